# The MQTT publisher: its pure parts, and the real imud binary against a real broker (Debian's
# mosquitto, started by each test on a loopback port of its own) and a real subscriber (libmosquitto).
imud_add_test_suite(imud_mqtt_tests GLUE_CODE
  ../e2e/imud_process.cpp
  mosquitto_broker.cpp
  mqtt_names_test.cpp
  mqtt_config_test.cpp
  mqtt_outbox_test.cpp
  mqtt_e2e_test.cpp
  mqtt_tls_test.cpp
)
target_include_directories(imud_mqtt_tests PRIVATE ../e2e)
target_link_libraries(imud_mqtt_tests PRIVATE imud_daemon_core imud_tcp_client PkgConfig::libmosquitto)
add_dependencies(imud_mqtt_tests imud)
imud_unity_build(imud_mqtt_tests 8)
# error_of (of a URI here, of a configuration in mqtt_config_test).
imud_unity_skip(mqtt_names_test.cpp)
