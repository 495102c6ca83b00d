#include "accel/grid/grid_bricks.h"

#include "accel/bvh/bvh_tree.h"
#include "accel/scene_geometry.h"
#include "base/check.h"

namespace hgrid {

void GridBricks::reset() {
  m_bricks.clear();
  m_free.clear();
  m_byKey.clear();
  m_brickOf.clear();
  m_slotOf.clear();
  m_edited.clear();
}

void GridBricks::markEdited(std::uint32_t b) {
  GridBrick& brick = m_bricks[b];
  if (brick.edited) return;
  brick.edited = true;
  m_edited.push_back(b);
}

std::uint32_t GridBricks::add(GeometryId id, const glm::ivec3& key, const Aabb& box) {
  auto [at, made] = m_byKey.try_emplace(key, kNone);
  if (made) {
    if (m_free.empty()) {
      at->second = std::uint32_t(m_bricks.size());
      m_bricks.emplace_back();
    } else {
      at->second = m_free.back();
      m_free.pop_back();
    }
    m_bricks[at->second].key = key;
  }
  const std::uint32_t b = at->second;
  GridBrick& brick = m_bricks[b];
  if (m_brickOf.size() <= id) {
    m_brickOf.resize(std::size_t(id) + 1, kNone);
    m_slotOf.resize(std::size_t(id) + 1, 0);
  }
  HGRID_DCHECK(m_brickOf[id] == kNone, "object " << id << " is in brick " << m_brickOf[id] << " already");
  m_brickOf[id] = b;
  m_slotOf[id] = std::uint32_t(brick.members.size());
  brick.members.push_back(id);
  brick.dead.push_back(0);
  brick.bounds.extend(box);
  ++brick.live;
  ++brick.liveLoose;
  markEdited(b);
  return b;
}

std::uint32_t GridBricks::remove(GeometryId id) {
  const std::uint32_t b = brickOf(id);
  HGRID_DCHECK(b != kNone, "object " << id << " is in no brick");
  GridBrick& brick = m_bricks[b];
  brick.dead[m_slotOf[id]] = 1;
  ++brick.deadCount;
  --brick.live;
  if (m_slotOf[id] >= brick.built) --brick.liveLoose;
  m_brickOf[id] = kNone;
  markEdited(b);
  return b;
}

std::uint32_t GridBricks::refit(GeometryId id, const Aabb& box) {
  const std::uint32_t b = brickOf(id);
  HGRID_DCHECK(b != kNone, "object " << id << " is in no brick");
  GridBrick& brick = m_bricks[b];
  brick.bounds.extend(box);
  const std::uint32_t slot = m_slotOf[id];
  if (slot < brick.built) {
    ++brick.refits;
    // Up from the leaf while a box grows.
    for (std::uint32_t place = brick.leafOf[slot]; place != GridBrick::kNoParent;) {
      const std::uint32_t node = place / WideBvhNode::kWidth;
      if (!brick.bvh.growChild(node, int(place % WideBvhNode::kWidth), box)) break;
      place = brick.parentOf[node];
    }
  }
  markEdited(b);
  return b;
}

void GridBricks::release(std::uint32_t b) {
  GridBrick& brick = m_bricks[b];
  HGRID_DCHECK(brick.live == 0, "brick " << b << " still holds " << brick.live << " objects");
  m_byKey.erase(brick.key);
  const bool edited = brick.edited;
  brick = GridBrick{};
  brick.edited = edited;  // it may still be in the edited list
  m_free.push_back(b);
}

void GridBricks::rebuild(std::uint32_t b, const SceneGeometry& geometry) {
  GridBrick& brick = m_bricks[b];
  std::vector<GeometryId> live;
  live.reserve(brick.live);
  for (std::size_t i = 0; i < brick.members.size(); ++i)
    if (!brick.dead[i]) live.push_back(brick.members[i]);
  std::vector<Aabb> boxes;
  boxes.reserve(live.size());
  brick.bounds = Aabb{};
  for (GeometryId id : live) {
    boxes.push_back(geometry.bounds(id));
    brick.bounds.extend(boxes.back());
  }
  brick.members.clear();
  if (live.size() > std::size_t(GridBrick::kLeafSize)) {
    BvhTree tree;
    tree.build(boxes, GridBrick::kLeafSize);
    for (std::uint32_t i : tree.primitiveOrder()) brick.members.push_back(live[i]);
    brick.bvh = WideBvh(tree);
    brick.built = std::uint32_t(live.size());
  } else {
    brick.members = std::move(live);
    brick.bvh = WideBvh();
    brick.built = 0;
  }
  brick.leafOf.assign(brick.built, 0);
  brick.parentOf.assign(brick.bvh.nodes().size(), GridBrick::kNoParent);
  for (std::uint32_t n = 0; n < brick.bvh.nodes().size(); ++n) {
    const WideBvhNode& node = brick.bvh.nodes()[n];
    for (int c = 0; c < node.childCount; ++c) {
      const std::uint32_t place = n * WideBvhNode::kWidth + std::uint32_t(c);
      if (!node.isLeaf(c))
        brick.parentOf[node.child[c]] = place;
      else
        for (std::uint32_t i = node.child[c]; i < node.child[c] + node.count[c]; ++i) brick.leafOf[i] = place;
    }
  }
  brick.refits = 0;
  brick.dead.assign(brick.members.size(), 0);
  brick.deadCount = 0;
  brick.live = std::uint32_t(brick.members.size());
  brick.liveLoose = brick.live - brick.built;
  for (std::uint32_t i = 0; i < brick.members.size(); ++i) m_slotOf[brick.members[i]] = i;
}

std::vector<std::uint32_t> GridBricks::takeEdited() {
  std::vector<std::uint32_t> edited;
  edited.swap(m_edited);
  for (std::uint32_t b : edited) m_bricks[b].edited = false;
  return edited;
}

std::size_t GridBricks::memoryBytes() const {
  std::size_t bytes = m_bricks.capacity() * sizeof(GridBrick) + m_free.capacity() * sizeof(std::uint32_t) +
                      m_byKey.size() * (sizeof(glm::ivec3) + 2 * sizeof(std::uint32_t) + sizeof(void*)) +
                      m_byKey.bucket_count() * sizeof(void*) +
                      (m_brickOf.capacity() + m_slotOf.capacity() + m_edited.capacity()) * sizeof(std::uint32_t);
  for (const GridBrick& brick : m_bricks)
    bytes += brick.members.capacity() * sizeof(GeometryId) + brick.dead.capacity() + brick.bvh.memoryBytes();
  return bytes;
}

void GridBricks::verify(const SceneGeometry& geometry) const {
  std::size_t held = 0;
  for (GeometryId id = 0; id < m_brickOf.size(); ++id) {
    const std::uint32_t b = m_brickOf[id];
    if (b == kNone) continue;
    ++held;
    HGRID_CHECK(b < m_bricks.size() && m_slotOf[id] < m_bricks[b].members.size() &&
                    m_bricks[b].members[m_slotOf[id]] == id && !m_bricks[b].dead[m_slotOf[id]],
                "object " << id << "'s slot in brick " << b << " does not hold it");
  }
  std::size_t live = 0;
  for (const auto& [key, b] : m_byKey) {
    const GridBrick& brick = m_bricks[b];
    HGRID_CHECK(brick.key == key, "brick " << b << " is filed under another cell");
    HGRID_CHECK(brick.members.size() == brick.dead.size() && brick.built <= brick.members.size(),
                "brick " << b << " has " << brick.members.size() << " members, " << brick.dead.size()
                         << " tombstones and " << brick.built << " built");
    std::uint32_t alive = 0, dead = 0, aliveLoose = 0;
    for (std::uint32_t i = 0; i < brick.members.size(); ++i) {
      const GeometryId id = brick.members[i];
      if (brick.dead[i]) {
        ++dead;
        continue;
      }
      ++alive;
      aliveLoose += i >= brick.built;
      HGRID_CHECK(brickOf(id) == b && m_slotOf[id] == i, "brick " << b << " slot " << i << " holds object " << id
                                                                  << ", which is not filed there");
      HGRID_CHECK(brick.bounds.contains(geometry.bounds(id)),
                  "brick " << b << "'s bounds do not contain object " << id);
    }
    HGRID_CHECK(alive == brick.live && dead == brick.deadCount && aliveLoose == brick.liveLoose && alive > 0,
                "brick " << b << " counts " << brick.live << " live (" << brick.liveLoose << " loose) and "
                         << brick.deadCount << " dead; a recount gives " << alive << " (" << aliveLoose << ") and "
                         << dead);
    live += alive;
    const std::span<const WideBvhNode> nodes = brick.bvh.nodes();
    for (const WideBvhNode& node : nodes)
      for (int c = 0; c < node.childCount; ++c) {
        const Aabb box = node.childBounds(c);
        if (!node.isLeaf(c)) {
          const WideBvhNode& below = nodes[node.child[c]];
          for (int k = 0; k < below.childCount; ++k)
            HGRID_CHECK(box.contains(below.childBounds(k)), "brick " << b << "'s BVH node does not contain a child");
          continue;
        }
        for (std::uint32_t i = node.child[c]; i < node.child[c] + node.count[c]; ++i)
          HGRID_CHECK(i < brick.built && (brick.dead[i] || box.contains(geometry.bounds(brick.members[i]))),
                      "brick " << b << "'s BVH leaf does not contain its object in slot " << i);
      }
  }
  HGRID_CHECK(live == held, held << " objects are filed in bricks, the bricks hold " << live);
}

}  // namespace hgrid
