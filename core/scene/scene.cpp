#include "scene/scene.h"

#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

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

}  // namespace hgrid
