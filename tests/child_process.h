// Work in a forked child process, for the tests whose conditions must not
// reach the test process: a resource limit (a file size for a full disk),
// a lesser user (root reads and writes through any permission), a kill -9.
// The child runs the work, writes what it has to say into a pipe and
// _exits; the parent reads until the pipe closes and reaps it. Only code
// that starts no threads belongs in the child (fork copies one thread).
#pragma once

#include <csignal>
#include <functional>
#include <stdexcept>
#include <string>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace hgrid::test {

// Whether this build runs under AddressSanitizer, which reserves terabytes of
// address space: an RLIMIT_AS test cannot run there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

// ThreadSanitizer maps its shadow memory at start too, and its allocator
// dies under a small RLIMIT_AS (the session tests run in the TSan build).
#if defined(__SANITIZE_THREAD__)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif
inline constexpr bool kSanitizerReservesAddressSpace = kAddressSanitizer || kThreadSanitizer;

struct ChildResult {
  bool exited = false;  // by _exit, with `code`; else killed by `signal`
  int code = -1;
  int signal = 0;
  std::string said;  // what the work returned, or "exception: ..." (code 1)
};

// Runs `work` in a child; its return value comes back in `said` (exit code 0).
inline ChildResult runInChild(const std::function<std::string()>& work) {
  int ends[2];
  if (::pipe(ends) != 0) throw std::runtime_error("pipe failed");
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    ::close(ends[0]);
    int code = 0;
    std::string said;
    try {
      said = work();
    } catch (const std::exception& e) {
      said = std::string("exception: ") + e.what();
      code = 1;
    }
    for (std::size_t done = 0; done < said.size();) {
      const ssize_t n = ::write(ends[1], said.data() + done, said.size() - done);
      if (n <= 0) break;
      done += std::size_t(n);
    }
    ::_exit(code);
  }
  ::close(ends[1]);
  ChildResult result;
  char buffer[4096];
  for (ssize_t n; (n = ::read(ends[0], buffer, sizeof buffer)) > 0;) result.said.append(buffer, std::size_t(n));
  ::close(ends[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
  }
  result.exited = WIFEXITED(status);
  result.code = result.exited ? WEXITSTATUS(status) : -1;
  result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return result;
}

// In a child: root reads and writes through any permission bit, so a test
// of an unreadable file or a read-only folder first becomes `nobody`.
// False if that failed.
inline bool becomeLesserUser() {
  constexpr uid_t kNobody = 65534;
  if (::geteuid() != 0) return true;
  return ::setgid(kNobody) == 0 && ::setuid(kNobody) == 0;
}

}  // namespace hgrid::test
