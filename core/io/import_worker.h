// Mesh import, in a child process or in this one: importScene checks the
// file, then reads it in the worker ImportOptions::worker names, or in this
// process (scene_import.h) when it names none.
//
// Assimp's forty-odd readers parse whatever a file holds, and a file that
// crashes one of them must cost the studio an error message, not the editor
// and the user's work. With a worker (the studio names its own executable),
// importScene starts
//
//     WORKER [ARGS...] --import-worker FILE normals|no-normals
//
// and reads its answer from the child's standard output: progress reports
// while Assimp reads, then either the ImportedScene (imported_scene_codec.h)
// or the ImportError message the child's import threw. The child's standard
// error is the parent's, so a sanitizer report or a crash message still
// shows. A child that dies (a signal, or an exit without an answer) is an
// ImportError naming the file and the signal; a cancel from the progress
// callback kills the child and is an ImportCancelled, so a reader stuck in a
// loop is stopped by the user's Cancel. The parent validates what it reads
// and builds the meshes' BVHs itself.
//
// The cost is a process start (about 20 ms for the studio's executable) and
// a copy of the triangles through a pipe, against an import that takes
// 100 ms or more for a mesh worth a progress bar. Without a worker (the
// command line, most tests), imports run in the calling process.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "io/scene_import.h"

namespace hgrid {

inline constexpr std::string_view kImportWorkerFlag = "--import-worker";

// Throws ImportError (bad file, or a worker that crashed or broke its answer)
// or ImportCancelled (the callback said stop). A missing, irregular or
// unreadable file is refused first, in the system's words, wherever the
// import would run.
ImportedScene importScene(const std::filesystem::path& file, const ImportOptions& options = {});

// The child's side, first thing in a main(): when argv[1] is
// kImportWorkerFlag, imports the file it names in this process, writes the
// answer on standard output and returns the exit code (0 when an answer,
// success or ImportError, was written; 2 for a bad command line); nullopt
// when argv asks for something else.
std::optional<int> runImportWorkerIfAsked(int argc, const char* const* argv);

}  // namespace hgrid
