// Where the tests find the real meshes of ../shared/data (design.md, "Real
// data"): the environment variable HGRID_DATA_DIR, else the directory CMake
// bakes in as HGRID_DEFAULT_DATA_DIR. A fresh clone without the data still
// passes: HGRID_REQUIRE_DATA_DIR skips the test case with a visible warning.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace hgrid::test {

inline std::optional<std::filesystem::path> findDataDir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("HGRID_DATA_DIR"); env && *env) {
    dir = env;
  } else {
#ifdef HGRID_DEFAULT_DATA_DIR
    dir = HGRID_DEFAULT_DATA_DIR;
#endif
  }
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace hgrid::test

// Declares `const std::filesystem::path var` (the data dir), or WARNs and
// returns from the test case when there is none.
#define HGRID_REQUIRE_DATA_DIR(var)                                                        \
  const auto var##_found = ::hgrid::test::findDataDir();                                   \
  if (!var##_found) {                                                                      \
    WARN("HGRID_DATA_DIR not found (set it to ../shared/data): skipping this test case"); \
    return;                                                                                \
  }                                                                                        \
  const std::filesystem::path var = *var##_found
