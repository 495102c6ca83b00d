// Fuzz target: a stream of scene edits (edit_stream.h) applied to a small
// scene and, through the render session's own path, to every structure. Each
// structure lives in a SessionWorld (render/session_world.h), which is how
// edits reach a structure in the studio: applyEdit on its scene, then at a
// flush the changed objects' shapes to the geometry and insert / update /
// remove on the structure, and commit. One world per kind (grid, igrid,
// hgrid, bvh, embree); a plain Scene takes the same edits by applyEdit alone
// and is the reference. After every edit the worlds must have answered as
// the reference (applied, refused, or aimed at a missing object); at every
// flush step and at the end each world is flushed and then
//   * its structure verifies (Accelerator::verify: lists, counts, bounds),
//   * its scene equals the reference and its geometry equals a from-scratch
//     buildGeometry of the reference, object by object (bounds and id maps),
//   * its structure agrees with brute force over its geometry on random and
//     hard-case rays (check/hit_check.h, the rule of `hgrid check`).
// Anything else aborts. Inputs are capped at kMaxEdits edits and kMaxChecks checks.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/common.hpp>

#include "accel/brute_force.h"
#include "accel/embree/embree_accel.h"
#include "check/hit_check.h"
#include "check/ray_families.h"
#include "edit_stream.h"
#include "fuzz_support.h"
#include "render/session_world.h"
#include "scene/scene_shapes.h"

namespace {

using namespace hgrid;
using fuzz::fail;

constexpr std::size_t kMaxEdits = 200;
constexpr std::size_t kMaxChecks = 16;  // check steps of an input (each is the dear part)
constexpr std::size_t kRandomRays = 24;
constexpr std::size_t kHardRays = 40;  // of hardCaseRays' few thousand, evenly spaced
constexpr AccelKind kKinds[] = {AccelKind::Grid, AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid,
                                AccelKind::Bvh, AccelKind::Embree};

const MeshBlasPtr& testMesh() {
  static const MeshBlasPtr mesh = std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 3, 5));
  return mesh;
}

// A sphere, a triangle and a mesh instance over a floor, with two materials.
Scene baseScene() {
  Scene s;
  s.name = "fuzz edits";
  s.materials.push_back(Material{.name = "red", .baseColor = {0.8f, 0.1f, 0.1f}});
  s.meshes.push_back({"ball", "", testMesh(), ""});
  SceneObject sphere{.name = "sphere", .kind = ShapeKind::Sphere};
  sphere.transform.translation = {0.0f, 0.0f, 1.0f};
  s.add(sphere);
  SceneObject triangle{.name = "triangle", .kind = ShapeKind::Triangle, .material = 1};
  triangle.vertices[0] = {1.0f, 0.0f, 0.0f};
  triangle.vertices[1] = {2.0f, 0.0f, 0.0f};
  triangle.vertices[2] = {1.0f, 1.0f, 0.5f};
  s.add(triangle);
  SceneObject instance{.name = "instance", .kind = ShapeKind::Mesh};
  instance.transform.translation = {-2.0f, 1.0f, 0.5f};
  instance.transform.scale = glm::vec3(0.5f);
  s.add(instance);
  SceneObject floor{.name = "floor", .kind = ShapeKind::Triangle};
  floor.vertices[0] = {-5.0f, -5.0f, 0.0f};
  floor.vertices[1] = {5.0f, -5.0f, 0.0f};
  floor.vertices[2] = {0.0f, 5.0f, 0.0f};
  s.add(floor);
  return s;
}

// How an edit ended, in the terms both paths share.
enum class Outcome { Applied, Missing, Refused };

Outcome referenceOutcome(const EditResult& r) {
  switch (r.status) {
    case EditResult::Status::Applied: return Outcome::Applied;
    case EditResult::Status::Missing: return Outcome::Missing;
    case EditResult::Status::Refused: break;
  }
  return Outcome::Refused;
}

Outcome worldOutcome(SessionWorld& world, SceneEdit edit, std::string& reason) {
  if (auto* s = std::get_if<edit::SwitchAccel>(&edit)) s->kind = world.scene().settings.accel;  // its own kind
  try {
    switch (world.apply(toEdit(std::move(edit)))) {
      case EditOutcome::Applied:
      case EditOutcome::Coalesced: return Outcome::Applied;
      case EditOutcome::Dropped: return Outcome::Missing;
      case EditOutcome::Ignored: fail("a scene edit was ignored by the world");
    }
  } catch (const std::invalid_argument& e) {  // applyEdit's refusal, as the session counts it
    reason = e.what();
    return Outcome::Refused;
  }
  return Outcome::Refused;
}

bool usable(const Ray& r) {
  const glm::vec3 d = glm::abs(r.direction);
  return std::isfinite(r.origin.x) && std::isfinite(r.origin.y) && std::isfinite(r.origin.z) && std::isfinite(d.x) &&
         std::isfinite(d.y) && std::isfinite(d.z) && std::max({d.x, d.y, d.z}) >= 1e-30f;
}

// Random rays over the scene and a spread of the hard cases, those a rays
// file could hold (finite, a direction that is not negligible).
std::vector<Ray> checkRays(const SceneGeometry& geometry, std::uint64_t seed) {
  Aabb bounds = geometry.sceneBounds();
  if (bounds.isEmpty()) bounds = {glm::vec3(-1.0f), glm::vec3(1.0f)};
  std::vector<Ray> rays;
  for (const Ray& r : randomRays(bounds, kRandomRays, seed))
    if (usable(r)) rays.push_back(r);
  const std::vector<Ray> hard = hardCaseRays(geometry, seed);
  const std::size_t stride = std::max<std::size_t>(1, hard.size() / kHardRays);
  for (std::size_t i = 0; i < hard.size(); i += stride)
    if (usable(hard[i])) rays.push_back(hard[i]);
  return rays;
}

bool within(const Ray& r, float range) {
  const glm::vec3 o = glm::abs(r.origin), d = glm::abs(r.direction);
  return std::max({o.x, o.y, o.z, d.x, d.y, d.z}) <= range;
}

bool sameBounds(const Aabb& a, const Aabb& b) { return a.lo == b.lo && a.hi == b.hi; }

void checkWorld(SessionWorld& world, const Scene& reference, const SceneGeometryView& scratch,
                std::vector<Ray> rays) {
  const std::string name(accelName(world.scene().settings.accel));
  world.flush();
  try {
    world.accel().verify();
  } catch (const CheckFailure& broken) {
    fail(name + ": verify: " + broken.what());
  }
  const Scene& scene = world.scene();
  if (scene.objects != reference.objects || scene.materials != reference.materials ||
      scene.meshes != reference.meshes || scene.camera != reference.camera || scene.nextId != reference.nextId)
    fail(name + ": the world's scene differs from the reference scene");
  const SceneGeometry& geometry = world.view().geometry;
  if (geometry.liveCount() != reference.objects.size()) fail(name + ": live objects differ from the scene's");
  for (std::size_t i = 0; i < reference.objects.size(); ++i) {
    const SceneObjectId id = reference.objects[i].id;
    const auto geometryId = world.geometryIdOf(id);
    if (!geometryId || !geometry.alive(*geometryId)) fail(name + ": object " + std::to_string(id) + " not in the geometry");
    if (world.sceneObjectOf(*geometryId) != id) fail(name + ": object " + std::to_string(id) + " maps back to another");
    if (!sameBounds(geometry.bounds(*geometryId), scratch.geometry.bounds(GeometryId(i))))
      fail(name + ": object " + std::to_string(id) + " has other bounds than a from-scratch build");
  }
  BruteForce brute;
  brute.build(geometry);
  if (const auto* embree = dynamic_cast<const EmbreeAccel*>(&world.accel())) {
    // It answers a miss past its range, and a hit point past it is beyond
    // what it computes (embree_accel.h): such rays are not compared.
    const float range = embree->rayRange();
    const auto hitBeyond = [range](const Accelerator& accel, const Ray& r) {
      const Answer a = closestHit(accel, r);
      if (!a.hit) return false;
      const glm::vec3 p = glm::abs(r.at(a.data.t));
      return !(std::max({p.x, p.y, p.z}) <= range);
    };
    std::erase_if(rays, [&](const Ray& r) {
      return !within(r, range) || hitBeyond(brute, r) || hitBeyond(*embree, r);
    });
  }
  const CheckReport report = checkAgainstOracle(geometry, brute, world.accel(), rays,
                                                toleranceBetween(AccelKind::Brute, world.accel().kind()));
  if (report.mismatches + report.occlusionMismatches > 0) {
    std::string examples;
    for (const std::string& e : report.examples) examples += "\n  " + e;
    fail(name + ": " + std::to_string(report.mismatches) + " closest-hit and " +
         std::to_string(report.occlusionMismatches) + " occlusion mismatches against brute force" + examples);
  }
}

void checkAll(std::vector<std::unique_ptr<SessionWorld>>& worlds, const Scene& reference, std::uint64_t seed) {
  SceneGeometryView scratch;
  try {
    scratch = buildGeometry(reference);
  } catch (const std::invalid_argument& e) {
    fail(std::string("applyEdit accepted a scene buildGeometry refuses: ") + e.what());
  }
  // The same rays for every world (its geometry equals the scratch one but for ids):
  // hardCaseRays makes thousands, the dearest part of a check.
  const std::vector<Ray> rays = checkRays(scratch.geometry, seed);
  for (auto& world : worlds) checkWorld(*world, reference, scratch, rays);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::setUpOnce();
  Scene reference = baseScene();
  ObjectPositions positions(reference);
  std::vector<std::unique_ptr<SessionWorld>> worlds;
  for (AccelKind kind : kKinds) {
    Scene scene = reference;
    scene.settings.accel = kind;
    worlds.push_back(std::make_unique<SessionWorld>(std::move(scene)));
  }
  fuzz::ByteSource bytes(data, size);
  fuzz::EditStream stream(bytes, testMesh());
  std::uint64_t checks = 0;
  for (std::size_t edits = 0; edits < kMaxEdits && !bytes.empty();) {
    const fuzz::Step step = stream.next(reference);
    if (!step.edit) {
      if (checks < kMaxChecks) checkAll(worlds, reference, ++checks);
      continue;
    }
    ++edits;
    const EditResult expected = applyEdit(reference, positions, *step.edit);
    for (auto& world : worlds) {
      std::string reason;
      if (worldOutcome(*world, *step.edit, reason) != referenceOutcome(expected))
        fail(std::string(accelName(world->scene().settings.accel)) + ": " + std::string(editName(*step.edit)) +
             " ended otherwise than in the reference scene (reference: " +
             (expected.applied() ? "applied" : expected.reason) + "; world: " + (reason.empty() ? "not refused" : reason) +
             ")");
    }
  }
  checkAll(worlds, reference, ++checks);
  return 0;
}
