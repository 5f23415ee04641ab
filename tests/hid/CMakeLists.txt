imud_add_test_suite(imud_hid_tests
  report_descriptor_test.cpp
  hid_sensor_test.cpp
  sony_test.cpp
  hid_target_test.cpp
  hid_source_test.cpp
  recordings_test.cpp
)
target_link_libraries(imud_hid_tests PRIVATE imud::drivers)
