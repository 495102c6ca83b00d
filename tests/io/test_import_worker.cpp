// Import in a child process (io/import_worker.h) and the bytes it answers in
// (io/imported_scene_codec.h). The oracle is the import in this process: the
// worker's scene and errors must be the same. The real worker is this test
// binary (tests/test_main.cpp answers --import-worker); workers that crash,
// hang, exit or babble are /bin/sh one-liners.
#include <catch2/catch.hpp>

#include <fstream>

#include "accel/bvh/mesh_blas.h"
#include "io/import_worker.h"
#include "io/imported_scene_codec.h"
#include "temp_file.h"
#include "test_data.h"

using namespace hgrid;
using hgrid::test::TempDir;

namespace {

ImportWorker thisTestBinary() { return {std::filesystem::read_symlink("/proc/self/exe"), {}}; }
ImportWorker shellWorker(const std::string& script) { return {"/bin/sh", {"-c", script, "sh"}}; }

// Two objects (one a node with two materials), normals in the file for one
// mesh only, so both the file's and the computed normals travel.
std::filesystem::path writeSmallObj(const std::filesystem::path& dir) {
  std::ofstream(dir / "two.mtl") << "newmtl red\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nNs 40\n"
                                    "newmtl glow\nKd 0.2 0.2 0.2\nKe 3 3 1\n";
  std::ofstream(dir / "two.obj") << "mtllib two.mtl\n"
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\n"
                                    "vn 0 0 1\n"
                                    "o left\nusemtl red\nf 1//1 2//1 3//1\nf 2//1 4//1 3//1\n"
                                    "o right\nusemtl glow\nf 1 2 5\nf 2 6 5\n";
  return dir / "two.obj";
}

void requireSameScene(const ImportedScene& a, const ImportedScene& b) {
  CHECK(a.name == b.name);
  CHECK(a.path == b.path);
  CHECK(a.metresPerUnit == b.metresPerUnit);
  CHECK(a.materials == b.materials);
  CHECK(a.objects == b.objects);
  REQUIRE(a.meshes.size() == b.meshes.size());
  for (std::size_t m = 0; m < a.meshes.size(); ++m) {
    INFO("mesh " << m);
    CHECK(a.meshes[m].name == b.meshes[m].name);
    CHECK(a.meshes[m].path == b.meshes[m].path);
    const MeshAsset &x = a.meshes[m].blas->mesh(), &y = b.meshes[m].blas->mesh();
    CHECK(x.name == y.name);
    CHECK(x.positions == y.positions);
    CHECK(x.indices == y.indices);
    CHECK(x.normals == y.normals);
    CHECK(a.meshes[m].blas->bounds().lo == b.meshes[m].blas->bounds().lo);
    CHECK(a.meshes[m].blas->bounds().hi == b.meshes[m].blas->bounds().hi);
  }
}

// The import's error, in `worker` or in this process.
std::string importError(const std::filesystem::path& file, std::optional<ImportWorker> worker = std::nullopt) {
  try {
    importScene(file, {.worker = std::move(worker)});
  } catch (const ImportError& e) {
    return e.what();
  }
  FAIL("no ImportError for " << file);
  return {};
}

}  // namespace

TEST_CASE("The import worker answers the scene the import in this process makes", "[io][import][worker]") {
  const TempDir dir("import-worker");
  const std::filesystem::path obj = writeSmallObj(dir.path);
  const ImportedScene here = importScene(obj);
  REQUIRE(here.objects.size() == 2);
  REQUIRE(here.materials.size() >= 2);

  std::vector<float> progress;
  ImportOptions options;
  options.worker = thisTestBinary();
  options.progress = [&progress](float f) {
    progress.push_back(f);
    return true;
  };
  requireSameScene(importScene(obj, options), here);
  REQUIRE_FALSE(progress.empty());
  CHECK(std::is_sorted(progress.begin(), progress.end()));
  CHECK(progress.back() == 1.0f);

  SECTION("without computed normals, as asked") {
    ImportOptions noNormals;
    noNormals.computeMissingNormals = false;
    noNormals.worker = thisTestBinary();
    const ImportedScene a = importScene(obj, noNormals);
    noNormals.worker.reset();
    requireSameScene(a, importScene(obj, noNormals));
  }
}

TEST_CASE("A real mesh comes through the worker unchanged", "[io][import][worker]") {
  HGRID_REQUIRE_DATA_DIR(data);
  for (const char* name : {"CornellBox/CornellBox-Original.obj", "stanford-bunny-binary.ply", "BoxTextured.glb"}) {
    INFO(name);
    const ImportedScene here = importScene(data / name);
    requireSameScene(importScene(data / name, {.worker = thisTestBinary()}), here);
  }
}

TEST_CASE("The worker's errors are the import's errors", "[io][import][worker]") {
  const TempDir dir("import-worker-errors");
  std::ofstream(dir.path / "nan.obj") << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir.path / "lines.obj") << "v 0 0 0\nv 1 0 0\nl 1 2\n";
  for (const char* name : {"nan.obj", "lines.obj"}) {
    INFO(name);
    const std::string here = importError(dir.path / name);
    CHECK(importError(dir.path / name, thisTestBinary()) == here);
  }
}

TEST_CASE("A worker that dies, hangs or babbles costs an ImportError, not the caller", "[io][import][worker]") {
  const TempDir dir("import-worker-faults");
  const std::filesystem::path obj = writeSmallObj(dir.path);

  SECTION("a crash inside the importer (SIGSEGV)") {
    const std::string why = importError(obj, shellWorker("kill -SEGV $$"));
    CHECK_THAT(why, Catch::StartsWith(obj.string() + ": the importer crashed reading this file (signal 11"));
  }
  SECTION("an exit without an answer") {
    CHECK_THAT(importError(obj, shellWorker("exit 3")),
               Catch::Contains("the import worker exited with code 3 without an answer"));
  }
  SECTION("bytes that are no answer") {
    CHECK_THAT(importError(obj, shellWorker("printf 'S\\001\\000\\000\\000\\000\\000\\000\\000x'")),
               Catch::Contains("the import worker's answer is broken"));
  }
  SECTION("a worker that cannot be started") {
    CHECK_THAT(importError(obj, ImportWorker{dir.path / "no-such-worker", {}}),
               Catch::Contains("cannot start the import worker"));
  }
  SECTION("a worker that never answers is stopped by a cancel") {
    int calls = 0;
    ImportOptions options;
    options.worker = shellWorker("exec sleep 600");
    options.progress = [&calls](float) { return ++calls < 3; };
    CHECK_THROWS_AS(importScene(obj, options), ImportCancelled);
    CHECK(calls == 3);
  }
}

TEST_CASE("Files that crash Assimp cost an ImportError through the worker", "[io][import][worker]") {
  // Found by the fuzz_mesh campaigns (tests/fuzz/known-library-crashes/, its
  // README): each file is the format's index byte, then the mesh file.
  const std::filesystem::path folder = std::filesystem::path(HGRID_TESTS_DIR) / "fuzz/known-library-crashes";
  const TempDir dir("import-worker-crashes");
  int crashes = 0;
  for (const auto& [name, extension] : {std::pair{"glb_segv_in_gltf2_reader.glb", ".glb"},
                                        std::pair{"glb_segv_in_gltf2_reader_2.glb", ".glb"},
                                        std::pair{"ply_binary_segv_in_ply_reader.ply", ".ply"},
                                        std::pair{"ply_abort_triangulate_assert.ply", ".ply"}}) {
    INFO(name);
    const std::string input = test::readText(folder / name);  // binary-safe
    REQUIRE(input.size() > 1);
    const std::filesystem::path file = dir.path / (std::string("mesh") + extension);
    std::ofstream(file, std::ios::binary) << input.substr(1);
    const std::string why = importError(file, thisTestBinary());
    INFO(why);
    CHECK_THAT(why, Catch::StartsWith(file.string() + ": "));
    // A signal in Release; the address build's report ends the child with an exit code.
    crashes += why.find("the importer crashed reading this file (signal") != std::string::npos ||
               why.find("the import worker exited with code") != std::string::npos;
  }
  // The two PLY files crash Assimp read from a file too (the GLB ones only
  // from memory, as the fuzzer read them): each is an ImportError all the same.
  CHECK(crashes >= 2);
}

TEST_CASE("A broken answer is refused whatever its bytes", "[io][import][worker]") {
  const TempDir dir("import-codec");
  const ImportedScene scene = importScene(writeSmallObj(dir.path));
  const std::string bytes = encodeImportedScene(scene);
  requireSameScene(decodeImportedScene(bytes, "two.obj"), scene);

  // Every proper prefix is cut short somewhere.
  for (std::size_t n = 0; n < bytes.size(); ++n)
    CHECK_THROWS_AS(decodeImportedScene(std::string_view(bytes).substr(0, n), "two.obj"), ImportError);
  CHECK_THROWS_WITH(decodeImportedScene(bytes + "x", "two.obj"), Catch::Contains("1 bytes after the end"));

  // Any byte set to 0xff: a count past the end, an index past the
  // positions, a NaN, a bad kind; refused or decoded, never a wild read
  // (the address build runs this too).
  int refused = 0;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string flipped = bytes;
    flipped[at] = char(0xff);
    try {
      decodeImportedScene(flipped, "two.obj");
    } catch (const ImportError&) {
      ++refused;
    }
  }
  CHECK(refused > 0);

  ImportedScene outOfRange = scene;
  outOfRange.objects[0].mesh = std::uint32_t(scene.meshes.size());
  CHECK_THROWS_WITH(decodeImportedScene(encodeImportedScene(outOfRange), "two.obj"),
                    Catch::Contains("names no mesh and material of the import"));
}
