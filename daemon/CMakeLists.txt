# The daemon's internals as a library, so the tests link the same code the binary runs.
add_library(imud_daemon_core
  lib/gpsd_protocol.cpp
  lib/report.cpp
  lib/listen_address.cpp
  lib/protocol_session.cpp
  lib/client_session.cpp
  lib/server.cpp
  lib/config.cpp
  lib/layered_settings.cpp
  lib/recorder.cpp
  lib/device_runner.cpp
  lib/daemon.cpp
  lib/tcp_client.cpp
  lib/http_files.cpp
  lib/http_session.cpp
  lib/http_server.cpp
  lib/web_hub.cpp
  lib/web_session.cpp
  lib/mqtt_options.cpp
  lib/mqtt_topics.cpp
  lib/mqtt_outbox.cpp
  lib/mqtt_publisher.cpp
)
target_include_directories(imud_daemon_core PUBLIC lib)
# Standalone Asio (Debian libasio-dev) is header-only and has no CMake target.
target_compile_definitions(imud_daemon_core PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED
  IMUD_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(imud_daemon_core
  PUBLIC imud::drivers imud::fusion imud::formats nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus)
imud_target_defaults(imud_daemon_core)
imud_glue_code(imud_daemon_core)
# The live display's web server: Boost.Beast (header-only, Debian libboost-dev) on Boost.Asio, on a
# loop of its own. The page is served from the source tree unless [http] root/modules say otherwise.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(imud_daemon_core PRIVATE Boost::headers)
# The MQTT publisher: libmosquitto (Debian libmosquitto-dev), only inside mqtt_publisher.cpp; GLOBAL
# because the MQTT tests subscribe with it too.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET GLOBAL libmosquitto)
target_link_libraries(imud_daemon_core PRIVATE PkgConfig::libmosquitto)
set_source_files_properties(lib/http_server.cpp PROPERTIES COMPILE_DEFINITIONS
  "IMUD_WEB_ROOT=\"${PROJECT_SOURCE_DIR}/web\";IMUD_NODE_MODULES=\"${PROJECT_SOURCE_DIR}/node_modules\"")

# --help's device text and --version (cmake/build_info.cmake generates the header it reads).
add_library(imud_build_info STATIC build_info/build_info.cpp)
target_include_directories(imud_build_info PUBLIC build_info PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(imud_build_info PRIVATE Eigen3::Eigen spdlog::spdlog CLI11::CLI11 tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json Boost::headers PkgConfig::libserialport PkgConfig::hidapi PkgConfig::libmosquitto)
imud_target_defaults(imud_build_info)

add_executable(imuctl
  imuctl/main.cpp
  imuctl/cmd_sim.cpp
  imuctl/cmd_sim_pty.cpp
  imuctl/cmd_fuse.cpp
  imuctl/cmd_eval.cpp
  imuctl/cmd_watch.cpp
  imuctl/cmd_dump.cpp
  imuctl/cmd_hid.cpp
  imuctl/cmd_calibrate.cpp
  imuctl/sample_file.cpp
  imuctl/calibration_block.cpp
  imuctl/cmd_allan.cpp
  imuctl/allan_plot.cpp
  imuctl/stop_signal.cpp
)
target_link_libraries(imuctl PRIVATE imud_build_info imud_daemon_core imud::calib imud::sim imud::formats imud::fusion CLI11::CLI11 spdlog::spdlog)
imud_target_defaults(imuctl)
# One translation unit for all commands: each includes CLI11, which is header-only, so its code was
# compiled (and, under the sanitizers, instrumented) once per command file.
set_target_properties(imuctl PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
imud_glue_code(imuctl)

add_executable(imud
  imud/main.cpp
)
target_link_libraries(imud PRIVATE imud_build_info imud_daemon_core imud::drivers imud::sim imud::fusion CLI11::CLI11 spdlog::spdlog)
imud_target_defaults(imud)
imud_glue_code(imud)

# Client-side measurement tool (latency, rates); not installed.
add_executable(imud_probe tools/imud_probe.cpp)
imud_target_defaults(imud_probe)
imud_glue_code(imud_probe)

# Subscriber-side measurement of the MQTT output (rate, latency); not installed.
add_executable(imud_mqtt_probe tools/imud_mqtt_probe.cpp)
target_link_libraries(imud_mqtt_probe PRIVATE PkgConfig::libmosquitto)
imud_target_defaults(imud_mqtt_probe)
imud_glue_code(imud_mqtt_probe)
