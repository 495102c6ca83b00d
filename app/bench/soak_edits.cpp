#include "bench/soak_edits.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <glm/geometric.hpp>

namespace hgrid::bench {

namespace {

// How often each kind of edit is drawn while the own object count is inside
// its band; below the band adds are drawn more and deletes less, above it
// the other way round.
constexpr double kSelect = 0.005, kRefused = 0.04, kUnknown = 0.015, kOtherThread = 0.05;
constexpr double kAddDelete = 0.15, kAddDeleteTilt = 0.10;
constexpr double kMaterial = 0.07, kRotate = 0.10, kScale = 0.10;  // the rest are moves
constexpr double kAddBeforeEnd = 0.2;  // adds that name a position in the object list
constexpr double kMirror = 0.2;        // material changes that make a mirror

// Ids no stream hands out (new ids stay far below) and the reserved maximum
// stays out: aimed at, they are dropped as unknown.
constexpr SceneObjectId kUnknownIds = 0x70000000u;

}  // namespace

SoakEditStream::SoakEditStream(SoakStreamConfig config)
    : m_config(std::move(config)),
      m_rng(m_config.seed * 0x9E3779B97F4A7C15ull + std::uint64_t(m_config.thread) + 1),
      m_ids(m_config.ownedIds),
      m_kinds(m_config.ownedKinds) {
  if (m_ids.size() != m_kinds.size()) throw std::invalid_argument("soak stream: owned ids and kinds differ in count");
  if (m_config.threads < 1 || m_config.thread < 0 || m_config.thread >= m_config.threads)
    throw std::invalid_argument("soak stream: thread " + std::to_string(m_config.thread) + " of " +
                                std::to_string(m_config.threads));
  if (m_config.region.isEmpty()) throw std::invalid_argument("soak stream: empty region");
}

double SoakEditStream::uniform(double lo, double hi) {
  // From the top 53 bits, not std::uniform_real_distribution: the same
  // numbers wherever the stream is drawn again.
  return lo + (hi - lo) * double(m_rng() >> 11) * 0x1.0p-53;
}

std::size_t SoakEditStream::below(std::size_t n) { return std::size_t(m_rng() % std::uint64_t(n)); }

glm::vec3 SoakEditStream::inRegion() {
  const Aabb& r = m_config.region;
  return {float(uniform(r.lo.x, r.hi.x)), float(uniform(r.lo.y, r.hi.y)), float(uniform(r.lo.z, r.hi.z))};
}

glm::vec3 SoakEditStream::unitVector() {
  for (;;) {  // rejection from the cube: uniform on the sphere
    const glm::dvec3 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    const double length = glm::length(v);
    if (length > 1e-3 && length <= 1.0) return glm::vec3(v / length);
  }
}

glm::quat SoakEditStream::unitRotation() {
  for (;;) {
    const glm::dvec4 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    const double length = glm::length(v);
    if (length > 1e-3 && length <= 1.0) {
      const glm::dvec4 u = v / length;
      return glm::normalize(glm::quat(float(u.w), float(u.x), float(u.y), float(u.z)));
    }
  }
}

std::size_t SoakEditStream::ownIndex(bool deletable) {
  const std::size_t index = below(m_ids.size());
  if (deletable && m_far && m_ids[index] == *m_far) return (index + 1) % m_ids.size();
  return index;
}

SceneObjectId SoakEditStream::otherThreadId() {
  // A starting id (any thread's) or a new id of another thread, among those
  // it may have handed out by now: alive, deleted, or not yet added.
  if (m_config.firstNewId > 0 && below(4) == 0) return SceneObjectId(below(m_config.firstNewId));
  const int other = (m_config.thread + 1 + int(below(std::size_t(std::max(1, m_config.threads - 1))))) %
                    m_config.threads;
  return m_config.firstNewId + SceneObjectId(below(m_newIds + 16) * std::uint64_t(m_config.threads)) +
         SceneObjectId(other);
}

SceneObjectId SoakEditStream::unknownId() { return kUnknownIds + SceneObjectId(below(0x0FFFFFFF)); }

Edit SoakEditStream::next() {
  if (done()) throw std::logic_error("soak stream: drawn past its end");
  const std::uint64_t draw = m_drawn++;
  // The object far out comes back at its time, and before the stream ends.
  if (m_far && (draw >= m_returnAt || done())) {
    const SceneObjectId id = *std::exchange(m_far, std::nullopt);
    ++m_counts.returns;
    m_switchNext = true;
    return edit::Move{id, inRegion()};
  }
  if (std::exchange(m_switchNext, false)) return switchAccel();
  double u = uniform(0, 1);
  const auto take = [&](double p) {
    if (u < p) return true;
    u -= p;
    return false;
  };
  if (take(1.0 / m_config.switchEvery)) return switchAccel();
  if (take(1.0 / m_config.farEvery) && !m_far && !m_ids.empty() && m_drawn + m_config.returnAfter < m_config.edits)
    return farMove();
  if (take(kSelect)) {
    ++m_counts.selects;
    return edit::Select{m_ids.empty() ? std::nullopt : std::optional<SceneObjectId>(m_ids[below(m_ids.size())])};
  }
  if (take(kRefused) && !m_ids.empty()) return refused();
  if (take(kUnknown)) return unknown();
  if (take(kOtherThread)) return otherThread();
  const double tilt = m_ids.size() < m_config.minOwned ? kAddDeleteTilt
                      : m_ids.size() > m_config.maxOwned ? -kAddDeleteTilt
                                                         : 0.0;
  if (take(kAddDelete + tilt)) return add();
  if (take(kAddDelete - tilt) && m_ids.size() > 1) return erase();
  if (m_ids.empty()) return add();
  if (take(kMaterial)) return material();
  if (take(kRotate)) {
    ++m_counts.rotations;
    return edit::Rotate{m_ids[below(m_ids.size())], unitRotation()};
  }
  if (take(kScale)) return scale(below(m_ids.size()));
  return move(m_ids[below(m_ids.size())]);
}

Edit SoakEditStream::add() {
  SceneObject object;
  object.id = m_config.firstNewId + SceneObjectId(m_newIds++ * std::uint64_t(m_config.threads)) +
              SceneObjectId(m_config.thread);
  object.name = "soak";
  object.material = std::uint32_t(below(m_config.materials));
  object.transform.translation = inRegion();
  object.transform.rotation = unitRotation();
  if (below(2) == 0) {
    object.kind = ShapeKind::Sphere;
    object.transform.scale = glm::vec3(float(uniform(0.1, 0.4)));
  } else {  // an equilateral triangle about the origin, of a random size and plane
    object.kind = ShapeKind::Triangle;
    const glm::vec3 normal = unitVector();
    const glm::vec3 helper = std::fabs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 e1 = glm::normalize(glm::cross(normal, helper)), e2 = glm::cross(normal, e1);
    const float radius = float(uniform(0.25, 0.6)), spin = float(uniform(0.0, 6.283185307179586));
    for (int k = 0; k < 3; ++k) {
      const float a = spin + 2.0943951f * float(k);
      object.vertices[k] = radius * (std::cos(a) * e1 + std::sin(a) * e2);
    }
  }
  std::optional<std::size_t> position;
  // Before the end: never past the objects this thread alone has in the scene.
  if (uniform(0, 1) < kAddBeforeEnd) position = below(m_ids.size() + 1);
  m_ids.push_back(object.id);
  m_kinds.push_back(object.kind);
  ++m_counts.adds;
  return edit::Add{std::move(object), position};
}

Edit SoakEditStream::erase() {
  const std::size_t index = ownIndex(true);
  const SceneObjectId id = m_ids[index];
  m_ids[index] = m_ids.back();
  m_kinds[index] = m_kinds.back();
  m_ids.pop_back();
  m_kinds.pop_back();
  ++m_counts.deletes;
  return edit::Delete{id, std::nullopt};
}

Edit SoakEditStream::move(SceneObjectId id) {
  ++m_counts.moves;
  return edit::Move{id, inRegion()};
}

Edit SoakEditStream::scale(std::size_t index) {
  ++m_counts.scales;
  // Absolute scales: a sphere's radius, a triangle's stretch per axis.
  if (m_kinds[index] == ShapeKind::Sphere) return edit::Scale{m_ids[index], glm::vec3(float(uniform(0.1, 0.4)))};
  return edit::Scale{m_ids[index], {float(uniform(0.6, 1.6)), float(uniform(0.6, 1.6)), float(uniform(0.6, 1.6))}};
}

Edit SoakEditStream::farMove() {
  const SceneObjectId id = m_ids[ownIndex(false)];
  m_far = id;
  m_returnAt = m_drawn + m_config.returnAfter + below(m_config.returnAfter + 1);
  ++m_counts.farMoves;
  const float distance = float(uniform(3.0, 6.0)) * m_config.sceneDiagonal;
  return edit::Move{id, m_config.region.center() + distance * unitVector()};
}

Edit SoakEditStream::refused() {
  ++m_counts.refused;
  const SceneObjectId own = m_ids[below(m_ids.size())];
  constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  switch (below(6)) {
    case 0: return edit::Move{own, {nan, 0.0f, 1.0f}};
    case 1: return edit::Scale{own, {1.0f, inf, 1.0f}};
    case 2: return edit::Rotate{own, glm::quat(2.0f, 0.0f, 0.0f, 0.0f)};  // length 2
    case 3: return edit::AssignMaterial{own, m_config.materials + std::uint32_t(below(8))};
    case 4: {  // index == count appends; one past it is refused
      Material m;
      m.name = "past the end";
      return edit::SetMaterial{m_config.materials + 1 + std::uint32_t(below(8)), m};
    }
    default: {  // an add of an id this thread has in the scene
      SceneObject object;
      object.id = own;
      object.transform.scale = glm::vec3(0.2f);
      object.transform.translation = inRegion();
      return edit::Add{object, std::nullopt};
    }
  }
}

Edit SoakEditStream::unknown() {
  ++m_counts.unknownIds;
  const SceneObjectId id = unknownId();
  switch (below(3)) {
    case 0: return edit::Move{id, inRegion()};
    case 1: return edit::Delete{id, std::nullopt};
    default: return edit::AssignMaterial{id, 0};
  }
}

Edit SoakEditStream::otherThread() {
  ++m_counts.otherThread;
  const SceneObjectId id = otherThreadId();
  switch (below(4)) {
    case 0: return edit::Move{id, inRegion()};
    case 1: return edit::Scale{id, glm::vec3(float(uniform(0.2, 0.6)))};
    case 2: return edit::Rotate{id, unitRotation()};
    default: return edit::AssignMaterial{id, std::uint32_t(below(m_config.materials))};
  }
}

Edit SoakEditStream::material() {
  ++m_counts.materials;
  if (uniform(0, 1) < 6.0 / 7.0) return edit::AssignMaterial{m_ids[below(m_ids.size())], std::uint32_t(below(m_config.materials))};
  Material m;
  m.name = "soak";
  m.baseColor = {float(uniform(0.1, 0.9)), float(uniform(0.1, 0.9)), float(uniform(0.1, 0.9))};
  m.ambient = 0.1f;
  m.diffuse = float(uniform(0.3, 0.8));
  m.specular = float(uniform(0.0, 0.5));
  m.phongExponent = float(uniform(8.0, 64.0));
  m.mirror = uniform(0, 1) < kMirror ? float(uniform(0.2, 0.5)) : 0.0f;
  return edit::SetMaterial{std::uint32_t(below(m_config.materials)), m};
}

Edit SoakEditStream::switchAccel() {
  ++m_counts.switches;
  AccelSettings settings = m_config.settings.accelSettings;
  settings.branching = m_counts.switches % 2 == 1 ? 4 : 2;
  return edit::SwitchAccel{AccelKind::HierarchicalGrid, settings};
}

}  // namespace hgrid::bench
