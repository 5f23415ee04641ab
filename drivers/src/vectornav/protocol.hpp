#pragma once
// The VectorNav ASCII entry in the serial protocol table (no options).

#include "imud/drivers/serial/serial_protocol.hpp"

namespace imud::drivers::vectornav {

extern const SerialProtocol kProtocol;

}  // namespace imud::drivers::vectornav
