#include "imud/drivers/open_source.hpp"

#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/serial/serial_source.hpp"

#include "imud/formats/format_error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace imud::drivers {
namespace {

std::string error_of(const std::string& uri) {
  try {
    open_source(parse_device_uri(uri));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OpenSource, UnknownSchemeListsTheKnownOnes) {
  const std::string e = error_of("tcp:localhost");
  EXPECT_NE(e.find("unknown scheme 'tcp'"), std::string::npos) << e;
  EXPECT_NE(e.find("replay:"), std::string::npos) << e;
}

TEST(OpenSource, AHidDeviceOpensAndWaitsForTheDevice) {
  // As with serial: the source exists before the device does and keeps looking (hid_source.hpp).
  const auto source = open_source(parse_device_uri("hid:046d:c52b"));
  ASSERT_NE(source, nullptr);
  auto* hid = dynamic_cast<hid::HidSource*>(source.get());
  ASSERT_NE(hid, nullptr);
  EXPECT_FALSE(hid->connected());
}

TEST(OpenSource, BadHidUriNamesTheForms) {
  EXPECT_NE(error_of("hid:zz:c52b").find("hid:VID:PID"), std::string::npos);
  EXPECT_NE(error_of("hid:auto?decoder=xbox").find("decoder=xbox"), std::string::npos);
}

TEST(OpenSource, AMissingSerialPortOpensAndWaitsForTheDevice) {
  // Unplugged is a normal state for a serial device: the source exists, is not connected, and keeps
  // retrying (see serial_source.hpp) instead of failing the daemon's start.
  const auto source = open_source(parse_device_uri("serial:/nonexistent/ttyIMU?baud=115200&protocol=witmotion"));
  ASSERT_NE(source, nullptr);
  auto* serial = dynamic_cast<SerialSource*>(source.get());
  ASSERT_NE(serial, nullptr);
  EXPECT_FALSE(serial->connected());
}

TEST(OpenSource, BadSerialParameterNamesIt) {
  EXPECT_NE(error_of("serial:/dev/ttyUSB0?bawd=9600").find("bawd"), std::string::npos);
}

TEST(OpenSource, ReplayOfAMissingFileSaysWhichFile) {
  EXPECT_NE(error_of("replay:/nonexistent/imu.csv").find("/nonexistent/imu.csv"), std::string::npos);
}

TEST(OpenSource, BadReplayParameterNamesTheUri) {
  EXPECT_NE(error_of("replay:/x.csv?sped=2").find("unknown parameter 'sped'"), std::string::npos);
}

}  // namespace
}  // namespace imud::drivers
