#include "imud/drivers/open_source.hpp"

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

TEST(OpenSource, SerialAndHidAreNotSupportedYet) {
  EXPECT_NE(error_of("serial:/dev/ttyUSB0?baud=115200").find("not supported yet"), std::string::npos);
  EXPECT_NE(error_of("hid:046d:c52b").find("not supported yet"), std::string::npos);
}

TEST(OpenSource, ReplayOfAMissingFileSaysWhichFile) {
  EXPECT_NE(error_of("replay:/nonexistent/imu.csv").find("/nonexistent/imu.csv"), std::string::npos);
}

TEST(OpenSource, BadReplayParameterNamesTheUri) {
  EXPECT_NE(error_of("replay:/x.csv?sped=2").find("unknown parameter 'sped'"), std::string::npos);
}

}  // namespace
}  // namespace imud::drivers
