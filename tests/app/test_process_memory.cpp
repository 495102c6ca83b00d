// The soak's memory figure (bench/process_memory.h): VmRSS parsed from a
// status text, and the live figure following memory the test touches.
#include <catch2/catch.hpp>

#include <cstring>
#include <memory>

#include "bench/process_memory.h"

using hgrid::bench::parseResidentBytes;
using hgrid::bench::residentBytes;

TEST_CASE("parseResidentBytes reads the VmRSS line in kB, nothing else", "[bench]") {
  CHECK(parseResidentBytes("Name:\thgrid\nVmPeak:\t  9999 kB\nVmRSS:\t   1234 kB\nVmData: 5 kB\n") == 1234u * 1024u);
  CHECK(parseResidentBytes("VmRSS:\t0 kB") == 0u);
  CHECK_FALSE(parseResidentBytes("Name:\thgrid\nVmHWM:\t 12 kB\n"));
  CHECK_FALSE(parseResidentBytes("VmRSS:\t   \n"));
  CHECK_FALSE(parseResidentBytes("VmRSS:\t 12 pages\n"));
}

TEST_CASE("residentBytes grows by the memory a test touches", "[bench]") {
  const auto before = residentBytes();
  REQUIRE(before);
  constexpr std::size_t size = 64u << 20;
  const auto block = std::make_unique<char[]>(size);
  std::memset(block.get(), 1, size);  // touched: now resident
  const auto after = residentBytes();
  REQUIRE(after);
  CHECK(*after >= *before + size * 9 / 10);
  CHECK(block[size - 1] == 1);
}
