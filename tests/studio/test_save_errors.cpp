// Saving that cannot succeed: into a read-only
// folder, onto a full disk (a file size limit, RLIMIT_FSIZE, in a child
// process) and over a path that is a folder. Each says why in the system's
// words, keeps the document modified, leaves the old file's bytes as they
// were and leaves no temporary file behind. The first two run in a forked
// child: the limit must not reach this process, and a read-only folder only
// stops a process without root's override, so a child run as root first
// becomes `nobody`.
#include <catch2/catch.hpp>

#include <QDir>
#include <QTemporaryDir>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <csignal>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "child_process.h"
#include "document_commands.h"
#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "scene_document.h"

namespace hgrid::studio {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Files in `folder` other than the given ones (a temporary left behind).
std::vector<std::string> strayFiles(const fs::path& folder, const std::vector<std::string>& expected) {
  std::vector<std::string> stray;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (std::find(expected.begin(), expected.end(), name) == expected.end()) stray.push_back(name);
  }
  return stray;
}

// What a save of a modified document said: the error (empty when it saved)
// and whether the document stayed modified.
struct SaveResult {
  std::string error;
  bool modified = false;
};

SaveResult saveModified(const fs::path& file) {
  SceneDocument doc(makeBuiltinScene("sphereflake:2"));
  const SceneObject& o = doc.scene().objects.front();
  Transform moved = o.transform;
  moved.translation.z += 1.0f;
  pushTransforms(doc, {{o.id, moved}}, newInteraction());
  SaveResult result;
  try {
    doc.saveAs(QString::fromStdString(file.string()));
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  result.modified = doc.isModified();
  return result;
}

// Runs `prepare` (limits, a lesser user) then saveModified(file) in a forked
// child, and brings the result back through a pipe.
SaveResult saveInChild(const fs::path& file, const std::function<bool()>& prepare) {
  const test::ChildResult r = test::runInChild([&]() -> std::string {
    if (!prepare()) return "?prepare failed";
    const SaveResult saved = saveModified(file);
    return (saved.modified ? "1" : "0") + saved.error;
  });
  REQUIRE(r.exited);
  REQUIRE(!r.said.empty());
  INFO("child said: " << r.said);
  REQUIRE(r.said[0] != '?');
  return {r.said.substr(1), r.said[0] == '1'};
}

struct OldProject {
  QTemporaryDir root;
  fs::path folder, file;
  std::string bytes;

  OldProject() {
    REQUIRE(root.isValid());
    ::chmod(root.path().toLocal8Bit().constData(), 0755);  // a lesser user may enter
    folder = fs::path(root.path().toStdString()) / "project";
    fs::create_directory(folder);
    file = folder / "scene.hgrid";
    saveProject(makeBuiltinScene("sphereflake:1"), file);
    bytes = readBytes(file);
    REQUIRE(!bytes.empty());
  }
};

}  // namespace

TEST_CASE("save errors: a read-only folder says why, stays modified, keeps the old file", "[studio][files]") {
  OldProject old;
  REQUIRE(::chmod(old.folder.c_str(), 0555) == 0);
  const SaveResult r = saveInChild(old.file, test::becomeLesserUser);  // root writes anywhere
  ::chmod(old.folder.c_str(), 0755);
  CHECK(r.error.find(old.file.string()) == 0);
  CHECK(r.error.find("Permission denied") != std::string::npos);
  CHECK(r.modified);
  CHECK(readBytes(old.file) == old.bytes);
  CHECK(strayFiles(old.folder, {"scene.hgrid"}).empty());
}

TEST_CASE("save errors: a full disk (a file size limit) says why, stays modified, keeps the old file",
          "[studio][files]") {
  OldProject old;
  const SaveResult r = saveInChild(old.file, [] {
    std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing
    const rlimit limit{4096, 4096};  // the sphereflake:2 project is larger
    return ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
  });
  CHECK(r.error.find(old.file.string()) == 0);
  CHECK(r.error.find("File too large") != std::string::npos);
  CHECK(r.modified);
  CHECK(readBytes(old.file) == old.bytes);
  CHECK(strayFiles(old.folder, {"scene.hgrid"}).empty());
}

TEST_CASE("save errors: a folder in the way says why, stays modified, keeps the folder", "[studio][files]") {
  OldProject old;
  const fs::path inTheWay = old.folder / "folder.hgrid";
  fs::create_directory(inTheWay);
  { std::ofstream(inTheWay / "inside.txt") << "kept"; }
  const SaveResult r = saveModified(inTheWay);
  CHECK(r.error.find(inTheWay.string()) == 0);
  CHECK(r.error.find("Is a directory") != std::string::npos);
  CHECK(r.modified);
  CHECK(readBytes(inTheWay / "inside.txt") == "kept");
  CHECK(strayFiles(old.folder, {"scene.hgrid", "folder.hgrid"}).empty());
  CHECK(readBytes(old.file) == old.bytes);
}

}  // namespace hgrid::studio
