#include "render/render_fixtures.h"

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
