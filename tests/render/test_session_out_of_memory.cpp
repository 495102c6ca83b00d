// The bad-input matrix, allocation failures in the render
// session: under an address-space limit (RLIMIT_AS, a soft limit a little
// above what the process maps, in a child process) a film that cannot be
// allocated (render options of 16384 x 16384), a frame that cannot be
// (4096 x 4096: the film fits, its published copy does not), and a scene
// whose structure cannot be (a uniform grid of 2^24 cells) each give a frame
// carrying the error, the scene unchanged, and a worker that renders the
// next edit to the from-scratch image. The child is this test binary run
// again on a hidden test case (a fresh process: fork would copy one thread of
// a process whose TBB workers exist). AddressSanitizer reserves terabytes of
// address space, so under it the case is skipped, visibly.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "child_process.h"
#include "render/render_fixtures.h"
#include "render/render_session.h"
#include "render/session_test_support.h"
#include "scene/builtin_scenes.h"

namespace hgrid {
namespace {

using test::idle;
using test::smallOptions;

constexpr const char* kChildCase = "session out of memory: the child's part";
constexpr const char* kChildVariable = "HGRID_OUT_OF_MEMORY_CHILD";
constexpr std::size_t kMiB = std::size_t(1) << 20;

// The address space the process maps now (VmSize of /proc/self/status).
std::size_t mappedBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmSize:", 0) == 0) return std::size_t(std::stoull(line.substr(7))) * 1024;
  FAIL("no VmSize in /proc/self/status");
  return 0;
}

// The soft limit `headroom` above what is mapped now; the hard limit stays,
// so liftLimit() can take it back.
void limitAddressSpace(std::size_t headroom) {
  rlimit limit{};
  REQUIRE(::getrlimit(RLIMIT_AS, &limit) == 0);
  limit.rlim_cur = rlim_t(mappedBytes() + headroom);
  REQUIRE(::setrlimit(RLIMIT_AS, &limit) == 0);
}
void liftLimit() {
  rlimit limit{};
  REQUIRE(::getrlimit(RLIMIT_AS, &limit) == 0);
  limit.rlim_cur = limit.rlim_max;
  REQUIRE(::setrlimit(RLIMIT_AS, &limit) == 0);
}

// Runs this binary on the hidden case; its exit code and output.
test::ChildResult runChildCase() {
  int ends[2];
  REQUIRE(::pipe(ends) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::dup2(ends[1], STDOUT_FILENO);
    ::dup2(ends[1], STDERR_FILENO);
    ::close(ends[0]);
    ::close(ends[1]);
    ::setenv(kChildVariable, "1", 1);
    ::execl("/proc/self/exe", "hgrid_session_tests", kChildCase, static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(ends[1]);
  test::ChildResult result;
  char buffer[4096];
  for (ssize_t n; (n = ::read(ends[0], buffer, sizeof buffer)) > 0;) result.said.append(buffer, std::size_t(n));
  ::close(ends[0]);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  result.exited = WIFEXITED(status);
  result.code = result.exited ? WEXITSTATUS(status) : -1;
  result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return result;
}

}  // namespace

TEST_CASE("session out of memory: a film, a frame and a structure that cannot be allocated give error frames",
          "[session][errors][matrix][memory]") {
  if (test::kSanitizerReservesAddressSpace) {
    WARN("skipped: RLIMIT_AS cannot work under AddressSanitizer or ThreadSanitizer, which reserve terabytes of "
         "address space");
    return;
  }
  const test::ChildResult r = runChildCase();
  INFO("the child said:\n" << r.said);
  REQUIRE(r.exited);
  CHECK(r.code == 0);
  CHECK_THAT(r.said, Catch::Contains("All tests passed"));
}

// Every frame's error and whether one failed, gathered on the worker as
// each is published: an error rides on the frame after it, which need not
// be the one the session is idle at.
struct FrameLog {
  std::atomic<const RenderSession*> session{nullptr};
  std::mutex mutex;
  std::string errors;
  bool anyFailed = false;

  void onFrame() {
    const RenderSession* s = session.load();
    if (!s) return;
    const auto frame = s->latestFrame();
    std::lock_guard lock(mutex);
    errors += frame->error + "\n";
    anyFailed = anyFailed || frame->failed;
  }
  std::pair<std::string, bool> take() {
    std::lock_guard lock(mutex);
    std::pair<std::string, bool> out{std::move(errors), anyFailed};
    errors.clear();
    anyFailed = false;
    return out;
  }
};

TEST_CASE("session out of memory: the child's part", "[.]") {
  if (!std::getenv(kChildVariable)) return;  // only in the child runChildCase() starts
  liftLimit();  // each section runs the case again from here
  Scene model = test::mixedScene();
  const Scene start = model;
  const RenderOptions small = smallOptions();
  FrameLog log;
  SessionOptions options;
  options.onFrame = [&log] { log.onFrame(); };
  RenderSession session(model, small, options);
  log.session = &session;
  idle(session);
  const edit::Move move{model.objects[2].id, {0.3f, 0.2f, 1.1f}};
  REQUIRE(applyEdit(model, move).applied());
  const Image want = test::reference(model, small);
  log.take();

  SECTION("a film that cannot be allocated: the old options stay, with the error") {
    limitAddressSpace(256 * kMiB);
    RenderOptions huge = small;
    huge.width = huge.height = kMaxRenderSide;  // 4 GiB of film
    session.post(edit::SetRenderOptions{huge});
    const auto frame = idle(session);
    CHECK_THAT(log.take().first, Catch::Contains("render options: ") && Catch::Contains("bad_alloc"));
    CHECK(frame->image.width == small.width);
    CHECK(frame->converged);
  }
  SECTION("a frame that cannot be allocated: an error frame with the last image") {
    RenderOptions large = small;
    large.width = large.height = 4096;
    const std::size_t pixels = std::size_t(large.width) * std::size_t(large.height);
    // The film (sum and count) and the preview fit, the published copy of the preview does not.
    limitAddressSpace(pixels * (16 + 12) + 64 * kMiB);
    session.post(edit::SetRenderOptions{large});
    const auto frame = idle(session);
    CHECK(frame->failed);
    CHECK_THAT(frame->error, Catch::Contains("bad_alloc"));
    CHECK(frame->image.width == small.width);  // the last good image
    session.post(edit::SetRenderOptions{small});
    CHECK(idle(session)->converged);
  }
  SECTION("a structure that cannot be allocated: the old one stays, with the error") {
    limitAddressSpace(32 * kMiB);
    AccelSettings fine = start.settings.accelSettings;
    fine.resolution = 65536;  // the uniform grid's cap, 2^24 cells: 64 MiB of cell offsets
    session.post(edit::SwitchAccel{AccelKind::Grid, fine});
    const auto frame = idle(session);
    CHECK_THAT(log.take().first, Catch::Contains("switch accel: ") && Catch::Contains("bad_alloc"));
    CHECK(frame->stats.editsRejected == 1);
    const Scene got = session.snapshot().get();
    INFO("first difference: " << test::firstDifference(got, start));
    CHECK(got == start);
  }

  // Still under the limit, the next edit renders to the from-scratch image.
  session.post(move);
  const auto frame = idle(session);
  CHECK_FALSE(frame->failed);
  CHECK(frame->converged);
  CHECK(frame->image.width == small.width);
  CHECK(test::largestDifference(frame->image, want) == 0.0f);
  liftLimit();
}

}  // namespace hgrid
