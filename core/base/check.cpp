// The failure path of HGRID_CHECK / HGRID_DCHECK and the debug-check switch
// (check.h).
#include "base/check.h"

namespace hgrid {

namespace check_detail {

#if defined(HGRID_DCHECKS_DEFAULT_ON)
std::atomic<bool> g_debugChecks{true};
#else
std::atomic<bool> g_debugChecks{false};
#endif

void fail(const char* file, int line, const char* condition, const std::string& message) {
  std::string text = std::string(file) + ":" + std::to_string(line) + ": check failed: " + condition;
  if (!message.empty()) text += ": " + message;
  throw CheckFailure(text);
}

}  // namespace check_detail

void setDebugChecksEnabled(bool on) { check_detail::g_debugChecks.store(on, std::memory_order_relaxed); }

}  // namespace hgrid
