// The grids' occupancy bits and counts (cell_occupancy.h) against a recount
// from scratch: after random fills and empties, some cleared at once and
// some deferred to a flush (and refilled before it), every bit says whether
// the cell holds anything and every count above the leaves is the number of
// occupied cells below it, for both branching factors. Before a flush the
// bits may only be a superset.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "accel/grid/cell_occupancy.h"

using namespace hgrid;

namespace {

struct Cell {
  int level;
  glm::ivec3 c;
};

// The stack of levels over a power-of-two leaf lattice, as the hierarchical
// grid lays it out: level l has max(1, n >> (shift * l)) cells per axis.
std::vector<CellOccupancy::Level> levelsOver(glm::ivec3 n, int shift) {
  std::vector<CellOccupancy::Level> levels;
  std::uint32_t start = 0;
  for (glm::ivec3 r = n;; r = glm::max(glm::ivec3(1), r >> shift)) {
    levels.push_back({start, r});
    start += std::uint32_t(r.x * r.y * r.z);
    if (r == glm::ivec3(1)) break;
  }
  return levels;
}

std::vector<Cell> cellsOf(const std::vector<CellOccupancy::Level>& levels) {
  std::vector<Cell> cells;
  for (int l = 0; l < int(levels.size()); ++l) {
    const glm::ivec3 r = levels[std::size_t(l)].resolution;
    for (int z = 0; z < r.z; ++z)
      for (int y = 0; y < r.y; ++y)
        for (int x = 0; x < r.x; ++x) cells.push_back({l, {x, y, z}});
  }
  return cells;
}

// Exact bits and counts, recounted from which cells hold something.
void requireExact(const CellOccupancy& occupancy, const std::vector<CellOccupancy::Level>& levels,
                  const std::vector<Cell>& cells, const std::vector<bool>& holds, int shift) {
  std::vector<std::uint32_t> below(cells.size(), 0);
  for (std::uint32_t i = 0; i < cells.size(); ++i) {
    REQUIRE(occupancy.test(i) == holds[i]);
    if (!holds[i]) continue;
    for (int u = cells[i].level + 1; u < int(levels.size()); ++u) {
      const CellOccupancy::Level& up = levels[std::size_t(u)];
      const glm::ivec3 a = cells[i].c >> (shift * (u - cells[i].level));
      REQUIRE(glm::all(glm::lessThan(a, up.resolution)));
      ++below[up.start + std::uint32_t((a.z * up.resolution.y + a.y) * up.resolution.x + a.x)];
    }
  }
  for (std::uint32_t i = levels[1].start; i < cells.size(); ++i) REQUIRE(occupancy.occupiedBelow(i) == below[i]);
}

}  // namespace

TEST_CASE("CellOccupancy: bits and counts match a recount, cleared at once or at a flush", "[accel][cell_occupancy]") {
  for (int shift : {1, 2})
    DYNAMIC_SECTION("branching " << (1 << shift)) {
      const auto levels = levelsOver(shift == 1 ? glm::ivec3(8, 4, 2) : glm::ivec3(16, 4, 1), shift);
      REQUIRE(levels.size() > 2);
      const std::vector<Cell> cells = cellsOf(levels);
      CellOccupancy occupancy;
      occupancy.reset(levels, shift);
      REQUIRE(occupancy.hasCountsAbove());
      std::vector<bool> holds(cells.size(), false);
      std::mt19937_64 rng(101 + std::uint64_t(shift));
      for (int step = 0; step < 4000; ++step) {
        const std::uint32_t i = std::uint32_t(rng() % cells.size());
        switch (rng() % 4) {
          case 0:
          case 1:  // filled (again)
            occupancy.set(i);
            holds[i] = true;
            break;
          case 2:  // emptied, cleared now
            occupancy.clear(i);
            holds[i] = false;
            break;
          default:  // emptied by a removal: cleared at the next flush if still empty
            if (holds[i]) occupancy.clearLater(i);
            holds[i] = false;
        }
        for (std::uint32_t k = 0; k < cells.size(); ++k)
          if (holds[k]) REQUIRE(occupancy.test(k));
        if (step % 50 == 0) {
          occupancy.flush([&](std::uint32_t k) { return !holds[k]; });
          requireExact(occupancy, levels, cells, holds, shift);
        }
      }
      occupancy.flush([&](std::uint32_t k) { return !holds[k]; });
      requireExact(occupancy, levels, cells, holds, shift);
      // A reset forgets the deferred cells with everything else.
      occupancy.clearLater(0);
      occupancy.reset(levels, shift);
      occupancy.flush([](std::uint32_t) { return true; });
      requireExact(occupancy, levels, cells, std::vector<bool>(cells.size(), false), shift);
    }
}

TEST_CASE("CellOccupancy: one level has bits and no counts", "[accel][cell_occupancy]") {
  CellOccupancy occupancy;
  occupancy.reset({{0, glm::ivec3(5, 3, 2)}}, 1);
  CHECK_FALSE(occupancy.hasCountsAbove());
  occupancy.set(7);
  occupancy.set(29);
  occupancy.set(3);
  CHECK(occupancy.test(7));
  occupancy.clearLater(7);
  occupancy.clearLater(3);
  CHECK(occupancy.test(7));  // until the flush
  occupancy.flush([](std::uint32_t cell) { return cell == 7; });  // 3 filled again
  CHECK_FALSE(occupancy.test(7));
  CHECK(occupancy.test(3));
  CHECK(occupancy.test(29));
  occupancy.clear(29);
  CHECK_FALSE(occupancy.test(29));
}
