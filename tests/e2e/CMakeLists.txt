# End-to-end: start the real imud binary and talk to it over TCP.
imud_add_test_suite(imud_e2e_tests GLUE_CODE
  imud_process.cpp
  watcher.cpp
  protocol_e2e_test.cpp
  recording_e2e_test.cpp
  lifecycle_e2e_test.cpp
  imuctl_e2e_test.cpp
  calibrate_e2e_test.cpp
  serial_e2e_test.cpp
  golden_e2e_test.cpp
  serial_input_e2e_test.cpp
  hostile_clients_e2e_test.cpp
  network_limits_e2e_test.cpp
  web_client.cpp
  device_faults_e2e_test.cpp
  file_faults_e2e_test.cpp
  hid_replay_e2e_test.cpp
  hostile_input_e2e_test.cpp
  offline_replay_e2e_test.cpp
  state_dir_e2e_test.cpp
  online_mag_state_e2e_test.cpp
)
# The line client (real POSIX sockets) is imuctl's (imud_tcp_client); the daemon itself is the binary.
target_link_libraries(imud_e2e_tests PRIVATE imud_daemon_core imud_tcp_client imud::formats imud::sim)
add_dependencies(imud_e2e_tests imud imuctl)
imud_unity_build(imud_e2e_tests 7)
