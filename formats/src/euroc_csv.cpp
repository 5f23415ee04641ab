#include "imud/formats/euroc_csv.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/formats/number_text.hpp"
#include "imud/formats/valid_range.hpp"

#include <limits>

namespace imud::formats {

namespace {
constexpr std::size_t kMaxFields = 10;
}  // namespace

EurocCsvReader::EurocCsvReader(const std::string& path, CsvReadOptions options)
    : lines_(path), options_(options) {}

std::string EurocCsvReader::parse_line(std::string_view line, fusion::ImuSample& sample) const {
  std::string_view f[kMaxFields];
  const std::size_t n = split_fields(line, ',', f, kMaxFields);
  if (n != 7 && n != 10) return "expected 7 or 10 comma-separated columns, found " + std::to_string(n);
  const auto t = parse_int64(f[0]);
  if (!t) return "timestamp [ns] is not an integer: '" + std::string(f[0]) + "'";
  if (auto out_of_range = range_error("timestamp [ns]", *t, kTimestampNsRange)) return *out_of_range;
  double v[9];
  for (std::size_t k = 1; k < n; ++k) {
    const auto d = parse_double(f[k]);
    if (!d) return "column " + std::to_string(k + 1) + " is not a number: '" + std::string(f[k]) + "'";
    v[k - 1] = *d;
  }
  sample = fusion::ImuSample{};
  sample.timestamp_ns = *t;
  sample.gyro_rad_s = {v[0], v[1], v[2]};
  sample.accel_m_s2 = Eigen::Vector3d{v[3], v[4], v[5]};
  if (n == 10) sample.mag_uT = Eigen::Vector3d{v[6], v[7], v[8]};
  return {};
}

bool EurocCsvReader::next(fusion::ImuSample& sample) {
  std::string_view line;
  while (lines_.next(line)) {
    if (line.empty() || line.front() == '#') continue;
    if (lines_.last_line_unterminated()) {
      // Cut short by a crash or a full disk: whatever it holds may be a number cut in the middle,
      // so it is skipped even when it parses, and even when bad lines are otherwise errors.
      cut_last_line_ = lines_.line_number();
      if (skipped_lines_++ == 0)
        first_skip_reason_ = "line " + std::to_string(cut_last_line_) + ": cut short (no final newline)";
      return false;
    }
    std::string why = parse_line(line, sample);
    if (why.empty()) return true;
    if (!options_.skip_bad_lines) throw FormatError(lines_.path(), lines_.line_number(), why);
    if (skipped_lines_++ == 0)
      first_skip_reason_ = "line " + std::to_string(lines_.line_number()) + ": " + why;
  }
  return false;
}

EurocCsvWriter::EurocCsvWriter(const std::string& path, bool with_mag) : out_(path), with_mag_(with_mag) {
  std::string& buffer = out_.buffer();
  buffer =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";
  if (with_mag_) buffer += ",m_RS_S_x [uT],m_RS_S_y [uT],m_RS_S_z [uT]";
  buffer += '\n';
}

void EurocCsvWriter::write(const fusion::ImuSample& s) {
  std::string& buffer = out_.buffer();
  append_int64(buffer, s.timestamp_ns);
  auto put3 = [&buffer](const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) {
      buffer += ',';
      append_double(buffer, v[k]);
    }
  };
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  put3(s.gyro_rad_s);
  put3(s.accel_m_s2 ? *s.accel_m_s2 : nan3);
  if (with_mag_) put3(s.mag_uT ? *s.mag_uT : nan3);
  buffer += '\n';
  out_.end_line();
}

}  // namespace imud::formats
