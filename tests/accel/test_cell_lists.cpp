// The grids' per-cell lists (cell_lists.h) against a plain model: random
// adds, removals and retags leave every cell holding exactly the model's
// entries, every back-reference pointing at its entry, and report exactly
// the cells a removal empties, through the pool's growth, free-list reuse and
// reset. And the edit path of the interactive and hierarchical grids: an
// update that lands on the object's cells again (kept in place, at most
// retagged) leaves the lists holding what a remove and insert writes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "accel/grid/cell_lists.h"
#include "grid_test_support.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {

using Entries = std::vector<std::pair<GeometryId, bool>>;  // (id, outside), sorted

Entries sortedEntries(std::span<const CellEntry> cell) {
  Entries entries;
  for (const CellEntry& e : cell) entries.emplace_back(e.id, e.outside != 0);
  std::sort(entries.begin(), entries.end());
  return entries;
}

// Every entry is found again through its owner's back-reference (an
// object's, or a brick's: grid_bricks.h), and the references count is the
// sum of the cells' sizes.
void requireConsistent(const CellLists& lists) {
  std::uint64_t references = 0;
  for (std::uint32_t c = 0; c < lists.cellCount(); ++c) {
    const auto cell = lists.cell(c);
    references += cell.size();
    for (std::uint32_t slot = 0; slot < cell.size(); ++slot) {
      const CellEntry& e = cell[slot];
      const auto refs = e.brick ? lists.refsOfBrick(e.id) : lists.refsOf(e.id);
      REQUIRE(e.refIndex < refs.size());
      REQUIRE(refs[e.refIndex].cell == c);
      REQUIRE(refs[e.refIndex].slot == slot);
    }
  }
  REQUIRE(lists.references() == references);
}

// What the lists should hold: per object, its cells and its tag.
struct Model {
  std::map<GeometryId, std::pair<std::vector<std::uint32_t>, bool>> objects;

  Entries cell(std::uint32_t c) const {
    Entries entries;
    for (const auto& [id, placed] : objects)
      if (std::find(placed.first.begin(), placed.first.end(), c) != placed.first.end())
        entries.emplace_back(id, placed.second);
    std::sort(entries.begin(), entries.end());
    return entries;
  }
};

void requireMatches(const CellLists& lists, const Model& model, std::size_t objectIds) {
  requireConsistent(lists);
  for (std::uint32_t c = 0; c < lists.cellCount(); ++c) REQUIRE(sortedEntries(lists.cell(c)) == model.cell(c));
  for (GeometryId id = 0; id < objectIds; ++id) {
    const auto it = model.objects.find(id);
    REQUIRE(lists.cellsOf(id) == (it == model.objects.end() ? 0 : it->second.first.size()));
  }
}

}  // namespace

TEST_CASE("CellLists: random adds, removals and retags match a plain model", "[accel][cell_lists]") {
  constexpr std::uint32_t kCells = 97;
  constexpr std::size_t kIds = 60;
  CellLists lists;
  lists.reset(kCells);
  Model model;
  std::mt19937_64 rng(91);
  std::uniform_int_distribution<std::uint32_t> anyCell(0, kCells - 1);
  std::uniform_int_distribution<GeometryId> anyId(0, GeometryId(kIds - 1));
  for (int round = 0; round < 3; ++round) {
    for (int step = 0; step < 3000; ++step) {
      const GeometryId id = anyId(rng);
      const auto it = model.objects.find(id);
      if (it == model.objects.end()) {
        // Add to distinct cells: mostly a few, sometimes many (a large
        // object), with some cells crowded (a hot spot), so blocks grow
        // through several size classes and get reused.
        const std::size_t count = (rng() % 8 == 0) ? 1 + rng() % 70 : 1 + rng() % 8;
        std::set<std::uint32_t> cells;
        while (cells.size() < count) cells.insert(rng() % 4 == 0 ? anyCell(rng) % 5 : anyCell(rng));
        std::vector<std::uint32_t> order(cells.begin(), cells.end());
        std::shuffle(order.begin(), order.end(), rng);
        const bool outside = rng() % 3 == 0;
        for (std::uint32_t c : order) lists.add(id, c, outside);
        model.objects[id] = {order, outside};
        // Back-references in the order the cells were added.
        const auto refs = lists.refsOf(id);
        REQUIRE(refs.size() == order.size());
        for (std::size_t k = 0; k < order.size(); ++k) CHECK(refs[k].cell == order[k]);
      } else if (rng() % 4 == 0) {
        const bool outside = !it->second.second;
        lists.setOutside(id, outside);
        it->second.second = outside;
      } else {
        std::vector<std::uint32_t> emptied;
        lists.removeAll(id, [&](std::uint32_t c) { emptied.push_back(c); });
        const std::vector<std::uint32_t> cells = it->second.first;
        model.objects.erase(it);
        std::vector<std::uint32_t> expected;
        for (std::uint32_t c : cells)
          if (model.cell(c).empty()) expected.push_back(c);
        std::sort(emptied.begin(), emptied.end());
        std::sort(expected.begin(), expected.end());
        CHECK(emptied == expected);
      }
      if (step % 97 == 0) requireMatches(lists, model, kIds);
    }
    requireMatches(lists, model, kIds);
    // A reset empties everything; the next round starts from scratch.
    lists.reset(kCells);
    model.objects.clear();
    requireMatches(lists, model, kIds);
    CHECK(lists.references() == 0);
  }
}

TEST_CASE("CellLists: a reset to far fewer cells gives the per-cell memory back", "[accel][cell_lists]") {
  CellLists lists;
  lists.reset(1 << 20);
  const std::uint64_t big = lists.memoryBytes();
  lists.reset(1000);
  CHECK(lists.memoryBytes() * 100 < big);
  lists.add(3, 999, false);
  CHECK(lists.cell(999).size() == 1);
  CHECK(lists.cellsOf(3) == 1);
}

TEST_CASE("WrappedGrid: an update onto the same cells leaves the lists a remove + insert writes",
          "[accel][igrid][hgrid]") {
  for (const GridConfig& base : wrappedGridConfigs())
    for (float threshold : {2.0f, 1e30f})
      DYNAMIC_SECTION(base.label << ", rebuild threshold " << threshold) {
        GridConfig config = base;
        config.settings.rebuildThreshold = threshold;
        // In a brick, a move refits where remove + insert leaves a tombstone
        // and a loose entry, by design (test_grid_bricks.cpp): this is the
        // pure grid's property.
        config.settings.bricks = false;
        config.settings.resolution = 16;
        // A flat scene, so that some axes of the upper levels have a single
        // cell: there an object can leave the physical box (its tag flips)
        // while staying in the same cells.
        SceneGeometry g;
        const Aabb region{glm::vec3(0.0f), glm::vec3(16.0f, 16.0f, 1.0f)};
        addRandomObjects(g, 150, region, 1e-2f, 4.0f, 93);
        const GeometryId plane = g.add(makeTriangle({0.5f, 0.5f, 0.5f}, {15.5f, 0.5f, 0.5f}, {0.5f, 15.5f, 0.5f}));
        const auto updated = buildGrid(config, g);  // update(id)
        const auto reinserted = buildGrid(config, g);  // remove(id) + insert(id)
        const WrappedGrid& a = wrappedGrid(*updated);
        const WrappedGrid& b = wrappedGrid(*reinserted);
        const glm::vec3 cell(leafLattice(*updated).cellSize());

        std::mt19937_64 rng(94);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        int keptInPlace = 0, retagged = 0;
        for (int step = 0; step < 600; ++step) {
          const GeometryId id = step % 5 == 0 ? plane : GeometryId(rng() % 150);
          // Mostly small steps (a drag), some a cell or two, a few far away;
          // the plane is also lifted above the slab and lowered again.
          const float scale = step % 7 == 0 ? 3.0f : step % 3 == 0 ? 0.5f : 0.02f;
          glm::vec3 offset = scale * cell * glm::vec3(u(rng), u(rng), u(rng));
          if (id == plane && step % 10 == 0) offset.z += (step % 20 == 0 ? 1.0f : -1.0f) * 2.0f;
          if (step % 53 == 0) offset += 20.0f * glm::vec3(u(rng), u(rng), 0.0f);

          const std::vector<CellRef> refsBefore(a.cellLists().refsOf(id).begin(), a.cellLists().refsOf(id).end());
          const bool outsideBefore = a.isOutside(id);
          const std::uint64_t rebuildsBefore = updated->stats().rebuilds;
          g.set(id, movedBy(g.shape(id), offset));
          updated->update(id);
          reinserted->remove(id);
          reinserted->insert(id);
          updated->commit();
          reinserted->commit();

          INFO("step " << step << ", object " << id);
          REQUIRE(updated->stats().rebuilds == reinserted->stats().rebuilds);
          const auto refsAfter = a.cellLists().refsOf(id);
          if (updated->stats().rebuilds == rebuildsBefore && refsAfter.size() == refsBefore.size() &&
              std::equal(refsAfter.begin(), refsAfter.end(), refsBefore.begin(),
                         [](const CellRef& x, const CellRef& y) { return x.cell == y.cell && x.slot == y.slot; })) {
            ++keptInPlace;
            retagged += a.isOutside(id) != outsideBefore;
          }
          CHECK(updated->lastInsertCellCount() == reinserted->lastInsertCellCount());
          CHECK(a.homeLevel(id) == b.homeLevel(id));
          CHECK(a.isOutside(id) == b.isOutside(id));
          REQUIRE(a.cellLists().cellCount() == b.cellLists().cellCount());
          if (step % 25 == 0 || id == plane) {
            requireConsistent(a.cellLists());
            for (std::uint32_t c = 0; c < a.cellLists().cellCount(); ++c)
              REQUIRE(sortedEntries(a.cellLists().cell(c)) == sortedEntries(b.cellLists().cell(c)));
            CHECK(a.logicalRange().lo == b.logicalRange().lo);
            CHECK(a.logicalRange().hi == b.logicalRange().hi);
          }
        }
        // Both edits happened: moves kept in place, and (where upper levels
        // have one cell along z) kept in place with the tag flipped.
        CHECK(keptInPlace > 50);
        if (base.kind == AccelKind::HierarchicalGrid) CHECK(retagged > 0);
        requireMatchesBrute(g, *updated, 3000, 95);
      }
}
