// The plain values the studio's widgets hand to the main window with their
// intent signals: an object's transform by id, and interaction ids. One
// interaction is one drag, one spin of a field or one slider stroke: the
// undo commands of one interaction merge into one step.
#pragma once

#include <QMetaType>

#include <atomic>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "scene/scene.h"

namespace hgrid::studio {

struct ObjectTransform {
  SceneObjectId id = 0;
  Transform transform;

  bool operator==(const ObjectTransform&) const = default;
};
using ObjectTransforms = std::vector<ObjectTransform>;
using ObjectIds = std::vector<SceneObjectId>;

// The objects of `ids` that are in the scene, in the scene's order: one pass
// over the scene, so a selection of every object costs O(n), not O(n^2).
inline std::vector<const SceneObject*> objectsOf(const Scene& scene, const std::vector<SceneObjectId>& ids) {
  std::vector<const SceneObject*> objects;
  if (ids.empty()) return objects;
  const std::unordered_set<SceneObjectId> wanted(ids.begin(), ids.end());
  for (const SceneObject& o : scene.objects)
    if (wanted.contains(o.id)) objects.push_back(&o);
  return objects;
}

// A fresh interaction id (never 0, which means "merges with nothing").
inline std::uint64_t newInteraction() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace hgrid::studio

Q_DECLARE_METATYPE(hgrid::studio::ObjectTransforms)
Q_DECLARE_METATYPE(hgrid::studio::ObjectIds)
