// Which instruction sets do the tracing, for the benchmark reports'
// `machine`: those our core was compiled for, and Embree's version and the
// ISA of the kernels it selects on this machine.
//
// Ours are two things: what the core's build flags let every file use
// (compiledIsa, from the compiler's macros: baseline x86-64 SSE2), and the
// SIMD path its batch kernels were chosen to run with at start-up
// (kernelIsa: accel/kernels/simd_path.h, forced with HGRID_SIMD).
//
// Embree: Embree 3 has no device
// property for the ISA (rtcGetDeviceProperty answers version, native packet
// sizes and features only); its documented device configuration `verbose`
// prints, from level 2, the intersectors each committed scene selects, named
// by ISA ("avx512::BVH8Triangle4vIntersector1Pluecker"). The probe commits a
// one-triangle ROBUST scene on a device made with "verbose=2" and reads the
// ISA off that line. Embree prints to std::cout, whose buffer the probe swaps
// for its own while it runs: probe while no other thread writes to std::cout
// (the benchmarks do it once, before timing).
#pragma once

#include <string>

namespace hgrid {

struct EmbreeDeviceInfo {
  std::string version;      // "3.13.5"
  std::string isa;          // the ISA of the selected single-ray intersector: "avx512", "avx2", ...; "unknown"
  std::string intersector;  // that intersector's full name
};

// Probed on the first call, then the same answer.
const EmbreeDeviceInfo& embreeDeviceInfo();

// "x86-64 SSE2" for a build without -march, "x86-64 SSE2 SSE4.2 AVX AVX2 FMA" ...
std::string compiledIsa();

// The batch kernels' path in use: "avx512 (16 lanes, widest on this CPU)".
std::string kernelIsa();

}  // namespace hgrid
