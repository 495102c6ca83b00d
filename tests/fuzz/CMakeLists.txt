# The fuzz targets, one per input the program reads (tests/fuzz/README.md):
# each is a file defining LLVMFuzzerTestOneInput. With HGRID_FUZZ (clang) they
# are libFuzzer binaries (tests/fuzz/run.sh runs a campaign); in every other
# build they link replay_main.cpp. Either way CTest replays the committed seed
# corpus corpus/TARGET/ (fuzz.TARGET.replay), in the Release and address
# builds alike; the inputs of library crashes we cannot fix are kept apart in
# known-library-crashes/ and are not replayed.
if(HGRID_FUZZ)
  set(hgrid_fuzz_main "")
else()
  add_library(hgrid_fuzz_replay OBJECT replay_main.cpp)
  target_link_libraries(hgrid_fuzz_replay PRIVATE hgrid_warnings)
  set(hgrid_fuzz_main hgrid_fuzz_replay)
endif()

function(hgrid_fuzz_target name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  if(HGRID_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # libFuzzer runs each input of the folder once and exits.
    set(replay_args -runs=0)
  else()
    target_link_libraries(${name} PRIVATE ${hgrid_fuzz_main})
    set(replay_args "")
  endif()
  target_link_libraries(${name} PRIVATE hgrid_core hgrid_warnings)
  add_test(NAME fuzz.${name}.replay COMMAND ${name} ${replay_args} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endfunction()

hgrid_fuzz_target(fuzz_project)
hgrid_fuzz_target(fuzz_rays)
target_link_libraries(fuzz_rays PRIVATE hgrid_rays_file)
hgrid_fuzz_target(fuzz_mesh)
hgrid_fuzz_target(fuzz_edits)
