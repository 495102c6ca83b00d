// The resident memory of this process, as the kernel counts it: VmRSS of
// /proc/self/status (pages of the process in RAM now, shared libraries
// included). The soak suite samples it over a run to see a leak as growth;
// it is what `top` shows, not what malloc holds, so freed memory malloc keeps
// for reuse still counts, and memory reserved but never touched does not.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace hgrid::bench {

// VmRSS in bytes; nullopt where /proc/self/status has no such line (not Linux).
std::optional<std::uint64_t> residentBytes();

// The "VmRSS:   1234 kB" line of a status text, in bytes; nullopt without one.
std::optional<std::uint64_t> parseResidentBytes(std::string_view status);

}  // namespace hgrid::bench
