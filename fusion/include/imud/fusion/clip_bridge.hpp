#pragma once
// The rotation a clipped gyro did not report. While an axis is pinned at its rail the true rate is
// above it by an unknown amount; the motion is smooth, so the rate across the clip is bridged by the
// cubic Hermite segment that leaves the rail's level with the slope the readings had before the clip
// and comes back to it with the slope they have after. Its area above the rail, over a clip of
// length T between the crossings with entry slope m0 and exit slope m1, is
//   ∫ (ω − rail) dt = T² (m0 − m1) / 12
// (the Hermite integral T (p0 + p1)/2 + T² (m0 − m1)/12 with p0 = p1 = rail; exact for a parabolic
// peak, whose slopes are ±a T: a T³ / 6). The crossings are where the straight lines through the
// readings beside the clip reach the rail. The bridge is only laid when the slopes show a peak
// (rising into the rail, falling out of it, seen from the rail's side); otherwise nothing is added.
// The missed rotation is known one reading after the clip ends (the exit slope needs two readings).
//
// Where it is laid matters as much as how much it is: while one axis is pinned the body keeps
// turning about the others (several rad/s on a swinging or shaken device), so a missed rotation of
// 0.1 rad about the body's axis as it was mid-clip is not the same rotation about that axis at the
// clip's end (the difference is of the order of the missed angle times the angle turned meanwhile,
// a few degrees). The bridge therefore keeps the inertial orientation after each reading while a clip
// is open (ClipStep), and when the clip closes it integrates again from the orientation before it,
// each step's own rotation followed by the part of the Hermite segment's area that falls in that
// step. Two axes clipped at once are laid one after the other, each on the path the other's bridge
// already corrected. A clip longer than kMaxClipSteps readings is laid at once at its end.
//
// While the clip is open the path already carries a guess (predicted_missed_rad): each reading's
// step includes what the guess added since the previous one, so the orientation the filter
// corrects with gravity and the field during the clip is the guessed one, not one that lags by all
// the rail hides (up to 15° a clip on a swinging body). When the clip closes, the measured peak
// replaces the guess step by step: each step gets the Hermite segment's area in it less the guess
// it carried. A clip that closes with no peak to measure takes its guess back the same way.

#include "imud/fusion/rotation.hpp"

#include <array>
#include <vector>

namespace imud::fusion {

/// What the bridge remembers about one axis.
struct ClipAxisState {
  enum class Phase { free, clipped, exiting };
  Phase phase = Phase::free;
  int history = 0;            // unclipped readings in v1/v2 (0..2)
  double v1 = 0.0, t1 = 0.0;  // last unclipped reading [rad/s] and its time [s]
  double v2 = 0.0, t2 = 0.0;  // the one before
  double rail = 0.0;          // the clip's level [rad/s]
  double entry_slope = 0.0;   // toward the rail [rad/s²], > 0 for a peak
  double t_enter = 0.0;       // where the entry line reaches the rail [s]
  double t_last_clipped = 0.0;
  /// Curvature of the peaks bridged so far on this axis [rad/s³]: the mean of (m0 − m1) / T over
  /// the last few (kCurvatureMemory); 0 until one has been. For the prediction inside a clip.
  double peak_curvature = 0.0;
  double peak_curvature2 = 0.0;  // the same mean of its square [rad²/s⁶]
  double peak_area_rad = 0.0;    // the same mean of the bridged areas [rad]
  int peaks = 0;  // bridged so far, up to kCurvatureMemory
  double guessed_rad = 0.0;  // of the open clip's guess, what the path carries so far [rad, ± the rail's side]
};

/// Peaks the learnt curvature averages over (a running mean, then exponential over this many).
inline constexpr int kCurvatureMemory = 8;
/// The prediction inside a clip needs this many bridged peaks on the axis, whose curvatures agree
/// within kCurvatureSpread (standard deviation over mean): a motion that peaks through the rail
/// the same way swing after swing. A rate that sits at the rail (a spin just above full scale)
/// closes clips where the noise happens to leave it, with curvatures that differ by orders of
/// magnitude (the built-in tumbling at 2.95 rad/s: 0.12 to 290 rad/s³), and mostly gets none.
inline constexpr int kMinPeaksToPredict = 3;
inline constexpr double kCurvatureSpread = 1.0;
/// …and a prediction is never more than this many times the mean area of those peaks: a peak like
/// the ones before is no larger than they were, by much. Noise that leaves a rail the rate sits at
/// closes clips of a reading or two, whose small areas keep the guess as small.
inline constexpr double kMaxAreaFactor = 2.0;

/// The inertial orientation (q_inertial_body) after one reading of an open clip, and its time.
struct ClipStep {
  double t_s = 0.0;
  Quat q_inertial_body = Quat::Identity();
  Vec3 guess_rad = Vec3::Zero();  // the guess this step added [rad, body]
};

/// A clip longer than this many readings (4 s at 250 Hz, 1 s at 1 kHz) is laid at its end in one
/// rotation: a bridge over so long a span is a guess, and the path is not kept without bound.
inline constexpr std::size_t kMaxClipSteps = 1024;

struct ClipBridgeState {
  std::array<ClipAxisState, 3> axes{};
  double t_s = 0.0;  // time of the current reading since the first
  // The path through the open clips: the reading before the first clipped one, then every reading
  // until no clip is open. Empty when none is; `path_overflowed` once it outgrew kMaxClipSteps.
  std::vector<ClipStep> path;
  bool path_overflowed = false;
};

/// What one reading did to the bridge.
struct ClipBridgeUpdate {
  Vec3 missed_rad = Vec3::Zero();  // the rotation vector [rad, body] clips closed here missed
  /// q_after with the open clips' guess added and the clips closed here laid along the path.
  Quat q_inertial_body = Quat::Identity();
};

class ClipBridge {
 public:
  /// One new gyro reading (omega [rad/s, body], over the dt_s since the previous new reading), its
  /// clipped axes (bit i: axis i at its rail), and the inertial orientation at the previous reading
  /// (q_before, as this bridge returned it) and after this reading's step from there (q_after).
  /// The result's missed_rad is the rotation vector [rad, body] the clipped axes missed, non-zero
  /// on the reading that closes a clip; its orientation is q_after with what the guess of the open
  /// clips added over this reading, and on a closing reading the orientation the path through the
  /// clip reaches with the missed rotation laid where it happened in place of the guess.
  ClipBridgeUpdate update(const Vec3& omega_rad_s, double dt_s, unsigned clipped_axes, const Quat& q_before,
                          const Quat& q_after);
  /// Some axis is clipped or its clip is still to be closed.
  bool active() const;
  /// While a clip is open, the rotation vector [rad, body] it has probably hidden so far: the
  /// parabolic peak that leaves the rail with the entry slope m0 and has the curvature c of the
  /// peaks this axis has shown (kCurvatureMemory): excess m0 τ − c τ²/2 for τ ≤ 2 m0 / c since the
  /// entry crossing, then held, its area capped at kMaxAreaFactor times theirs. The motion's
  /// curvature at its peaks is what carries over from one swing to the next (a swing of amplitude
  /// A clipped at R peaks with curvature A w², nearly R w² for every clip of one motion, where the
  /// clip's length goes as √(A − R) and does not). Zero where nothing has been learnt, the peaks
  /// disagree (kMinPeaksToPredict, kCurvatureSpread) or the entry was no peak. update() adds it
  /// to the path as it grows and replaces it with the measured peak when the clip closes.
  Vec3 predicted_missed_rad() const;
  void reset();

  const ClipBridgeState& state() const { return s_; }
  void set_state(const ClipBridgeState& s) { s_ = s; }

 private:
  using Axis = ClipAxisState;
  using Phase = ClipAxisState::Phase;
  /// What one axis's reading closed.
  struct AxisClose {
    double area_rad = 0.0;   // the measured peak above the rail [rad, signed]; 0 when none
    double guess_rad = 0.0;  // the guess the path carried for it [rad, signed], now replaced
  };
  /// One axis's reading; on the reading that closes its clip, lays the measured area above the
  /// rail along the path in place of the guess (lay()) and says what it laid.
  AxisClose axis_update(int axis, double v, bool clipped);
  /// Integrates the path again with, in each step, the Hermite segment's area in it of a closed
  /// clip on `axis` between t_enter and t_exit (entry and exit slopes seen from the rail's side s;
  /// none when span_s is 0) less the guess that step carried on that axis; nothing when the path
  /// was not kept whole (the caller lays the clip at once).
  void lay(int axis, double s, double t_enter, double t_exit, double entry_slope, double exit_slope);

  ClipBridgeState s_;
};

}  // namespace imud::fusion
