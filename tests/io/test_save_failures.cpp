// The bad-input matrix, saving: saveProject into a read-only
// folder, onto a full disk (RLIMIT_FSIZE in a child, SIGXFSZ ignored, so the
// write fails with EFBIG), over a folder, and killed with SIGKILL at 50
// random moments of a large save. Each failure says why in the system's
// words and keeps the old file byte for byte; a kill leaves the old or the
// new file, never a mix, checked by its bytes (and by loading the first
// file of each kind: the same bytes load the same). The studio's
// save path (SceneDocument::saveAs, the same saveProject) has the same cases
// with the document's state in tests/studio/test_save_errors.cpp.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <random>
#include <set>
#include <thread>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "child_process.h"
#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "temp_file.h"

namespace hgrid {
namespace {

namespace fs = std::filesystem;
using test::readText;
using test::TempDir;

// The files of a folder other than `kept` (a temporary left behind).
std::vector<std::string> strayFiles(const fs::path& folder, const std::string& kept) {
  std::vector<std::string> stray;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename() != kept) stray.push_back(entry.path().filename().string());
  return stray;
}

// A folder a lesser user may enter, holding an old project.
struct OldProject {
  TempDir dir{"save-failures"};
  fs::path file = dir.path / "scene.hgrid";
  std::string bytes;

  OldProject() {
    ::chmod(dir.path.c_str(), 0755);
    saveProject(makeBuiltinScene("sphereflake:1"), file);
    bytes = readText(file);
  }
};

// What a save of another scene said in a child after `prepare` (empty: saved).
test::ChildResult saveInChild(const fs::path& file, const std::function<bool()>& prepare) {
  return test::runInChild([&]() -> std::string {
    if (!prepare()) return "prepare failed";
    try {
      saveProject(makeBuiltinScene("sphereflake:2"), file);
    } catch (const ProjectError& e) {
      return e.what();
    }
    return "";
  });
}

}  // namespace

TEST_CASE("save failures: a read-only folder says why and keeps the old file", "[io][project][files][matrix]") {
  OldProject old;
  REQUIRE(::chmod(old.dir.path.c_str(), 0555) == 0);
  const test::ChildResult r = saveInChild(old.file, test::becomeLesserUser);
  ::chmod(old.dir.path.c_str(), 0755);
  INFO("child said: " << r.said);
  REQUIRE(r.exited);
  CHECK_THAT(r.said, Catch::StartsWith(old.file.string() + ": cannot save: ") && Catch::Contains("Permission denied"));
  CHECK(readText(old.file) == old.bytes);
  CHECK(strayFiles(old.dir.path, "scene.hgrid").empty());
}

TEST_CASE("save failures: a full disk (a file size limit) says why and keeps the old file",
          "[io][project][files][matrix]") {
  OldProject old;
  const test::ChildResult r = saveInChild(old.file, [] {
    std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing
    const rlimit limit{4096, 4096};  // the sphereflake:2 project is larger
    return ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
  });
  INFO("child said: " << r.said);
  REQUIRE(r.exited);
  CHECK_THAT(r.said, Catch::StartsWith(old.file.string() + ": cannot save: ") && Catch::Contains("File too large"));
  CHECK(readText(old.file) == old.bytes);
  CHECK(strayFiles(old.dir.path, "scene.hgrid").empty());
}

TEST_CASE("save failures: a folder where the file should be says why and keeps the folder",
          "[io][project][files][matrix]") {
  OldProject old;
  const fs::path inTheWay = old.dir.path / "folder.hgrid";
  fs::create_directory(inTheWay);
  test::writeText(inTheWay / "inside.txt", "kept");
  CHECK_THROWS_WITH(saveProject(makeBuiltinScene("sphereflake:1"), inTheWay),
                    Catch::StartsWith(inTheWay.string() + ": cannot save: ") && Catch::Contains("Is a directory"));
  CHECK(readText(inTheWay / "inside.txt") == "kept");
  CHECK(readText(old.file) == old.bytes);
  CHECK(strayFiles(old.dir.path, "scene.hgrid") == std::vector<std::string>{"folder.hgrid"});
}

TEST_CASE("save failures: kill -9 at 50 random moments of a large save leaves the old or the new file",
          "[io][project][files][matrix]") {
  TempDir dir("save-kill");
  const fs::path file = dir.path / "big.hgrid";
  // Two scenes of the same size whose every object differs: a mix of the two
  // files would be neither.
  // sphereflake:4 (2 MB) here; under AddressSanitizer, whose saves are 5 to 9
  // times slower, sphereflake:3 (250 KB): the 50 kills take 13 s, not 128 s.
  const Scene oldScene = makeBuiltinScene(test::kAddressSanitizer ? "sphereflake:3" : "sphereflake:4");
  Scene newScene = oldScene;
  for (SceneObject& o : newScene.objects) o.transform.translation.z += 0.5f;
  newScene.name = "moved";
  const fs::path oldFile = dir.path / "old.reference", newFile = dir.path / "new.reference";
  saveProject(oldScene, oldFile);
  saveProject(newScene, newFile);
  const std::string oldBytes = readText(oldFile), newBytes = readText(newFile);
  REQUIRE(oldBytes.size() > (test::kAddressSanitizer ? 200'000u : 1'000'000u));
  const std::string oldText = serializeProject(loadProject(oldFile), file);
  const std::string newText = serializeProject(loadProject(newFile), file);

  // How long a save takes here (fork included), to spread the kills over it.
  const auto start = std::chrono::steady_clock::now();
  const test::ChildResult timed = test::runInChild([&] {
    saveProject(newScene, dir.path / "timed.hgrid");
    return std::string();
  });
  REQUIRE(timed.exited);
  const auto saveTime = std::chrono::steady_clock::now() - start;
  fs::remove(dir.path / "timed.hgrid");

  std::mt19937 rng(13);
  std::uniform_int_distribution<long long> moment(0, std::chrono::duration_cast<std::chrono::microseconds>(saveTime).count() * 3 / 2);
  int keptOld = 0, gotNew = 0;
  std::set<std::string> temporariesLeft;  // by killed saves, each seen once (a later save may remove it)
  for (int trial = 0; trial < 50; ++trial) {
    fs::copy_file(oldFile, file, fs::copy_options::overwrite_existing);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        saveProject(newScene, file);
      } catch (...) {
        ::_exit(1);
      }
      ::_exit(0);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(moment(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK((WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)));

    INFO("trial " << trial);
    const std::string bytes = readText(file);
    const bool isOld = bytes == oldBytes, isNew = bytes == newBytes;
    CHECK((isOld || isNew));
    if ((isOld && keptOld == 0) || (isNew && gotNew == 0)) {  // the same bytes load the same: once for each
      const std::string loaded = serializeProject(loadProject(file), file);
      CHECK(loaded == (isNew ? newText : oldText));
    }
    keptOld += isOld;
    gotNew += isNew;
    for (const std::string& stray : strayFiles(dir.path, "big.hgrid"))
      if (stray.find(".tmp-") != std::string::npos) temporariesLeft.insert(stray);  // never the project
  }
  INFO("a save takes " << std::chrono::duration<double>(saveTime).count() << " s; " << keptOld
                       << " kills kept the old file, " << gotNew << " found the new one, " << temporariesLeft.size()
                       << " left a temporary");
  CHECK(keptOld + gotNew == 50);
  CHECK(keptOld > 0);  // some kills came before the rename: the test saw a save cut short
  CHECK(gotNew > 0);
  // The next save of the file removes what the killed ones left.
  saveProject(newScene, file);
  for (const std::string& stray : strayFiles(dir.path, "big.hgrid")) CHECK(stray.find(".tmp-") == std::string::npos);
}

TEST_CASE("save failures: a save removes the temporaries of killed saves of its file, and only those",
          "[io][project][files][matrix]") {
  OldProject old;
  // A temporary as a killed save leaves it: named by a process that is gone.
  const pid_t gone = ::fork();
  REQUIRE(gone >= 0);
  if (gone == 0) ::_exit(0);
  REQUIRE(::waitpid(gone, nullptr, 0) == gone);
  // And one of a process still running (a save in progress elsewhere).
  const pid_t running = ::fork();
  REQUIRE(running >= 0);
  if (running == 0) {
    ::pause();
    ::_exit(0);
  }
  const auto temporary = [&](const std::string& project, pid_t pid) {
    const std::string name = project + ".tmp-" + std::to_string(pid) + "-3";
    test::writeText(old.dir.path / name, "half a project");
    return name;
  };
  temporary("scene.hgrid", gone);
  const std::set<std::string> kept{temporary("scene.hgrid", running), temporary("scene.hgrid", ::getpid()),
                                   temporary("other.hgrid", gone), "scene.hgrid.tmp-notapid-1"};
  test::writeText(old.dir.path / "scene.hgrid.tmp-notapid-1", "not ours");

  saveProject(makeBuiltinScene("sphereflake:1"), old.file);
  ::kill(running, SIGKILL);
  ::waitpid(running, nullptr, 0);
  const std::vector<std::string> left = strayFiles(old.dir.path, "scene.hgrid");
  CHECK(std::set<std::string>(left.begin(), left.end()) == kept);
}

}  // namespace hgrid
