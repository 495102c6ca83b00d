#include "accel/embree/trace_isa.h"

#include <iostream>
#include <sstream>

#include <embree3/rtcore.h>

#include "accel/kernels/simd_path.h"

namespace hgrid {

namespace {

// Embree's verbose output for one committed scene, with the device version.
std::string verboseCommitOutput(std::string& version) {
  std::ostringstream captured;
  std::streambuf* const previous = std::cout.rdbuf(captured.rdbuf());
  RTCDevice device = rtcNewDevice("verbose=2");
  if (device) {
    const long v = long(rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION));  // 31305 for 3.13.5
    version = std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry triangle = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(triangle, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(triangle, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 1));
    if (vertices && indices) {
      const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
      for (int i = 0; i < 9; ++i) vertices[i] = corners[i];
      for (unsigned i = 0; i < 3; ++i) indices[i] = i;
    }
    rtcCommitGeometry(triangle);
    rtcAttachGeometry(scene, triangle);
    rtcReleaseGeometry(triangle);
    rtcCommitScene(scene);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  std::cout.rdbuf(previous);
  return captured.str();
}

}  // namespace

const EmbreeDeviceInfo& embreeDeviceInfo() {
  static const EmbreeDeviceInfo info = [] {
    EmbreeDeviceInfo result{"unknown", "unknown", "unknown"};
    std::istringstream lines(verboseCommitOutput(result.version));
    // "selected scene intersector", then "  intersector1  = avx512::BVH8...".
    bool selected = false;
    for (std::string line; std::getline(lines, line);) {
      if (line.find("selected scene intersector") != std::string::npos) selected = true;
      const auto equals = line.find('=');
      if (!selected || line.find("intersector1") == std::string::npos || equals == std::string::npos) continue;
      const auto start = line.find_first_not_of(' ', equals + 1);
      if (start == std::string::npos) break;
      result.intersector = line.substr(start);
      const auto scope = result.intersector.find("::");
      if (scope != std::string::npos) result.isa = result.intersector.substr(0, scope);
      break;
    }
    return result;
  }();
  return info;
}

std::string compiledIsa() {
  std::string isa;
#if defined(__x86_64__)
  isa = "x86-64";
#elif defined(__aarch64__)
  isa = "aarch64";
#else
  isa = "unknown architecture";
#endif
  for (const char* feature : {
#ifdef __SSE2__
           "SSE2",
#endif
#ifdef __SSE4_2__
           "SSE4.2",
#endif
#ifdef __AVX__
           "AVX",
#endif
#ifdef __AVX2__
           "AVX2",
#endif
#ifdef __FMA__
           "FMA",
#endif
#ifdef __AVX512F__
           "AVX-512F",
#endif
           static_cast<const char*>(nullptr)})
    if (feature) isa += std::string(" ") + feature;
  return isa;
}

std::string kernelIsa() { return describeActiveSimdPath(); }

}  // namespace hgrid
