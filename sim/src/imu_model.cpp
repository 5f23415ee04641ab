#include "imud/sim/imu_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace imud::sim {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kG = fusion::kStandardGravity_m_s2;

// splitmix64: decorrelates the per-stream seeds derived from the one user seed.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

SensorErrorParams bmi088_gyro_params() {
  SensorErrorParams p;
  p.noise_density = 0.014 * kDegToRad;
  p.bias_random_walk = 1.9393e-5;
  p.range = fusion::Vec3::Constant(2000.0 * kDegToRad);
  p.resolution = kDegToRad / 16.384;
  return p;
}

SensorErrorParams bmi088_accel_params() {
  SensorErrorParams p;
  p.noise_density = 175e-6 * kG;
  p.bias_random_walk = 3.0e-3;
  p.range = fusion::Vec3::Constant(6.0 * kG);
  p.resolution = kG / 5460.0;
  return p;
}

SensorErrorParams bmm150_mag_params() {
  SensorErrorParams p;
  p.noise_density = 0.6 / std::sqrt(10.0);
  p.range = fusion::Vec3(1300.0, 1300.0, 2500.0);
  p.resolution = 0.3;
  return p;
}

double GaussianStream::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Uniforms in (0, 1]: 53 random bits, offset so log() never sees 0.
  const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

ImuModel::ImuModel(const ImuParams& params)
    : params_(params),
      jitter_noise_(splitmix64(params.seed ^ 0x01)),
      gyro_noise_(splitmix64(params.seed ^ 0x02)),
      accel_noise_(splitmix64(params.seed ^ 0x03)),
      mag_noise_(splitmix64(params.seed ^ 0x04)),
      duplicate_engine_(splitmix64(params.seed ^ 0x05)),
      gyro_bias_(params.gyro.bias),
      accel_bias_(params.accel.bias),
      mag_bias_(params.mag.bias) {
  if (!(params.rate_hz > 0.0) || !std::isfinite(params.rate_hz))
    throw std::invalid_argument("IMU rate must be > 0 Hz");
  if (params.interval_mean_points < 0 || params.interval_mean_points > 1000)
    throw std::invalid_argument("IMU interval_mean_points must be in 0..1000");
  for (const SensorErrorParams* p : {&params.gyro, &params.accel, &params.mag})
    if (p->hold < 1 || p->hold > 1000) throw std::invalid_argument("IMU sensor hold must be in 1..1000");
  if (!(params.duplicate_row_probability >= 0.0 && params.duplicate_row_probability < 1.0))
    throw std::invalid_argument("IMU duplicate_row_probability must be in [0, 1)");
}

bool ImuModel::duplicate_row() {
  if (params_.ideal || params_.duplicate_row_probability <= 0.0) return false;
  const double u = static_cast<double>(duplicate_engine_() >> 11) * 0x1.0p-53;
  return u < params_.duplicate_row_probability;
}

std::int64_t ImuModel::next_sample_time_ns() {
  const double period_ns = 1e9 / params_.rate_hz;
  auto t = static_cast<std::int64_t>(std::llround(static_cast<double>(sample_index_) * period_ns));
  ++sample_index_;
  if (!params_.ideal && params_.timestamp_jitter_s > 0.0) {
    const double limit_ns = 0.4 * period_ns;
    const double jitter_ns = std::clamp(jitter_noise_.next() * params_.timestamp_jitter_s * 1e9, -limit_ns, limit_ns);
    t += static_cast<std::int64_t>(std::llround(jitter_ns));
  }
  t = std::max(t, last_sample_time_ns_ + 1);
  last_sample_time_ns_ = t;
  return t;
}

fusion::Vec3 ImuModel::corrupt(const SensorErrorParams& p, fusion::Vec3& bias, GaussianStream& noise,
                               const fusion::Vec3& truth, double dt_s) const {
  if (p.bias_random_walk > 0.0 && dt_s > 0.0) {
    const double step = p.bias_random_walk * std::sqrt(dt_s);
    for (int i = 0; i < 3; ++i) bias(i) += step * noise.next();
  }
  const fusion::Mat3 gain = fusion::Mat3::Identity() + p.scale_factor.asDiagonal().toDenseMatrix() + p.misalignment;
  fusion::Vec3 m = gain * truth + bias;
  const double sigma = p.noise_density * std::sqrt(params_.rate_hz);
  for (int i = 0; i < 3; ++i) {
    if (sigma > 0.0) m(i) += sigma * noise.next();
    if (p.resolution > 0.0) m(i) = std::round(m(i) / p.resolution) * p.resolution;
    m(i) = std::clamp(m(i), -p.range(i), p.range(i));
  }
  return m;
}

fusion::Vec3 ImuModel::read(const SensorErrorParams& p, Hold& hold, fusion::Vec3& bias, GaussianStream& noise,
                            const fusion::Vec3& truth, std::int64_t timestamp_ns) {
  ++hold.rows;
  hold.truth_sum += truth;
  if (hold.has_reading && hold.rows < p.hold) return hold.reading;
  // Interval means: the rows' truths are means over their own intervals, so their mean is the mean
  // over the whole held interval. Instantaneous: the truth at this row.
  const fusion::Vec3 seen = params_.interval_mean_points > 0 ? fusion::Vec3(hold.truth_sum / hold.rows) : truth;
  const double dt_s = hold.has_reading ? static_cast<double>(timestamp_ns - hold.reading_ns) * 1e-9 : 0.0;
  hold.reading = corrupt(p, bias, noise, seen, dt_s);
  hold.reading_ns = timestamp_ns;
  hold.has_reading = true;
  hold.rows = 0;
  hold.truth_sum.setZero();
  return hold.reading;
}

fusion::ImuSample ImuModel::measure(std::int64_t timestamp_ns, const TrueImuSignals& truth) {
  fusion::ImuSample s;
  s.timestamp_ns = timestamp_ns;
  if (params_.ideal) {
    s.gyro_rad_s = truth.omega_body_rad_s;
    s.accel_m_s2 = truth.specific_force_body_m_s2;
    if (params_.with_mag) s.mag_uT = truth.mag_body_uT;
    return s;
  }
  s.gyro_rad_s = read(params_.gyro, gyro_hold_, gyro_bias_, gyro_noise_, truth.omega_body_rad_s, timestamp_ns);
  s.accel_m_s2 =
      read(params_.accel, accel_hold_, accel_bias_, accel_noise_, truth.specific_force_body_m_s2, timestamp_ns);
  if (params_.with_mag) s.mag_uT = read(params_.mag, mag_hold_, mag_bias_, mag_noise_, truth.mag_body_uT, timestamp_ns);
  return s;
}

}  // namespace imud::sim
