add_library(imud_drivers
  src/device_uri.cpp
  src/replay_source.cpp
  src/open_source.cpp
  src/sim_source.cpp
)
add_library(imud::drivers ALIAS imud_drivers)
target_include_directories(imud_drivers PUBLIC include)
target_link_libraries(imud_drivers PUBLIC imud::fusion imud::sim imud::formats PRIVATE spdlog::spdlog)
imud_target_defaults(imud_drivers)
