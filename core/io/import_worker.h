// Mesh import in a child process:
// Assimp's forty-odd readers parse whatever a file holds, and a file that
// crashes one of them must cost the studio an error message, not the editor
// and the user's work. Once a worker is configured (the studio does it at
// start, naming its own executable), importScene (scene_import.h) starts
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
// command line, the tests), imports run in the calling process as before.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/scene_import.h"

namespace hgrid {

inline constexpr std::string_view kImportWorkerFlag = "--import-worker";

struct ImportWorker {
  std::filesystem::path executable;
  std::vector<std::string> arguments;  // before kImportWorkerFlag and the file
};

// Process-wide; set once at start, before any import (not synchronised with
// imports running at the same time). nullopt: imports run in this process.
void setImportWorker(std::optional<ImportWorker> worker);
const std::optional<ImportWorker>& importWorker();

// The parent's side: runs the import in `worker`. Throws ImportError or
// ImportCancelled as importScene does.
ImportedScene importSceneInWorker(const ImportWorker& worker, const std::filesystem::path& file,
                                  const ImportOptions& options);

// The child's side, first thing in a main(): when argv[1] is
// kImportWorkerFlag, imports the file it names in this process, writes the
// answer on standard output and returns the exit code (0 when an answer,
// success or ImportError, was written; 2 for a bad command line); nullopt
// when argv asks for something else.
std::optional<int> runImportWorkerIfAsked(int argc, const char* const* argv);

}  // namespace hgrid
