#pragma once
// The BNO08x UART-RVC entry in the serial protocol table (no options).

#include "imud/drivers/serial/serial_protocol.hpp"

namespace imud::drivers::bno08x_rvc {

extern const SerialProtocol kProtocol;

}  // namespace imud::drivers::bno08x_rvc
