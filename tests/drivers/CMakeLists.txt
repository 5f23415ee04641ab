imud_add_test_suite(imud_drivers_tests GLUE_CODE
  device_uri_test.cpp
  replay_source_test.cpp
  open_source_test.cpp
  raw_capture_test.cpp
)
target_link_libraries(imud_drivers_tests PRIVATE imud::drivers imud::formats)
imud_unity_build(imud_drivers_tests 8)
