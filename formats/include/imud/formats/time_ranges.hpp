#pragma once
// Time ranges as a CSV file, one inclusive "start_ns,end_ns" per line, '#' comments: BROAD's
// movement ranges (the rows `imuctl eval --movement` and imud.eval score).

#include "imud/fusion/metrics.hpp"

#include <string>
#include <vector>

namespace imud::formats {

/// Throws FormatError with the line number for a malformed line or a range with end < start.
std::vector<fusion::TimeRange> read_time_ranges(const std::string& path);

}  // namespace imud::formats
