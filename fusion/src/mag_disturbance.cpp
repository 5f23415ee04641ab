#include "imud/fusion/mag_disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

MagDisturbanceDetector::MagDisturbanceDetector(const MagDisturbanceParams& params)
    : params_(params), min_rate2_(params.new_field_min_rate_rad_s * params.new_field_min_rate_rad_s) {
  reset();
}

void MagDisturbanceDetector::reset() {
  state_ = MagDisturbanceState{};
  // Start with a full budget spent: until a reference exists the field is used at reduced gain.
  state_.rejected_s = params_.max_rejection_s;
  if (params_.initial_reference && params_.initial_reference->norm_uT > 0.0) {
    state_.reference_norm_uT = params_.initial_reference->norm_uT;
    state_.reference_sin_dip = params_.initial_reference->sin_dip;
    state_.rejected_s = 0.0;
  }
}

bool MagDisturbanceDetector::consistent(double norm_ref, double sin_dip_ref) const {
  if (!(std::abs(state_.norm_lp_uT - norm_ref) < params_.norm_tolerance * norm_ref)) return false;
  // |Δ dip| < tol  ⇔  |Δ sin dip| < tol · cos dip, to first order; squared, no sqrt needed.
  const double d = state_.sin_dip_lp - sin_dip_ref;
  const double tol = params_.dip_tolerance_rad;
  return d * d < tol * tol * (1.0 - sin_dip_ref * sin_dip_ref);
}

double MagDisturbanceDetector::update(double norm_uT, double sin_dip, double rate2_rad2_s2,
                                      double dt_s) {
  if (dt_s != cached_dt_s_ && dt_s > 0.0) {
    cached_dt_s_ = dt_s;
    current_alpha_ = params_.current_tau_s > 0.0 ? -std::expm1(-dt_s / params_.current_tau_s) : 1.0;
    reference_alpha_ = -std::expm1(-dt_s / params_.reference_tau_s);
  }
  MagDisturbanceState& s = state_;
  if (!s.has_lp) {
    s.norm_lp_uT = norm_uT;
    s.sin_dip_lp = sin_dip;
    s.has_lp = true;
  } else {
    s.norm_lp_uT += current_alpha_ * (norm_uT - s.norm_lp_uT);
    s.sin_dip_lp += current_alpha_ * (sin_dip - s.sin_dip_lp);
  }

  if (s.reference_norm_uT > 0.0 && consistent(s.reference_norm_uT, s.reference_sin_dip)) {
    s.undisturbed_s += dt_s;
    if (s.undisturbed_s >= params_.min_undisturbed_s) {
      s.disturbed = false;
      s.reference_norm_uT += reference_alpha_ * (s.norm_lp_uT - s.reference_norm_uT);
      s.reference_sin_dip += reference_alpha_ * (s.sin_dip_lp - s.reference_sin_dip);
    }
  } else {
    s.undisturbed_s = 0.0;
    s.disturbed = true;
  }

  if (s.candidate_norm_uT > 0.0 && consistent(s.candidate_norm_uT, s.candidate_sin_dip)) {
    const bool first = s.reference_norm_uT == 0.0;
    // The first reference needs no rotation when first_field_at_rest: there is nothing better to
    // compare with, and a start-up rest is the best look at the field there is.
    if (rate2_rad2_s2 >= min_rate2_ || (first && params_.first_field_at_rest))
      s.candidate_s += dt_s;
    s.candidate_norm_uT += reference_alpha_ * (s.norm_lp_uT - s.candidate_norm_uT);
    s.candidate_sin_dip += reference_alpha_ * (s.sin_dip_lp - s.candidate_sin_dip);
    if (s.disturbed && (s.candidate_s >= params_.new_field_s ||
                        (first && s.candidate_s >= params_.new_field_first_s))) {
      s.reference_norm_uT = s.candidate_norm_uT;
      s.reference_sin_dip = s.candidate_sin_dip;
      s.disturbed = false;
      s.undisturbed_s = params_.min_undisturbed_s;
    }
  } else {
    s.candidate_s = 0.0;
    s.candidate_norm_uT = s.norm_lp_uT;
    s.candidate_sin_dip = s.sin_dip_lp;
  }

  if (!s.disturbed) {
    s.rejected_s = std::max(0.0, s.rejected_s - params_.rejection_factor * dt_s);
    return 1.0;
  }
  if (s.rejected_s <= params_.max_rejection_s) {
    s.rejected_s += dt_s;
    return 0.0;
  }
  return 1.0 / params_.rejection_factor;
}

}  // namespace imud::fusion
