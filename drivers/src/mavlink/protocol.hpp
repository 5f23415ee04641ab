#pragma once
// MAVLink's entry in the serial protocol table, and its URI options.

#include "imud/drivers/serial/serial_protocol.hpp"
#include "mavlink/assembler.hpp"
#include "mavlink/decoder.hpp"

namespace imud::drivers::mavlink {

struct Options {
  AssemblerOptions assembler;
  DecodeOptions decode;
};

/// mavlink_msgid, mavlink_sysid, mavlink_compid, mavlink_raw_imu=ardupilot|counts.
Options parse_options(const DeviceUri& uri);

extern const SerialProtocol kProtocol;

}  // namespace imud::drivers::mavlink
