imud_add_test_suite(imud_fusion_tests
  rotation_test.cpp
  euler_test.cpp
  swing_twist_test.cpp
  orthonormalize_test.cpp
  integrators_test.cpp
  axis_remap_test.cpp
  mounting_test.cpp
  output_reference_test.cpp
  accel_world_test.cpp
  orientation_uncertainty_test.cpp
  rest_detector_test.cpp
  metrics_test.cpp
  tracker_input_test.cpp
  filters_test.cpp
  layered_filter_test.cpp
  layered_state_test.cpp
  magnetometer_rate_test.cpp
  saturation_held_test.cpp
  online_mag_calibration_test.cpp
)
target_link_libraries(imud_fusion_tests PRIVATE imud::fusion)
imud_unity_build(imud_fusion_tests 8)
# pi (twice), kPi (also a local of butterworth_lowpass.hpp's, which clang's -Wshadow sees shadow
# integrators_test's), about, kDeg (in degrees per radian here, radians per degree in metrics_test),
# kStep.
imud_unity_skip(euler_test.cpp swing_twist_test.cpp mounting_test.cpp layered_filter_test.cpp orientation_uncertainty_test.cpp
  saturation_held_test.cpp integrators_test.cpp)

# Filter tests driven by the simulator (rigid body + simulated IMU).
imud_add_test_suite(imud_fusion_sim_tests
  filters_sim_test.cpp
  layered_sim_test.cpp
  low_rate_stream_test.cpp
  offline_smoother_test.cpp
  imperfect_sim_test.cpp
  online_mag_sim_test.cpp
  orientation_uncertainty_sim_test.cpp
)
target_link_libraries(imud_fusion_sim_tests PRIVATE imud::fusion imud::sim)
