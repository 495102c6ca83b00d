#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <string>

#include "io/mesh_import.h"
#include "temp_file.h"
#include "test_data.h"

using namespace hgrid;

namespace {
using test::TempFile;

// The first `fraction` of a file's bytes, written to `out`.
void writeTruncated(const std::filesystem::path& in, const std::filesystem::path& out, double fraction) {
  std::ifstream src(in, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(src), {}};
  std::ofstream(out, std::ios::binary) << bytes.substr(0, std::size_t(double(bytes.size()) * fraction));
}
}  // namespace

TEST_CASE("Every mesh in the data dir imports with the triangle count of SOURCES.md", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const std::pair<const char*, std::size_t> expected[] = {
      {"stanford-bunny.obj", 69451},
      {"stanford-bunny-binary.ply", 69451},
      {"bunny-decimated.off", 6966},
      {"teapot.obj", 6320},
      {"suzanne.obj", 968},
      {"spider-binary.stl", 1368},
      {"BoxTextured.glb", 12},
      {"BoxTextured-glTF/BoxTextured.gltf", 12},
      {"CornellBox/CornellBox-Original.obj", 36},
      {"CornellBox/CornellBox-Mirror.obj", 36},
      {"cornell_box_embree/cornell_box.obj", 36},
  };
  for (const auto& [file, triangles] : expected) {
    INFO(file);
    const MeshAsset mesh = importMesh(dir / file);
    CHECK(mesh.triangleCount() == triangles);
    CHECK(mesh.name == std::filesystem::path(file).filename().string());
  }
}

TEST_CASE("OBJ and PLY bunny import to the same bounds", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const Aabb obj = importMesh(dir / "stanford-bunny.obj").bounds();
  const Aabb ply = importMesh(dir / "stanford-bunny-binary.ply").bounds();
  for (int a = 0; a < 3; ++a) {
    CHECK(obj.lo[a] == Approx(ply.lo[a]).margin(1e-6));
    CHECK(obj.hi[a] == Approx(ply.hi[a]).margin(1e-6));
  }
  // SOURCES.md: [-0.0947, 0.0330, -0.0619] .. [0.0610, 0.1873, 0.0588].
  CHECK(obj.lo.x == Approx(-0.0947).margin(1e-4));
  CHECK(obj.hi.y == Approx(0.1873).margin(1e-4));
}

TEST_CASE("glTF node transforms are applied: the box lands in its world bounds", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  // The parent node rotates Y-up to Z-up; the unit box stays [-0.5, 0.5]^3.
  for (const char* file : {"BoxTextured.glb", "BoxTextured-glTF/BoxTextured.gltf"}) {
    INFO(file);
    const Aabb b = importMesh(dir / file).bounds();
    for (int a = 0; a < 3; ++a) {
      CHECK(b.lo[a] == Approx(-0.5f).margin(1e-6));
      CHECK(b.hi[a] == Approx(0.5f).margin(1e-6));
    }
  }
}

TEST_CASE("A missing mesh file is an ImportError naming the file", "[io][import][input]") {
  const TempFile missing("hgrid-no-such-mesh.obj");  // never written
  CHECK_THROWS_AS(importMesh(missing.path), ImportError);
  CHECK_THROWS_WITH(importMesh(missing.path),
                    Catch::Contains(missing.path.string()) && Catch::Contains("no such file"));
}

TEST_CASE("A truncated or garbage mesh file is an ImportError naming the file", "[io][import][input]") {
  SECTION("garbage bytes with a mesh extension") {
    TempFile tmp("hgrid-garbage.glb");
    std::ofstream(tmp.path, std::ios::binary) << "this is not a glb file";
    CHECK_THROWS_AS(importMesh(tmp.path), ImportError);
    CHECK_THROWS_WITH(importMesh(tmp.path), Catch::Contains(tmp.path.string()));
  }
  SECTION("an OBJ without faces has no triangles") {
    TempFile tmp("hgrid-no-faces.obj");
    std::ofstream(tmp.path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    CHECK_THROWS_WITH(importMesh(tmp.path), Catch::Contains(tmp.path.string()));
  }
  SECTION("truncated real files") {
    HGRID_REQUIRE_DATA_DIR(dir);
    for (const char* file : {"stanford-bunny-binary.ply", "BoxTextured.glb"}) {
      INFO(file);
      TempFile tmp(std::string("hgrid-truncated-") + file);
      writeTruncated(dir / file, tmp.path, 0.5);
      CHECK_THROWS_AS(importMesh(tmp.path), ImportError);
      CHECK_THROWS_WITH(importMesh(tmp.path), Catch::Contains(tmp.path.string()));
    }
  }
}
