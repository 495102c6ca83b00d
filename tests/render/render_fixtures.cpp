#include "render/render_fixtures.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "geometry/mesh_asset.h"

namespace hgrid::test {

namespace {

std::uint32_t addMaterial(Scene& scene, Material m) {
  scene.materials.push_back(std::move(m));
  return std::uint32_t(scene.materials.size() - 1);
}

SceneObject sphere(glm::vec3 centre, float radius, std::uint32_t material) {
  SceneObject o;
  o.kind = ShapeKind::Sphere;
  o.transform.translation = centre;
  o.transform.scale = glm::vec3(radius);
  o.material = material;
  return o;
}

SceneObject triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, std::uint32_t material) {
  SceneObject o;
  o.kind = ShapeKind::Triangle;
  o.vertices[0] = a;
  o.vertices[1] = b;
  o.vertices[2] = c;
  o.material = material;
  return o;
}

}  // namespace

Scene mixedScene() {
  Scene scene;
  scene.name = "render-test";
  scene.background = {0.1f, 0.2f, 0.4f};
  scene.camera = {{0.5f, -6.0f, 2.5f}, {0.0f, 0.0f, 0.6f}, {0.0f, 0.0f, 1.0f}, 50.0f};
  const auto floor = addMaterial(scene, {"floor", {1.0f, 0.75f, 0.33f}, 0.1f, 0.8f, 0.0f, 1.0f, 0.0f, {}});
  const auto matte = addMaterial(scene, {"matte", {0.3f, 0.8f, 0.4f}, 0.05f, 0.7f, 0.3f, 20.0f, 0.0f, {}});
  const auto mirror = addMaterial(scene, {"mirror", {1.0f, 0.9f, 0.7f}, 0.0f, 0.3f, 0.5f, 40.0f, 0.6f, {}});
  const auto red = addMaterial(scene, {"red", {0.9f, 0.2f, 0.2f}, 0.05f, 0.8f, 0.0f, 1.0f, 0.0f, {}});

  scene.add(triangle({-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, floor));
  scene.add(triangle({-4, -4, 0}, {4, 4, 0}, {-4, 4, 0}, floor));
  scene.add(sphere({0.0f, 0.0f, 1.0f}, 1.0f, mirror));
  scene.add(sphere({-1.8f, -0.8f, 0.5f}, 0.5f, matte));
  scene.add(sphere({1.6f, -1.2f, 0.3f}, 0.3f, red));
  scene.add(triangle({-2.5f, 1.5f, 0.2f}, {-0.5f, 2.0f, 2.2f}, {-1.0f, 1.0f, 0.1f}, red));

  MeshResource mesh{"ball", "", std::make_shared<const MeshBlas>(makeUvSphereMesh({0, 0, 0}, 1.0f, 8, 12))};
  scene.meshes.push_back(mesh);
  SceneObject inst;
  inst.kind = ShapeKind::Mesh;
  inst.mesh = 0;
  inst.material = matte;
  inst.transform.translation = {1.7f, 0.6f, 0.7f};
  inst.transform.rotation = glm::angleAxis(0.6f, glm::normalize(glm::vec3(1, 2, 3)));
  inst.transform.scale = {0.6f, 0.8f, 0.7f};
  scene.add(inst);

  scene.pointLights.push_back({{4.0f, -3.0f, 5.0f}, glm::vec3(30.0f), true});
  scene.areaLights.push_back({{-1.5f, -2.0f, 4.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, -1.0f, 0.0f}, glm::vec3(4.0f)});
  return scene;
}

SceneObject sphereObject(SceneObjectId id, glm::vec3 centre, float radius, std::uint32_t material) {
  SceneObject o = sphere(centre, radius, material);
  o.id = id;
  o.name = "ball";
  return o;
}

PreparedScene::PreparedScene(Scene s, AccelKind kind)
    : scene(std::move(s)), view(buildGeometry(scene)), accel(makeAccelerator(kind)) {
  accel->build(view.geometry);
  accel->commit();
}

}  // namespace hgrid::test

namespace hgrid::test {

std::string firstDifference(const Scene& a, const Scene& b) {
  if (a.objects.size() != b.objects.size())
    return "objects: " + std::to_string(a.objects.size()) + " vs " + std::to_string(b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const SceneObject &x = a.objects[i], &y = b.objects[i];
    const std::string at = "objects[" + std::to_string(i) + "] (ids " + std::to_string(x.id) + ", " +
                           std::to_string(y.id) + ")";
    if (x.id != y.id) return at + ": id";
    if (x.name != y.name) return at + ": name '" + x.name + "' vs '" + y.name + "'";
    if (x.transform != y.transform) return at + ": transform";
    if (!(x == y)) return at + ": kind, material, vertices or mesh";
  }
  if (a.materials != b.materials) return "materials";
  if (a.camera != b.camera) return "camera";
  if (a.settings != b.settings) return "settings";
  if (a.nextId != b.nextId) return "nextId " + std::to_string(a.nextId) + " vs " + std::to_string(b.nextId);
  if (a.motions != b.motions) return "motions";
  return a == b ? "" : "name, meshes, lights or background";
}

std::vector<SceneEdit> RandomSceneEdits::next(const Scene& scene) {
  const auto& objects = scene.objects;
  if (m_withBad && m_rng() % 6 == 0) return {bad(scene, objects.empty() ? 0 : objects[below(objects.size())].id)};
  // Keep between 4 and 40 objects.
  const unsigned roll = objects.size() < 4 ? 0 : objects.size() > 40 ? 1 : unsigned(m_rng() % 12);
  if (roll == 0) {  // an add at a random position: a deleted object back, or a new sphere
    const std::size_t position = below(objects.size() + 1);
    if (!m_deleted.empty() && m_rng() % 2) {
      SceneObject back = m_deleted.back();
      m_deleted.pop_back();
      return {edit::Add{back, position}};
    }
    SceneObject o = sphereObject(scene.nextId, {uniform(-3, 3), uniform(-3, 3), uniform(0.3f, 2)}, uniform(0.1f, 0.5f),
                                 std::uint32_t(below(scene.materials.size())));
    return {edit::Add{o, m_rng() % 3 ? std::optional<std::size_t>(position) : std::nullopt}};
  }
  if (roll == 1) {  // a selection deleted as the document does: from the last position down
    std::vector<std::size_t> picked;
    for (std::size_t k = 1 + below(3); k-- > 0;) picked.push_back(below(objects.size()));
    std::sort(picked.begin(), picked.end(), std::greater<>());
    picked.erase(std::unique(picked.begin(), picked.end()), picked.end());
    std::vector<SceneEdit> deletes;
    for (std::size_t at : picked) {
      m_deleted.push_back(objects[at]);
      deletes.push_back(edit::Delete{objects[at].id});
    }
    return deletes;
  }
  const SceneObject& any = objects[below(objects.size())];
  switch (roll) {
    case 2:
    case 3: return {edit::Move{any.id, {uniform(-3, 3), uniform(-3, 3), uniform(0.3f, 2)}}};
    case 4: return {edit::Scale{any.id, glm::vec3(uniform(0.2f, 0.6f))}};
    case 5: return {edit::Rotate{any.id, glm::angleAxis(uniform(-3, 3), glm::normalize(glm::vec3(1, 2, uniform(0, 3))))}};
    case 6: return {edit::Rename{any.id, "renamed " + std::to_string(m_rng() % 100)}};
    case 7: return {edit::AssignMaterial{any.id, std::uint32_t(below(scene.materials.size()))}};
    case 8: {
      Material m = scene.materials[below(scene.materials.size())];
      m.baseColor = {uniform(0, 1), uniform(0, 1), uniform(0, 1)};
      m.phongExponent = uniform(0, 100);
      return {edit::SetMaterial{std::uint32_t(below(scene.materials.size() + 1)), m}};
    }
    case 9: {
      Camera c = scene.camera;
      c.from += glm::vec3(uniform(-0.3f, 0.3f), 0.0f, uniform(-0.3f, 0.3f));
      c.fovDegrees = uniform(30, 70);
      return {edit::SetCamera{c}};
    }
    case 10: {
      const auto& kinds = allAccelKinds();
      AccelSettings s;
      s.resolution = int(below(3)) * 8;
      s.levels = int(below(4));
      s.branching = m_rng() % 2 ? 2 : 4;
      s.rebuildThreshold = uniform(1.5f, 4.0f);
      s.embreeMode = EmbreeMode(below(3));
      return {edit::SwitchAccel{kinds[below(kinds.size())], s}};
    }
    default: return {edit::Move{any.id, {uniform(-12, 12), uniform(-3, 3), 1.0f}}};  // far: the grids' box grows
  }
}

SceneEdit RandomSceneEdits::bad(const Scene& scene, SceneObjectId any) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float huge = std::numeric_limits<float>::max();
  const SceneObjectId unknown = scene.nextId + 1000 + SceneObjectId(below(1000));
  switch (m_rng() % 16) {
    case 0: return edit::Move{any, {nan, 0.0f, 1.0f}};
    case 1: return edit::Move{any, {0.0f, -inf, 1.0f}};
    case 2: return edit::Scale{any, glm::vec3(inf)};
    case 3: return edit::Scale{any, glm::vec3(0.0f)};  // refused for spheres and meshes; a triangle collapses
    case 4: {  // sizes past the float range: a triangle's vertices, or a sphere's bounds
      const SceneObject* o = scene.find(any);
      if (o && o->kind == ShapeKind::Triangle && m_rng() % 2) return edit::Scale{any, glm::vec3(huge)};
      return edit::Add{sphereObject(unknown, {huge, 0.0f, 1.0f}, 1e38f), std::nullopt};
    }
    case 5: return edit::Rotate{any, glm::quat(nan, 0.0f, 0.0f, 0.0f)};
    case 6: return edit::Rotate{any, glm::quat(0.0f, 0.0f, 0.0f, 0.0f)};
    case 7: return edit::Move{unknown, {0.0f, 0.0f, 1.0f}};
    case 8: return edit::Delete{unknown};
    case 9: return edit::AssignMaterial{any, std::uint32_t(scene.materials.size() + below(3))};
    case 10: return edit::SetMaterial{std::uint32_t(scene.materials.size() + 1), Material{}};
    case 11: return edit::SetMaterial{0, Material{.diffuse = nan}};
    case 12: {
      Camera c = scene.camera;
      c.at = c.from;
      return edit::SetCamera{c};
    }
    case 13: return edit::SwitchAccel{AccelKind::HierarchicalGrid, AccelSettings{.branching = 3}};
    case 14: return edit::Add{sphereObject(any, {0.0f, 0.0f, 1.0f}, 0.3f), std::nullopt};  // an id in use
    default: return edit::Add{sphereObject(unknown, {0.0f, 0.0f, 1.0f}, 0.3f), scene.objects.size() + 1};
  }
}

}  // namespace hgrid::test
