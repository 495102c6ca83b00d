// Scratch files and folders in the system's temporary folder, removed when
// the test case ends, for tests that write broken or generated input files;
// and reading and writing a whole file. Each scratch path is this process's
// alone: CTest runs test cases as parallel processes, and two checkouts (or
// CI beside a developer) run the same cases at once.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace hgrid::test {

// A path in the temporary folder that no other process, and no other call in
// this one, is given: the process id and a count before `name`, which stays
// the end of the file name (its extension picks the importer).
inline std::filesystem::path uniqueTempPath(const std::string& name) {
  static std::atomic<unsigned> made{0};
  return std::filesystem::temp_directory_path() /
         ("hgrid-test-" + std::to_string(::getpid()) + "-" + std::to_string(made++) + "-" + name);
}

// A file path, not created; the file is removed at the end if written.
struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& name) : path(uniqueTempPath(name)) {}
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
};

// A fresh, empty folder (one a process of the same id left is emptied first).
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) : path(uniqueTempPath(name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Creates the folders on the way.
inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

}  // namespace hgrid::test
