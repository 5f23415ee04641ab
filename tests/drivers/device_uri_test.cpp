#include "imud/drivers/device_uri.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace imud::drivers {
namespace {

TEST(DeviceUri, SchemePathAndParameters) {
  const auto u = parse_device_uri("replay:/data/imu0.csv?speed=max&loop=1");
  EXPECT_EQ(u.scheme, "replay");
  EXPECT_EQ(u.path, "/data/imu0.csv");
  EXPECT_EQ(u.param("speed"), "max");
  EXPECT_EQ(u.param("loop"), "1");
  EXPECT_FALSE(u.param("rate"));
  EXPECT_EQ(u.text, "replay:/data/imu0.csv?speed=max&loop=1");
}

TEST(DeviceUri, PathMayContainColons) {
  const auto u = parse_device_uri("hid:046d:c52b");
  EXPECT_EQ(u.scheme, "hid");
  EXPECT_EQ(u.path, "046d:c52b");
  EXPECT_TRUE(u.params.empty());
}

TEST(DeviceUri, RejectsMalformed) {
  for (const char* bad : {"", "sim", ":x", "sim:", "sim:x?speed", "sim:x?=1", "replay:a?speed=1&bad"})
    EXPECT_THROW(parse_device_uri(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace imud::drivers
