#pragma once
// A parsed report descriptor as text for people (`imuctl hid describe`): every report with its
// fields, usages by name where imud knows them, ranges, units and exponents, and what the HID
// Sensor decoder would make of it.

#include "imud/drivers/hid/report_descriptor.hpp"

#include <cstdint>
#include <string>

namespace imud::drivers::hid {

/// "Sensors: Gyrometer 3D" or "page 0xff00 usage 0x0001".
std::string usage_name(std::uint32_t usage);

std::string describe_descriptor(const ReportDescriptor& descriptor);

}  // namespace imud::drivers::hid
