add_executable(imuctl
  imuctl/main.cpp
  imuctl/cmd_sim.cpp
  imuctl/cmd_fuse.cpp
  imuctl/cmd_eval.cpp
)
target_link_libraries(imuctl PRIVATE imud::sim imud::formats imud::fusion CLI11::CLI11 spdlog::spdlog)
imud_target_defaults(imuctl)

add_executable(imud
  imud/main.cpp
)
target_link_libraries(imud PRIVATE imud::drivers imud::sim imud::fusion CLI11::CLI11 spdlog::spdlog)
imud_target_defaults(imud)
