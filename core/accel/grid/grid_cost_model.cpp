#include "accel/grid/grid_cost_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "accel/grid/grid_homing.h"
#include "accel/grid/grid_lattice.h"

namespace hgrid {

namespace {

// Weights in units of one object test, fitted to camera-ray times of five
// scenes at every candidate resolution (sphereflake, triangles, the bunny
// and the teapot as triangles, the edit-frame scene; performance.md):
// a leaf step with its level walk and skip test costs six object tests, a
// cell entry (its mailbox and outside checks) a fifth of one, and a step
// costs 2 % more for every doubling of the leaf cells beyond 4096, as the
// occupancy bits and counts it reads outgrow the caches.
constexpr double kStepCost = 6.0;
constexpr double kEntryCost = 0.2;
constexpr double kStepCostPerDoubling = 0.02;
constexpr double kCachedLeafCellsLog2 = 12.0;
// Candidates below the old rule's resolution: down to a quarter of it, and
// never fewer than 4 cells along the longest axis (a lattice of one or two
// cells is no grid).
constexpr int kCoarserCandidates = 2;
constexpr int kMinLongestAxisCells = 4;
// With bricks, down to 1/32 of it: a brick's BVH serves a coarse cell well.
constexpr int kCoarserCandidatesWithBricks = 5;
// A line meeting a brick's box: a walk of its BVH, in object tests.
double brickTests(double objects) {
  constexpr double kLeaf = 4.0;  // GridBrick::kLeafSize
  return objects <= kLeaf ? objects : kLeaf + 1.5 * std::log2(objects / kLeaf);
}
// Finer candidates stop after two in a row that cost more than the cheapest
// (the cost falls, then rises, with the resolution), before the finest ones,
// which cost the most to evaluate.
constexpr int kDearerCandidatesToStop = 2;

double surfaceArea(const glm::dvec3& e) { return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x); }

// One bit per cell of a level.
class LevelBits {
 public:
  explicit LevelBits(const glm::ivec3& resolution)
      : m_n(resolution), m_words((std::size_t(m_n.x) * m_n.y * m_n.z + 63) / 64, 0) {}
  std::size_t index(int x, int y, int z) const { return (std::size_t(z) * m_n.y + y) * m_n.x + x; }
  void set(int x, int y, int z) {
    const std::size_t i = index(x, y, z);
    m_words[i >> 6] |= std::uint64_t(1) << (i & 63);
  }
  bool test(int x, int y, int z) const {
    const std::size_t i = index(x, y, z);
    return (m_words[i >> 6] >> (i & 63)) & 1u;
  }
  // f(x, y, z) for each set bit, word by word: the cost is the set bits'.
  template <class F>
  void forEachSet(F&& f) const {
    for (std::size_t w = 0; w < m_words.size(); ++w)
      for (std::uint64_t bits = m_words[w]; bits != 0; bits &= bits - 1) {
        const std::size_t i = w * 64 + std::size_t(std::countr_zero(bits));
        const std::size_t row = i / std::size_t(m_n.x);
        f(int(i % std::size_t(m_n.x)), int(row % std::size_t(m_n.y)), int(row / std::size_t(m_n.y)));
      }
  }

 private:
  glm::ivec3 m_n;
  std::vector<std::uint64_t> m_words;
};

ResolutionRequest candidateRequest(std::size_t objectCount, const HierarchyShape& shape, int longestAxisCells) {
  return {.longestAxisCells = longestAxisCells,
          .objectCount = objectCount,
          .maxCells = shape.maxLeafCells,
          .powerOf = 1 << shape.shiftPerLevel};
}

ResolutionCost costAt(std::span<const Aabb> objects, const GridLattice& leaf, const HierarchyShape& shape,
                      int longestAxisCells) {
  ResolutionCost r;
  r.longestAxisCells = longestAxisCells;
  r.leafCells = leaf.cellCount();
  const int shift = shape.shiftPerLevel;
  const HomingRule rule{.levels = levelStackFor(leaf.resolution(), shift, shape.maxLevels),
                        .cellsPerAxis = shape.cellsPerAxis,
                        .physicalDiagonal = leaf.diagonalOf(leaf.physicalRange())};
  const int levels = rule.levels.count;
  const glm::dvec3 extent = leaf.cellSize() * glm::dvec3(leaf.resolution());
  const double boxArea = surfaceArea(extent);
  // P(a line meeting the box meets a region of these edges inside it).
  const auto meets = [&](const glm::dvec3& edges) { return surfaceArea(glm::min(edges, extent)) / boxArea; };

  std::vector<glm::ivec3> resolution;
  std::vector<LevelBits> occupied;
  for (int l = 0; l < levels; ++l) {
    resolution.push_back(glm::max(glm::ivec3(1), leaf.resolution() >> (shift * l)));
    occupied.emplace_back(resolution.back());
  }
  const CellRange physical = leaf.physicalRange();
  // An object's or a brick's cost, and its cells marked occupied.
  const auto count = [&](int level, const CellRange& range, double tests) {
    const glm::dvec3 cell = levelCellSize(leaf, shift, level);
    r.objectTests += tests * meets(glm::dvec3(range.size()) * cell);
    r.entries += double(range.cellCount()) * meets(cell);
    for (int z = range.lo.z; z <= range.hi.z; ++z)
      for (int y = range.lo.y; y <= range.hi.y; ++y)
        for (int x = range.lo.x; x <= range.hi.x; ++x) occupied[std::size_t(level)].set(x, y, z);
  };
  struct Brick {
    CellRange range;
    double objects = 0.0;
  };
  std::unordered_map<std::uint64_t, Brick> bricks;
  for (const Aabb& box : objects) {
    CellRange leafRange = leaf.cellsOverlapping(box);
    if (leafRange.isEmpty()) continue;
    leafRange = {glm::clamp(leafRange.lo, physical.lo, physical.hi),
                 glm::clamp(leafRange.hi, physical.lo, physical.hi)};
    const int level = homeLevel(rule, leaf, box, leafRange);
    if (shape.bricks && level == 0) {
      const glm::ivec3& k = leafRange.lo;
      const glm::ivec3& n = leaf.resolution();
      Brick& brick = bricks[(std::uint64_t(k.z) * std::uint64_t(n.y) + std::uint64_t(k.y)) * std::uint64_t(n.x) +
                            std::uint64_t(k.x)];
      if (brick.objects == 0.0) brick.range = leafRange;
      brick.range.extend(leafRange);
      brick.objects += 1.0;
      continue;
    }
    count(level, leafRange.shifted(shift * level), 1.0);
  }
  for (const auto& [key, brick] : bricks) {
    count(0, brick.range, brickTests(brick.objects));
    r.largestBrick = std::max(r.largestBrick, std::size_t(brick.objects));
  }

  const double leafMeets = meets(leaf.cellSize());
  if (levels == 1 || !shape.skipEmptySpace) {
    r.leafSteps = double(leaf.cellCount()) * leafMeets;
  } else {
    // below[l]: level-l cells with an occupied cell at a lower level under them.
    std::vector<LevelBits> below;
    below.emplace_back(resolution[0]);  // unused at the leaves
    for (int l = 1; l < levels; ++l) {
      below.emplace_back(resolution[std::size_t(l)]);
      LevelBits& parents = below.back();
      const auto markParent = [&](int x, int y, int z) { parents.set(x >> shift, y >> shift, z >> shift); };
      occupied[std::size_t(l - 1)].forEachSet(markParent);
      if (l > 1) below[std::size_t(l - 1)].forEachSet(markParent);
    }
    // Leaves walked one by one: those under a level-1 cell with an occupied
    // leaf. Landings: one per maximal block with nothing below.
    const glm::ivec3 leavesPerCell = glm::min(glm::ivec3(1 << shift), leaf.resolution());
    const double leavesUnder = double(leavesPerCell.x) * leavesPerCell.y * leavesPerCell.z;
    for (int l = 1; l < levels; ++l) {
      const glm::ivec3& n = resolution[std::size_t(l)];
      const double cellMeets = meets(levelCellSize(leaf, shift, l));
      for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y)
          for (int x = 0; x < n.x; ++x) {
            if (below[std::size_t(l)].test(x, y, z)) {
              if (l == 1) r.leafSteps += leavesUnder * leafMeets;
            } else if (l + 1 == levels || below[std::size_t(l + 1)].test(x >> shift, y >> shift, z >> shift)) {
              r.leafSteps += cellMeets;
            }
          }
    }
  }
  const double doublings = std::max(0.0, std::log2(double(leaf.cellCount())) - kCachedLeafCellsLog2);
  r.cost = kStepCost * (1.0 + kStepCostPerDoubling * doublings) * r.leafSteps + r.objectTests + kEntryCost * r.entries;
  return r;
}

}  // namespace

ResolutionCost resolutionCost(std::span<const Aabb> objects, const Aabb& box, const HierarchyShape& shape,
                              int longestAxisCells) {
  const GridLattice leaf = fitLattice(box, candidateRequest(objects.size(), shape, longestAxisCells));
  return costAt(objects, leaf, shape, longestAxisCells);
}

std::vector<ResolutionCost> hierarchicalResolutionCosts(std::span<const Aabb> objects, const Aabb& box,
                                                        const HierarchyShape& shape) {
  std::vector<ResolutionCost> costs;
  if (objects.empty()) return costs;
  const int branching = 1 << shape.shiftPerLevel;
  const glm::ivec3 oldRule = fitLattice(box, candidateRequest(objects.size(), shape, 0)).resolution();
  int cells = std::max({oldRule.x, oldRule.y, oldRule.z});
  const int coarser = shape.bricks ? kCoarserCandidatesWithBricks : kCoarserCandidates;
  for (int i = 0; i < coarser && cells / branching >= kMinLongestAxisCells; ++i) cells /= branching;
  std::size_t previousLeafCells = 0;
  double cheapest = INFINITY;
  int dearer = 0;  // candidates in a row costlier than the cheapest so far
  for (; cells <= kMaxLogicalCell / branching && dearer < kDearerCandidatesToStop; cells *= branching) {
    const GridLattice leaf = fitLattice(box, candidateRequest(objects.size(), shape, cells));
    if (leaf.cellCount() <= previousLeafCells) break;  // the memory cap holds it where it was
    previousLeafCells = leaf.cellCount();
    costs.push_back(costAt(objects, leaf, shape, cells));
    dearer = costs.back().cost < cheapest ? 0 : dearer + 1;
    cheapest = std::min(cheapest, costs.back().cost);
  }
  return costs;
}

int costModelResolution(std::span<const Aabb> objects, const Aabb& box, const HierarchyShape& shape) {
  std::vector<ResolutionCost> costs = hierarchicalResolutionCosts(objects, box, shape);
  if (costs.empty()) return 0;
  const auto small = [](const ResolutionCost& c) { return c.largestBrick <= kMaxBrickObjects; };
  if (std::ranges::any_of(costs, small)) std::erase_if(costs, [&](const ResolutionCost& c) { return !small(c); });
  else costs.erase(costs.begin(), costs.end() - 1);
  return std::min_element(costs.begin(), costs.end(),
                          [](const ResolutionCost& a, const ResolutionCost& b) { return a.cost < b.cost; })
      ->longestAxisCells;
}

}  // namespace hgrid
