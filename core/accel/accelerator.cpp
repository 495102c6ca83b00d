#include "accel/accelerator.h"

#include <array>
#include <stdexcept>

#include "base/check.h"

namespace hgrid {

namespace {
constexpr std::array<std::pair<AccelKind, std::string_view>, 6> kNames{{
    {AccelKind::Brute, "brute"},
    {AccelKind::Grid, "grid"},
    {AccelKind::InteractiveGrid, "igrid"},
    {AccelKind::HierarchicalGrid, "hgrid"},
    {AccelKind::Bvh, "bvh"},
    {AccelKind::Embree, "embree"},
}};
}  // namespace

void Accelerator::intersectBatch(std::span<const Ray> rays, std::span<Hit> hits, RayCoherence) const {
  HGRID_CHECK(hits.size() == rays.size(), hits.size() << " hits for " << rays.size() << " rays");
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit hit;
    if (!intersect(rays[i], hit)) hit = Hit{};
    hits[i] = hit;
  }
}

TraversalCounters Accelerator::countCoherentBatch(std::span<const Ray> rays) const {
  TraversalCounters sum;
  for (const Ray& ray : rays) {
    TraversalCounters one;
    Hit hit;
    intersect(ray, hit, &one);
    sum += one;
  }
  return sum;
}

void Accelerator::occludedBatch(std::span<const Ray> rays, std::span<std::uint8_t> blocked, RayCoherence) const {
  HGRID_CHECK(blocked.size() == rays.size(), blocked.size() << " answers for " << rays.size() << " rays");
  for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = std::uint8_t(occluded(rays[i]));
}

std::string_view accelName(AccelKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "?";
}

std::optional<AccelKind> parseAccelKind(std::string_view name) {
  for (const auto& [k, n] : kNames)
    if (n == name) return k;
  return std::nullopt;
}

const std::vector<AccelKind>& allAccelKinds() {
  static const std::vector<AccelKind> kinds = [] {
    std::vector<AccelKind> v;
    for (const auto& entry : kNames) v.push_back(entry.first);
    return v;
  }();
  return kinds;
}

const std::vector<AccelKind>& comparedAccelKinds() {
  static const std::vector<AccelKind> kinds = [] {
    std::vector<AccelKind> v;
    for (AccelKind kind : allAccelKinds())
      if (kind != AccelKind::Brute) v.push_back(kind);
    return v;
  }();
  return kinds;
}

}  // namespace hgrid
