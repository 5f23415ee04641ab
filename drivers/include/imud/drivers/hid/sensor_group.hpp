#pragma once
// Devices that come in pieces. AMD's Sensor Fusion Hub (amd_sfh, in many laptops) exposes each sensor
// as a HID device of its own: an accelerometer, a gyrometer, a magnetometer, each with its own report
// descriptor and report id, no serial number, all with the same ids (1022:0001) and all hanging off
// the hub's PCI function in sysfs. Alone, the accelerometer is no IMU (the tracker needs rates) and
// the gyrometer is one without gravity.
//
// Siblings are recognised by their parent in sysfs (HidDeviceInfo::parent: the directory above the
// HID device's own, /sys/devices/…/0000:04:00.7 for the hub), the one thing they share that unrelated
// devices do not. They are joined when, together, they are one IMU without ambiguity: each has HID
// Sensor vectors (hid_sensor.hpp) and numbers its reports, exactly one has a gyrometer, no two have
// the same quantity (a laptop's lid and base accelerometers stay apart) and no report id is used
// twice. The joined device has one descriptor (the members' one after the other), takes feature
// reports to the member owning their id, and delivers the members' input reports in the order they
// arrived; the HID Sensor decoder then reads it as the hub it is. Merging in time is the decoder's:
// a sample with each gyro report, carrying the accelerometer and magnetometer readings that arrived
// since the previous sample (none when none did: a reading is never published twice).

#include "imud/drivers/hid/hid_device.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace imud::drivers::hid {

struct SensorGroup {
  std::vector<HidDeviceInfo> members;  // the gyrometer's device first; just `device` when alone
  HidDeviceInfo merged;                // what the decoder sees (paths joined with '+')
  std::string note;                    // what was joined, or why `device` stays alone
};

/// The group `device` belongs to among the devices `present`.
SensorGroup find_sensor_group(const HidDeviceInfo& device, const std::vector<HidDeviceInfo>& present);

using MemberOpener = std::function<std::unique_ptr<HidDevice>(const HidDeviceInfo&)>;

/// Opens every member (a TransportError of one is the group's) as one device. Input reports are
/// read by one thread per member from the first read on; feature reports go through before that.
std::unique_ptr<HidDevice> open_sensor_group(const SensorGroup& group, const MemberOpener& open);

}  // namespace imud::drivers::hid
