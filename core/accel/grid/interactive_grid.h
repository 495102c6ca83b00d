// The interactive grid of the paper, section 3: one uniform grid whose cells
// hold dynamic object lists, objects and rays wrapping around the physical
// box, a logical bounding box that grows to contain every object, objects
// outside the physical box tagged so rays skip them where they are not, and a
// rebuild once the logical diagonal exceeds rebuildThreshold times the
// physical one (checked on insert and update). An insert or removal costs the
// number of cells the object overlaps, which grows with its size: the
// hierarchical grid's reason to exist. All of it is the shared engine in
// wrapped_grid.h, run with a single level.
#pragma once

#include "accel/grid/wrapped_grid.h"

namespace hgrid {

class InteractiveGrid final : public WrappedGridAccelerator {
 public:
  explicit InteractiveGrid(const AccelSettings& settings);
};

}  // namespace hgrid
