#pragma once
// Magnetic disturbance detection from the field's norm and dip angle, and the heading gain policy.
//
// The norm ‖m‖ and the dip (angle of the field below the horizontal, from the tilt estimate) are
// low-passed briefly (current_tau_s) and compared with a reference field. The dip is kept as its
// sine; the angle tolerance is applied to it to first order, |Δ sin dip| < tol · cos(dip_ref). Within tolerance for
// min_undisturbed_s in a row, the field is undisturbed and the reference follows it slowly
// (reference_tau_s). Outside, it is disturbed: the heading correction is switched off and the gyro
// carries the heading alone, for at most max_rejection_s (a budget, refilled at rejection_factor
// times the rate while undisturbed); past the budget the field is used at 1/rejection_factor gain,
// so a permanently changed field cannot leave the heading uncorrected forever.
// New field: a candidate reference tracks any field that stays self-consistent; once it has been
// consistent for new_field_s of real rotation (gyro rate ≥ new_field_min_rate_rad_s, so a magnet
// next to a still sensor is not learned), it becomes the reference. With no reference yet,
// new_field_first_s suffice, with or without rotation (first_field_at_rest), and until then the
// field is used at reduced gain.
// This is the disturbance logic published with VQF (Laidig and Seel 2023), in imud's own form.

#include <cstdint>
#include <optional>

namespace imud::fusion {

/// A reference field: its norm and the sine of its dip (positive down).
struct FieldReference {
  double norm_uT = 0.0;
  double sin_dip = 0.0;
};

struct MagDisturbanceParams {
  /// Low-pass of norm and dip before the tests [s]; default 0.05.
  double current_tau_s = 0.05;
  /// Time constant of the reference following an undisturbed field [s]; default 20.
  double reference_tau_s = 20.0;
  /// Norm tolerance, relative to the reference norm; default 0.1.
  double norm_tolerance = 0.1;
  /// Dip tolerance [rad]; default 10°.
  double dip_tolerance_rad = 10.0 * 0.017453292519943295;
  /// Undisturbed time before the field is trusted again [s]; default 0.5.
  double min_undisturbed_s = 0.5;
  /// Rotation time before a consistent new field becomes the reference [s]; default 20.
  double new_field_s = 20.0;
  /// The same for the first reference [s]; default 5.
  double new_field_first_s = 5.0;
  /// The first reference may be learned without rotation (e.g. over a start-up rest); default
  /// true. A field that is not the earth's there is replaced later as any changed field is.
  bool first_field_at_rest = true;
  /// Gyro rate that counts as rotation for new_field_s [rad/s]; default 20 °/s.
  double new_field_min_rate_rad_s = 20.0 * 0.017453292519943295;
  /// Longest time the field is ignored in one go [s]; default 60.
  double max_rejection_s = 60.0;
  /// Gain divisor past the budget, and refill rate of the budget; default 2.
  double rejection_factor = 2.0;
  /// A reference known beforehand (the offline smoother's backward pass starts at the end of a
  /// recording with the field the start of it showed): the detector starts with it, with a full
  /// rejection budget, instead of learning the first one. nullopt (default): learnt.
  std::optional<FieldReference> initial_reference;
};

struct MagDisturbanceState {
  double norm_lp_uT = 0.0;
  double sin_dip_lp = 0.0;
  bool has_lp = false;
  double reference_norm_uT = 0.0;  // 0: no reference yet
  double reference_sin_dip = 0.0;
  double candidate_norm_uT = -1.0;
  double candidate_sin_dip = 0.0;
  double candidate_s = 0.0;
  double undisturbed_s = 0.0;
  double rejected_s = 0.0;
  bool disturbed = true;
};

class MagDisturbanceDetector {
 public:
  explicit MagDisturbanceDetector(const MagDisturbanceParams& params = {});

  void reset();
  /// One field reading: its norm, the sine of its dip (positive down) and the squared gyro rate
  /// [rad²/s²] (squares and sines: no sqrt or asin on the per-sample path). Returns the factor (0,
  /// 1/rejection_factor or 1) for the heading gain.
  double update(double norm_uT, double sin_dip, double rate2_rad2_s2, double dt_s);

  bool disturbed() const { return state_.disturbed; }
  const MagDisturbanceState& state() const { return state_; }
  void set_state(const MagDisturbanceState& s) { state_ = s; }

 private:
  bool consistent(double norm_ref, double sin_dip_ref) const;

  MagDisturbanceParams params_;
  double cached_dt_s_ = -1.0;
  double current_alpha_ = 1.0;
  double reference_alpha_ = 0.0;
  double min_rate2_ = 0.0;
  MagDisturbanceState state_;
};

}  // namespace imud::fusion
