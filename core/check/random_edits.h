// Random add / move / scale / delete edits, applied to a SceneGeometry and,
// in the same order, to every registered acceleration structure, following
// the protocol of accelerator.h. This is the dynamic half of `hgrid check
// --edits` and of the dynamic tests: moves include jumps far outside the
// original bounds on every side (negative logical coordinates, several wraps
// of a grid), and sizes span 1e-4 to 1 of the scene's extent.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "accel/accelerator.h"

namespace hgrid {

struct EditCounts {
  std::uint64_t adds = 0, moves = 0, farMoves = 0, scales = 0, deletes = 0;
};

class RandomEditor {
 public:
  // The region is the scene's bounds now; far moves go up to 2 region
  // extents beyond it on each side. Adds of mesh instances use meshForAdds
  // (when given), else a tessellated sphere made here.
  RandomEditor(SceneGeometry& geometry, std::uint64_t seed, MeshBlasPtr meshForAdds = nullptr);

  void addStructure(Accelerator& structure) { m_structures.push_back(&structure); }
  void run(std::size_t edits);  // the caller commit()s the structures afterwards
  void step();
  const EditCounts& counts() const { return m_counts; }

 private:
  void add();
  void move(GeometryId id);
  void scale(GeometryId id);
  void erase(std::size_t liveIndex);
  Shape randomShape();
  float randomSize();  // log-uniform in [1e-4, 1] of the region's extent

  SceneGeometry& m_geometry;
  std::vector<Accelerator*> m_structures;
  std::mt19937_64 m_rng;
  Aabb m_region;
  MeshBlasPtr m_mesh;
  std::vector<GeometryId> m_live;
  EditCounts m_counts;
};

// Translate / scale a shape about its centre (spheres scale uniformly).
Shape translated(const Shape& shape, const glm::vec3& offset);
Shape scaled(const Shape& shape, float factor);

}  // namespace hgrid
