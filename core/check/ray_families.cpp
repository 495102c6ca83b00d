#include "check/ray_families.h"

#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>

#include "render/pinhole_camera.h"

namespace hgrid {

namespace {

class RaySampler {
 public:
  explicit RaySampler(std::uint64_t seed) : m_rng(seed) {}

  float uniform(float lo = 0.0f, float hi = 1.0f) { return std::uniform_real_distribution<float>(lo, hi)(m_rng); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(m_rng); }
  glm::vec3 direction() {
    const float z = uniform(-1.0f, 1.0f);
    const float phi = uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
  glm::vec3 pointIn(const Aabb& b) {
    return {uniform(b.lo.x, b.hi.x), uniform(b.lo.y, b.hi.y), uniform(b.lo.z, b.hi.z)};
  }

 private:
  std::mt19937_64 m_rng;
};

// The scene bounds, unchanged where they have volume (so the dyadic planes
// are the grids' cell planes), widened only along flat axes.
Aabb usableBounds(const Aabb& b) {
  if (b.isEmpty()) return {glm::vec3(-1.0f), glm::vec3(1.0f)};
  Aabb out = b;
  const float pad = std::max(1e-3f * b.diagonal(), 1e-6f);
  for (int a = 0; a < 3; ++a)
    if (!(out.hi[a] > out.lo[a])) {
      out.lo[a] -= pad;
      out.hi[a] += pad;
    }
  return out;
}

Aabb grownAround(const Aabb& b, float factor) {
  const glm::vec3 c = b.center(), h = 0.5f * factor * b.extent();
  return {c - h, c + h};
}

// A dyadic lattice coordinate of the bounds along one axis: k / 2^m of the extent.
float latticeCoordinate(const Aabb& b, int axis, RaySampler& s) {
  const int m = s.integer(1, 6);
  const int k = s.integer(0, 1 << m);
  return b.lo[axis] + (b.hi[axis] - b.lo[axis]) * (float(k) / float(1 << m));
}

glm::vec3 latticePoint(const Aabb& b, RaySampler& s) {
  return {latticeCoordinate(b, 0, s), latticeCoordinate(b, 1, s), latticeCoordinate(b, 2, s)};
}

void addRaysInGridPlanes(const Aabb& b, RaySampler& s, std::vector<Ray>& out) {
  // Axis-parallel rays whose other two coordinates lie on cell boundaries:
  // they run exactly along voxel faces and edges.
  const glm::vec3 margin = 0.25f * b.extent() + glm::vec3(1e-3f);
  for (int i = 0; i < 1500; ++i) {
    const int axis = i % 3;
    const float sign = (i / 3) % 2 ? -1.0f : 1.0f;
    glm::vec3 o = latticePoint(b, s);
    o[axis] = sign > 0 ? b.lo[axis] - margin[axis] : b.hi[axis] + margin[axis];
    glm::vec3 d(0.0f);
    d[axis] = sign;
    out.push_back({o, d});
  }
  // Diagonal rays inside a grid plane (one coordinate on a boundary, the
  // direction has a zero in that axis).
  for (int i = 0; i < 1500; ++i) {
    const int planeAxis = i % 3;
    glm::vec3 o = s.pointIn(grownAround(b, 1.5f));
    o[planeAxis] = latticeCoordinate(b, planeAxis, s);
    glm::vec3 d = s.direction();
    d[planeAxis] = (i / 3) % 2 ? 0.0f : -0.0f;
    if (glm::length(d) < 1e-3f) d[(planeAxis + 1) % 3] = 1.0f;
    out.push_back({o, d});
  }
}

void addRaysThroughEdgesAndCorners(const Aabb& b, RaySampler& s, std::vector<Ray>& out) {
  const Aabb around = grownAround(b, 2.0f);
  for (int i = 0; i < 1500; ++i) {
    const glm::vec3 corner = latticePoint(b, s);
    // Through a lattice corner from a random origin; a quarter of them at
    // exact 45-degree diagonals, which pass through many corners in a row.
    if (i % 4 == 0) {
      const glm::vec3 d{s.uniform() < 0.5f ? 1.0f : -1.0f, s.uniform() < 0.5f ? 1.0f : -1.0f,
                        s.uniform() < 0.5f ? 1.0f : -1.0f};
      out.push_back({corner - 3.0f * b.diagonal() * d, d});
    } else {
      const glm::vec3 o = s.pointIn(around);
      if (glm::length(corner - o) > 0.0f) out.push_back({o, corner - o});
    }
  }
}

void addOriginsOnCellBoundaries(const Aabb& b, RaySampler& s, std::vector<Ray>& out) {
  for (int i = 0; i < 1000; ++i) {
    glm::vec3 o = s.pointIn(b);
    o[i % 3] = latticeCoordinate(b, i % 3, s);
    if (i % 2) o = latticePoint(b, s);
    out.push_back({o, s.direction()});
  }
}

void addSpecialDirectionComponents(const Aabb& b, RaySampler& s, std::vector<Ray>& out) {
  const float specials[] = {0.0f, -0.0f, 1e-40f, -1e-40f, 1e-38f, -1e-38f, 1e-30f};
  const Aabb around = grownAround(b, 1.5f);
  for (int i = 0; i < 1400; ++i) {
    glm::vec3 d = s.direction();
    const float special = specials[i % 7];
    const int axis = (i / 7) % 3;
    d[axis] = special;
    if (i % 2) d[(axis + 1) % 3] = specials[(i / 2) % 7];
    if (std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z) < 1e-20f) d[(axis + 2) % 3] = 1.0f;
    out.push_back({s.pointIn(around), d});
  }
}

void addObjectRays(const SceneGeometry& g, RaySampler& s, std::vector<Ray>& out) {
  const std::vector<GeometryId> ids = g.liveIds();
  if (ids.empty()) return;
  const Aabb around = grownAround(usableBounds(g.sceneBounds()), 1.5f);
  for (int i = 0; i < 3000; ++i) {
    const GeometryId id = ids[std::size_t(s.integer(0, int(ids.size()) - 1))];
    const Shape& shape = g.shape(id);
    if (const auto* sp = std::get_if<Sphere>(&shape)) {
      if (i % 3 == 0) {
        out.push_back({sp->center, s.direction()});  // origin inside
      } else {
        // Grazing: pass the centre at (1 -+ 1e-4) r, perpendicular to the offset.
        const glm::vec3 d = s.direction();
        glm::vec3 side = glm::cross(d, s.direction());
        if (glm::length(side) < 1e-6f) continue;
        side = glm::normalize(side);
        const float offset = sp->radius * (i % 3 == 1 ? 1.0f - 1e-4f : 1.0f + 1e-4f);
        const glm::vec3 o = sp->center + offset * side - 4.0f * sp->radius * d;
        out.push_back({o, d});
      }
    } else if (const auto* tri = std::get_if<Triangle>(&shape)) {
      // At a vertex, an edge midpoint, or from the centroid (origin on the surface).
      const glm::vec3 targets[] = {tri->v0, tri->v1, tri->v2, 0.5f * (tri->v0 + tri->v1),
                                   0.5f * (tri->v1 + tri->v2), (tri->v0 + tri->v1 + tri->v2) / 3.0f};
      const glm::vec3 target = targets[s.integer(0, 5)];
      if (i % 5 == 0) {
        out.push_back({target, s.direction()});
      } else {
        const glm::vec3 o = s.pointIn(around);
        if (glm::length(target - o) > 0.0f) out.push_back({o, target - o});
      }
    } else {
      const auto& inst = std::get<MeshInstance>(shape);
      const MeshAsset& mesh = inst.blas->mesh();
      if (mesh.positions.empty()) continue;
      const glm::vec3 local = mesh.positions[std::size_t(s.integer(0, int(mesh.positions.size()) - 1))];
      const glm::vec3 vertex = glm::vec3(inst.objectToWorld * glm::vec4(local, 1.0f));
      const glm::vec3 inside = g.bounds(id).center();
      const glm::vec3 o = i % 2 ? inside : s.pointIn(around);
      if (glm::length(vertex - o) > 0.0f) out.push_back({o, vertex - o});
    }
  }
}

}  // namespace

std::vector<Ray> randomRays(const Aabb& sceneBounds, std::size_t count, std::uint64_t seed) {
  RaySampler s(seed);
  const Aabb b = usableBounds(sceneBounds);
  const Aabb around = grownAround(b, 1.5f);
  std::vector<Ray> rays;
  rays.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::vec3 o = s.pointIn(around);
    glm::vec3 d = s.direction();
    if (i % 2 == 0) {
      const glm::vec3 target = s.pointIn(b);
      if (glm::length(target - o) > 0.0f) d = target - o;
    }
    rays.push_back({o, d});
  }
  return rays;
}

std::vector<Ray> cameraRays(const Camera& camera, int width, int height) {
  const PinholeCamera pinhole(camera, width, height);
  std::vector<Ray> rays;
  rays.reserve(std::size_t(width) * std::size_t(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) rays.push_back(pinhole.ray(float(x) + 0.5f, float(y) + 0.5f));
  return rays;
}

std::vector<Ray> hardCaseRays(const SceneGeometry& geometry, std::uint64_t seed) {
  RaySampler s(seed);
  const Aabb b = usableBounds(geometry.sceneBounds());
  std::vector<Ray> rays;
  addRaysInGridPlanes(b, s, rays);
  addRaysThroughEdgesAndCorners(b, s, rays);
  addOriginsOnCellBoundaries(b, s, rays);
  addSpecialDirectionComponents(b, s, rays);
  addObjectRays(geometry, s, rays);
  return rays;
}

}  // namespace hgrid
