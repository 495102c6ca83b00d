// A scratch file in the system's temporary folder, removed when the test
// case ends, for tests that write broken or generated input files.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace hgrid::test {

struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& name) : path(std::filesystem::temp_directory_path() / name) {}
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
};

}  // namespace hgrid::test
