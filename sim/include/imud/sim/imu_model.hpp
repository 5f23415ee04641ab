#pragma once
// A MEMS IMU on the simulated body: turns true body-frame signals into measurements.
//
// Per axis, in this order:  m = clamp(quantize((I + diag(scale_factor) + misalignment) · truth
//                                               + bias + white noise), ±range)
// - white noise: σ per sample = noise_density · √rate (density in units/√Hz);
// - bias: starts at `bias`, random walk b += bias_random_walk · √Δt · N(0, 1) at every sample
//   (bias_random_walk in units/s/√Hz, i.e. units·s^-½ per √s);
// - quantize: round to a multiple of `resolution` (one LSB); then clamp at ±range per axis (saturation).
// Noise comes from std::mt19937_64 (its output sequence is fixed by the standard) through our own
// Box-Muller transform (std::normal_distribution is not the same across standard libraries), one
// stream per sensor and one for timestamp jitter, all derived from the one seed: a run is
// reproducible across runs and machines, and changing, say, the jitter does not change the noise.
// `ideal` bypasses all of it, including jitter, holds and duplicated rows: measurements equal the
// truth (for tests).
//
// What loggers and low-cost parts add on top, each off by default:
// - hold (per sensor): the sensor makes a new reading every `hold`-th row and the row repeats its
//   last reading, bit for bit, in between (a 50 Hz gyro written out at 100 Hz: hold = 2). With
//   interval_mean_points the new reading is the mean over all the rows it stands for;
// - range (per sensor, per axis): readings clip there (a gyro pinned at its full scale);
// - timestamp_jitter: each row's instant scatters around its nominal time;
// - duplicate_row_probability: a row is written twice, identical (same timestamp, same values),
//   as a logger that re-sends a buffer does.

#include "imud/fusion/imu_sample.hpp"
#include "imud/fusion/rotation.hpp"

#include <cstdint>
#include <limits>
#include <random>

namespace imud::sim {

struct SensorErrorParams {
  double noise_density = 0.0;     // units/√Hz
  double bias_random_walk = 0.0;  // units/s/√Hz
  fusion::Vec3 bias = fusion::Vec3::Zero();          // initial bias, units
  fusion::Vec3 scale_factor = fusion::Vec3::Zero();  // relative gain error per axis (0.01 = +1 %)
  fusion::Mat3 misalignment = fusion::Mat3::Zero();  // cross-axis coupling, zero diagonal
  fusion::Vec3 range = fusion::Vec3::Constant(std::numeric_limits<double>::infinity());  // ± per axis
  double resolution = 0.0;        // one LSB; 0 = not quantized
  /// A new reading every `hold` rows, repeated bit for bit in between; 1 = every row. Range 1..1000.
  int hold = 1;
};

/// Bosch BMI088 gyroscope in its ±2000 °/s range (datasheet BST-BMI088-DS001, typical values):
/// rate noise density 0.014 °/s/√Hz = 2.443e-4 rad/s/√Hz; sensitivity 16.384 LSB/(°/s), so one
/// LSB = 0.061 °/s = 1.065e-3 rad/s; range ±2000 °/s = ±34.91 rad/s. The datasheet gives no bias
/// random walk; 1.9393e-5 rad/s²/√Hz is the value published with the EuRoC dataset for its MEMS IMU.
/// Initial bias 0: the datasheet's zero-rate offset (±1 °/s) is a spread between units, so set
/// `bias` to simulate one unit.
SensorErrorParams bmi088_gyro_params();
/// Bosch BMI088 accelerometer in its ±6 g range: output noise density 175 µg/√Hz = 1.716e-3
/// m/s²/√Hz; sensitivity 5460 LSB/g, one LSB = 1.796e-3 m/s²; range ±6 g = ±58.84 m/s². Bias random
/// walk 3.0e-3 m/s³/√Hz (EuRoC's published value; not in the datasheet).
SensorErrorParams bmi088_accel_params();
/// Bosch BMM150 magnetometer: resolution 0.3 µT; range ±1300 µT (x, y), ±2500 µT (z); RMS noise
/// 0.6 µT in the regular preset at 10 Hz, i.e. a density of 0.6/√10 = 0.19 µT/√Hz in this model.
SensorErrorParams bmm150_mag_params();

struct ImuParams {
  double rate_hz = 200.0;           // sample rate
  std::uint64_t seed = 1;
  bool ideal = false;               // true: measurements equal the truth, no jitter
  double timestamp_jitter_s = 0.0;  // σ of each sample instant around its nominal time (clipped to ±0.4 period)
  /// What a sample's truth is. 0 (default): the true signals at the sample's instant. N > 0: their
  /// mean at N evenly spaced instants over the interval that ends at the sample, the last one at
  /// the sample itself: what a MEMS part reports when its decimation filter averages over the output
  /// period (the first sample, with no interval before it, is instantaneous). At most 1000.
  int interval_mean_points = 0;
  /// Probability that a row is written twice, identical; range [0, 1).
  double duplicate_row_probability = 0.0;
  bool with_mag = true;             // emit magnetometer readings
  /// World magnetic field, µT, ENU: 20 µT north (+y) and 40 µT down (−z), roughly mid-latitude Europe
  /// (inclination ≈ 63°).
  fusion::Vec3 magnetic_field_world_uT{0.0, 20.0, -40.0};
  SensorErrorParams gyro = bmi088_gyro_params();    // rad/s
  SensorErrorParams accel = bmi088_accel_params();  // m/s²
  SensorErrorParams mag = bmm150_mag_params();      // µT
};

/// What a perfect IMU at the centre of mass reads, in the body frame.
struct TrueImuSignals {
  fusion::Vec3 omega_body_rad_s = fusion::Vec3::Zero();
  fusion::Vec3 specific_force_body_m_s2 = fusion::Vec3::Zero();  // Rᵀ (a_world − g_world)
  fusion::Vec3 mag_body_uT = fusion::Vec3::Zero();               // Rᵀ B_world
};

/// Standard normal deviates from a mt19937_64 stream (Box-Muller, both outputs used).
class GaussianStream {
 public:
  explicit GaussianStream(std::uint64_t seed) : engine_(seed) {}
  double next();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

class ImuModel {
 public:
  /// Throws std::invalid_argument unless rate_hz > 0.
  explicit ImuModel(const ImuParams& params);
  const ImuParams& params() const { return params_; }

  /// Instant of the next sample, ns: round(k · 1e9 / rate) plus jitter, strictly increasing, ≥ 0.
  /// Nominal times are computed from k, not accumulated, so a rate that does not divide 1 s does not drift.
  std::int64_t next_sample_time_ns();
  /// One measurement of `truth` taken at `timestamp_ns`; the bias walk advances by the time since the
  /// previous measurement.
  fusion::ImuSample measure(std::int64_t timestamp_ns, const TrueImuSignals& truth);

  /// Whether the row just measured is written a second time (duplicate_row_probability); one draw
  /// per row from its own stream.
  bool duplicate_row();

  const fusion::Vec3& gyro_bias_rad_s() const { return gyro_bias_; }
  const fusion::Vec3& accel_bias_m_s2() const { return accel_bias_; }

 private:
  /// A sensor's readings between its new ones (SensorErrorParams::hold).
  struct Hold {
    int rows = 0;                                   // rows since its last new reading
    fusion::Vec3 truth_sum = fusion::Vec3::Zero();  // of those rows, for the interval mean
    fusion::Vec3 reading = fusion::Vec3::Zero();
    std::int64_t reading_ns = 0;
    bool has_reading = false;
  };
  fusion::Vec3 corrupt(const SensorErrorParams& p, fusion::Vec3& bias, GaussianStream& noise,
                       const fusion::Vec3& truth, double dt_s) const;
  /// This row's reading of one sensor: a new one every p.hold rows, else the last one.
  fusion::Vec3 read(const SensorErrorParams& p, Hold& hold, fusion::Vec3& bias, GaussianStream& noise,
                    const fusion::Vec3& truth, std::int64_t timestamp_ns);

  ImuParams params_;
  GaussianStream jitter_noise_, gyro_noise_, accel_noise_, mag_noise_;
  std::mt19937_64 duplicate_engine_;
  Hold gyro_hold_, accel_hold_, mag_hold_;
  fusion::Vec3 gyro_bias_, accel_bias_, mag_bias_;
  std::int64_t sample_index_ = 0;
  std::int64_t last_sample_time_ns_ = -1;
};

}  // namespace imud::sim
