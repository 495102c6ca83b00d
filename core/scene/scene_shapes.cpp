#include "scene/scene_shapes.h"

#include <cmath>
#include <string>

#include "geometry/input_check.h"

namespace hgrid {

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

void addTriangleObjects(Scene& scene, const MeshAsset& mesh) {
  scene.objects.reserve(scene.objects.size() + mesh.triangleCount());
  for (std::size_t i = 0; i < mesh.triangleCount(); ++i) {
    const Triangle t = mesh.triangle(i);
    SceneObject o;
    o.kind = ShapeKind::Triangle;
    o.vertices[0] = t.v0;
    o.vertices[1] = t.v1;
    o.vertices[2] = t.v2;
    scene.add(std::move(o));
  }
}

}  // namespace hgrid
