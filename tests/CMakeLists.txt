find_package(Catch2 REQUIRED)
include(Catch)

# The tests' own code is compiled at -O1 in a Release build (the engine they
# call, core and app, keeps -O3): their time is spent in the engine, and at
# -O3 their files took 45 % of the build's compile time. CI builds three
# times and has 30 minutes.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O1)
endif()

# Catch2's implementation, compiled once for every test binary (it is the
# costliest file of the suite to build: a minute in the address build, where
# each main used to compile it). It stays instrumented in sanitizer builds:
# the inline code of the standard library it holds (shared_ptr's release,
# say) is one definition for the whole binary, and the linker may pick this
# file's copy for every caller; uninstrumented, ThreadSanitizer then missed
# shared_ptr's synchronisation and reported a race that was not there.
add_library(hgrid_catch_runner OBJECT catch_runner.cpp)
target_link_libraries(hgrid_catch_runner PRIVATE Catch2::Catch2)

# The engine tests' main, with HGRID_DCHECK on.
add_library(hgrid_test_main OBJECT test_main.cpp)
target_link_libraries(hgrid_test_main PRIVATE hgrid_core hgrid_warnings)

# Catch2's header is most of the compile time of a small test file: each test
# binary precompiles it once (HGRID_PCH, CMakeLists.txt).
function(hgrid_precompile_catch target)
  if(HGRID_PCH)
    target_precompile_headers(${target} PRIVATE <catch2/catch.hpp>)
  endif()
endfunction()

# Tests of core link only core. One executable mirrors core/.
add_executable(hgrid_core_tests
  math/test_aabb.cpp
  geometry/test_sphere.cpp
  geometry/test_sphere_batch.cpp
  geometry/test_sphere_packet.cpp
  geometry/test_triangle.cpp
  geometry/test_triangle_packet.cpp
  geometry/test_triangle_ray_packet.cpp
  geometry/test_mesh_asset.cpp
  accel/scene_fixtures.cpp
  accel/test_differential.cpp
  accel/test_dynamic.cpp
  accel/test_cell_lists.cpp
  accel/test_cell_occupancy.cpp
  accel/test_invariants.cpp
  accel/test_hard_cases.cpp
  accel/test_grid_lattice.cpp
  accel/test_static_grid.cpp
  accel/test_interactive_grid.cpp
  accel/test_grid_bricks.cpp
  accel/test_hierarchical_grid.cpp
  accel/test_traversal_counters.cpp
  accel/test_grid_cost_model.cpp
  accel/test_grid_overlay.cpp
  accel/test_level_stats.cpp
  accel/test_grid_numerics.cpp
  accel/test_bvh.cpp
  accel/test_wide_bvh.cpp
  accel/test_bvh_packets.cpp
  accel/test_lone_object.cpp
  accel/test_embree.cpp
  accel/test_batch_queries.cpp
  accel/test_grid_packets.cpp
  accel/test_real_meshes.cpp
  accel/test_scene_geometry.cpp
  accel/test_float_environment.cpp
  accel/test_simd_paths.cpp
  accel/test_packet_slice.cpp
  scene/test_builtin_scenes.cpp
  scene/test_scene_edit.cpp
  io/test_mesh_import.cpp
  io/test_project_file.cpp
  io/test_scene_import.cpp
  io/test_import_worker.cpp
  io/test_mesh_checks.cpp
  io/test_bad_numbers.cpp
  io/test_save_failures.cpp
  io/test_unreadable_inputs.cpp
  io/test_huge_project.cpp
  render/render_fixtures.cpp
  render/test_tracer.cpp
  render/test_tile_wavefront.cpp
  render/test_progressive.cpp
  render/test_image_io.cpp
  render/test_structure_comparison.cpp
)
target_link_libraries(hgrid_core_tests PRIVATE hgrid_test_main hgrid_catch_runner hgrid_core Catch2::Catch2 hgrid_warnings)
hgrid_precompile_catch(hgrid_core_tests)
target_include_directories(hgrid_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The real meshes live beside the checkout; tests skip visibly without them.
target_compile_definitions(hgrid_core_tests PRIVATE
  HGRID_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  HGRID_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources"
  HGRID_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# A test case without its data folder prints the skip warning of
# tests/test_data.h; CTest then reports it as skipped, not passed.
# -w NoTests: a name CTest mangled (a ";" in it) matches nothing and fails, never passes.
catch_discover_tests(hgrid_core_tests EXTRA_ARGS -w NoTests PROPERTIES SKIP_REGULAR_EXPRESSION "HGRID_DATA_DIR not found")

# The render session (worker thread and edit queue) in an executable of its
# own, so the ThreadSanitizer build of .ci/bootstrap builds just core and this.
add_executable(hgrid_session_tests
  render/render_fixtures.cpp
  render/test_frame_board.cpp
  render/test_session_world.cpp
  render/test_render_session.cpp
  render/test_session_bad_input.cpp
  render/test_session_out_of_memory.cpp
)
target_link_libraries(hgrid_session_tests PRIVATE hgrid_test_main hgrid_catch_runner hgrid_core Catch2::Catch2 hgrid_warnings)
hgrid_precompile_catch(hgrid_session_tests)
target_include_directories(hgrid_session_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The address-space limit cannot work under AddressSanitizer: that case skips, visibly.
catch_discover_tests(hgrid_session_tests EXTRA_ARGS -w NoTests
  PROPERTIES SKIP_REGULAR_EXPRESSION "RLIMIT_AS cannot work under AddressSanitizer")

# The hgrid command line, run as a script would run it.
add_subdirectory(app)

# The fuzz targets, replaying their seed corpus (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# The studio: document, undo commands and the window driven by QTest on the
# offscreen platform, with the real render session.
add_executable(hgrid_studio_tests
  studio/studio_test_main.cpp
  studio/studio_test_support.cpp
  studio/test_scene_document.cpp
  studio/test_main_window.cpp
  studio/test_screenshot.cpp
  studio/test_recovery.cpp
  studio/test_save_errors.cpp
  studio/test_background_work.cpp
  studio/test_watch_and_preferences.cpp
  studio/test_missing_meshes.cpp
  studio/test_structure_comparison_dock.cpp
  studio/test_stats_dock.cpp
  studio/test_stats_history.cpp
  studio/test_viewport_controls.cpp
  studio/test_viewport_tools.cpp
)
set_target_properties(hgrid_studio_tests PROPERTIES AUTOMOC ON)
target_link_libraries(hgrid_studio_tests PRIVATE hgrid_studio Qt6::Test Catch2::Catch2 hgrid_catch_runner hgrid_warnings)
hgrid_precompile_catch(hgrid_studio_tests)
hgrid_precompile_qt(hgrid_studio_tests)
target_include_directories(hgrid_studio_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hgrid_studio_tests PRIVATE HGRID_STUDIO_EXECUTABLE="$<TARGET_FILE:hgrid-studio>"
  HGRID_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  HGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # test_viewport_controls.cpp reads README.md there
add_dependencies(hgrid_studio_tests hgrid-studio)
catch_discover_tests(hgrid_studio_tests EXTRA_ARGS -w NoTests PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
  SKIP_REGULAR_EXPRESSION "HGRID_DATA_DIR not found")
