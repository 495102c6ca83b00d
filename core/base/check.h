// Checks that state what must hold, the two kinds Chromium and Abseil use:
//
//  * HGRID_CHECK(cond, message): always on, in every build. For input and
//    state that must never be wrong whatever the build: a caller's broken
//    promise (an object inserted twice), a structure's invariant that an
//    edit has just relied on.
//  * HGRID_DCHECK(cond, message): for checks too costly for a release
//    build's every call (recounting a structure after an edit). On in Debug
//    and sanitizer builds (HGRID_DCHECKS_DEFAULT_ON, set by CMake) and in
//    every test binary (tests/test_main.cpp turns it on at start-up), off in
//    Release. Off costs one predictable branch on a global flag and
//    evaluates nothing: keep DCHECKs out of per-ray loops all the same.
//
// A failed check throws CheckFailure (a std::logic_error) naming the file,
// the line, the condition and the message, rather than aborting: the render
// session turns an exception of a pass into an error frame and the editor
// keeps the user's document, and a test or a fuzz target sees which promise
// broke. `message` is anything that streams into a std::ostream, built only
// when the check fails.
#pragma once

#include <atomic>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hgrid {

class CheckFailure : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Whether HGRID_DCHECK checks; set once at start-up (tests) or never.
bool debugChecksEnabled();
void setDebugChecksEnabled(bool on);

namespace check_detail {
[[noreturn]] void fail(const char* file, int line, const char* condition, const std::string& message);
extern std::atomic<bool> g_debugChecks;
}  // namespace check_detail

inline bool debugChecksEnabled() { return check_detail::g_debugChecks.load(std::memory_order_relaxed); }

}  // namespace hgrid

#define HGRID_CHECK(cond, message)                                              \
  do {                                                                          \
    if (!(cond)) [[unlikely]] {                                                 \
      std::ostringstream hgrid_check_message_;                                  \
      hgrid_check_message_ << message;                                          \
      ::hgrid::check_detail::fail(__FILE__, __LINE__, #cond, hgrid_check_message_.str()); \
    }                                                                           \
  } while (false)

#define HGRID_DCHECK(cond, message)                                  \
  do {                                                               \
    if (::hgrid::debugChecksEnabled()) [[unlikely]]                  \
      HGRID_CHECK(cond, message);                                    \
  } while (false)
