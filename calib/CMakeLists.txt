# Sensor calibration and characterisation from recorded samples: fits, no I/O (imuctl reads the files).
add_library(imud_calib
  src/ellipsoid_fit.cpp
  src/sphere_coverage.cpp
  src/norm_fit.cpp
  src/mag_calibration.cpp
  src/accel_calibration.cpp
  src/allan_deviation.cpp
)
add_library(imud::calib ALIAS imud_calib)
target_include_directories(imud_calib PUBLIC include)
target_link_libraries(imud_calib PUBLIC imud::fusion Eigen3::Eigen)
imud_target_defaults(imud_calib)
imud_unity_build(imud_calib 3)
