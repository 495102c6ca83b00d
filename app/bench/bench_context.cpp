#include "bench/bench_context.h"

#include <algorithm>
#include <cstdlib>

#include "accel/embree/embree_accel.h"
#include "check/ray_batch.h"
#include "scene_loader.h"

namespace hgrid::bench {

std::optional<std::filesystem::path> findDataDir() {
  const char* env = std::getenv("HGRID_DATA_DIR");
  const std::filesystem::path dir = env ? std::filesystem::path(env) : std::filesystem::path(HGRID_DEFAULT_DATA_DIR);
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return std::nullopt;
  return dir;
}

std::optional<std::filesystem::path> BenchContext::dataFile(std::string_view name) const {
  if (!dataDir) {
    log << "  skipped " << name << ": HGRID_DATA_DIR not found\n";
    return std::nullopt;
  }
  const std::filesystem::path file = *dataDir / std::string(name);
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    log << "  skipped " << name << ": not in " << dataDir->string() << "\n";
    return std::nullopt;
  }
  return file;
}

LoadedScene loadBenchScene(std::string_view spec, bool asInstances) {
  LoadedScene loaded;
  loaded.scene = cli::loadSceneSpec(spec, {.meshAsInstance = asInstances});
  loaded.name = loaded.scene.name;
  loaded.view = std::make_unique<SceneGeometryView>(buildGeometry(loaded.scene));
  return loaded;
}

std::unique_ptr<Accelerator> buildAccel(AccelKind kind, const SceneGeometry& geometry, const AccelSettings& settings) {
  std::unique_ptr<Accelerator> accel = makeAccelerator(kind, settings);
  accel->build(geometry);
  accel->commit();
  return accel;
}

std::vector<AccelVariant> withEmbreeModes(std::initializer_list<AccelKind> kinds) {
  std::vector<AccelVariant> variants;
  for (AccelKind kind : kinds) variants.push_back({std::string(accelName(kind)), kind, {}});
  for (EmbreeMode mode : allEmbreeModes())
    variants.push_back({"embree-" + std::string(embreeModeName(mode)), AccelKind::Embree, {.embreeMode = mode}});
  return variants;
}

AccelVariant pureHgridVariant() { return {"hgrid-pure", AccelKind::HierarchicalGrid, paperSettings()}; }

std::string headlineName(std::string label) {
  std::replace(label.begin(), label.end(), '-', '_');
  return label;
}

GeometryId largestObject(const SceneGeometry& geometry) {
  const std::vector<GeometryId> ids = geometry.liveIds();
  return *std::max_element(ids.begin(), ids.end(), [&](GeometryId a, GeometryId b) {
    return geometry.bounds(a).diagonal() < geometry.bounds(b).diagonal();
  });
}

RenderOptions frameOptions(int width, int height, int spp) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.spp = spp;
  options.previews = false;
  return options;
}

void renderFrame(const LoadedScene& scene, const Accelerator& accel, const RenderOptions& options) {
  (void)render(scene.scene, *scene.view, accel, options);
}

void addTraversalCounts(Json& row, const Accelerator& accel, std::span<const Ray> rays) {
  const TraversalCounters c = countClosest(accel, rays);
  if (c.cellsVisited == 0 && c.objectsTested == 0) return;
  const double n = double(rays.size());
  row["cells_per_ray"] = perItem(double(c.cellsVisited), n);
  row["leaf_steps_per_ray"] = perItem(double(c.leafSteps), n);
  row["objects_tested_per_ray"] = perItem(double(c.objectsTested), n);
  row["duplicates_skipped_per_ray"] = perItem(double(c.duplicatesSkipped), n);
  row["retests_per_ray"] = perItem(double(c.retests), n);
  // The same rays as one coherent batch, where the structure walks packets.
  const TraversalCounters p = accel.countCoherentBatch(rays);
  if (p.packets == 0) return;
  const double packets = double(p.packets);
  row["packet_slices_per_packet"] = perItem(double(p.slices), packets);
  row["packet_cells_per_packet"] = perItem(double(p.packetCells), packets);
  row["packet_objects_per_packet"] = perItem(double(p.packetTests), packets);
  row["packet_tests_per_ray"] = perItem(double(p.rayTests), n);
  row["packet_lane_fill"] = perItem(double(p.rayTests), double(p.laneSlots));
}

}  // namespace hgrid::bench
