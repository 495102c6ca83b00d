// makeAccelerator (accelerator.h): the one place that knows every family,
// kept apart from the interface so that no family's header is included by
// the file that defines what the families implement.
#include <memory>
#include <stdexcept>

#include "accel/accelerator.h"
#include "accel/brute_force.h"
#include "accel/bvh/bvh.h"
#include "accel/embree/embree_accel.h"
#include "accel/grid/hierarchical_grid.h"
#include "accel/grid/interactive_grid.h"
#include "accel/grid/static_grid.h"

namespace hgrid {

std::unique_ptr<Accelerator> makeAccelerator(AccelKind kind, const AccelSettings& settings) {
  switch (kind) {
    case AccelKind::Brute: return std::make_unique<BruteForce>();
    case AccelKind::Grid: return std::make_unique<StaticGrid>(settings);
    case AccelKind::InteractiveGrid: return std::make_unique<InteractiveGrid>(settings);
    case AccelKind::HierarchicalGrid: return std::make_unique<HierarchicalGrid>(settings);
    case AccelKind::Bvh: return std::make_unique<Bvh>();
    case AccelKind::Embree: return std::make_unique<EmbreeAccel>(settings);
  }
  throw std::invalid_argument("unknown structure kind");
}

}  // namespace hgrid
