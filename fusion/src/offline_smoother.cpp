#include "imud/fusion/offline_smoother.hpp"

#include "bulk_allocator.hpp"
#include "imud/fusion/field_lag.hpp"
#include "imud/fusion/input_guard.hpp"
#include "imud/fusion/integrators.hpp"
#include "imud/fusion/layered_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace imud::fusion {

namespace {

/// Time constants of the tilt and heading corrections of the configured filter [s]; infinite for
/// a layer that never corrects (the gyro filter).
struct LayerTaus {
  double tilt_s;
  double heading_s;
};

LayerTaus layer_taus(const TrackerConfig& c) {
  constexpr double kNever = 1e9;
  if (c.filter == "layered") return {c.layered.accel_tau_s, c.layered.mag_tau_s};
  if (c.filter == "complementary") {
    const ComplementaryParams& p = c.complementary;
    return {p.accel_gain_per_s > 0.0 ? 1.0 / p.accel_gain_per_s : kNever,
            p.mag_gain_per_s > 0.0 ? 1.0 / p.mag_gain_per_s : kNever};
  }
  return {kNever, kNever};
}

/// One layer's variance in units of its steady-state variance (offline_smoother.hpp): decays to 1
/// while the layer corrects, grows by 2/τ per second while it cannot.
class LayerVariance {
 public:
  LayerVariance(double tau_s, double initial) : tau_s_(tau_s), initial_(initial), p_(initial) {}

  void restart() { p_ = initial_; }
  void set(double p) { p_ = p; }
  double value() const { return p_; }

  void step(double dt_s, bool corrected) {
    if (!(dt_s > 0.0)) return;
    if (dt_s != cached_dt_s_) {
      cached_dt_s_ = dt_s;
      decay_ = std::exp(-2.0 * dt_s / tau_s_);
      growth_ = 2.0 * dt_s / tau_s_;
    }
    p_ = corrected ? 1.0 + (p_ - 1.0) * decay_ : p_ + growth_;
  }

 private:
  double tau_s_;
  double initial_;
  double p_;
  double cached_dt_s_ = -1.0;
  double decay_ = 1.0;
  double growth_ = 0.0;
};

/// What one pass's layers did at a sample: bits of PassFlags.
enum PassFlags : std::uint8_t {
  kTiltCorrected = 1u << 0,     // an accelerometer reading was used
  kFieldUsable = 1u << 1,       // a field reading within kMagSilence_s, the detector undisturbed
  kRestart = 1u << 2,           // a gap: the pass starts over
  kHasAccel = 1u << 3,          // the estimate carries the sample's accelerometer
  kHasMag = 1u << 4,            // and its magnetometer
  kFieldDisturbed = 1u << 5,    // the pass's detector called the field disturbed
  kNoVerdict = 1u << 6,         // … before it first found it undisturbed: its start-up, no verdict
};

/// Marks a pass's disturbed readings before its detector first found the field undisturbed: the
/// forward pass's detector calls the field disturbed until it has learnt a reference, the backward
/// pass's (given the forward pass's reference) until the field has agreed with it for
/// min_undisturbed_s. That is the detector starting, not a verdict on the field.
struct StartUp {
  bool over = false;
  std::uint8_t mark(std::uint8_t f) {
    if ((f & kHasMag) && !(f & kFieldDisturbed)) over = true;
    if ((f & kFieldDisturbed) && !over) f |= kNoVerdict;
    return f;
  }
};

/// The flags of one estimate; `last_mag_ns` is the pass's state (time of its last field reading,
/// or INT64_MIN).
std::uint8_t pass_flags(const Estimate& e, std::int64_t& last_mag_ns) {
  constexpr std::int64_t kSilence_ns = static_cast<std::int64_t>(kMagSilence_s * 1e9);
  std::uint8_t f = 0;
  if (e.status & kStatusGap) {
    last_mag_ns = INT64_MIN;
    f |= kRestart;
  }
  if (e.accel_m_s2) f |= kHasAccel;
  if (e.mag_uT) {
    f |= kHasMag;
    last_mag_ns = e.timestamp_ns;
  }
  if (e.accel_m_s2 && !(e.status & kStatusAccelRejected)) f |= kTiltCorrected;
  const bool recent = last_mag_ns != INT64_MIN && std::abs(e.timestamp_ns - last_mag_ns) < kSilence_ns;
  if (recent && !(e.status & kStatusMagDisturbed)) f |= kFieldUsable;
  if (e.mag_uT && (e.status & kStatusMagDisturbed)) f |= kFieldDisturbed;
  return f;
}

/// Both layers of one pass. The heading layer counts as correcting only where both passes trust
/// the field: a disturbance one side detects and the other misses is a disturbance.
class PassVariance {
 public:
  PassVariance(const LayerTaus& taus, double initial)
      : tilt_(taus.tilt_s, initial), heading_(taus.heading_s, initial) {}

  void step(std::uint8_t own, std::uint8_t other, double dt_s) {
    if (own & kRestart) {
      tilt_.restart();
      heading_.restart();
      return;
    }
    tilt_.step(dt_s, own & kTiltCorrected);
    heading_.step(dt_s, (own & kFieldUsable) && (other & kFieldUsable));
  }
  LayerVariance& tilt() { return tilt_; }
  LayerVariance& heading() { return heading_; }

 private:
  LayerVariance tilt_;
  LayerVariance heading_;
};

// What the passes keep per accepted sample, as compactly as the combination allows: an hour at
// 1 kHz is 3.6 million of each, and every page of them costs a fault on first touch (64 + 24 bytes
// instead of 88 + 40: an hour's smoothing went from 1007 to 874 ns a sample,
// bench/offline_bench.cpp; with bulk_allocator.hpp's huge pages and no zeroing, from about 800 to
// 630). The forward pass's orientation, which the combination differences against, is kept in double; the backward pass's in float (6e-8 of a unit quaternion, 1e-5°), and
// the rate and bias (outputs only) in float.

/// A unit quaternion as four unaligned numbers (Eigen's own would pad the points to 16 bytes).
template <typename T>
struct PackedQuat {
  T w, x, y, z;
  static PackedQuat of(const Quat& q) {
    return {static_cast<T>(q.w()), static_cast<T>(q.x()), static_cast<T>(q.y()), static_cast<T>(q.z())};
  }
  Quat unpacked() const { return Quat(static_cast<double>(w), static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)); }
};

/// What the forward pass keeps per accepted sample (the estimate, its readings left in the samples).
struct ForwardPoint {
  PackedQuat<double> q_world_body;
  Eigen::Vector3f omega_body_rad_s;
  Eigen::Vector3f gyro_bias_rad_s;
  std::uint32_t status;
};

/// What the backward pass keeps per accepted sample.
struct BackwardPoint {
  PackedQuat<float> q_world_body;
  float tilt_variance;
  float heading_variance;
};

/// log(q) for a unit q with w >= 0: the rotation vector. The combination's q is almost always
/// within a degree of identity, where θ/sin(θ/2) = 2 asin(s)/s is its series in s² = sin²(θ/2)
/// (to s⁶: relative error below 1e-11 for s < 0.01).
Vec3 log_small(const Quat& q) {
  const Vec3 v = q.vec();
  const double s2 = v.squaredNorm();
  if (s2 < 1e-4) return (2.0 * (1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0)))) * v;
  return log_rotation_vector(q);
}

/// The positions of the samples the tracker will accept (its input guard's admission rule, which
/// only the gyro and the time enter: the same on remapped samples). Both passes run over exactly these.
BulkVector<std::uint32_t> accepted_positions(std::span<const ImuSample> samples) {
  BulkVector<std::uint32_t> out;
  out.reserve(samples.size());
  std::optional<std::int64_t> last_ns;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (InputGuard::admission(samples[k], last_ns) != InputGuard::Admission::kAccepted) continue;
    out.push_back(static_cast<std::uint32_t>(k));
    last_ns = samples[k].timestamp_ns;
  }
  return out;
}

/// The field reference the tracker's detector holds (mag_disturbance.hpp); nullopt for a filter
/// without one, or none learnt.
std::optional<FieldReference> field_reference(const Tracker& tracker) {
  const auto* layered = dynamic_cast<const LayeredFilter*>(&tracker.filter());
  if (!layered || !layered->params().mag_rejection) return std::nullopt;
  const MagDisturbanceState& s = layered->mag_detector().state();
  if (!(s.reference_norm_uT > 0.0)) return std::nullopt;
  return FieldReference{s.reference_norm_uT, s.reference_sin_dip};
}

double seconds_between(std::int64_t a_ns, std::int64_t b_ns) { return 1e-9 * static_cast<double>(b_ns - a_ns); }

}  // namespace

std::optional<std::string> offline_params_error(const OfflineParams& params) {
  if (!(params.initial_variance >= 1.0)) return "initial_variance must be >= 1";
  if (!(params.max_field_lag_s >= 0.0 && params.max_field_lag_s <= kMaxFieldLag_s))
    return "max_field_lag_s must be in [0, " + std::to_string(kMaxFieldLag_s) + "]";
  if (params.tracker.gap_threshold_s)
    if (auto error = gap_threshold_error(*params.tracker.gap_threshold_s)) return "gap threshold " + *error;
  if (!make_filter(params.tracker)) return "unknown filter '" + params.tracker.filter + "'";
  return std::nullopt;
}

TrackerCounters smooth_offline(std::span<const ImuSample> samples, const OfflineParams& params,
                               const OfflineSink& sink) {
  if (const auto error = offline_params_error(params)) throw std::invalid_argument(*error);
  if (samples.size() > UINT32_MAX) throw std::invalid_argument("more than 2^32 samples");
  const LayerTaus taus = layer_taus(params.tracker);
  const std::optional<double> lead_s = params.tracker.layered.output_lead_s;
  TrackerConfig config = params.tracker;
  config.layered.output_lead_s.reset();  // applied once, to the combination
  config.initial_q_world_body.reset();

  const BulkVector<std::uint32_t> accepted = accepted_positions(samples);
  const std::size_t n = accepted.size();
  // Every field reading moves to the row it was measured at (field_lag.hpp): row j carries the
  // reading lag rows later, between rows interpolated linearly (the nearer one where only one of
  // the two has a reading), the last rows none.
  const double lag = params.max_field_lag_s > 0.0 ? estimate_field_lag_rows(samples, accepted, params.max_field_lag_s) : 0.0;
  const auto lag_rows = static_cast<std::ptrdiff_t>(std::floor(lag));
  const double lag_fraction = lag - static_cast<double>(lag_rows);
  const auto field_at = [&](std::ptrdiff_t i) -> const std::optional<Vec3>* {
    return i >= 0 && i < static_cast<std::ptrdiff_t>(n) ? &samples[accepted[static_cast<std::size_t>(i)]].mag_uT : nullptr;
  };
  const auto field_of = [&](std::size_t j) -> std::optional<Vec3> {
    const auto i = static_cast<std::ptrdiff_t>(j) + lag_rows;
    const std::optional<Vec3>* a = field_at(i);
    const std::optional<Vec3>* b = lag_fraction > 0.0 ? field_at(i + 1) : nullptr;
    const bool has_a = a && a->has_value(), has_b = b && b->has_value();
    if (has_a && has_b) return (1.0 - lag_fraction) * **a + lag_fraction * **b;
    if (has_a && (lag_fraction <= 0.5 || !b)) return *a;
    if (has_b && lag_fraction > 0.5) return *b;
    return std::nullopt;
  };
  const bool moves_field = lag != 0.0;

  // Each pass writes its points before they are read: forward[j] where matched[j], backward[j] for every j.
  BulkVector<ForwardPoint> forward(n);
  Estimate forward_end;  // the forward pass's last estimate
  BulkVector<std::uint8_t> forward_flags(n, 0);
  BulkVector<std::uint8_t> backward_flags(n, 0);
  std::vector<bool> matched(n, false);
  BulkVector<BackwardPoint> backward(n);
  // Field readings a pass leaves out: those the other pass's detector called disturbed (second round).
  BulkVector<std::uint8_t> skip_forward(n, 0), skip_backward(n, 0);
  Tracker tracker(config);
  // For the backward pass (below): readings shifted by one sample, time mirrored.
  const bool shift = config.filter == "layered" && config.layered.rates_are_interval_means;
  const std::int64_t mirror_ns = n ? samples[accepted.front()].timestamp_ns + samples[accepted.back()].timestamp_ns : 0;
  // Round 0: both passes with every field reading. A detector trips only once the field has left
  // its tolerance, so the readings on the way into a disturbance correct the heading of the pass
  // that meets them first; the other pass, coming out of the disturbance there, still holds the
  // field off (min_undisturbed_s) and calls them disturbed. Where the two disagree, round 1 runs
  // both passes again, each without the readings the other called disturbed: a disturbance one
  // side sees is one for both (BROAD trial 33, a magnet brought to the sensor and taken away: the
  // passes came out with +2.2° and +2.9° of heading error, which the combination kept).
  for (int round = 0; round < 2; ++round) {
    if (round == 1) {
      bool disagree = false;
      for (std::size_t j = 0; j < n; ++j) {
        const auto verdict = [](std::uint8_t f) { return (f & kFieldDisturbed) && !(f & kNoVerdict); };
        skip_forward[j] = verdict(backward_flags[j]) ? 1 : 0;
        skip_backward[j] = verdict(forward_flags[j]) ? 1 : 0;
        disagree = disagree || skip_forward[j] != skip_backward[j];
      }
      if (!disagree) break;
      tracker = Tracker(config);
      std::fill(matched.begin(), matched.end(), false);
      std::fill(forward_flags.begin(), forward_flags.end(), std::uint8_t{0});
      std::fill(backward_flags.begin(), backward_flags.end(), std::uint8_t{0});
    }
    // Forward pass, as online, over every sample (its counters are the result's).
    {
      std::size_t j = 0;
      std::int64_t last_mag_ns = INT64_MIN;
      StartUp start_up;
      for (std::size_t k = 0; k < samples.size(); ++k) {
        while (j < n && accepted[j] < k) ++j;
        const bool foreseen = j < n && accepted[j] == k;
        std::optional<Estimate> e;
        if ((moves_field || round > 0) && foreseen) {
          ImuSample moved = samples[k];
          moved.mag_uT = skip_forward[j] ? std::nullopt : field_of(j);
          e = tracker.update(moved);
        } else {
          e = tracker.update(samples[k]);
        }
        if (!e) continue;
        if (!foreseen) continue;  // not foreseen: left out (never expected)
        forward[j] = {PackedQuat<double>::of(e->q_world_body), e->omega_body_rad_s.cast<float>(),
                      e->gyro_bias_rad_s.cast<float>(), e->status};
        if (j + 1 == n) forward_end = *e;  // the backward pass starts here, in full precision
        forward_flags[j] = start_up.mark(pass_flags(*e, last_mag_ns));
        matched[j] = true;
      }
    }
    if (n == 0) return tracker.counters();

    // Backward pass, over the accepted samples in reverse, from the forward pass's state at the end
    // (orientation, bias, field reference: it starts converged and in the same heading frame, which
    // matters in 6D). An interval-mean reading belongs to the interval that ends at it; in reverse,
    // the interval that ends at sample k is the one that ends at k + 1 going forward, so sample k
    // carries k + 1's readings.
    {
      TrackerConfig backward_config = config;
      backward_config.initial_q_world_body = forward_end.q_world_body;
      backward_config.gyro_bias.initial_rad_s = -forward_end.gyro_bias_rad_s;
      backward_config.layered.mag.initial_reference = field_reference(tracker);
      Tracker reverse(backward_config);
      PassVariance variance(taus, params.initial_variance);
      std::int64_t last_mag_ns = INT64_MIN;
      StartUp start_up;
      std::optional<std::int64_t> previous_ns;
      for (std::size_t j = n; j-- > 0;) {
        const ImuSample& here = samples[accepted[j]];
        const std::size_t from_j = shift && j + 1 < n ? j + 1 : j;
        const ImuSample& from = samples[accepted[from_j]];
        ImuSample r;
        r.timestamp_ns = mirror_ns - here.timestamp_ns;
        r.gyro_rad_s = -from.gyro_rad_s;
        r.accel_m_s2 = from.accel_m_s2;
        r.mag_uT = skip_backward[from_j] ? std::nullopt : field_of(from_j);
        const auto e = reverse.update(r);
        if (!e) {
          backward[j] = {PackedQuat<float>::of(Quat::Identity()), INFINITY, INFINITY};  // this sample trusts the forward pass
          continue;
        }
        backward_flags[j] = start_up.mark(pass_flags(*e, last_mag_ns));
        variance.step(backward_flags[j], forward_flags[j], previous_ns ? seconds_between(*previous_ns, e->timestamp_ns) : 0.0);
        previous_ns = e->timestamp_ns;
        backward[j] = {PackedQuat<float>::of(e->q_world_body), static_cast<float>(variance.tilt().value()),
                       static_cast<float>(variance.heading().value())};
      }
    }
  }

  // The combination, forward in time, with the forward pass's variance.
  const BodyFromSensor body_from_sensor(config.axis_remap, config.mounting);
  PassVariance variance(taus, params.initial_variance);
  for (std::size_t j = 0; j < n; ++j) {
    if (!matched[j]) continue;
    const ImuSample& s = samples[accepted[j]];
    const ForwardPoint& f = forward[j];
    variance.step(forward_flags[j], backward_flags[j], j > 0 ? seconds_between(samples[accepted[j - 1]].timestamp_ns, s.timestamp_ns) : 0.0);
    Estimate e;
    e.timestamp_ns = s.timestamp_ns;
    const Quat q_forward = f.q_world_body.unpacked();
    e.q_world_body = q_forward;
    e.omega_body_rad_s = f.omega_body_rad_s.cast<double>();
    e.gyro_bias_rad_s = f.gyro_bias_rad_s.cast<double>();
    e.status = f.status;
    if (forward_flags[j] & kHasAccel) e.accel_m_s2 = body_from_sensor.apply(*s.accel_m_s2);
    if (forward_flags[j] & kHasMag) e.mag_uT = body_from_sensor.apply(*field_of(j));
    const BackwardPoint& b = backward[j];
    if (std::isfinite(b.tilt_variance)) {
      const double pf_tilt = variance.tilt().value();
      const double pf_heading = variance.heading().value();
      const double w_tilt = pf_tilt / (pf_tilt + b.tilt_variance);
      const double w_heading = pf_heading / (pf_heading + b.heading_variance);
      Quat d = b.q_world_body.unpacked() * q_forward.conjugate();
      if (d.w() < 0.0) d.coeffs() = -d.coeffs();
      const Vec3 v = log_small(d);
      e.q_world_body =
          (exp_rotation_vector_fast(Vec3(w_tilt * v.x(), w_tilt * v.y(), w_heading * v.z())) * q_forward)
              .normalized();
    }
    if (lead_s) e.q_world_body = (e.q_world_body * exp_rotation_vector_fast(e.omega_body_rad_s * *lead_s)).normalized();
    sink(accepted[j], e);
  }
  return tracker.counters();
}

std::vector<Estimate> smooth_offline(std::span<const ImuSample> samples, const OfflineParams& params,
                                     TrackerCounters* counters) {
  std::vector<Estimate> out;
  out.reserve(samples.size());
  const TrackerCounters c = smooth_offline(samples, params, [&out](std::size_t, const Estimate& e) { out.push_back(e); });
  if (counters) *counters = c;
  return out;
}

}  // namespace imud::fusion
