// hid: URIs and which present devices they mean, over hand-made enumerations.

#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/hid/hid_target.hpp"
#include "imud/drivers/hid/report_decoder.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace imud::drivers::hid {
namespace {

HidDeviceInfo device(std::string path, std::uint16_t vid, std::uint16_t pid, std::string serial = "",
                     HidBus bus = HidBus::usb) {
  HidDeviceInfo d;
  d.path = std::move(path);
  d.vendor_id = vid;
  d.product_id = pid;
  d.serial_number = std::move(serial);
  d.bus = bus;
  return d;
}

TEST(HidTarget, ParsesTheThreeForms) {
  const auto p = parse_hid_target("hid:/dev/hidraw3", "/dev/hidraw3");
  EXPECT_EQ(p.kind, HidTarget::Kind::path);
  EXPECT_EQ(p.path, "/dev/hidraw3");
  const auto ids = parse_hid_target("hid:054C:09cc", "054C:09cc");
  EXPECT_EQ(ids.kind, HidTarget::Kind::ids);
  EXPECT_EQ(ids.vendor_id, 0x054C);
  EXPECT_EQ(ids.product_id, 0x09CC);
  EXPECT_FALSE(ids.serial_number);
  // A Bluetooth address as the serial number keeps its colons.
  const auto serial = parse_hid_target("x", "054c:05c4:a4:ae:12:34:56:78");
  ASSERT_TRUE(serial.serial_number);
  EXPECT_EQ(*serial.serial_number, "a4:ae:12:34:56:78");
  EXPECT_EQ(serial.text(), "054c:05c4:a4:ae:12:34:56:78");
  EXPECT_EQ(parse_hid_target("hid:auto", "auto").kind, HidTarget::Kind::automatic);
}

TEST(HidTarget, RejectsMalformedIds) {
  for (const char* bad : {"054c", "zz:09cc", "054c:", "12345:1", "054c:09cc:"}) {
    try {
      parse_hid_target(std::string("hid:") + bad, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("hid:") + bad), std::string::npos) << e.what();
    }
  }
}

TEST(HidTarget, ResolvesIdsSerialsPathsAndAuto) {
  const std::vector<HidDeviceInfo> present{
      device("/dev/hidraw0", 0x046D, 0xC52B),                        // a receiver nobody claims
      device("/dev/hidraw1", 0x054C, 0x09CC, "A4:AE:12:00:00:01"),   // DualShock 4
      device("/dev/hidraw2", 0x054C, 0x09CC, "a4:ae:12:00:00:02"),   // another one
      device("/dev/hidraw3", 0x054C, 0x0CE6, "", HidBus::bluetooth),  // DualSense over Bluetooth: not claimed
  };
  auto paths = [](const std::vector<HidDeviceInfo>& v) {
    std::vector<std::string> out;
    for (const auto& d : v) out.push_back(d.path);
    return out;
  };
  EXPECT_EQ(paths(resolve_target(parse_hid_target("", "054c:09cc"), present)),
            (std::vector<std::string>{"/dev/hidraw1", "/dev/hidraw2"}));
  EXPECT_EQ(paths(resolve_target(parse_hid_target("", "054c:09cc:a4:ae:12:00:00:02"), present)),
            (std::vector<std::string>{"/dev/hidraw2"}));
  EXPECT_EQ(paths(resolve_target(parse_hid_target("", "054c:09cc:A4:AE:12:00:00:01"), present)),
            (std::vector<std::string>{"/dev/hidraw1"}));
  EXPECT_EQ(paths(resolve_target(parse_hid_target("", "/dev/hidraw0"), present)),
            (std::vector<std::string>{"/dev/hidraw0"}));
  EXPECT_EQ(paths(resolve_target(parse_hid_target("", "auto"), present)),
            (std::vector<std::string>{"/dev/hidraw1", "/dev/hidraw2"}));
  EXPECT_TRUE(resolve_target(parse_hid_target("", "1234:5678"), present).empty());
}

TEST(HidTarget, StableUriPrefersTheSerialNumber) {
  EXPECT_EQ(stable_uri(device("/dev/hidraw1", 0x054C, 0x09CC, "a4:ae:12:00:00:01")), "hid:054c:09cc:a4:ae:12:00:00:01");
  EXPECT_EQ(stable_uri(device("/dev/hidraw4", 0x1234, 0x5678)), "hid:/dev/hidraw4");
}

TEST(HidDrivers, ClaimsAndReasons) {
  const auto ds4 = match_hid_driver(device("/dev/hidraw1", 0x054C, 0x05C4));
  ASSERT_NE(ds4.driver, nullptr);
  EXPECT_EQ(ds4.driver->name, "dualshock4");
  const auto dongle = match_hid_driver(device("/dev/hidraw1", 0x054C, 0x0BA0));
  ASSERT_NE(dongle.driver, nullptr);
  EXPECT_EQ(dongle.driver->name, "dualshock4");
  const auto ds = match_hid_driver(device("/dev/hidraw1", 0x054C, 0x0DF2));
  ASSERT_NE(ds.driver, nullptr);
  EXPECT_EQ(ds.driver->name, "dualsense");
  const auto none = match_hid_driver(device("/dev/hidraw0", 0x046D, 0xC52B));
  EXPECT_EQ(none.driver, nullptr);
  // Every decoder says why not.
  EXPECT_NE(none.reason.find("dualshock4: not a DualShock 4"), std::string::npos) << none.reason;
  EXPECT_NE(none.reason.find("dualsense: not a DualSense"), std::string::npos) << none.reason;
  EXPECT_NE(none.reason.find("hid-sensor: report descriptor unavailable"), std::string::npos) << none.reason;
}

TEST(HidOptions, DecoderParameter) {
  const auto o = parse_hid_options(parse_device_uri("hid:054c:09cc?decoder=dualshock4"));
  EXPECT_EQ(o.decoder, "dualshock4");
  EXPECT_THROW(parse_hid_options(parse_device_uri("hid:054c:09cc?decoder=xbox")), std::invalid_argument);
  EXPECT_THROW(parse_hid_options(parse_device_uri("hid:054c:09cc?rate=5")), std::invalid_argument);
}

}  // namespace
}  // namespace imud::drivers::hid
