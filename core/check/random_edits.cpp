#include "check/random_edits.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace hgrid {

namespace {
glm::vec3 shapeCenter(const Shape& shape) { return shapeBounds(shape).center(); }
}  // namespace

Shape translated(const Shape& shape, const glm::vec3& offset) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return makeSphere(s->center + offset, s->radius);
  if (const auto* t = std::get_if<Triangle>(&shape)) return makeTriangle(t->v0 + offset, t->v1 + offset, t->v2 + offset);
  const auto& m = std::get<MeshInstance>(shape);
  return makeMeshInstance(m.blas, glm::translate(glm::mat4(1.0f), offset) * m.objectToWorld);
}

Shape scaled(const Shape& shape, float factor) {
  const glm::vec3 c = shapeCenter(shape);
  if (const auto* s = std::get_if<Sphere>(&shape)) return makeSphere(s->center, s->radius * factor);
  if (const auto* t = std::get_if<Triangle>(&shape)) {
    const auto about = [&](const glm::vec3& v) { return c + factor * (v - c); };
    return makeTriangle(about(t->v0), about(t->v1), about(t->v2));
  }
  const auto& m = std::get<MeshInstance>(shape);
  const glm::mat4 around = glm::translate(glm::mat4(1.0f), c) * glm::scale(glm::mat4(1.0f), glm::vec3(factor)) *
                           glm::translate(glm::mat4(1.0f), -c);
  return makeMeshInstance(m.blas, around * m.objectToWorld);
}

RandomEditor::RandomEditor(SceneGeometry& geometry, std::uint64_t seed, MeshBlasPtr meshForAdds)
    : m_geometry(geometry), m_rng(seed), m_mesh(std::move(meshForAdds)), m_live(geometry.liveIds()) {
  m_region = geometry.sceneBounds();
  if (m_region.isEmpty() || m_region.diagonal() == 0.0f) m_region = {glm::vec3(-1.0f), glm::vec3(1.0f)};
  // Flat scenes still get a region with volume to move things in.
  const float d = m_region.diagonal();
  for (int a = 0; a < 3; ++a)
    if (m_region.hi[a] - m_region.lo[a] < 0.05f * d) {
      m_region.lo[a] -= 0.05f * d;
      m_region.hi[a] += 0.05f * d;
    }
  if (!m_mesh) m_mesh = std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 6, 10));
}

void RandomEditor::run(std::size_t edits) {
  for (std::size_t i = 0; i < edits; ++i) step();
}

void RandomEditor::step() {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float r = u(m_rng);
  // Keep the population roughly steady: adds and deletes balance.
  if (m_live.empty() || r < 0.2f) return add();
  const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, m_live.size() - 1)(m_rng);
  if (r < 0.4f) return erase(pick);
  if (r < 0.8f) return move(m_live[pick]);
  scale(m_live[pick]);
}

float RandomEditor::randomSize() {
  const float e = std::uniform_real_distribution<float>(-4.0f, 0.0f)(m_rng);
  return std::pow(10.0f, e) * m_region.diagonal();
}

Shape RandomEditor::randomShape() {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 c{m_region.lo.x + u(m_rng) * (m_region.hi.x - m_region.lo.x),
                    m_region.lo.y + u(m_rng) * (m_region.hi.y - m_region.lo.y),
                    m_region.lo.z + u(m_rng) * (m_region.hi.z - m_region.lo.z)};
  const float size = randomSize();
  const float kind = u(m_rng);
  if (kind < 0.4f) return makeSphere(c, 0.5f * size);
  if (kind < 0.85f) {
    const auto corner = [&] { return c + size * glm::vec3(u(m_rng) - 0.5f, u(m_rng) - 0.5f, u(m_rng) - 0.5f); };
    return makeTriangle(corner(), corner(), corner());
  }
  const float meshSize = std::max(m_mesh->bounds().diagonal(), 1e-30f);
  const glm::mat4 place = glm::translate(glm::mat4(1.0f), c) *
                          glm::rotate(glm::mat4(1.0f), 6.2831853f * u(m_rng), glm::vec3(u(m_rng), u(m_rng), 1.0f)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(size / meshSize)) *
                          glm::translate(glm::mat4(1.0f), -m_mesh->bounds().center());
  return makeMeshInstance(m_mesh, place);
}

void RandomEditor::add() {
  const GeometryId id = m_geometry.add(randomShape());
  m_live.push_back(id);
  for (Accelerator* s : m_structures) s->insert(id);
  ++m_counts.adds;
}

void RandomEditor::move(GeometryId id) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const glm::vec3 extent = m_region.extent();
  glm::vec3 offset;
  if (std::uniform_real_distribution<float>(0.0f, 1.0f)(m_rng) < 0.25f) {
    // Far: to anywhere within two extents beyond the region on every side.
    const glm::vec3 target = m_region.center() + 2.5f * extent * glm::vec3(u(m_rng), u(m_rng), u(m_rng));
    offset = target - shapeCenter(m_geometry.shape(id));
    ++m_counts.farMoves;
  } else {
    offset = 0.05f * extent * glm::vec3(u(m_rng), u(m_rng), u(m_rng));
  }
  m_geometry.set(id, translated(m_geometry.shape(id), offset));
  for (Accelerator* s : m_structures) s->update(id);
  ++m_counts.moves;
}

void RandomEditor::scale(GeometryId id) {
  const float factor = std::pow(2.0f, std::uniform_real_distribution<float>(-2.0f, 2.0f)(m_rng));
  const float size = m_geometry.bounds(id).diagonal() * factor;
  const float d = m_region.diagonal();
  // Keep sizes within [1e-5, 1] of the region so the population does not
  // degenerate into points or swallow the scene.
  if (size < 1e-5f * d || size > d) return move(id);
  m_geometry.set(id, scaled(m_geometry.shape(id), factor));
  for (Accelerator* s : m_structures) s->update(id);
  ++m_counts.scales;
}

void RandomEditor::erase(std::size_t liveIndex) {
  const GeometryId id = m_live[liveIndex];
  for (Accelerator* s : m_structures) s->remove(id);
  m_geometry.remove(id);
  m_live[liveIndex] = m_live.back();
  m_live.pop_back();
  ++m_counts.deletes;
}

}  // namespace hgrid
