#pragma once
// Every sample of a recorded file, as `imuctl fuse` reads it: an imud raw capture or a MAVLink
// telemetry log through the replay driver, anything else as an IMU CSV file (EuRoC / TUM-VI, the
// recorder's CSV, optional magnetometer columns). For the commands that need the whole file at once.
#include "imud/fusion/imu_sample.hpp"

#include <string>
#include <vector>

namespace imud::imuctl {

/// Throws formats::FormatError for a malformed CSV file.
std::vector<fusion::ImuSample> read_sample_file(const std::string& path);

}  // namespace imud::imuctl
