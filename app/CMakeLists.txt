# hgrid: the command-line front end (check now; render, info and bench later).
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
)
target_link_libraries(hgrid PRIVATE hgrid_core nlohmann_json::nlohmann_json hgrid_warnings)
