add_library(imud_fusion
  src/rotation.cpp
  src/euler.cpp
  src/swing_twist.cpp
  src/orthonormalize.cpp
  src/integrators.cpp
  src/axis_remap.cpp
  src/mounting.cpp
  src/output_reference.cpp
  src/sensor_calibration.cpp
  src/input_guard.cpp
  src/saturation_detector.cpp
  src/clip_bridge.cpp
  src/rest_detector.cpp
  src/filter.cpp
  src/complementary_filter.cpp
  src/bias_kalman.cpp
  src/mag_disturbance.cpp
  src/online_mag_calibration.cpp
  src/layered_filter.cpp
  src/orientation_uncertainty.cpp
  src/tracker.cpp
  src/field_lag.cpp
  src/offline_smoother.cpp
  src/metrics.cpp
)
add_library(imud::fusion ALIAS imud_fusion)
target_include_directories(imud_fusion PUBLIC include)
target_link_libraries(imud_fusion PUBLIC Eigen3::Eigen)
imud_target_defaults(imud_fusion)
imud_unity_build(imud_fusion 6)
