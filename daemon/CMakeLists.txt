# Each filter's settings table (names, units, ranges; fusion and formats' ValidRange only): a
# library of its own so the configuration file, imuctl, the Python package (python/) and the man
# page's generator (tools/imud_settings_roff.cpp) read the one table.
add_library(imud_filter_settings STATIC config/filter_settings.cpp)
target_include_directories(imud_filter_settings PUBLIC config)
target_link_libraries(imud_filter_settings PUBLIC imud::fusion imud::formats)
imud_target_defaults(imud_filter_settings)

# The daemon's internals as a library, so the tests link the same code the binary runs.
# Folders by concern, each including only those listed before it: protocol/ (the client protocol,
# transport-free), config/ (settings and their ranges), the publishers tcp/, web/, mqtt/ and
# record/, and core/ (device runners and the daemon that wires them to the publishers).
add_library(imud_daemon_core
  protocol/gpsd_protocol.cpp
  protocol/report.cpp
  protocol/protocol_session.cpp
  config/listen_address.cpp
  config/config.cpp
  config/mqtt_options.cpp
  tcp/client_session.cpp
  tcp/server.cpp
  record/recorder.cpp
  state/device_state.cpp
  web/http_files.cpp
  web/http_session.cpp
  web/http_server.cpp
  web/web_hub.cpp
  web/web_session.cpp
  mqtt/mqtt_topics.cpp
  mqtt/mqtt_outbox.cpp
  mqtt/mqtt_publisher.cpp
  core/offline_replay.cpp
  core/device_runner.cpp
  core/daemon.cpp
)
target_include_directories(imud_daemon_core PUBLIC protocol config tcp web mqtt record state core)
target_compile_definitions(imud_daemon_core PUBLIC IMUD_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(imud_daemon_core
  PUBLIC imud_filter_settings imud::drivers imud::fusion imud::formats nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus)
imud_target_defaults(imud_daemon_core)
imud_unity_build(imud_daemon_core 4)
imud_glue_code(imud_daemon_core)
# One Asio for every event loop: Boost.Asio (header-only, Debian libboost-dev), which the web
# server's Boost.Beast is built on; the TCP server's header shows it, so it is public. The page is
# served from the source tree unless [http] root/modules say otherwise.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(imud_daemon_core PUBLIC Boost::headers)
# The MQTT publisher: libmosquitto (Debian libmosquitto-dev), only inside mqtt_publisher.cpp; GLOBAL
# because the MQTT tests subscribe with it too.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET GLOBAL libmosquitto)
target_link_libraries(imud_daemon_core PRIVATE PkgConfig::libmosquitto)
set_source_files_properties(web/http_server.cpp PROPERTIES COMPILE_DEFINITIONS
  "IMUD_WEB_ROOT=\"${PROJECT_SOURCE_DIR}/web\";IMUD_NODE_MODULES=\"${PROJECT_SOURCE_DIR}/node_modules\"")

# --help's device text and --version (cmake/build_info.cmake generates the header it reads).
add_library(imud_build_info STATIC build_info/build_info.cpp)
target_include_directories(imud_build_info PUBLIC build_info PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(imud_build_info PRIVATE Eigen3::Eigen spdlog::spdlog CLI11::CLI11 tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json Boost::headers PkgConfig::libserialport PkgConfig::hidapi PkgConfig::libmosquitto)
imud_target_defaults(imud_build_info)

# imuctl's blocking line client, also what the end-to-end tests talk to imud with.
add_library(imud_tcp_client STATIC imuctl/tcp_client.cpp)
target_include_directories(imud_tcp_client PUBLIC imuctl)
imud_target_defaults(imud_tcp_client)
imud_glue_code(imud_tcp_client)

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
target_link_libraries(imuctl PRIVATE imud_build_info imud_daemon_core imud_tcp_client imud::calib imud::sim imud::formats imud::fusion CLI11::CLI11 spdlog::spdlog)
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

# imud.toml(5) with each filter's settings written from their table (filter_settings.hpp), so the
# page cannot fall behind the configuration file; built with everything, installed from BUILD/man/.
add_executable(imud_settings_roff tools/imud_settings_roff.cpp)
target_link_libraries(imud_settings_roff PRIVATE imud_filter_settings)
imud_target_defaults(imud_settings_roff)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/man/imud.toml.5
  COMMAND imud_settings_roff ${PROJECT_BINARY_DIR}/man/imud.toml.5.template ${PROJECT_BINARY_DIR}/man/imud.toml.5
  DEPENDS imud_settings_roff ${PROJECT_BINARY_DIR}/man/imud.toml.5.template
  COMMENT "Writing man/imud.toml.5 with the filters' settings")
add_custom_target(imud_man_pages ALL DEPENDS ${PROJECT_BINARY_DIR}/man/imud.toml.5)

# Client-side measurement tool (latency, rates); not installed.
add_executable(imud_probe tools/imud_probe.cpp)
imud_target_defaults(imud_probe)
imud_glue_code(imud_probe)

# Subscriber-side measurement of the MQTT output (rate, latency); not installed.
add_executable(imud_mqtt_probe tools/imud_mqtt_probe.cpp)
target_link_libraries(imud_mqtt_probe PRIVATE PkgConfig::libmosquitto)
imud_target_defaults(imud_mqtt_probe)
imud_glue_code(imud_mqtt_probe)
