# hgrid_core: the engine, C++20 and no Qt. Layers point one way:
# base <- math <- geometry <- accel <- scene <- render <- io, check.
# accel/ holds the structures' interface, accel/grid/, accel/bvh/,
# accel/embree/ and accel/kernels/ the families; check/ is the oracle
# harness of `hgrid check`, the benchmarks and the structure comparison.
add_library(hgrid_core STATIC
  base/check.cpp
  base/memory_policy.cpp
  math/aabb.cpp
  geometry/sphere.cpp
  geometry/triangle.cpp
  geometry/mesh_asset.cpp
  geometry/input_check.cpp
  accel/bvh/bvh_tree.cpp
  accel/bvh/wide_bvh.cpp
  accel/scene_geometry.cpp
  accel/kernels/simd_path.cpp
  accel/kernels/hot_batch.cpp
  accel/kernels/packet_boxes.cpp
  accel/kernels/packet_objects.cpp
  accel/kernels/packet_slice.cpp
  accel/kernels/tables_sse2.cpp
  accel/kernels/tables_avx2.cpp
  accel/kernels/tables_avx512.cpp
  accel/bvh/mesh_blas.cpp
  accel/bvh/mesh_blas_packet.cpp
  accel/accelerator.cpp
  accel/make_accelerator.cpp
  accel/brute_force.cpp
  accel/grid/grid_lattice.cpp
  accel/grid/grid_homing.cpp
  accel/grid/grid_cost_model.cpp
  accel/grid/cell_lists.cpp
  accel/grid/grid_bricks.cpp
  accel/grid/cell_occupancy.cpp
  accel/grid/grid_overlay.cpp
  accel/grid/wrapped_grid.cpp
  accel/grid/wrapped_grid_bricks.cpp
  accel/grid/wrapped_grid_packets.cpp
  accel/grid/wrapped_grid_lone.cpp
  accel/grid/static_grid.cpp
  accel/grid/interactive_grid.cpp
  accel/grid/hierarchical_grid.cpp
  accel/bvh/bvh.cpp
  accel/embree/embree_accel.cpp
  accel/embree/embree_instances.cpp
  accel/embree/embree_queries.cpp
  accel/embree/trace_isa.cpp
  scene/builtin_scenes.cpp
  scene/scene.cpp
  scene/mesh_placeholder.cpp
  scene/scene_shapes.cpp
  scene/scene_checks.cpp
  scene/scene_edit.cpp
  render/film.cpp
  render/tracer.cpp
  render/tile_wavefront.cpp
  render/progressive_renderer.cpp
  render/session_edit.cpp
  render/session_world.cpp
  render/background_rebuild.cpp
  render/rebuild_swap.cpp
  render/animation_clock.cpp
  render/frame_board.cpp
  render/render_session.cpp
  io/scene_import.cpp
  io/imported_scene_codec.cpp
  io/import_worker.cpp
  io/mesh_import.cpp
  io/project_reader.cpp
  io/project_writer.cpp
  io/atomic_file.cpp
  io/image_io.cpp
  io/mesh_checks.cpp
  check/hit_check.cpp
  check/ray_families.cpp
  check/random_edits.cpp
  check/ray_batch.cpp
  check/structure_comparison.cpp
  check/timing.cpp
)
# -ffp-contract=off, which the packet and batch kernels need to equal the
# scalar ones bit for bit, is set for every target in the top CMakeLists.txt.
# Clang (the libFuzzer build, HGRID_FUZZ) ignores `#pragma GCC target`: the
# two table files get their instruction set on the command line instead,
# which also compiles the library code they include for it, so such a build
# runs only on a CPU with AVX-512F (as the fuzzing machine has).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(accel/kernels/tables_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-Wno-unknown-pragmas")
  set_source_files_properties(accel/kernels/tables_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-Wno-unknown-pragmas;-Wno-unknown-warning-option")
endif()
# OpenMesh (mesh checks and normals) is used by core alone.
find_package(OpenMesh REQUIRED)
find_package(PNG REQUIRED)
target_include_directories(hgrid_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# HGRID_DCHECK (base/check.h) is on by default in Debug, sanitizer and fuzz builds.
if(NOT HGRID_SANITIZE STREQUAL "" OR HGRID_FUZZ)
  target_compile_definitions(hgrid_core PRIVATE HGRID_DCHECKS_DEFAULT_ON)
else()
  target_compile_definitions(hgrid_core PRIVATE $<$<CONFIG:Debug>:HGRID_DCHECKS_DEFAULT_ON>)
endif()
target_link_libraries(hgrid_core
  PUBLIC glm::glm TBB::tbb
  PRIVATE embree assimp::assimp nlohmann_json::nlohmann_json OpenMeshCore PNG::PNG hgrid_warnings)
