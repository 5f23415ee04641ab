// A magnetometer slower than the gyro (issue 16, items 1 and 2): the heading must converge with the
// configured time constant in seconds whatever the field's rate, and the start-up rest must not throw
// the heading away on a sample that has no field reading. On a still simulated device (where the
// time constant follows from the filter's equations) and on the real x-IMU3 recording.
#include "ximu3_recording.hpp"

#include "imud/fusion/tracker.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace imud::fusion {
namespace {

using testing::load_ximu3;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// Yaw of the ZYX angles (about world z, from east), radians.
double yaw_rad(const Quat& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

double wrapped_deg(double a_rad) { return std::remainder(a_rad, 2.0 * std::numbers::pi) * kDegPerRad; }

/// A still, level device at 100 Hz whose field turns by `turn_rad` about the vertical at
/// `turn_at_s` (a new magnetic environment the filter has to follow; norm and dip unchanged, so no
/// disturbance test rejects it). The magnetometer reads on one sample in `mag_every`. Returns the
/// heading error after the turn, normalised to 1 at the turn, as (time since the turn, error) pairs.
/// The error is the one the filter's equation is linear in: for the complementary filter, whose
/// heading error is sin ψ (dψ/dt = −k sin ψ, so d/dt ln tan(ψ/2) = −k exactly), tan(ψ/2); for the
/// layered filter, whose heading layer is a first-order filter of the angle itself, ψ.
std::vector<std::pair<double, double>> heading_error_after_turn(const std::string& filter, int mag_every,
                                                                double turn_rad, double turn_at_s,
                                                                double duration_s) {
  TrackerConfig config;
  config.filter = filter;
  Tracker tracker(config);
  const Vec3 field_world_uT(0.0, 20.0, -44.0);  // north and down (ENU)
  const Vec3 turned_world_uT = Eigen::AngleAxisd(turn_rad, Vec3::UnitZ()) * field_world_uT;
  // The device is level with yaw 0, so the body sees the world field as it is. Once the filter has
  // followed the turned field it believes the body is turned by −turn_rad.
  const double target_rad = -turn_rad;
  const bool tan_half = filter == "complementary";
  const double error0 = tan_half ? std::tan(0.5 * turn_rad) : turn_rad;
  std::vector<std::pair<double, double>> out;
  constexpr std::int64_t kStepNs = 10'000'000;
  for (std::int64_t k = 0; k * kStepNs < std::llround((turn_at_s + duration_s) * 1e9); ++k) {
    const double t_s = static_cast<double>(k * kStepNs) * 1e-9;
    ImuSample s;
    s.timestamp_ns = k * kStepNs;
    s.accel_m_s2 = Vec3(0.0, 0.0, kStandardGravity_m_s2);
    if (k % mag_every == 0) s.mag_uT = t_s < turn_at_s ? field_world_uT : turned_world_uT;
    const auto e = tracker.update(s);
    if (!e || t_s < turn_at_s) continue;
    const double psi = std::remainder(yaw_rad(e->q_world_body) - target_rad, 2.0 * std::numbers::pi);
    out.emplace_back(t_s - turn_at_s, (tan_half ? std::tan(0.5 * psi) : psi) / error0);
  }
  return out;
}

/// Time constant of an exponential decay: least-squares slope of ln(error) over the points between
/// 1 and e⁻² (two time constants).
double fitted_time_constant_s(const std::vector<std::pair<double, double>>& decay) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (const auto& [t, e] : decay) {
    if (!(e > std::exp(-2.0)) || e > 1.0) continue;
    const double y = std::log(e);
    n += 1;
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  if (n < 10) return std::nan("");
  const double slope = (n * sty - st * sy) / (n * stt - st * st);
  return -1.0 / slope;
}

TEST(MagnetometerRate, HeadingTimeConstantIsTheConfiguredOneAtEveryFieldRate) {
  // The configured time constants, from the filters' equations: the complementary filter turns at
  // k sin ψ with k = mag_gain_per_s (steady state, after its start-up phase), so τ = 1/k; the
  // layered filter's heading layer is first order with τ = mag_tau_s.
  const TrackerConfig defaults;
  const double tau_complementary_s = 1.0 / defaults.complementary.mag_gain_per_s;
  const double tau_layered_s = defaults.layered.mag_tau_s;
  for (const std::string filter : {"complementary", "layered"}) {
    const double tau_s = filter == "complementary" ? tau_complementary_s : tau_layered_s;
    for (const int every : {1, 5, 10}) {
      // After 40 s the start-up phases (complementary 1.5 s, the layered filter's averaging of the
      // first field over τ) are long over; 10° keeps the angle small.
      const auto decay = heading_error_after_turn(filter, every, 10.0 / kDegPerRad, 40.0, 2.5 * tau_s);
      const double fitted_s = fitted_time_constant_s(decay);
      std::printf("%s, magnetometer on 1 sample in %d: heading time constant %.2f s (configured %.2f s)\n",
                  filter.c_str(), every, fitted_s, tau_s);
      // A reading every 0.1 s at most: discretisation changes τ by well under 1 %.
      EXPECT_NEAR(fitted_s, tau_s, 0.01 * tau_s) << filter << ", field on 1 sample in " << every;
    }
  }
}

struct YawRun {
  std::vector<double> t_s;
  std::vector<double> yaw_rad;
};

YawRun run_ximu3(const std::string& filter, const std::vector<ImuSample>& samples, double until_s) {
  TrackerConfig config;
  config.filter = filter;
  Tracker tracker(config);
  YawRun run;
  for (const ImuSample& s : samples) {
    const double t_s = static_cast<double>(s.timestamp_ns) * 1e-9;
    if (t_s > until_s) break;
    const auto e = tracker.update(s);
    if (!e) continue;
    run.t_s.push_back(t_s);
    run.yaw_rad.push_back(yaw_rad(e->q_world_body));
  }
  return run;
}

/// Largest change of yaw between consecutive estimates in [from_s, to_s], degrees.
double largest_yaw_step_deg(const YawRun& run, double from_s, double to_s) {
  double largest = 0.0;
  for (std::size_t i = 1; i < run.t_s.size(); ++i)
    if (run.t_s[i] >= from_s && run.t_s[i] <= to_s)
      largest = std::max(largest, std::abs(wrapped_deg(run.yaw_rad[i] - run.yaw_rad[i - 1])));
  return largest;
}

/// RMS of the yaw difference of two runs over the same samples, degrees.
double yaw_rms_difference_deg(const YawRun& a, const YawRun& b) {
  EXPECT_EQ(a.t_s.size(), b.t_s.size());
  double sum2 = 0.0;
  const std::size_t n = std::min(a.t_s.size(), b.t_s.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double d = wrapped_deg(a.yaw_rad[i] - b.yaw_rad[i]);
    sum2 += d * d;
  }
  return std::sqrt(sum2 / static_cast<double>(n));
}

TEST(MagnetometerRate, StartupRestKeepsTheHeadingOnTheRealXimu3Recording) {
  // The x-IMU3 lies still for its first seconds: the start-up rest is declared at t ≈ 1.5 s, and
  // with the field on one sample in five that sample has no reading four times in five. The
  // orientation set again there must keep the heading (the device has not turned), as it does
  // with the field on every sample. Before: the layered filter's yaw went 90° → 0° → 89° within
  // 50 ms, the complementary filter's stayed near 0° for a minute.
  const auto every_sample = load_ximu3(1);
  for (const std::string filter : {"layered", "complementary"}) {
    const YawRun reference = run_ximu3(filter, every_sample, 12.0);
    for (const int phase : {0, 1, 2, 3, 4}) {
      const YawRun slow = run_ximu3(filter, load_ximu3(5, phase), 12.0);
      // Over the rest and after it the still device's yaw moves only by what the re-initialisation
      // corrects: the error of the heading taken from the first single field reading, a few
      // degrees with this magnetometer's noise (its readings differ by up to 0.7 µT of 15 µT
      // horizontal), not a reset to 0.
      const double step_deg = largest_yaw_step_deg(slow, 1.0, 3.0);
      // After the rest both runs start from the same gravity and (noisy) field: they agree to the
      // noise of one reading.
      double worst_deg = 0.0;
      for (std::size_t i = 0; i < slow.t_s.size(); ++i)
        if (slow.t_s[i] > 1.6)
          worst_deg = std::max(worst_deg, std::abs(wrapped_deg(slow.yaw_rad[i] - reference.yaw_rad[i])));
      std::printf("%s, field on 1 sample in 5 (phase %d): largest yaw step 1-3 s %.2f deg, largest yaw "
                  "difference from every sample 1.6-12 s %.2f deg\n",
                  filter.c_str(), phase, step_deg, worst_deg);
      EXPECT_LT(step_deg, 5.0) << filter << " phase " << phase;
      EXPECT_LT(worst_deg, 2.0) << filter << " phase " << phase;
    }
  }
}

TEST(MagnetometerRate, HeadingOnTheRealXimu3RecordingAgreesAtEveryFieldRate) {
  // The first 100 s (a magnet comes near the still device after that): the field on one sample in
  // five or ten gives the heading it gives on every sample, to within the field's own noise.
  const auto every_sample = load_ximu3(1);
  for (const std::string filter : {"layered", "complementary"}) {
    const YawRun reference = run_ximu3(filter, every_sample, 100.0);
    for (const int every : {5, 10}) {
      const YawRun slow = run_ximu3(filter, load_ximu3(every, 0), 100.0);
      const double rms_deg = yaw_rms_difference_deg(slow, reference);
      std::printf("%s, field on 1 sample in %d: yaw RMS against every sample %.2f deg (0-100 s)\n",
                  filter.c_str(), every, rms_deg);
      EXPECT_LT(rms_deg, 1.0) << filter << ", field on 1 sample in " << every;
    }
  }
}

}  // namespace
}  // namespace imud::fusion
