#include "filter_settings.hpp"

#include "setting_ranges.hpp"

#include <array>
#include <cstdio>

namespace imud::daemon {

namespace {

using formats::above;
using formats::closed;
using L = fusion::LayeredParams;
using C = fusion::ComplementaryParams;
using M = fusion::OnlineMagConfig;
using ranges::kMaxDuration_s;
using ranges::kMaxRate_rad_s;
using ranges::kMaxTimeConstant_s;
constexpr double kHalfPi = 1.5707963267948966;
constexpr double kPi = 3.14159265358979323846;

template <class P>
FilterSetting<P> number(std::string_view name, std::string_view unit, std::string_view doc, formats::ValidRange range,
                        double& (*field)(P&)) {
  FilterSetting<P> s{name, unit, doc, range};
  s.number = field;
  return s;
}

template <class P>
FilterSetting<P> optional(std::string_view name, std::string_view unit, std::string_view doc,
                          formats::ValidRange range, std::optional<double>& (*field)(P&)) {
  FilterSetting<P> s{name, unit, doc, range};
  s.optional_number = field;
  return s;
}

template <class P>
FilterSetting<P> flag(std::string_view name, std::string_view doc, bool& (*field)(P&)) {
  FilterSetting<P> s{name, "", doc};
  s.flag = field;
  return s;
}

// Ranges: a time constant, an uncertainty or a weight divides somewhere, so it is > 0; a period or
// a window may be 0 (every sample). The upper bounds are the configuration file's for each kind of
// quantity (setting_ranges.hpp): no value inside makes an arithmetic step overflow or a loop spin.
constexpr formats::ValidRange kTau_s = above(0, kMaxTimeConstant_s);
constexpr formats::ValidRange kPeriod_s = closed(0, kMaxDuration_s);
constexpr formats::ValidRange kSigma_rad_s = above(0, kMaxRate_rad_s);
constexpr formats::ValidRange kWeight = above(0, 1e6);

const std::array kLayered{
    number<L>("accel_tau_s", "s", "time constant of the accelerometer low-pass (tilt layer)", kTau_s,
              [](L& p) -> double& { return p.accel_tau_s; }),
    number<L>("mag_tau_s", "s", "time constant of the heading correction (heading layer)", kTau_s,
              [](L& p) -> double& { return p.mag_tau_s; }),
    number<L>("rest_gyro_tau_s", "s", "low-pass of the gyro whose value is the bias measured at rest", kTau_s,
              [](L& p) -> double& { return p.rest_gyro_tau_s; }),
    number<L>("heading_period_s", "s", "the heading layer runs once per this period, on the mean field since its last run (0: every reading)", kPeriod_s,
              [](L& p) -> double& { return p.heading_period_s; }),
    number<L>("bias_window_s", "s", "the bias filter steps once per window of this length (0: every sample)",
              kPeriod_s, [](L& p) -> double& { return p.bias_window_s; }),
    flag<L>("motion_bias", "estimate the gyro bias from the tilt correction in motion",
            [](L& p) -> bool& { return p.motion_bias; }),
    flag<L>("heading_bias", "in 9D, also the world-vertical bias from the heading correction",
            [](L& p) -> bool& { return p.heading_bias; }),
    flag<L>("rest_bias", "estimate the gyro bias from the gyro at rest", [](L& p) -> bool& { return p.rest_bias; }),
    flag<L>("mag_rejection", "ignore a disturbed magnetic field (off: every reading corrects)",
            [](L& p) -> bool& { return p.mag_rejection; }),
    flag<L>("rates_are_interval_means",
            "gyro samples are mean rates over the interval ending at them (off: instantaneous)",
            [](L& p) -> bool& { return p.rates_are_interval_means; }),
    flag<L>("midpoint_readings",
            "accelerometer and magnetometer rotated at the middle of their interval (off: at its end)",
            [](L& p) -> bool& { return p.midpoint_readings; }),
    number<L>("accel_bias_sigma_m_s2", "m/s²",
              "std of the accelerometer's remaining bias, for the published tilt std only (0: none)",
              closed(0, 100), [](L& p) -> double& { return p.accel_bias_sigma_m_s2; }),
    number<L>("bias.initial_sigma_rad_s", "rad/s", "initial uncertainty of the gyro bias", kSigma_rad_s,
              [](L& p) -> double& { return p.bias.initial_sigma_rad_s; }),
    number<L>("bias.forget_sigma_rad_s", "rad/s", "the bias variance grows by its square per forget_time_s",
              kSigma_rad_s, [](L& p) -> double& { return p.bias.forget_sigma_rad_s; }),
    number<L>("bias.forget_time_s", "s", "see forget_sigma_rad_s", kTau_s,
              [](L& p) -> double& { return p.bias.forget_time_s; }),
    number<L>("bias.motion_sigma_rad_s", "rad/s", "steady-state bias uncertainty under motion updates", kSigma_rad_s,
              [](L& p) -> double& { return p.bias.motion_sigma_rad_s; }),
    number<L>("bias.rest_sigma_rad_s", "rad/s", "steady-state bias uncertainty under rest updates", kSigma_rad_s,
              [](L& p) -> double& { return p.bias.rest_sigma_rad_s; }),
    number<L>("bias.vertical_weight", "1", "weight of the world-vertical row without a heading measurement",
              kWeight, [](L& p) -> double& { return p.bias.vertical_weight; }),
    number<L>("bias.heading_weight", "1", "weight of the vertical row measured by the heading correction", kWeight,
              [](L& p) -> double& { return p.bias.heading_weight; }),
    number<L>("bias.clip_rad_s", "rad/s", "clip of disagreements and of the estimate, per axis", kSigma_rad_s,
              [](L& p) -> double& { return p.bias.clip_rad_s; }),
    number<L>("mag.current_tau_s", "s", "low-pass of the field's norm and dip before the tests (0: none)",
              closed(0, kMaxTimeConstant_s), [](L& p) -> double& { return p.mag.current_tau_s; }),
    number<L>("mag.reference_tau_s", "s", "time constant of the reference following an undisturbed field", kTau_s,
              [](L& p) -> double& { return p.mag.reference_tau_s; }),
    number<L>("mag.norm_tolerance", "1", "norm tolerance, relative to the reference norm", above(0, 1e3),
              [](L& p) -> double& { return p.mag.norm_tolerance; }),
    number<L>("mag.dip_tolerance_rad", "rad", "dip tolerance", above(0, kHalfPi),
              [](L& p) -> double& { return p.mag.dip_tolerance_rad; }),
    number<L>("mag.min_undisturbed_s", "s", "undisturbed time before the field is trusted again", kPeriod_s,
              [](L& p) -> double& { return p.mag.min_undisturbed_s; }),
    number<L>("mag.new_field_s", "s", "rotation time before a consistent new field becomes the reference",
              kPeriod_s, [](L& p) -> double& { return p.mag.new_field_s; }),
    number<L>("mag.new_field_first_s", "s", "the same for the first reference", kPeriod_s,
              [](L& p) -> double& { return p.mag.new_field_first_s; }),
    flag<L>("mag.first_field_at_rest", "the first reference may be learnt without rotation",
            [](L& p) -> bool& { return p.mag.first_field_at_rest; }),
    number<L>("mag.new_field_min_rate_rad_s", "rad/s", "gyro rate that counts as rotation for new_field_s",
              closed(0, kMaxRate_rad_s), [](L& p) -> double& { return p.mag.new_field_min_rate_rad_s; }),
    number<L>("mag.max_rejection_s", "s", "longest time the field is ignored in one go", kPeriod_s,
              [](L& p) -> double& { return p.mag.max_rejection_s; }),
    number<L>("mag.rejection_factor", "1", "gain divisor past that time, and refill rate of the budget",
              closed(1, 1e6), [](L& p) -> double& { return p.mag.rejection_factor; }),
};

// The complementary filter's gains: above the sample rate (k·dt > 1) a gain overshoots.
const std::array kComplementary{
    number<C>("accel_gain_per_s", "1/s", "gravity gain: the inverse time constant of the tilt correction",
              ranges::kGainPerS, [](C& p) -> double& { return p.accel_gain_per_s; }),
    number<C>("mag_gain_per_s", "1/s", "heading gain", ranges::kGainPerS,
              [](C& p) -> double& { return p.mag_gain_per_s; }),
    optional<C>("integral_gain_per_s2", "1/s^2", "integral gain (gyro bias correction)",
                ranges::kIntegralGainPerS2, [](C& p) -> std::optional<double>& { return p.integral_gain_per_s2; }),
    number<C>("integral_limit_rad_s", "rad/s", "clamp of the integral term, per axis", ranges::kRate_rad_s,
              [](C& p) -> double& { return p.integral_limit_rad_s; }),
    optional<C>("accel_lowpass_tau_s", "s", "low-pass of the accelerometer in the world frame",
                ranges::kDuration_s, [](C& p) -> std::optional<double>& { return p.accel_lowpass_tau_s; }),
    optional<C>("accel_rejection_m_s2", "m/s^2", "gravity correction only while | |a| - g | is within this",
                ranges::kAccel_m_s2, [](C& p) -> std::optional<double>& { return p.accel_rejection_m_s2; }),
    optional<C>("mag_norm_tolerance_uT", "uT", "the field is used only within this of the reference norm",
                ranges::kField_uT, [](C& p) -> std::optional<double>& { return p.mag_norm_tolerance_uT; }),
    optional<C>("mag_dip_tolerance_rad", "rad", "and within this of the reference dip", closed(0, kPi),
                [](C& p) -> std::optional<double>& { return p.mag_dip_tolerance_rad; }),
    optional<C>("mag_reacquire_s", "s", "a field rejected this long becomes the new reference",
                ranges::kDuration_s, [](C& p) -> std::optional<double>& { return p.mag_reacquire_s; }),
    number<C>("startup_s", "s", "start-up phase after the start and after a gap", ranges::kDuration_s,
              [](C& p) -> double& { return p.startup_s; }),
    number<C>("startup_gain_factor", "1", "gain factor during start-up", ranges::kStartupGainFactor,
              [](C& p) -> double& { return p.startup_gain_factor; }),
};

// The online magnetometer calibration (online_mag_calibration.hpp says what each does and why its
// default is what it is).
const std::array kOnlineMag{
    flag<M>("enabled", "learn the magnetometer's hard (and soft) iron while the device turns",
            [](M& c) -> bool& { return c.enabled; }),
    flag<M>("soft_iron", "learn the soft iron S too (off: only the hard iron h)",
            [](M& c) -> bool& { return c.params.soft_iron; }),
    number<M>("noise_uT", "uT", "noise of one field reading, per axis", above(0, ranges::kMaxField_uT),
              [](M& c) -> double& { return c.params.noise_uT; }),
    number<M>("gyro_sigma_rad_s", "rad/s", "error of the bias-corrected gyro over a pair's span",
              closed(0, kMaxRate_rad_s), [](M& c) -> double& { return c.params.gyro_sigma_rad_s; }),
    number<M>("timing_sigma_s", "s", "uncertainty of the magnetometer's timing against the gyro's", closed(0, 1),
              [](M& c) -> double& { return c.params.timing_sigma_s; }),
    number<M>("window_s", "s", "readings averaged into one entry", above(0, 10),
              [](M& c) -> double& { return c.params.window_s; }),
    number<M>("max_pair_age_s", "s", "oldest reading a pair may use", above(0, kMaxDuration_s),
              [](M& c) -> double& { return c.params.max_pair_age_s; }),
    number<M>("pair_angle_rad", "rad", "rotation between a pair's readings before it is used", above(0, kPi),
              [](M& c) -> double& { return c.params.pair_angle_rad; }),
    number<M>("initial_hard_iron_sigma_uT", "uT", "starting uncertainty of h", above(0, ranges::kMaxField_uT),
              [](M& c) -> double& { return c.params.initial_hard_iron_sigma_uT; }),
    number<M>("initial_soft_iron_sigma", "1", "starting uncertainty of each entry of S", above(0, 1e3),
              [](M& c) -> double& { return c.params.initial_soft_iron_sigma; }),
    number<M>("hard_iron_walk_uT_per_sqrt_s", "uT/sqrt(s)", "random walk of h", closed(0, ranges::kMaxField_uT),
              [](M& c) -> double& { return c.params.hard_iron_walk_uT_per_sqrt_s; }),
    number<M>("soft_iron_walk_per_sqrt_s", "1/sqrt(s)", "random walk of S", closed(0, 1e3),
              [](M& c) -> double& { return c.params.soft_iron_walk_per_sqrt_s; }),
    number<M>("ready_hard_iron_sigma_uT", "uT", "ready (and applied) when h's largest sigma is below this",
              above(0, ranges::kMaxField_uT), [](M& c) -> double& { return c.params.ready_hard_iron_sigma_uT; }),
    number<M>("ready_soft_iron_sigma", "1", "ready also needs S's largest sigma below this", above(0, 1e3),
              [](M& c) -> double& { return c.params.ready_soft_iron_sigma; }),
    number<M>("ready_max_nis", "1", "ready also needs the mean normalized innovation squared at most this",
              above(0, 1e6), [](M& c) -> double& { return c.params.ready_max_nis; }),
    number<M>("gate_chi2", "1",
              "a pair whose innovation is beyond this (chi squared, 3 degrees of freedom) is rejected", above(0, 1e6),
              [](M& c) -> double& { return c.params.gate_chi2; }),
    number<M>("norm_tolerance", "1", "once ready, a calibrated norm this far off the learnt one is disturbed",
              above(0, 1e3), [](M& c) -> double& { return c.params.norm_tolerance; }),
    number<M>("relearn_s", "s", "rejected this long in a row: the estimate is learnt again", above(0, kMaxDuration_s),
              [](M& c) -> double& { return c.params.relearn_s; }),
};

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::span<const LayeredSetting> layered_settings() { return kLayered; }
std::span<const ComplementarySetting> complementary_settings() { return kComplementary; }
std::span<const OnlineMagSetting> online_mag_settings() { return kOnlineMag; }

template <class P>
std::string setting_names(std::span<const FilterSetting<P>> table) {
  std::string list;
  for (const auto& s : table) list += (list.empty() ? "" : ", ") + std::string(s.name);
  return list;
}

template <class P>
std::string range_text(const FilterSetting<P>& s) {
  if (s.flag) return "true or false";
  return s.range.text() + (s.optional_number ? "; 0: off" : "");
}

template <class P>
std::optional<std::string> range_error(const FilterSetting<P>& s, std::string_view key, double value) {
  return formats::range_error(key, value, s.range);
}

template <class P>
std::string default_text(const FilterSetting<P>& s) {
  P defaults;
  if (s.flag) return s.flag(defaults) ? "true" : "false";
  if (s.optional_number) {
    const std::optional<double>& v = s.optional_number(defaults);
    return v ? number_text(*v) : "off";
  }
  return number_text(s.number(defaults));
}

template <class P>
void store_number(const FilterSetting<P>& s, P& params, double value) {
  if (s.optional_number) {
    if (value == 0.0) s.optional_number(params).reset();
    else s.optional_number(params) = value;
  } else {
    s.number(params) = value;
  }
}

template <class P>
std::optional<std::string> set_number(const FilterSetting<P>& s, P& params, std::string_view key, double value) {
  if (auto error = range_error(s, key, value)) return error;
  store_number(s, params, value);
  return std::nullopt;
}

template <class P>
double value_of(const FilterSetting<P>& s, P& params) {
  if (s.flag) return s.flag(params) ? 1.0 : 0.0;
  if (s.optional_number) return s.optional_number(params).value_or(0.0);
  return s.number(params);
}

#define IMUD_FILTER_SETTINGS_FOR(P)                                                                     \
  template std::string setting_names(std::span<const FilterSetting<P>>);                              \
  template std::string range_text(const FilterSetting<P>&);                                            \
  template std::optional<std::string> range_error(const FilterSetting<P>&, std::string_view, double);  \
  template std::string default_text(const FilterSetting<P>&);                                          \
  template void store_number(const FilterSetting<P>&, P&, double);                                      \
  template std::optional<std::string> set_number(const FilterSetting<P>&, P&, std::string_view, double); \
  template double value_of(const FilterSetting<P>&, P&);
IMUD_FILTER_SETTINGS_FOR(fusion::LayeredParams)
IMUD_FILTER_SETTINGS_FOR(fusion::ComplementaryParams)
IMUD_FILTER_SETTINGS_FOR(fusion::OnlineMagConfig)
#undef IMUD_FILTER_SETTINGS_FOR

}  // namespace imud::daemon
