add_library(imud_drivers
  src/device_uri.cpp
  src/replay_source.cpp
  src/open_source.cpp
  src/sim_source.cpp
  # Serial protocols: one folder each (framer, pure decoder, assembler, encoder).
  src/tick_unwrapper.cpp
  src/host_time_smoother.cpp
  src/protocol.cpp
  src/protocol_detector.cpp
  src/witmotion/framer.cpp
  src/witmotion/decoder.cpp
  src/witmotion/assembler.cpp
  src/witmotion/encoder.cpp
  src/mavlink/framer.cpp
  src/mavlink/decoder.cpp
  src/mavlink/assembler.cpp
  src/mavlink/encoder.cpp
  src/ximu3/framer.cpp
  src/ximu3/decoder.cpp
  src/ximu3/assembler.cpp
  src/ximu3/encoder.cpp
  # Serial transport and source.
  src/serial_port.cpp
  src/tty_port.cpp
  src/tty_baud.cpp
  src/raw_capture.cpp
  src/pseudo_terminal.cpp
  src/serial_source.cpp
  src/stream_diagnosis.cpp
  src/tlog.cpp
  # HID: descriptor parser, pure decoders, hidapi transport, recorded streams, the device loop.
  src/hid/report_descriptor.cpp
  src/hid/descriptor_text.cpp
  src/hid/hid_sensor.cpp
  src/hid/crc32.cpp
  src/hid/sony_calibration.cpp
  src/hid/sony_motion.cpp
  src/hid/sony_decoders.cpp
  src/hid/hid_sensor_decoder.cpp
  src/hid/report_decoder.cpp
  src/hid/hid_target.cpp
  src/hid/hidapi_device.cpp
  src/hid/hid_recording.cpp
  src/hid/hid_source.cpp
  src/hid/hid_replay.cpp
  src/hid/sensor_group.cpp
)
add_library(imud::drivers ALIAS imud_drivers)
target_include_directories(imud_drivers PUBLIC include)
target_link_libraries(imud_drivers PUBLIC imud::fusion imud::sim imud::formats PRIVATE spdlog::spdlog PkgConfig::libserialport PkgConfig::hidapi)
imud_target_defaults(imud_drivers)
imud_glue_code(imud_drivers)
