imud_add_test_suite(imud_hid_tests GLUE_CODE
  report_descriptor_test.cpp
  hid_sensor_test.cpp
  sony_test.cpp
  sony_real_calibration_test.cpp
  sensor_group_test.cpp
  hid_replay_test.cpp
  hid_target_test.cpp
  hid_source_test.cpp
  recordings_test.cpp
  nintendo_test.cpp
)
# spdlog: the Nintendo test reads the warnings the decoder logs, through the same registry.
target_link_libraries(imud_hid_tests PRIVATE imud::drivers_internals nlohmann_json::nlohmann_json spdlog::spdlog)
imud_unity_build(imud_hid_tests 8)
# drain, kDeg, kG, put_i16.
imud_unity_skip(hid_source_test.cpp nintendo_test.cpp sensor_group_test.cpp sony_real_calibration_test.cpp)

# imuctl hid describe on a recording's descriptor and on a broken one (the error names the byte).
add_test(NAME imuctl_hid_describe_recording
  COMMAND imuctl hid describe ${PROJECT_SOURCE_DIR}/tests/data/hid/sensor_hub.hidrec)
set_tests_properties(imuctl_hid_describe_recording PROPERTIES
  PASS_REGULAR_EXPRESSION "input report 1: 12 bytes.*HID Sensor decoder: usable.*1e\\+06 ns per count")
add_test(NAME imuctl_hid_describe_broken
  COMMAND imuctl hid describe ${PROJECT_SOURCE_DIR}/tests/data/hid/broken_descriptor.hex)
set_tests_properties(imuctl_hid_describe_broken PROPERTIES
  PASS_REGULAR_EXPRESSION "report descriptor byte 6: item 0x26 needs 2 data bytes")
