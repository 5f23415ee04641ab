#include "imud/fusion/mag_disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace imud::fusion {

MagDisturbanceDetector::MagDisturbanceDetector(const MagDisturbanceParams& params) : params_(params) {
  reset();
}

void MagDisturbanceDetector::reset() {
  state_ = MagDisturbanceState{};
  // Start with a full budget spent: until a reference exists the field is used at reduced gain.
  state_.rejected_s = params_.max_rejection_s;
}

bool MagDisturbanceDetector::consistent(double norm_ref, double dip_ref) const {
  return std::abs(state_.norm_lp_uT - norm_ref) < params_.norm_tolerance * norm_ref &&
         std::abs(state_.dip_lp_rad - dip_ref) < params_.dip_tolerance_rad;
}

double MagDisturbanceDetector::update(double norm_uT, double dip_rad, double rate_rad_s, double dt_s) {
  if (dt_s != cached_dt_s_ && dt_s > 0.0) {
    cached_dt_s_ = dt_s;
    current_alpha_ = params_.current_tau_s > 0.0 ? -std::expm1(-dt_s / params_.current_tau_s) : 1.0;
    reference_alpha_ = -std::expm1(-dt_s / params_.reference_tau_s);
  }
  MagDisturbanceState& s = state_;
  if (!s.has_lp) {
    s.norm_lp_uT = norm_uT;
    s.dip_lp_rad = dip_rad;
    s.has_lp = true;
  } else {
    s.norm_lp_uT += current_alpha_ * (norm_uT - s.norm_lp_uT);
    s.dip_lp_rad += current_alpha_ * (dip_rad - s.dip_lp_rad);
  }

  if (s.reference_norm_uT > 0.0 && consistent(s.reference_norm_uT, s.reference_dip_rad)) {
    s.undisturbed_s += dt_s;
    if (s.undisturbed_s >= params_.min_undisturbed_s) {
      s.disturbed = false;
      s.reference_norm_uT += reference_alpha_ * (s.norm_lp_uT - s.reference_norm_uT);
      s.reference_dip_rad += reference_alpha_ * (s.dip_lp_rad - s.reference_dip_rad);
    }
  } else {
    s.undisturbed_s = 0.0;
    s.disturbed = true;
  }

  if (s.candidate_norm_uT > 0.0 && consistent(s.candidate_norm_uT, s.candidate_dip_rad)) {
    if (rate_rad_s >= params_.new_field_min_rate_rad_s) s.candidate_s += dt_s;
    s.candidate_norm_uT += reference_alpha_ * (s.norm_lp_uT - s.candidate_norm_uT);
    s.candidate_dip_rad += reference_alpha_ * (s.dip_lp_rad - s.candidate_dip_rad);
    const bool first = s.reference_norm_uT == 0.0;
    if (s.disturbed && (s.candidate_s >= params_.new_field_s ||
                        (first && s.candidate_s >= params_.new_field_first_s))) {
      s.reference_norm_uT = s.candidate_norm_uT;
      s.reference_dip_rad = s.candidate_dip_rad;
      s.disturbed = false;
      s.undisturbed_s = params_.min_undisturbed_s;
    }
  } else {
    s.candidate_s = 0.0;
    s.candidate_norm_uT = s.norm_lp_uT;
    s.candidate_dip_rad = s.dip_lp_rad;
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
