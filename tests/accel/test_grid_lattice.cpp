// The lattice and the 3D-DDA every grid shares: floor-mod wrap-around, the
// padded cell range of an object, and a walk that visits, in order of t,
// exactly a connected run of cells covering every point of the ray.
#include <catch2/catch.hpp>

#include <random>

#include "accel/grid/grid_dda.h"
#include "accel/grid/grid_lattice.h"

using namespace hgrid;

namespace {
const GridLattice kLattice({-1.0, -2.0, 0.5}, {0.25, 0.5, 0.125}, {8, 4, 16});

struct Walk {
  std::vector<DdaCell> cells;
};

Walk walk(const GridLattice& lattice, const CellRange& range, const Ray& r) {
  Walk w;
  walkGridCells(lattice, range, r, [&](const DdaCell& c) {
    w.cells.push_back(c);
    return false;
  });
  return w;
}
}  // namespace

TEST_CASE("Lattice: floor-mod maps negative logical cells onto physical ones", "[accel][grid][lattice]") {
  CHECK(floorMod(0, 5) == 0);
  CHECK(floorMod(7, 5) == 2);
  CHECK(floorMod(-1, 5) == 4);
  CHECK(floorMod(-5, 5) == 0);
  CHECK(floorMod(-11, 5) == 4);
  CHECK(kLattice.wrap({-1, 4, 33}) == glm::ivec3(7, 0, 1));
  // Shifting a range is floor division, negative indices included.
  const CellRange r{{-5, -1, 3}, {-2, 0, 4}};
  CHECK(r.shifted(1).lo == glm::ivec3(-3, -1, 1));
  CHECK(r.shifted(1).hi == glm::ivec3(-1, 0, 2));
}

TEST_CASE("Lattice: an object on a cell plane is inserted on both sides", "[accel][grid][lattice]") {
  // x = -0.5 is the plane between cells 1 and 2.
  const CellRange r = kLattice.cellsOverlapping(Aabb{{-0.5f, -1.9f, 0.6f}, {-0.5f, -1.9f, 0.6f}});
  CHECK(r.lo.x == 1);
  CHECK(r.hi.x == 2);
  CHECK(r.lo.y == 0);
  CHECK(r.hi.y == 0);
  // Far outside the physical box: logical, unclamped cells.
  const CellRange far = kLattice.cellsOverlapping(Aabb{{-10.1f, -1.9f, 0.6f}, {-10.05f, -1.9f, 0.6f}});
  CHECK(far.lo.x == -37);
  CHECK(far.hi.x == -37);
}

TEST_CASE("3D-DDA: a connected walk in t order that covers the whole ray", "[accel][grid][lattice]") {
  const CellRange range{{-3, -2, -1}, {10, 6, 20}};  // logical box beyond the physical one
  const Aabb box = kLattice.boundsOf(range);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int k = 0; k < 2000; ++k) {
    const glm::vec3 o = box.lo - 0.5f * box.extent() + 2.0f * box.extent() * glm::vec3(u(rng), u(rng), u(rng));
    glm::vec3 d(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
    if (k % 4 == 1) d[k % 3] = 0.0f;  // in a plane parallel to an axis pair
    if (k % 8 == 3) d[(k + 1) % 3] = -0.0f;
    const Ray r{o, d};
    const Walk w = walk(kLattice, range, r);
    float t0, t1;
    const bool hitsBox = intersectSlabs(box, TraceRay(r), r.tMin, r.tMax, t0, t1) && t1 - t0 > 1e-3f;
    if (!hitsBox) continue;
    REQUIRE(!w.cells.empty());
    for (std::size_t i = 1; i < w.cells.size(); ++i) {
      const glm::ivec3 step = w.cells[i].cell - w.cells[i - 1].cell;
      CHECK(std::abs(step.x) + std::abs(step.y) + std::abs(step.z) == 1);  // face neighbours
      CHECK(w.cells[i].exitT >= w.cells[i - 1].exitT);
      CHECK(d[w.cells[i].axis] != 0.0f);  // never steps along a zero component
      CHECK(range.contains(w.cells[i].cell));
    }
    // Sample points along the ray inside the box fall in the visited cells,
    // in the cell whose t interval holds them.
    for (int s = 1; s < 20; ++s) {
      const double t = double(t0) + (double(t1) - double(t0)) * s / 20.0;
      glm::ivec3 cell;
      for (int a = 0; a < 3; ++a)
        cell[a] = kLattice.cellCoordinate(a, double(o[a]) + t * double(d[a]));
      std::size_t i = 0;
      while (i + 1 < w.cells.size() && w.cells[i].exitT < t) ++i;
      const glm::ivec3 diff = glm::abs(w.cells[i].cell - cell);
      CHECK(diff.x + diff.y + diff.z <= 1);  // exact up to a point on a cell face
    }
  }
}

TEST_CASE("3D-DDA: zero and negative-zero components never step, denormal ones step where they cross",
          "[accel][grid][lattice][numerics]") {
  const CellRange range = kLattice.physicalRange();
  for (float tiny : {0.0f, -0.0f, 1e-40f, -1e-40f}) {
    INFO("tiny = " << tiny);
    // Along x, exactly in the planes y = -1.5 and z = 1.0 (cell boundaries,
    // the lower faces of cells y = 1 and z = 4). Moving up by a denormal it
    // stays in those cells (the next planes are 1e39 away in t); moving down
    // it leaves them at t = 0, onto cells y = 0 and z = 3.
    const Walk w = walk(kLattice, range, Ray{{-3.0f, -1.5f, 1.0f}, {1.0f, tiny, tiny}});
    const bool down = tiny < 0.0f;
    const std::size_t first = down ? 2 : 0;
    REQUIRE(w.cells.size() == first + 8);
    // Those planes are crossed at t = 0, before x brings the ray into the box.
    for (std::size_t i = 0; i < first; ++i) CHECK(w.cells[i].exitT == 0.0);
    for (std::size_t i = 0; i < 8; ++i) {
      CHECK(w.cells[first + i].cell == (down ? glm::ivec3(int(i), 0, 3) : glm::ivec3(int(i), 1, 4)));
      if (i > 0) CHECK(w.cells[first + i].axis == 0);
    }
    // Outside the box, parallel to it or 1e39 in t from it: nothing.
    CHECK(walk(kLattice, range, Ray{{-3.0f, -2.5f, 1.0f}, {1.0f, tiny, tiny}}).cells.empty());
  }
  // Three denormals to the right of the plane x = 0 (cell 4's lower face),
  // moving left by one denormal per unit t: into cell 3 at t = 3 exactly, a
  // t the double reciprocal gives exactly. (Until the fuzzer found such a
  // ray, the walk took any denormal component as no motion at all.)
  const float denorm = std::numeric_limits<float>::denorm_min();
  const Walk across = walk(kLattice, range, Ray{{3.0f * denorm, -1.9f, 0.6f}, {-denorm, 0.1f, 0.0f}});
  REQUIRE(across.cells.size() >= 3);
  CHECK(across.cells[0].cell == glm::ivec3(4, 0, 0));
  CHECK(across.cells[0].exitT == 3.0);
  CHECK(across.cells[1].cell == glm::ivec3(3, 0, 0));
  CHECK(across.cells[1].axis == 0);
  CHECK(across.cells[1].step == -1);
  CHECK(across.cells[1].exitT == Approx(4.0));  // y = -1.5
  CHECK(across.cells[2].cell == glm::ivec3(3, 1, 0));
  // A zero direction visits the one cell holding the origin.
  const Walk still = walk(kLattice, range, Ray{{0.1f, -0.1f, 1.1f}, {0.0f, 0.0f, 0.0f}});
  REQUIRE(still.cells.size() == 1);
  CHECK(still.cells[0].cell == glm::ivec3(4, 3, 4));
}

TEST_CASE("3D-DDA: the walk ends on t: at tMax and at the logical box", "[accel][grid][lattice]") {
  const CellRange range = kLattice.physicalRange();
  Ray r{{-1.0f, -1.9f, 0.6f}, {1.0f, 0.0f, 0.0f}};
  r.tMax = 0.6f;  // ends inside cell 2
  const Walk w = walk(kLattice, range, r);
  REQUIRE(w.cells.size() == 3);
  CHECK(w.cells.back().exitT == Approx(0.6));
  r.tMax = kInfinity;
  const Walk full = walk(kLattice, range, r);
  REQUIRE(full.cells.size() == 8);
  CHECK(full.cells.back().exitT == Approx(2.0));
}
