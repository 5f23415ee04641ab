#pragma once
// The real x-IMU3 recording in tests/data/real/ximu3 (x-io's Fusion example data, 100 Hz: time s,
// gyro °/s, accelerometer g, magnetometer µT) as tracker samples in SI units.

#include "imud/fusion/imu_sample.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace imud::fusion::testing {

inline const std::string kXimu3Csv = std::string(IMUD_SOURCE_DIR) + "/tests/data/real/ximu3/fusion_sensor_data.csv";

/// The recording's samples; the magnetometer only on samples k with k % mag_every == mag_phase
/// (an x-IMU3 sends its magnetometer at a fraction of the gyro rate; the file repeats the last
/// reading on every row).
inline std::vector<ImuSample> load_ximu3(int mag_every = 1, int mag_phase = 0) {
  std::ifstream in(kXimu3Csv);
  if (!in) throw std::runtime_error("cannot open " + kXimu3Csv);
  std::string line;
  std::getline(in, line);  // header
  constexpr double kRadPerDeg = 0.017453292519943295;
  std::vector<ImuSample> out;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double v[10];
    for (double& x : v) {
      std::string f;
      if (!std::getline(fields, f, ',')) throw std::runtime_error("short row in " + kXimu3Csv + ": " + line);
      x = std::stod(f);
    }
    ImuSample s;
    s.timestamp_ns = std::llround(v[0] * 1e9);
    s.gyro_rad_s = Eigen::Vector3d(v[1], v[2], v[3]) * kRadPerDeg;
    s.accel_m_s2 = Eigen::Vector3d(v[4], v[5], v[6]) * kStandardGravity_m_s2;
    if (static_cast<int>(out.size() % static_cast<std::size_t>(mag_every)) == mag_phase)
      s.mag_uT = Eigen::Vector3d(v[7], v[8], v[9]);
    out.push_back(s);
  }
  return out;
}

}  // namespace imud::fusion::testing
