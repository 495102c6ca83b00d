// The bad-input matrix, files that cannot be read: a folder where
// a file is expected and a file without read permission (chmod 000), for a
// project, a mesh file and a project's mesh. Each is an error naming the
// file and saying why. Root reads through any permission bit, so the
// unreadable cases run in a child that first becomes `nobody` (the rays
// file's cases are in tests/app/test_rays_file_input.cpp).
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include "child_process.h"
#include "io/mesh_import.h"
#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "temp_file.h"

namespace hgrid {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::writeText;

constexpr const char* kTetrahedronObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// What `read` threw in a child run as a lesser user (empty: it read the file).
std::string errorAsLesserUser(const std::function<void()>& read) {
  const test::ChildResult r = test::runInChild([&]() -> std::string {
    if (!test::becomeLesserUser()) return "could not become a lesser user";
    try {
      read();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  });
  REQUIRE(r.exited);
  return r.said;
}

std::string errorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A folder a lesser user may enter with a project, its mesh and an
// unreadable copy of each.
struct Inputs {
  TempDir dir{"unreadable"};
  fs::path mesh = dir.path / "tetra.obj", lockedMesh = dir.path / "locked.obj";
  fs::path project = dir.path / "p.hgrid", lockedProject = dir.path / "locked.hgrid";
  fs::path folder = dir.path / "folder.hgrid", folderMesh = dir.path / "folder.obj";

  Inputs() {
    ::chmod(dir.path.c_str(), 0755);
    writeText(mesh, kTetrahedronObj);
    writeText(lockedMesh, kTetrahedronObj);
    saveProject(makeBuiltinScene("sphereflake:1"), project);
    fs::copy_file(project, lockedProject);
    ::chmod(lockedMesh.c_str(), 0);
    ::chmod(lockedProject.c_str(), 0);
    fs::create_directory(folder);
    fs::create_directory(folderMesh);
  }
  std::string projectUsing(const fs::path& meshFile) const {
    return R"({"format": "hgrid-project", "version": 1, "meshes": [{"path": ")" + meshFile.filename().string() +
           R"("}], "objects": [{"id": 0, "kind": "mesh", "mesh": 0}]})";
  }
};

}  // namespace

TEST_CASE("unreadable inputs: a folder where a project or a mesh file is expected", "[io][input][files][matrix]") {
  const Inputs in;
  CHECK_THAT(errorOf([&] { loadProject(in.folder); }),
             Catch::StartsWith(in.folder.string() + ": cannot read: ") && Catch::Contains("Is a directory"));
  CHECK_THAT(errorOf([&] { importMesh(in.folderMesh); }),
             Catch::StartsWith(in.folderMesh.string() + ": ") && Catch::Contains("not a regular file"));
  const fs::path file = in.dir.path / "uses-folder.hgrid";
  CHECK_THAT(errorOf([&] { parseProject(in.projectUsing(in.folderMesh), file); }),
             Catch::StartsWith(file.string() + ": /meshes/0/path: ") && Catch::Contains(in.folderMesh.string()) &&
                 Catch::Contains("not a regular file"));
  // The readable ones read, so the refusals above are about the folders.
  CHECK(loadProject(in.project).objects.size() == 12);
  CHECK(parseProject(in.projectUsing(in.mesh), file).objects.size() == 1);
}

TEST_CASE("unreadable inputs: a project or a mesh file without read permission says so",
          "[io][input][files][matrix]") {
  const Inputs in;
  CHECK_THAT(errorAsLesserUser([&] { loadProject(in.lockedProject); }),
             Catch::StartsWith(in.lockedProject.string() + ": cannot read: ") && Catch::Contains("Permission denied"));
  CHECK_THAT(errorAsLesserUser([&] { importMesh(in.lockedMesh); }),
             Catch::StartsWith(in.lockedMesh.string() + ": ") && Catch::Contains("Permission denied"));
  const fs::path file = in.dir.path / "uses-locked.hgrid";
  CHECK_THAT(errorAsLesserUser([&] { parseProject(in.projectUsing(in.lockedMesh), file); }),
             Catch::StartsWith(file.string() + ": /meshes/0/path: ") && Catch::Contains(in.lockedMesh.string()) &&
                 Catch::Contains("Permission denied"));
  // The same user reads the readable ones.
  CHECK(errorAsLesserUser([&] { loadProject(in.project); }).empty());
  CHECK(errorAsLesserUser([&] { importMesh(in.mesh); }).empty());
}

}  // namespace hgrid
