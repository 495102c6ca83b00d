# Tests of the `hgrid` command line through CTest: each runs the real binary
# and checks its exit code and output the way a script would (run_cli.cmake).
# What a test writes goes into this build folder under a name of its own:
# CTest runs the tests in parallel.
set(run_cli ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set(cli_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(checked_line "^checked [0-9]+ rays on [a-z,]+: 0 mismatches$")

function(hgrid_cli_test name exit_code)
  cmake_parse_arguments(ARG "" "LAST_LINE;STDERR;STDOUT" "COMMAND;EXTRA" ${ARGN})
  set(defines -DEXPECT_EXIT=${exit_code})
  if(ARG_LAST_LINE)
    list(APPEND defines "-DEXPECT_LAST_LINE=${ARG_LAST_LINE}")
  endif()
  if(ARG_STDERR)
    list(APPEND defines "-DEXPECT_STDERR=${ARG_STDERR}")
  endif()
  if(ARG_STDOUT)
    list(APPEND defines "-DEXPECT_STDOUT=${ARG_STDOUT}")
  endif()
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} ${defines} ${ARG_EXTRA} -P ${run_cli} -- $<TARGET_FILE:hgrid> ${ARG_COMMAND})
endfunction()

# The check tests run real structures against the brute-force oracle (the
# oracle against itself would prove nothing); the rays file's hits, dumped
# from the first structure named, are compared with answers exact in floats.
set(grids_and_bvh grid,igrid,hgrid,bvh)
hgrid_cli_test(check_sphereflake 0 LAST_LINE "^checked [0-9]+ rays on ${grids_and_bvh}: 0 mismatches$"
  COMMAND check builtin:sphereflake:2 --accel ${grids_and_bvh} --rays 2000)
hgrid_cli_test(check_triangles_after_edits 0 LAST_LINE "^checked [0-9]+ rays on ${grids_and_bvh}: 0 mismatches$"
  COMMAND check builtin:triangles --accel ${grids_and_bvh} --rays 1000 --edits 300 --seed 7)
hgrid_cli_test(check_rays_file 0 LAST_LINE "^checked 10 rays on hgrid,grid: 0 mismatches$"
  COMMAND check builtin:sphereflake:1 --accel hgrid,grid --rays-file ${cli_data}/rays.txt
          --dump-hits ${CMAKE_CURRENT_BINARY_DIR}/rays_hits.txt
  EXTRA -DEXPECT_FILE=${CMAKE_CURRENT_BINARY_DIR}/rays_hits.txt
        -DEXPECT_FILE_CONTENT=${cli_data}/rays_expected_hits.txt)
hgrid_cli_test(check_bad_rays_file 2 STDERR "bad_rays.txt:4: direction is zero"
  COMMAND check builtin:sphereflake:1 --accel brute --rays-file ${cli_data}/bad_rays.txt)
hgrid_cli_test(check_unknown_option 2 STDERR "unknown option '--frobnicate'"
  COMMAND check builtin:sphereflake:1 --frobnicate)
hgrid_cli_test(check_bad_number 2 STDERR "--rays: 'many' is not a non-negative integer"
  COMMAND check builtin:sphereflake:1 --rays many)
hgrid_cli_test(check_unknown_structure 2 STDERR "unknown structure 'octree'"
  COMMAND check builtin:sphereflake:1 --accel brute,octree)
hgrid_cli_test(check_missing_mesh 2 STDERR "no-such-mesh.obj: no such file"
  COMMAND check ${CMAKE_CURRENT_BINARY_DIR}/no-such-mesh.obj)
hgrid_cli_test(info_sphereflake_json 0 COMMAND info builtin:sphereflake:2 --json
  EXTRA -DEXPECT_JSON_COUNTS=spheres=91,triangles=2,objects=93)
hgrid_cli_test(render_png 0 LAST_LINE "^wrote .*sphereflake1.png$"
  COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/sphereflake1.png --size 32x32 --spp 1)
hgrid_cli_test(render_pfm 0 LAST_LINE "^wrote .*cornell.pfm$"
  COMMAND render builtin:cornell -o ${CMAKE_CURRENT_BINARY_DIR}/cornell.pfm --size 16x16 --spp 1 --mode normals)
hgrid_cli_test(render_bad_mode 2 STDERR "--mode: must be shaded, cost or normals, got 'sketch'"
  COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/render_bad_mode.png --mode sketch)
hgrid_cli_test(render_bad_size 2 STDERR "--size width: 0 is outside"
  COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/render_bad_size.png --size 0x10)
# Zero, negative, absurd and overflowing sizes and sample counts (the
# bad-input matrix): refused with the option and the range, at
# the limits the render session keeps (kMaxRenderSide, kMaxSamplesPerPixel).
foreach(bad IN ITEMS "10x0|--size height: 0 is outside" "-5x5|--size width: '-5' is not a non-negative integer"
                     "16385x16|--size width: 16385 is outside \\[1, 16384\\]"
                     "16x99999999999999999999|--size height: 99999999999999999999 is outside"
                     "16|--size: expected WxH")
  string(REPLACE "|" ";" bad "${bad}")
  list(GET bad 0 value)
  list(GET bad 1 message)
  string(MAKE_C_IDENTIFIER "render_size_${value}" name)
  hgrid_cli_test(${name} 2 STDERR "${message}"
    COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/${name}.png --size ${value})
endforeach()
foreach(bad IN ITEMS "0|--spp: 0 is outside \\[1, 1048576\\]" "1048577|--spp: 1048577 is outside"
                     "99999999999999999999|--spp: 99999999999999999999 is outside"
                     "-1|--spp: '-1' is not a non-negative integer")
  string(REPLACE "|" ";" bad "${bad}")
  list(GET bad 0 value)
  list(GET bad 1 message)
  string(MAKE_C_IDENTIFIER "render_spp_${value}" name)
  hgrid_cli_test(${name} 2 STDERR "${message}"
    COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/${name}.png --spp ${value})
endforeach()
hgrid_cli_test(render_resolution 0 LAST_LINE "^wrote .*sphereflake1-r64.png$"
  COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/sphereflake1-r64.png --size 16x16 --spp 1 --resolution 64)
hgrid_cli_test(render_bad_resolution 2 STDERR "--resolution: 0 is outside"
  COMMAND render builtin:sphereflake:1 -o ${CMAKE_CURRENT_BINARY_DIR}/render_bad_resolution.png --resolution 0)
# A bad or unavailable kernel path (accel/kernels/simd_path.h) is refused before any work.
hgrid_cli_test(bad_simd_path 2 STDERR "HGRID_SIMD: unknown value 'avx3' \\(expected scalar\\|sse2\\|avx2\\|avx512\\)"
  COMMAND info builtin:cornell)
set_tests_properties(cli.bad_simd_path PROPERTIES ENVIRONMENT HGRID_SIMD=avx3)
hgrid_cli_test(scalar_simd_path 0 LAST_LINE "^wrote .*cornell-scalar.png$"
  COMMAND render builtin:cornell -o ${CMAKE_CURRENT_BINARY_DIR}/cornell-scalar.png --size 16x16 --spp 1)
set_tests_properties(cli.scalar_simd_path PROPERTIES ENVIRONMENT HGRID_SIMD=scalar)
hgrid_cli_test(render_unwritable 2 STDERR "cannot write /nonexistent-dir/x.png"
  COMMAND render builtin:sphereflake:1 -o /nonexistent-dir/x.png)
hgrid_cli_test(render_unknown_scene 2 STDERR "builtin scene 'nosuch': unknown scene"
  COMMAND render builtin:nosuch -o ${CMAKE_CURRENT_BINARY_DIR}/render_unknown_scene.png)
hgrid_cli_test(unknown_command 2 STDERR "unknown command 'frobnicate'" COMMAND frobnicate)
hgrid_cli_test(help 0 COMMAND --help)

# `hgrid bench`: its argument errors and usage; running a suite takes too
# long for CI, but for the soak's quick run (below). The suites in the order the usage and the error list them
# (their SuiteInfo::order): a suite added or dropped shows here.
set(bench_suites fig3 fig4-update fig4-expand update-vs-rebuild branching scaling edit-frame embree convergence session soak)
string(REPLACE ";" ", " bench_known "${bench_suites}")
string(REPLACE ";" " [^\n]*\n  " bench_usage "${bench_suites}")
hgrid_cli_test(bench_no_suite 2 STDERR "hgrid bench: expected one SUITE \\(or all\\), got 0 arguments"
  COMMAND bench)
hgrid_cli_test(bench_unknown_suite 2 STDERR "unknown suite 'frobnicate' \\(known: ${bench_known}, all\\)"
  COMMAND bench frobnicate --quick)
hgrid_cli_test(bench_edits_other_suite 2 STDERR "--edits: only the soak suite takes it, not 'fig3'"
  COMMAND bench fig3 --edits 5000)
hgrid_cli_test(bench_help 0 STDOUT "^usage: hgrid bench SUITE\\|all .*\nsuites:\n  ${bench_usage} [^\n]*\n  all "
  COMMAND bench --help)

# The soak's quick run: 100,000 edits from two threads into a
# render session; it exits 1 when an edit is unaccounted or the converged
# frame differs from a render from scratch. The address build runs it too.
hgrid_cli_test(bench_soak_quick 0
  LAST_LINE "^bench soak \\([0-9.]+ s\\): edits_per_second=[^ ]+ edits_unaccounted=0 .* frame_pixels_differing=0 "
  COMMAND bench soak --quick --out ${CMAKE_CURRENT_BINARY_DIR}/soak-quick)

# Unit tests of the benchmarks' report and timing (app/bench, the hgrid_bench
# library): pure code, no suite is run.
add_executable(hgrid_bench_tests
  test_bench_report.cpp
  test_bench_timing.cpp
  test_process_memory.cpp
)
target_link_libraries(hgrid_bench_tests PRIVATE hgrid_test_main hgrid_catch_runner hgrid_bench hgrid_core Catch2::Catch2 hgrid_warnings)
hgrid_precompile_catch(hgrid_bench_tests)
catch_discover_tests(hgrid_bench_tests TEST_PREFIX "bench.")

# Real meshes, when the data folder is there (HGRID_DATA_DIR at configure
# time, else the default beside the checkout, as for the Catch2 tests).
if(DEFINED ENV{HGRID_DATA_DIR})
  set(data_dir "$ENV{HGRID_DATA_DIR}")
else()
  set(data_dir "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
if(EXISTS "${data_dir}/suzanne.obj")
  hgrid_cli_test(check_mesh_triangles 0 LAST_LINE "${checked_line}"
    COMMAND check ${data_dir}/suzanne.obj --accel hgrid,bvh --rays 2000)
  hgrid_cli_test(check_mesh_instance 0 LAST_LINE "${checked_line}"
    COMMAND check ${data_dir}/stanford-bunny.obj --as-instance --accel hgrid,bvh --rays 2000 --edits 50)
else()
  message(STATUS "hgrid CLI tests: ${data_dir} not found, the mesh tests are skipped")
endif()

# Projects: the README's example, through the same loader as every SCENE.
hgrid_cli_test(check_project 0 LAST_LINE "^checked [0-9]+ rays on brute,hgrid: 0 mismatches$"
  COMMAND check ${PROJECT_SOURCE_DIR}/resources/examples/two-spheres.hgrid --accel brute,hgrid --rays 1000)
hgrid_cli_test(check_bad_project 2 STDERR "bad_project.hgrid: /objects/0/kind: unknown kind 'cube'"
  COMMAND check ${cli_data}/bad_project.hgrid --accel brute)
# A project whose mesh file is missing: the studio opens it with a
# placeholder, the commands keep refusing it with the error naming the file.
set(missing_mesh_error "missing_mesh_project.hgrid: /meshes/0/path: no such mesh file: [^\n]*/no-such-mesh-file.obj")
hgrid_cli_test(info_missing_mesh_project 2 STDERR "${missing_mesh_error}"
  COMMAND info ${cli_data}/missing_mesh_project.hgrid)
hgrid_cli_test(render_missing_mesh_project 2 STDERR "${missing_mesh_error}"
  COMMAND render ${cli_data}/missing_mesh_project.hgrid -o ${CMAKE_CURRENT_BINARY_DIR}/missing.png --size 16x16 --spp 1)
hgrid_cli_test(check_missing_mesh_project 2 STDERR "${missing_mesh_error}"
  COMMAND check ${cli_data}/missing_mesh_project.hgrid --accel brute --rays 10)
hgrid_cli_test(check_cornell 0 LAST_LINE "${checked_line}"
  COMMAND check builtin:cornell --accel brute,hgrid --rays 1000)

# The rays file's bad input (the bad-input matrix): its reader
# compiled in, as the hgrid executable has it.
add_executable(hgrid_rays_file_tests
  test_rays_file_input.cpp
  ${PROJECT_SOURCE_DIR}/app/rays_file.cpp
)
target_link_libraries(hgrid_rays_file_tests PRIVATE hgrid_test_main hgrid_catch_runner hgrid_scene_loader hgrid_core Catch2::Catch2 hgrid_warnings)
target_include_directories(hgrid_rays_file_tests PRIVATE ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/tests)
catch_discover_tests(hgrid_rays_file_tests TEST_PREFIX "rays.")
