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

// The same after handing the free heap back to the system (glibc's
// malloc_trim; elsewhere nothing is trimmed): what is in use, not what the
// allocator keeps. A large block freed by a thread stays in that thread's
// arena, and glibc raises its mmap threshold after each large free, so
// without the trim a structure that was large once shows as resident for
// good, which reads like a leak and is none.
std::optional<std::uint64_t> residentBytesInUse();

// Bytes malloc has handed out and not had back (glibc's mallinfo2: in-use
// chunks of every arena plus mmapped blocks); nullopt without glibc. Under
// AddressSanitizer its allocator answers, not glibc's: nullopt too.
std::optional<std::uint64_t> heapBytesInUse();

// The "VmRSS:   1234 kB" line of a status text, in bytes; nullopt without one.
std::optional<std::uint64_t> parseResidentBytes(std::string_view status);

}  // namespace hgrid::bench
