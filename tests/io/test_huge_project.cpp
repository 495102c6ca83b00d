// The bad-input matrix, a 10^7-object project: generated here into
// a temporary file (300 MB of the smallest objects a project can hold), it
// is refused while it is parsed, once its "objects" pass kMaxProjectEntries
// (2^20): the parse of a million entries, about 3 s here, not the 80 s and
// 6 GB a full load of it takes. A scene past the limit is not saved either,
// so nothing the loader would refuse is ever written.
#include <catch2/catch.hpp>

#include <fstream>

#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "temp_file.h"

namespace hgrid {

namespace fs = std::filesystem;

TEST_CASE("huge project: 10^7 objects are refused while parsing, naming the file and the array",
          "[io][project][input][matrix]") {
  test::TempDir dir("huge-project");
  const fs::path file = dir.path / "ten-million.hgrid";
  {
    std::ofstream out(file, std::ios::binary);
    out << R"({"format": "hgrid-project", "version": 1, "objects": [)";
    std::string chunk;
    for (std::size_t id = 0; id < 10'000'000; ++id) {
      chunk += (id ? ",{\"id\":" : "{\"id\":") + std::to_string(id) + ",\"kind\":\"sphere\"}";
      if (chunk.size() > (1u << 20)) {
        out << chunk;
        chunk.clear();
      }
    }
    out << chunk << "]}";
    REQUIRE(out.good());
  }
  CHECK_THROWS_WITH(loadProject(file), Catch::StartsWith(file.string() + ": /objects: more than 1048576 entries"));
}

TEST_CASE("huge project: a scene past the limit is not saved, the old file kept", "[io][project][input][matrix]") {
  test::TempDir dir("huge-save");
  const fs::path file = dir.path / "p.hgrid";
  saveProject(makeBuiltinScene("sphereflake:1"), file);
  const std::string before = test::readText(file);
  Scene huge = makeBuiltinScene("sphereflake:0");
  huge.objects.resize(kMaxProjectEntries + 1, huge.objects.front());
  CHECK_THROWS_WITH(saveProject(huge, file),
                    Catch::StartsWith(file.string() + ": cannot save: /objects: 1048577 entries, more than"));
  CHECK(test::readText(file) == before);
}

}  // namespace hgrid
