#pragma once
// HID devices through hidapi's hidraw backend (Debian libhidapi-hidraw0). Report descriptors come
// from sysfs (/sys/class/hidraw/hidrawN/device/report_descriptor): hidapi 0.13 has no call for them,
// and sysfs is readable without access to the device node, so listing needs no permissions.

#include "imud/drivers/hid/hid_device.hpp"
#include "imud/drivers/hid/hid_target.hpp"

#include <memory>
#include <string>
#include <vector>

namespace imud::drivers::hid {

/// The udev rule the project ships for access without root (README, "HID devices").
inline constexpr const char* kUdevRulePath = "packaging/udev/70-imud-hid.rules";

/// Every HID device present: hidapi's list, with each device's sysfs parent, and the hidraw nodes
/// hidapi leaves out (hidapi 0.13 lists only USB, Bluetooth, I2C and SPI devices; an AMD Sensor
/// Fusion Hub's are on bus 0x20). Throws TransportError when hidapi cannot start.
std::vector<HidDeviceInfo> enumerate_hid_devices();

/// The hidraw nodes sysfs knows (`sysfs_root`/class/hidraw/hidrawN), from the HID device's uevent
/// (HID_ID bus:vendor:product, HID_NAME, HID_UNIQ), report_descriptor and parent directory. Paths
/// are /dev/hidrawN. Nodes whose files cannot be read are left out.
std::vector<HidDeviceInfo> enumerate_sysfs_hidraw(const std::string& sysfs_root = "/sys");

/// Reads a descriptor from sysfs for a /dev/hidrawN path; empty with `problem` set when it cannot.
std::vector<std::uint8_t> read_sysfs_report_descriptor(const std::string& hidraw_path, std::string& problem);

/// Opens one device node. Throws HidPermissionError (naming the node and the udev rule) or
/// TransportError.
std::unique_ptr<HidDevice> open_hidapi_device(const HidDeviceInfo& device);

/// Enumerates, resolves the target and opens the first match, joined with its siblings when they
/// make one IMU together (sensor_group.hpp). Throws TransportError when nothing matches (the
/// message says what was looked for).
std::unique_ptr<HidDevice> open_hid_target(const HidTarget& target);

}  // namespace imud::drivers::hid
