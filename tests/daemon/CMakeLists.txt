imud_add_test_suite(imud_daemon_tests GLUE_CODE
  gpsd_protocol_test.cpp
  report_test.cpp
  config_test.cpp
  config_calibration_test.cpp
  config_mounting_test.cpp
  device_state_test.cpp
  server_test.cpp
  session_timeline_test.cpp
  log_budget_test.cpp
  backoff_test.cpp
  protocol_session_test.cpp
  filter_settings_test.cpp
  recorder_test.cpp
  device_runner_test.cpp
)
target_link_libraries(imud_daemon_tests PRIVATE imud_daemon_core)
imud_unity_build(imud_daemon_tests 8)
