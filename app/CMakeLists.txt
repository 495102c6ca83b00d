# hgrid: the command-line front end (check, info, render, bench).
# One file pair per job: argument parsing, scene loading, the rays file, and
# one per subcommand.
add_executable(hgrid
  hgrid_main.cpp
  cli_args.cpp
  scene_loader.cpp
  rays_file.cpp
  check_command.cpp
  info_command.cpp
  render_command.cpp
  bench/bench_command.cpp
  bench/bench_context.cpp
  bench/bench_report.cpp
  bench/bench_timing.cpp
  bench/bench_suites.cpp
  bench/ray_batches.cpp
)
# Every benchmark suite is one file that registers itself (bench/bench_suites.h).
file(GLOB HGRID_BENCH_SUITES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/suite_*.cpp)
target_sources(hgrid PRIVATE ${HGRID_BENCH_SUITES})
target_link_libraries(hgrid PRIVATE hgrid_core nlohmann_json::nlohmann_json hgrid_warnings)
target_include_directories(hgrid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The benchmarks find the data folder and the plot script, and record how
# they were built, through these.
string(TOUPPER "${CMAKE_BUILD_TYPE}" HGRID_BUILD_TYPE_UPPER)
target_compile_definitions(hgrid PRIVATE
  HGRID_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  HGRID_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/bench/plot_bench.py"
  HGRID_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HGRID_BUILD_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${HGRID_BUILD_TYPE_UPPER}}")
