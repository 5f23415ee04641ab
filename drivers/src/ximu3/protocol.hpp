#pragma once
// x-IMU3's entry in the serial protocol table, and its URI options.

#include "imud/drivers/serial/serial_protocol.hpp"
#include "ximu3/assembler.hpp"

namespace imud::drivers::ximu3 {

/// mag_uT_per_unit.
AssemblerOptions parse_options(const DeviceUri& uri);

extern const SerialProtocol kProtocol;

}  // namespace imud::drivers::ximu3
