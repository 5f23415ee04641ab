// The layered filter's settings table as the configuration file reads it: every entry reaches its
// own field of LayeredParams, the ranges are enforced with the key in the message, and the
// sub-tables [device.layered.bias] and [device.layered.mag] are the "bias." and "mag." names.
#include "layered_settings.hpp"
#include "config.hpp"
#include "config_error_of.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace imud::daemon {
namespace {

using test::config_error_of;

/// A [[device]] with one layered setting, in the table its name says ("bias.x" → [device.layered.bias]).
std::string config_with(const LayeredSetting& s, const std::string& value) {
  const std::string name(s.name);
  const auto dot = name.find('.');
  const std::string table =
      dot == std::string::npos ? "device.layered" : "device.layered." + name.substr(0, dot);
  const std::string key = dot == std::string::npos ? name : name.substr(dot + 1);
  return "[[device]]\nuri = \"sim:turntable\"\n[" + table + "]\n" + key + " = " + value + "\n";
}

/// Every field of LayeredParams that the table reaches, read through the table.
std::vector<double> field_values(fusion::LayeredParams& p) {
  std::vector<double> v;
  for (const auto& s : layered_settings()) v.push_back(s.flag ? (s.flag(p) ? 1.0 : 0.0) : s.number(p));
  return v;
}

TEST(LayeredSettings, NamesAreUniqueAndPointAtDistinctFields) {
  std::set<std::string_view> names;
  std::set<const void*> fields;
  fusion::LayeredParams p;
  for (const auto& s : layered_settings()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    ASSERT_NE(s.number == nullptr, s.flag == nullptr) << s.name << ": exactly one of number and flag";
    const void* field =
        s.flag ? static_cast<const void*>(&s.flag(p)) : static_cast<const void*>(&s.number(p));
    EXPECT_TRUE(fields.insert(field).second) << s.name << " shares its field with another setting";
  }
  // LayeredParams: 5 numbers and 6 switches of its own, BiasKalmanParams 8, MagDisturbanceParams 11
  // (output_lead_s is latency_s, integrator the device's integrator).
  EXPECT_EQ(names.size(), 5u + 6u + 8u + 11u);
}

TEST(LayeredSettings, EachKeyOfTheFileSetsItsOwnFieldOnly) {
  for (const auto& s : layered_settings()) {
    fusion::LayeredParams defaults;
    std::vector<double> expected = field_values(defaults);
    std::string value;
    const std::size_t index = static_cast<std::size_t>(&s - layered_settings().data());
    if (s.flag) {
      value = s.flag(defaults) ? "false" : "true";
      expected[index] = s.flag(defaults) ? 0.0 : 1.0;
    } else {
      // Inside the range, and not the default: the midpoint of default and the upper bound, or
      // 1.5 times the default when there is none (min + 1 for a default of 0).
      const double d = s.number(defaults);
      const double v = s.max < 1e9 ? (d + s.max) / 2 : (d > 0 ? 1.5 * d : s.min + 1.0);
      value = std::to_string(v);
      expected[index] = std::stod(value);
    }
    const auto c = parse_config(config_with(s, value), "imud.toml");
    ASSERT_EQ(c.devices.size(), 1u);
    fusion::LayeredParams got = c.devices[0].tracker.layered;
    const auto values = field_values(got);
    for (std::size_t i = 0; i < values.size(); ++i)
      EXPECT_EQ(values[i], expected[i])
          << "setting " << s.name << " = " << value << " changed " << layered_settings()[i].name;
  }
}

TEST(LayeredSettings, RangesAreEnforcedWithTheKeyInTheMessage) {
  EXPECT_EQ(config_error_of(config_with(*find_layered_setting("mag_tau_s"), "0")),
            "imud.toml:4:13: device[0].layered.mag_tau_s: must be > 0");
  EXPECT_EQ(config_error_of(config_with(*find_layered_setting("mag.rejection_factor"), "0.5")),
            "imud.toml:4:20: device[0].layered.mag.rejection_factor: must be >= 1");
  EXPECT_EQ(config_error_of(config_with(*find_layered_setting("mag.dip_tolerance_rad"), "2")),
            "imud.toml:4:21: device[0].layered.mag.dip_tolerance_rad: must be > 0 and <= 1.5708");
  EXPECT_EQ(config_error_of(config_with(*find_layered_setting("bias_window_s"), "0")), "(no error)");
  EXPECT_EQ(config_error_of(config_with(*find_layered_setting("motion_bias"), "1")),
            "imud.toml:4:15: device[0].layered.motion_bias: expected true or false");
}

TEST(LayeredSettings, UnknownKeysListTheKnownOnes) {
  const std::string error =
      config_error_of("[[device]]\nuri = \"sim:turntable\"\n[device.layered]\nmag_tau = 3\n");
  EXPECT_NE(
      error.find("imud.toml:4:1: device[0].layered.mag_tau: unknown key (known here: accel_tau_s, mag_tau_s"),
      std::string::npos)
      << error;
  const std::string nested =
      config_error_of("[[device]]\nuri = \"sim:turntable\"\n[device.layered.bias]\nsigma = 3\n");
  EXPECT_NE(nested.find("device[0].layered.bias.sigma: unknown key"), std::string::npos) << nested;
}

TEST(LayeredSettings, RangeTextAndDefaults) {
  EXPECT_EQ(range_text(*find_layered_setting("accel_tau_s")), "> 0");
  EXPECT_EQ(range_text(*find_layered_setting("heading_period_s")), ">= 0");
  EXPECT_EQ(default_text(*find_layered_setting("accel_tau_s")), "3");
  EXPECT_EQ(default_text(*find_layered_setting("mag_rejection")), "true");
  // 0.5 °/s in rad/s, as bias_kalman.hpp documents it.
  EXPECT_EQ(default_text(*find_layered_setting("bias.initial_sigma_rad_s")), "0.00872665");
  EXPECT_TRUE(range_error(*find_layered_setting("accel_tau_s"), std::nan("")).has_value());
  EXPECT_EQ(find_layered_setting("output_lead_s"), nullptr);
}

}  // namespace
}  // namespace imud::daemon
