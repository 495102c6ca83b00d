# hgrid: the command-line front end (check now; render, info and bench later).
add_executable(hgrid
  hgrid_main.cpp
)
target_link_libraries(hgrid PRIVATE hgrid_core hgrid_warnings)
