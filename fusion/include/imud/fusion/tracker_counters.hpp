#pragma once
// Counts of every input the tracker dropped or handled by a rule, so that bad input shows up in the
// status and in summaries instead of in the orientation.

#include <cstdint>

namespace imud::fusion {

struct TrackerCounters {
  std::uint64_t samples_in = 0;           // every update() call
  std::uint64_t samples_accepted = 0;     // produced an estimate

  // Dropped samples (update() returned nullopt).
  std::uint64_t dropped_nonfinite_gyro = 0;   // NaN/Inf in any gyro component
  std::uint64_t dropped_implausible_gyro = 0; // a gyro component beyond kImplausibleGyroRadS
  std::uint64_t dropped_duplicate_time = 0;   // timestamp equal to the last accepted one
  std::uint64_t dropped_backward_time = 0;    // timestamp before the last accepted one

  // Handled, sample kept.
  std::uint64_t accel_nonfinite = 0;      // accelerometer NaN/Inf: treated as absent for this sample
  std::uint64_t mag_nonfinite = 0;        // magnetometer NaN/Inf: treated as absent for this sample
  std::uint64_t accel_implausible = 0;    // beyond kImplausibleAccelMS2: treated as absent
  std::uint64_t mag_implausible = 0;      // beyond kImplausibleMagUT: treated as absent
  std::uint64_t gaps = 0;                 // steps longer than the gap threshold: not integrated
  std::uint64_t long_steps = 0;           // rows lost but no gap: bridged (InputGuard's long step)
  std::uint64_t gyro_saturated = 0;       // a gyro axis at its rail: integrated as measured, flagged
  std::uint64_t gyro_held = 0;            // gyro equal to its previous reading: no new reading
  std::uint64_t accel_held = 0;           // accelerometer equal to its previous reading: absent
  std::uint64_t mag_held = 0;             // magnetometer equal to its previous reading: absent
  std::uint64_t accel_saturated = 0;      // not used for correction, flagged
  std::uint64_t mag_saturated = 0;        // not used for correction, flagged
  std::uint64_t accel_rejected = 0;       // filter did not use the accelerometer (not ~1 g, …)
  std::uint64_t mag_disturbed = 0;        // filter did not use the magnetometer (norm or dip off)
  std::uint64_t rest_samples = 0;         // samples the rest detector called still

  std::uint64_t dropped() const {
    return dropped_nonfinite_gyro + dropped_implausible_gyro + dropped_duplicate_time + dropped_backward_time;
  }
};

}  // namespace imud::fusion
