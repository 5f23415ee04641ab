#pragma once
// The serial protocols imud speaks, as a table: each protocol folder (src/witmotion, src/mavlink,
// src/ximu3, …) defines one SerialProtocol entry (its name, the URI option keys it reads, how it
// makes a decoder from them, how protocol=auto counts its frames, the simulator's encodings) and
// src/serial/serial_protocols.cpp lists the entries, as src/hid/report_decoder.cpp lists the HID
// drivers. Nothing else names a protocol.

#include "imud/drivers/device_uri.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace imud::drivers {

class SampleDecoder;

/// The protocol options of a device URI: the parameters that are some protocol's option keys, as
/// text (`uri.text` names the device in error messages). Each protocol reads its own keys.
struct ProtocolOptions {
  DeviceUri uri;
};

/// Appends the bytes of one sample (none when the protocol's rate skips it); keeps what the protocol
/// needs between samples (a sequence number, an integrated orientation).
using SimEncoder = std::function<void(const fusion::ImuSample& sample, std::vector<std::uint8_t>& out)>;

/// The simulator's samples in a protocol's wire format (`imuctl sim … --pty NAME`).
struct SimEncoding {
  std::string_view name;  // as in --pty NAME
  SimEncoder (*make)();   // a fresh encoder for one stream
};

struct SerialProtocol {
  std::string_view name;  // as in ?protocol=NAME and in DEVICE objects
  std::span<const std::string_view> option_keys;
  /// A decoder with this protocol's options read from `options` (other keys are left alone).
  /// Throws std::invalid_argument naming the device for a bad value.
  std::unique_ptr<SampleDecoder> (*make_decoder)(const ProtocolOptions& options);
  /// protocol=auto: true when the check is weak (a short sum), so that a bad checksum or an
  /// undecodable frame between valid ones starts the count again; false for a strong CRC whose
  /// streams hold frames imud cannot check (MAVLink), where only the distance between frames counts.
  bool weak_check = true;
  std::string_view usual_baud;     // for the no-frames hint: "9600 or 115200"
  std::string_view enable_advice;  // for the no-IMU-frames hint: which messages to enable, or ""
  std::span<const SimEncoding> sim_encodings;
};

/// Every protocol, in the order protocol=auto tries them.
std::span<const SerialProtocol* const> serial_protocols();
/// nullptr for a name no protocol has.
const SerialProtocol* find_serial_protocol(std::string_view name);
/// "witmotion, mavlink, ximu3" (for messages that list the choices).
std::string serial_protocol_names();

/// The parameters of `uri` that are protocol option keys, each checked by its protocol. Throws
/// std::invalid_argument naming the URI for bad values.
ProtocolOptions parse_protocol_options(const DeviceUri& uri);
/// `key` is an option key of some protocol.
bool is_protocol_option(std::string_view key);

std::unique_ptr<SampleDecoder> make_sample_decoder(const SerialProtocol& protocol, const ProtocolOptions& options = {});
/// The same by name; throws std::invalid_argument for an unknown name.
std::unique_ptr<SampleDecoder> make_sample_decoder(std::string_view protocol, const ProtocolOptions& options = {});

/// The encoding named `name` of any protocol; nullptr if none.
const SimEncoding* find_sim_encoding(std::string_view name);
/// "witmotion, mavlink, ximu3, ximu3-binary".
std::string sim_encoding_names();

}  // namespace imud::drivers
