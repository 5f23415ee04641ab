add_library(imud_sim
  src/rigid_body.cpp
  src/integrators.cpp
  src/imu_model.cpp
  src/scenario.cpp
  src/builtin_scenarios.cpp
  src/simulation.cpp
)
add_library(imud::sim ALIAS imud_sim)
target_include_directories(imud_sim PUBLIC include)
target_link_libraries(imud_sim PUBLIC imud::fusion imud::formats PRIVATE tomlplusplus::tomlplusplus)
imud_target_defaults(imud_sim)
imud_unity_build(imud_sim 6)
