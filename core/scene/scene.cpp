#include "scene/scene.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/input_check.h"

namespace hgrid {

glm::mat4 Transform::matrix() const {
  return glm::translate(glm::mat4(1.0f), translation) * glm::mat4_cast(rotation) * glm::scale(glm::mat4(1.0f), scale);
}

glm::vec3 MotionPath::positionAt(float t) const {
  const float angle = 2.0f * std::numbers::pi_v<float> * frequency * t + phase;
  return base + velocity * t + amplitude * std::sin(angle);
}

SceneObjectId Scene::add(SceneObject object) {
  object.id = nextId++;
  objects.push_back(std::move(object));
  return objects.back().id;
}

const SceneObject* Scene::find(SceneObjectId id) const {
  for (const SceneObject& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

namespace {
// The shape from the object's fields, before the check of its bounds.
Shape shapeFromFields(const Scene& scene, const SceneObject& object, const std::string& label) {
  requireFinite(object.transform.translation, label + " translation");
  requireFinite(object.transform.scale, label + " scale");
  switch (object.kind) {
    case ShapeKind::Sphere:
      return makeSphere(object.transform.translation, std::fabs(object.transform.scale.x));
    case ShapeKind::Triangle: {
      const glm::mat4 m = object.transform.matrix();
      const auto world = [&](const glm::vec3& v) { return glm::vec3(m * glm::vec4(v, 1.0f)); };
      return makeTriangle(world(object.vertices[0]), world(object.vertices[1]), world(object.vertices[2]));
    }
    case ShapeKind::Mesh:
      if (object.mesh >= scene.meshes.size())
        throw InvalidGeometry(label + " uses mesh " + std::to_string(object.mesh) + " of " +
                              std::to_string(scene.meshes.size()));
      return makeMeshInstance(scene.meshes[object.mesh].blas, object.transform.matrix());
  }
  throw InvalidGeometry(label + " has an unknown kind");
}
}  // namespace


Shape shapeOf(const Scene& scene, const SceneObject& object) {
  const std::string label = "object '" + object.name + "'";
  Shape shape = shapeFromFields(scene, object, label);
  try {
    checkedBounds(shape);
  } catch (const InvalidGeometry& e) {
    throw InvalidGeometry(label + ": " + e.what());
  }
  return shape;
}

SceneGeometryView buildGeometry(const Scene& scene) {
  SceneGeometryView view;
  view.objectIndex.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    view.geometry.add(shapeOf(scene, scene.objects[i]));
    view.objectIndex.push_back(std::uint32_t(i));
  }
  return view;
}

}  // namespace hgrid
