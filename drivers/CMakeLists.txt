add_library(imud_drivers
  src/device_uri.cpp
  src/replay_source.cpp
  src/open_source.cpp
  src/sim_source.cpp
  src/tick_unwrapper.cpp
  src/host_time_smoother.cpp
  src/sim_attitude.cpp
  src/ned_frd.cpp
  # Serial protocols: one folder each (framer, pure decoder, assembler, encoder, and protocol.cpp: its
  # entry in the table src/serial/serial_protocols.cpp).
  src/witmotion/framer.cpp
  src/witmotion/decoder.cpp
  src/witmotion/assembler.cpp
  src/witmotion/encoder.cpp
  src/witmotion/protocol.cpp
  src/mavlink/framer.cpp
  src/mavlink/decoder.cpp
  src/mavlink/assembler.cpp
  src/mavlink/encoder.cpp
  src/mavlink/protocol.cpp
  src/mavlink/tlog.cpp
  src/ximu3/framer.cpp
  src/ximu3/decoder.cpp
  src/ximu3/assembler.cpp
  src/ximu3/encoder.cpp
  src/ximu3/protocol.cpp
  src/bno08x_rvc/framer.cpp
  src/bno08x_rvc/decoder.cpp
  src/bno08x_rvc/assembler.cpp
  src/bno08x_rvc/encoder.cpp
  src/bno08x_rvc/protocol.cpp
  src/vectornav/framer.cpp
  src/vectornav/decoder.cpp
  src/vectornav/binary.cpp
  src/vectornav/binary_encoder.cpp
  src/vectornav/assembler.cpp
  src/vectornav/encoder.cpp
  src/vectornav/protocol.cpp
  src/xsens/framer.cpp
  src/xsens/decoder.cpp
  src/xsens/assembler.cpp
  src/xsens/encoder.cpp
  src/xsens/protocol.cpp
  src/mip/framer.cpp
  src/mip/decoder.cpp
  src/mip/assembler.cpp
  src/mip/encoder.cpp
  src/mip/protocol.cpp
  # Serial transport, the protocol table and detection, the source.
  src/serial/serial_protocols.cpp
  src/serial/option_text.cpp
  src/serial/protocol_detector.cpp
  src/serial/serial_port.cpp
  src/serial/tty_port.cpp
  src/serial/tty_baud.cpp
  src/serial/raw_capture.cpp
  src/serial/pseudo_terminal.cpp
  src/serial/serial_source.cpp
  src/serial/serial_log.cpp
  src/serial/stream_diagnosis.cpp
  # HID: descriptor parser, pure decoders, hidapi transport, recorded streams, the device loop.
  src/hid/report_descriptor.cpp
  src/hid/descriptor_text.cpp
  src/hid/hid_sensor.cpp
  src/hid/crc32.cpp
  src/hid/sony_calibration.cpp
  src/hid/sony_motion.cpp
  src/hid/sony_decoders.cpp
  src/hid/nintendo_protocol.cpp
  src/hid/nintendo_decoder.cpp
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
# include/: what users of the library need. src/: the headers that live next to their sources
# (framers, decoders, assemblers), for the library itself and for the tests, fuzzers and benchmarks
# that exercise them (imud::drivers_internals).
target_include_directories(imud_drivers PUBLIC include PRIVATE src)
add_library(imud_drivers_internals INTERFACE)
add_library(imud::drivers_internals ALIAS imud_drivers_internals)
target_include_directories(imud_drivers_internals INTERFACE src)
target_link_libraries(imud_drivers_internals INTERFACE imud_drivers)
target_link_libraries(imud_drivers PUBLIC imud::fusion imud::sim imud::formats PRIVATE spdlog::spdlog PkgConfig::libserialport PkgConfig::hidapi)
imud_target_defaults(imud_drivers)
imud_unity_build(imud_drivers 12)
# The kernel's termios2 (<asm/termbits.h>, for any baud rate) and glibc's <termios.h> define the
# same structures: tty_baud.cpp, the one file with the former, is compiled on its own.
set_source_files_properties(src/serial/tty_baud.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
imud_glue_code(imud_drivers)
