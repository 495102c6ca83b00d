#include "bench/process_memory.h"

#include <charconv>
#include <fstream>
#include <iterator>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hgrid::bench {

std::optional<std::uint64_t> parseResidentBytes(std::string_view status) {
  constexpr std::string_view key = "VmRSS:";
  for (std::size_t start = 0; start < status.size();) {
    const std::size_t end = std::min(status.find('\n', start), status.size());
    std::string_view line = status.substr(start, end - start);
    start = end + 1;
    if (!line.starts_with(key)) continue;
    line.remove_prefix(key.size());
    const std::size_t digits = line.find_first_not_of(" \t");
    if (digits == std::string_view::npos) return std::nullopt;
    std::uint64_t kilobytes = 0;
    const auto [rest, error] = std::from_chars(line.data() + digits, line.data() + line.size(), kilobytes);
    if (error != std::errc() || std::string_view(rest, line.data() + line.size()).find("kB") == std::string_view::npos)
      return std::nullopt;
    return kilobytes * 1024;
  }
  return std::nullopt;
}

std::optional<std::uint64_t> residentBytes() {
  std::ifstream in("/proc/self/status");
  if (!in) return std::nullopt;
  const std::string status{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parseResidentBytes(status);
}

}  // namespace hgrid::bench

namespace hgrid::bench {

std::optional<std::uint64_t> residentBytesInUse() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  return residentBytes();
}

std::optional<std::uint64_t> heapBytesInUse() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  const struct mallinfo2 info = mallinfo2();
  return std::uint64_t(info.uordblks) + std::uint64_t(info.hblkhd);
#else
  return std::nullopt;
#endif
}

}  // namespace hgrid::bench
