# Calibration fits on synthetic data with known errors, and on BROAD with a known distortion.
imud_add_test_suite(imud_calib_tests
  ellipsoid_fit_test.cpp
  sphere_coverage_test.cpp
  mag_calibration_test.cpp
  accel_calibration_test.cpp
  allan_deviation_test.cpp
)
target_link_libraries(imud_calib_tests PRIVATE imud::calib imud::fusion)
imud_unity_build(imud_calib_tests 8)

imud_add_test_suite(imud_calib_broad_tests
  distorted_broad_test.cpp
  online_mag_broad_test.cpp
)
target_link_libraries(imud_calib_broad_tests PRIVATE imud::calib imud::fusion imud::formats)
