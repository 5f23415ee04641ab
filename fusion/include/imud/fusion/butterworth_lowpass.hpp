#pragma once
// Second-order Butterworth low-pass over N channels, for signals sampled one step at a time.
//
// Time constant τ: the cutoff is f_c = √2 / (2π τ), which makes the filter's step response settle
// about as fast as a first-order filter of time constant τ while rolling off at −40 dB/decade, so
// kinetic accelerations are attenuated more strongly for the same lag (the choice VQF makes for its
// accelerometer filter). Coefficients come from the bilinear transform with prewarping:
//   C = tan(π f_c Δt),  D = C² + √2 C + 1,
//   b0 = b2 = C² / D,  b1 = 2 b0,  a1 = 2 (C² − 1) / D,  a2 = (C² − √2 C + 1) / D,
// run in transposed direct form II (two state vectors). Start-up: for the first τ seconds the output
// is the running mean of the inputs (a biquad started from a single sample would remember its noise);
// after that the biquad takes over from the steady state of that mean.
//
// The coefficients may change from one step to the next (another interval, another time constant).
// The two state vectors of this form hold, for a constant input x, (b1 + b2 − a1 − a2) x and
// (b2 − a2) x, nearly +x and −x whatever the coefficients, their difference of the order of the
// cutoff: switched as they are from τ = 3 s to 1 s at 100 Hz, a constant input came out at 58 %
// of itself 0.6 s later and at 233 % 2.4 s after switching back, and a direction that had just
// changed came out turned by several times its change. So when the coefficients change, the state
// is moved by the difference of the two steady states at the current output: a constant passes the
// switch unchanged, and what the state holds beyond the steady state (the recent change) is kept.

#include <Eigen/Core>

#include <cmath>

namespace imud::fusion {

struct ButterworthCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  /// The two states per unit of a constant input: b1 + b2 − a1 − a2 and b2 − a2.
  double steady_s1 = 0.0, steady_s2 = 0.0;
};

/// Coefficients for time constant tau_s > 0 at step dt_s > 0.
inline ButterworthCoefficients butterworth_coefficients(double tau_s, double dt_s) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kSqrt2 = 1.4142135623730951;
  const double fc_hz = kSqrt2 / (2.0 * kPi * tau_s);
  const double c = std::tan(kPi * fc_hz * dt_s);
  const double d = c * c + kSqrt2 * c + 1.0;
  ButterworthCoefficients k;
  k.b0 = c * c / d;
  k.b1 = 2.0 * k.b0;
  k.b2 = k.b0;
  k.a1 = 2.0 * (c * c - 1.0) / d;
  k.a2 = (c * c - kSqrt2 * c + 1.0) / d;
  k.steady_s1 = k.b1 + k.b2 - k.a1 - k.a2;
  k.steady_s2 = k.b2 - k.a2;
  return k;
}

/// Everything a low-pass remembers: its output, the biquad's two state vectors, and how far the
/// running-mean start-up has come. Plain values, so a filter's state can be saved and restored.
template <int N>
struct ButterworthState {
  using Vec = Eigen::Matrix<double, N, 1>;
  Vec output = Vec::Zero();
  Vec s1 = Vec::Zero();  // transposed direct form II
  Vec s2 = Vec::Zero();
  unsigned long samples = 0;  // inputs averaged so far in the running-mean phase
  double elapsed_s = 0.0;     // time covered by those inputs
  double steady_s1 = 0.0;     // of the coefficients the biquad ran with last (ButterworthCoefficients)
  double steady_s2 = 0.0;
};

template <int N>
class ButterworthLowpass {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using State = ButterworthState<N>;

  /// Forgets everything: the next input starts the running-mean phase.
  void reset() { s_ = State{}; }

  /// One input x over a step of dt_s with coefficients k (for this dt); tau_s ends the mean phase.
  const Vec& update(const Vec& x, double dt_s, double tau_s, const ButterworthCoefficients& k) {
    if (s_.elapsed_s < tau_s) {
      ++s_.samples;
      s_.elapsed_s += dt_s;
      s_.output += (x - s_.output) / static_cast<double>(s_.samples);
      if (s_.elapsed_s >= tau_s) {
        // Steady state of the biquad for a constant input equal to the mean (its DC gain is 1).
        s_.s2 = k.steady_s2 * s_.output;
        s_.s1 = k.steady_s1 * s_.output;
        s_.steady_s1 = k.steady_s1;
        s_.steady_s2 = k.steady_s2;
      }
      return s_.output;
    }
    if (k.steady_s1 != s_.steady_s1 || k.steady_s2 != s_.steady_s2) {
      // New coefficients: the state moves from the old steady state to the new one at the output.
      s_.s1 += (k.steady_s1 - s_.steady_s1) * s_.output;
      s_.s2 += (k.steady_s2 - s_.steady_s2) * s_.output;
      s_.steady_s1 = k.steady_s1;
      s_.steady_s2 = k.steady_s2;
    }
    s_.output = k.b0 * x + s_.s1;
    s_.s1 = k.b1 * x - k.a1 * s_.output + s_.s2;
    s_.s2 = k.b2 * x - k.a2 * s_.output;
    return s_.output;
  }

  const Vec& output() const { return s_.output; }
  bool has_output() const { return s_.samples > 0; }
  /// The running-mean phase is over (the biquad runs).
  bool settled(double tau_s) const { return s_.elapsed_s >= tau_s; }

  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }

 private:
  State s_;
};

}  // namespace imud::fusion
