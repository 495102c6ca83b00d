// The bad-input matrix, the rays file of `hgrid check
// --rays-file`: every one of a ray's eight numbers written as NaN, an
// infinity or a number past the float range, in turn, is an InputError
// naming the file, the line and the field (only tmax may be infinite); a
// folder where the file is expected and a file without read permission
// (read in a child run as `nobody`: root reads through any permission bit)
// say what they are.
#include <catch2/catch.hpp>

#include <sstream>

#include <sys/stat.h>

#include "child_process.h"
#include "cli_args.h"
#include "rays_file.h"
#include "temp_file.h"

namespace hgrid::cli {
namespace {

namespace fs = std::filesystem;

// Each column's name as the messages put it.
constexpr const char* kColumns[8] = {"(ox)", "(oy)", "(oz)", "(dx)", "(dy)", "(dz)", "(tmin)", "(tmax)"};
// The word of the check that refuses each column's value.
constexpr const char* kFields[8] = {"origin", "origin", "origin", "direction", "direction", "direction", "tmin", "tmax"};

std::string errorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("rays file: NaN, infinities and numbers past the float range in every field", "[rays][input][matrix]") {
  const std::string good[8] = {"0", "0", "5", "0", "0", "-1", "0", "100"};
  const std::string header = "# a comment, then a good ray\n0 0 5 0 0 -1\n";
  for (int column = 0; column < 8; ++column) {
    for (const char* bad : {"nan", "-nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e999", "1e39"}) {
      std::string line;
      for (int i = 0; i < 8; ++i) {
        if (i) line += ' ';
        line += i == column ? std::string(bad) : good[i];
      }
      std::istringstream in(header + line + "\n");
      INFO(line);
      const bool allowed = column == 7 && (std::string(bad) == "inf" || std::string(bad) == "infinity");
      const std::string error = errorOf([&] { readRays(in, "bad.rays"); });
      if (allowed) {
        CHECK(error.empty());
      } else {
        CHECK_THAT(error, Catch::StartsWith("bad.rays:3: ") &&
                              (Catch::Contains(kFields[column]) || Catch::Contains(kColumns[column])));
      }
    }
  }
}

TEST_CASE("rays file: a folder and a file without read permission say what they are", "[rays][input][files][matrix]") {
  test::TempDir dir("rays-input");
  ::chmod(dir.path.c_str(), 0755);
  const fs::path folder = dir.path / "folder.rays", locked = dir.path / "locked.rays", readable = dir.path / "ok.rays";
  fs::create_directory(folder);
  test::writeText(locked, "0 0 5 0 0 -1\n");
  test::writeText(readable, "0 0 5 0 0 -1\n");
  ::chmod(locked.c_str(), 0);
  CHECK_THAT(errorOf([&] { readRaysFile(folder); }),
             Catch::StartsWith(folder.string() + ": ") && Catch::Contains("not a regular file"));
  const auto asLesserUser = [&](const fs::path& file) {
    const test::ChildResult r = test::runInChild([&]() -> std::string {
      if (!test::becomeLesserUser()) return "could not become a lesser user";
      return errorOf([&] { readRaysFile(file); });
    });
    REQUIRE(r.exited);
    return r.said;
  };
  CHECK_THAT(asLesserUser(locked), Catch::StartsWith(locked.string() + ": ") && Catch::Contains("Permission denied"));
  CHECK(asLesserUser(readable).empty());  // the same user reads a readable one
}

}  // namespace hgrid::cli
