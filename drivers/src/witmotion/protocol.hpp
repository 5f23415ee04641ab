#pragma once
// WitMotion's entry in the serial protocol table, and its URI options.

#include "imud/drivers/serial/serial_protocol.hpp"
#include "witmotion/decoder.hpp"

namespace imud::drivers::witmotion {

struct Options {
  DecodeOptions decode;
  bool smooth_host_time = true;  // see HostTimeSmoother: the protocol has no device clock
};

/// accel_range_g, gyro_range_dps, quaternion=wxyz|xyzw, mag_uT_per_count, smooth=0|1.
Options parse_options(const DeviceUri& uri);

extern const SerialProtocol kProtocol;

}  // namespace imud::drivers::witmotion
