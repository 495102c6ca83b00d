# hgrid: the command-line front end (check, info, render, bench).
# One file pair per job: argument parsing, scene loading, the rays file, and
# one per subcommand.

# The benchmarks' report (JSON/CSV writer), timing statistics and memory
# figure depend on no structure and on nothing else of the front end: they
# are a small library of their own so that tests/app can unit-test them
# without linking hgrid. The timing is built on core's (check/timing.h).
add_library(hgrid_bench STATIC
  bench/bench_report.cpp
  bench/bench_timing.cpp
  bench/process_memory.cpp
)
target_link_libraries(hgrid_bench PUBLIC hgrid_core nlohmann_json::nlohmann_json PRIVATE hgrid_warnings)
target_include_directories(hgrid_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The report records how hgrid was built and finds the plot script through these.
string(TOUPPER "${CMAKE_BUILD_TYPE}" HGRID_BUILD_TYPE_UPPER)
target_compile_definitions(hgrid_bench PRIVATE
  HGRID_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/bench/plot_bench.py"
  HGRID_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HGRID_BUILD_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${HGRID_BUILD_TYPE_UPPER}}")

# How a SCENE argument becomes a scene (builtin:NAME, a project, a mesh
# file), shared by hgrid and hgrid-studio.
add_library(hgrid_scene_loader STATIC
  cli_args.cpp
  scene_loader.cpp
)
target_include_directories(hgrid_scene_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hgrid_scene_loader PUBLIC hgrid_core PRIVATE hgrid_warnings)

# The rays file of `hgrid check --rays-file`, a library of its own so that
# tests/fuzz/fuzz_rays.cpp reads rays with the code hgrid uses.
add_library(hgrid_rays_file STATIC rays_file.cpp)
target_include_directories(hgrid_rays_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hgrid_rays_file PUBLIC hgrid_scene_loader hgrid_core PRIVATE hgrid_warnings)

# The libFuzzer build (HGRID_FUZZ) needs only the libraries above.
if(HGRID_FUZZ)
  return()
endif()

add_executable(hgrid
  hgrid_main.cpp
  check_command.cpp
  info_command.cpp
  render_command.cpp
  bench/bench_command.cpp
  bench/bench_context.cpp
  bench/bench_suites.cpp
  bench/soak_edits.cpp
)
# Every benchmark suite is one file that registers itself (bench/bench_suites.h).
file(GLOB HGRID_BENCH_SUITES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/suite_*.cpp)
target_sources(hgrid PRIVATE ${HGRID_BENCH_SUITES})
target_link_libraries(hgrid PRIVATE hgrid_core hgrid_scene_loader hgrid_rays_file hgrid_bench nlohmann_json::nlohmann_json hgrid_warnings)
target_include_directories(hgrid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The benchmarks find the data folder through this.
target_compile_definitions(hgrid PRIVATE HGRID_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# hgrid-studio: the editor window. Its document, undo commands, session host
# and main window are a library, so that the studio's tests drive the same code.
add_library(hgrid_studio STATIC
  studio/animation_controls.cpp
  studio/scene_document.cpp
  studio/document_commands.cpp
  studio/session_host.cpp
  studio/main_window.cpp
  studio/document_files.cpp
  studio/overlay_actions.cpp
  studio/status_line.cpp
  studio/studio_settings.cpp
  studio/autosaver.cpp
  studio/background_job.cpp
  studio/preferences_dialog.cpp
  studio/project_watcher.cpp
  studio/recovery_file.cpp
  studio/recovery_offer.cpp
  studio/missing_mesh_notice.cpp
  studio/comparison_runner.cpp
  studio/structure_comparison_dock.cpp
)
set_target_properties(hgrid_studio PROPERTIES AUTOMOC ON)
target_include_directories(hgrid_studio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/studio)
target_link_libraries(hgrid_studio PUBLIC hgrid_widgets hgrid_scene_loader hgrid_core Qt6::Widgets PRIVATE hgrid_warnings)
hgrid_precompile_qt(hgrid_studio)

add_executable(hgrid-studio studio/studio_main.cpp)
target_link_libraries(hgrid-studio PRIVATE hgrid_studio hgrid_warnings)
