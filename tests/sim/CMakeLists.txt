imud_add_test_suite(imud_sim_tests
  quiz_test.cpp
  rigid_body_test.cpp
  imu_model_test.cpp
  scenario_test.cpp
  builtin_scenarios_test.cpp
  sim_source_test.cpp
  imuctl_sim_test.cpp
)
target_link_libraries(imud_sim_tests PRIVATE imud::sim imud::formats imud::drivers GTest::gmock)
# The end-to-end test runs the real imuctl binary.
add_dependencies(imud_sim_tests imuctl)
imud_unity_build(imud_sim_tests 8)
