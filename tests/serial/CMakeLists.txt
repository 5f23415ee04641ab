imud_add_test_suite(imud_serial_tests GLUE_CODE
  framer_table_test.cpp
  witmotion_test.cpp
  mavlink_test.cpp
  ximu3_test.cpp
  bno08x_rvc_test.cpp
  vectornav_test.cpp
  vectornav_binary_test.cpp
  xsens_test.cpp
  mip_test.cpp
  tick_unwrapper_test.cpp
  host_time_smoother_test.cpp
  protocol_detector_test.cpp
  real_captures_test.cpp
  arduplane_attitude_test.cpp
  serial_source_pty_test.cpp
  tty_baud_test.cpp
)
target_link_libraries(imud_serial_tests PRIVATE imud::drivers_internals)
imud_unity_build(imud_serial_tests 8)
# decode_all, kDeg, kG, packet, rotation_distance.
imud_unity_skip(bno08x_rvc_test.cpp real_captures_test.cpp xsens_test.cpp vectornav_binary_test.cpp witmotion_test.cpp)
