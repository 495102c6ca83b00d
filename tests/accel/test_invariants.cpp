// The checks of core/base/check.h and the structures' verify(): HGRID_CHECK
// throws naming the file, the condition and the message; HGRID_DCHECK
// evaluates nothing when off; verify() passes on every structure after
// random edits and names the broken promise when a caller breaks one (an
// object moved or removed behind the structure's back, an object added
// twice to a cell, an occupancy bit over an empty cell).
#include <catch2/catch.hpp>

#include <string>

#include "accel/brute_force.h"
#include "accel/grid/cell_lists.h"
#include "accel/grid/cell_occupancy.h"
#include "check/random_edits.h"
#include "accel/scene_fixtures.h"
#include "base/check.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

// The message of the CheckFailure f() throws, or "" if it throws none.
template <class F>
std::string checkMessage(F&& f) {
  try {
    f();
  } catch (const CheckFailure& failure) {
    return failure.what();
  }
  return "";
}

// Restores the switch the test binary started with.
struct DebugChecksSetting {
  bool before = debugChecksEnabled();
  explicit DebugChecksSetting(bool on) { setDebugChecksEnabled(on); }
  ~DebugChecksSetting() { setDebugChecksEnabled(before); }
};

}  // namespace

TEST_CASE("HGRID_CHECK throws with the file, the condition and the message", "[check]") {
  const int cells = 3;
  const std::string message = checkMessage([&] { HGRID_CHECK(cells == 4, "cells: " << cells); });
  CHECK(message.find("test_invariants.cpp") != std::string::npos);
  CHECK(message.find("check failed: cells == 4: cells: 3") != std::string::npos);
  CHECK(checkMessage([&] { HGRID_CHECK(cells == 3, "never built"); }).empty());
}

TEST_CASE("HGRID_DCHECK checks only when switched on, and evaluates nothing when off", "[check]") {
  CHECK(debugChecksEnabled());  // tests/test_main.cpp turns it on
  int evaluated = 0;
  const auto condition = [&] {
    ++evaluated;
    return false;
  };
  {
    const DebugChecksSetting off(false);
    CHECK(checkMessage([&] { HGRID_DCHECK(condition(), "off"); }).empty());
    CHECK(evaluated == 0);
  }
  CHECK_FALSE(checkMessage([&] { HGRID_DCHECK(condition(), "on"); }).empty());
  CHECK(evaluated == 1);
}

TEST_CASE("verify() holds for every structure after random edits", "[check][accel]") {
  for (const AccelConfig& config : structuresUnderTest()) {
    INFO("structure: " << config.label);
    SceneGeometry geometry;
    populate(geometry, {ShapeMix::Mixed, 150, 10.0f, 1e-4f, 0.5f, 31});
    auto accel = makeAccelerator(config.kind, config.settings);
    accel->build(geometry);
    accel->commit();
    RandomEditor editor(geometry, 32);
    editor.addStructure(*accel);
    for (int batch = 0; batch < 5; ++batch) {
      editor.run(200);
      accel->commit();
      INFO("after " << (batch + 1) * 200 << " edits");
      REQUIRE(checkMessage([&] { accel->verify(); }) == "");
    }
  }
}

TEST_CASE("verify() names an object moved or removed behind the structure's back", "[check][accel]") {
  for (AccelKind kind : {AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid, AccelKind::Bvh, AccelKind::Embree}) {
    INFO("structure: " << accelName(kind));
    SceneGeometry geometry;
    populate(geometry, {ShapeMix::Spheres, 50, 10.0f, 1e-3f, 0.1f, 41});
    const GeometryId moved = geometry.add(makeSphere({1, 1, 1}, 0.05f));
    auto accel = makeAccelerator(kind);
    accel->build(geometry);
    accel->commit();
    REQUIRE(checkMessage([&] { accel->verify(); }) == "");

    SECTION("moved without update(): the structure still has it where it was") {
      if (kind == AccelKind::Embree) return;  // Embree keeps no bounds of its own to compare
      geometry.set(moved, makeSphere({8, 8, 8}, 2.0f));
      CHECK_THAT(checkMessage([&] { accel->verify(); }), Catch::Contains("object " + std::to_string(moved)));
    }
    SECTION("removed without remove(): the structure holds a removed object") {
      geometry.remove(moved);
      CHECK_THAT(checkMessage([&] { accel->verify(); }), Catch::Contains("removed object " + std::to_string(moved)));
    }
  }
}

TEST_CASE("CellLists::verify names an object added twice to one cell", "[check][cells]") {
  CellLists lists;
  lists.reset(4);
  lists.add(7, 1, false);
  lists.add(7, 2, false);
  lists.add(9, 1, true);
  REQUIRE(checkMessage([&] { lists.verify(); }) == "");
  lists.add(7, 1, false);
  CHECK_THAT(checkMessage([&] { lists.verify(); }), Catch::Contains("object 7 is twice in cell 1"));
}

TEST_CASE("CellOccupancy::verify compares bits and counts with the lists", "[check][cells]") {
  // Two levels of 4^3 and 2^3 cells, branching 2: cell 64 + k is level 1's.
  CellOccupancy occupancy;
  occupancy.reset({{0, {4, 4, 4}}, {64, {2, 2, 2}}}, 1);
  std::vector<bool> full(72, false);
  const auto isEmpty = [&](std::uint32_t cell) { return !full[cell]; };
  for (std::uint32_t cell : {0u, 5u, 63u, 64u}) {
    full[cell] = true;
    occupancy.set(cell);
  }
  REQUIRE(checkMessage([&] { occupancy.verify(isEmpty); }) == "");

  SECTION("a bit over an empty list") {
    occupancy.set(21);
    CHECK_THAT(checkMessage([&] { occupancy.verify(isEmpty); }), Catch::Contains("cell 21 of level 0"));
  }
  SECTION("an emptied cell still waiting for the flush") {
    full[5] = false;
    occupancy.clearLater(5);
    CHECK_THAT(checkMessage([&] { occupancy.verify(isEmpty); }), Catch::Contains("wait for a flush"));
    occupancy.flush(isEmpty);
    CHECK(checkMessage([&] { occupancy.verify(isEmpty); }) == "");
  }
}
