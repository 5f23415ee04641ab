#include "imud/formats/time_ranges.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/formats/line_reader.hpp"
#include "imud/formats/number_text.hpp"

namespace imud::formats {

std::vector<fusion::TimeRange> read_time_ranges(const std::string& path) {
  LineReader lines(path);
  std::vector<fusion::TimeRange> ranges;
  std::string_view line;
  while (lines.next(line)) {
    if (line.empty() || line.front() == '#') continue;
    std::string_view f[2];
    const auto n = split_fields(line, ',', f, 2);
    const auto start = n == 2 ? parse_int64(f[0]) : std::nullopt;
    const auto end = n == 2 ? parse_int64(f[1]) : std::nullopt;
    if (!start || !end || *end < *start)
      throw FormatError(path, lines.line_number(), "expected 'start_ns,end_ns' with start <= end");
    ranges.push_back({*start, *end});
  }
  return ranges;
}

}  // namespace imud::formats
