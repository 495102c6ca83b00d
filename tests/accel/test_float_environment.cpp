// Queries answer as in IEEE arithmetic whatever floating-point mode the
// calling thread is in (base/float_environment.h): Embree leaves
// flush-to-zero and denormals-are-zero on the oneTBB workers its builds ran
// on, and a parallel query of ours landing there answered otherwise
// (fuzz_edits, corpus/fuzz_edits/bvh_misses_under_denormals_are_zero.bin).
#include <catch2/catch.hpp>

#include <xmmintrin.h>

#include <memory>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/brute_force.h"
#include "accel/bvh/bvh.h"
#include "check/hit_check.h"
#include "accel/bvh/mesh_blas.h"
#include "accel/scene_geometry.h"
#include "base/float_environment.h"
#include "geometry/mesh_asset.h"
#include "check/ray_batch.h"

using namespace hgrid;

namespace {

constexpr unsigned kFlushToZero = 0x8000u, kDenormalsAreZero = 0x0040u;
constexpr unsigned kExceptionFlags = 0x3fu;

// FTZ and DAZ on for this thread for the scope: the mode Embree leaves on a worker.
class DenormalsFlushed {
 public:
  DenormalsFlushed() : m_saved(_mm_getcsr()) { _mm_setcsr(m_saved | kFlushToZero | kDenormalsAreZero); }
  ~DenormalsFlushed() { _mm_setcsr(m_saved); }

 private:
  unsigned m_saved;
};

// A mesh instance seen from 1e38 away: the rays' z reciprocal, 1 / -1.07e38,
// is a denormal, read as 0 under DAZ, and the box's z slab comes out empty.
struct FarAwayRays {
  SceneGeometry geometry;
  std::vector<Ray> rays{{{5.52295589f, 4.63345766f, 1.07433571e+38f}, {-5.52295589f, -6.30012417f, -1.07433571e+38f}},
                        {{-8.07284164f, -5.23166847f, 1.19461557e+38f}, {10.5728416f, 5.23166847f, -1.19461557e+38f}},
                        {{-8.28815651f, -3.37533998f, 1.89648115e+38f}, {5.53815651f, 3.37533998f, -1.89648115e+38f}}};

  FarAwayRays() {
    const auto mesh = std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 3, 5));
    geometry.add(makeMeshInstance(mesh, glm::translate(glm::mat4(1.0f), glm::vec3(-2.0f, 1.0f, 0.5f)) *
                                            glm::scale(glm::mat4(1.0f), glm::vec3(7.25f))));
    geometry.add(makeTriangle({-5, -5, 0}, {5, -5, 0}, {0, 5, 0}));
  }
};

}  // namespace

TEST_CASE("IeeeFloatScope gives IEEE arithmetic for its scope and the thread's mode back after",
          "[accel][numerics]") {
  const unsigned before = _mm_getcsr();
  {
    const DenormalsFlushed flushed;
    volatile float denormal = 1e-40f;
    CHECK(denormal * 1.0f == 0.0f);  // the mode is on
    {
      const IeeeFloatScope ieee;
      CHECK((_mm_getcsr() & (kFlushToZero | kDenormalsAreZero)) == 0);
      CHECK(denormal * 1.0f == 1e-40f);
    }
    CHECK((_mm_getcsr() & (kFlushToZero | kDenormalsAreZero)) == (kFlushToZero | kDenormalsAreZero));
  }
  CHECK((_mm_getcsr() & ~kExceptionFlags) == (before & ~kExceptionFlags));
}

TEST_CASE("Parallel queries from a thread with FTZ and DAZ on answer as in IEEE arithmetic", "[accel][numerics]") {
  const FarAwayRays c;
  Bvh bvh;
  bvh.build(c.geometry);
  BruteForce brute;
  brute.build(c.geometry);
  std::vector<Hit> ieee(c.rays.size());
  for (std::size_t i = 0; i < c.rays.size(); ++i) REQUIRE(bvh.intersect(c.rays[i], ieee[i]));

  const DenormalsFlushed flushed;
  // The premise: in this mode the BVH's own slab test loses the box.
  Hit lost;
  CHECK_FALSE(bvh.intersect(c.rays[0], lost));
  // Each task of ours sets IEEE arithmetic for itself.
  const std::vector<Answer> answers = closestHits(bvh, c.rays);
  for (std::size_t i = 0; i < c.rays.size(); ++i) {
    REQUIRE(answers[i].hit);
    CHECK(answers[i].data.t == ieee[i].t);
    CHECK(answers[i].data.object == ieee[i].object);
  }
  CHECK(traceClosest(bvh, c.rays, 1) == c.rays.size());
  CHECK(traceOccluded(bvh, c.rays, 1) == c.rays.size());
  const CheckReport report = checkAgainstOracle(c.geometry, brute, bvh, c.rays, kBruteTolerance);
  CHECK(report.mismatches == 0);
  CHECK(report.occlusionMismatches == 0);
}
