// Writing a file so that a reader, a crash or a kill at any moment finds the
// old bytes or the new ones, never a mix: the bytes go to a temporary beside
// the file (NAME.tmp-PID-N, on the same file system), are flushed to disk,
// and the temporary is renamed over the file, which is atomic. A temporary
// left by a writer that was killed is removed by the next write of the same
// file, once its process is gone.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace hgrid {

// Why a write failed, in the system's words ("Permission denied", "File too
// large", "No space left on device", "Is a directory"), naming the
// temporary when that is what failed. The file itself is untouched.
struct AtomicWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void writeFileAtomically(const std::filesystem::path& file, std::string_view bytes);

}  // namespace hgrid
