#include "imud/formats/tum_trajectory.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/formats/line_reader.hpp"
#include "imud/formats/number_text.hpp"
#include "imud/formats/valid_range.hpp"

#include <cerrno>
#include <cstring>

namespace imud::formats {

namespace {
// Splits on runs of spaces or tabs.
std::size_t split_whitespace(std::string_view line, std::string_view* fields, std::size_t max) {
  std::size_t count = 0;
  std::size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    if (pos >= line.size()) break;
    const std::size_t start = pos;
    while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
    if (count < max) fields[count] = line.substr(start, pos - start);
    ++count;
  }
  return count;
}
}  // namespace

std::vector<TumPose> read_tum_file(const std::string& path, std::size_t* cut_last_line) {
  LineReader lines(path);
  std::vector<TumPose> poses;
  std::string_view line;
  if (cut_last_line) *cut_last_line = 0;
  while (lines.next(line)) {
    if (line.empty() || line.front() == '#') continue;
    if (lines.last_line_unterminated()) {  // cut short by a crash or a full disk (see EurocCsvReader)
      if (cut_last_line) *cut_last_line = lines.line_number();
      break;
    }
    std::string_view f[8];
    const std::size_t n = split_whitespace(line, f, 8);
    if (n == 0) continue;
    if (n != 8)
      throw FormatError(path, lines.line_number(),
                        "expected 8 fields 't x y z qx qy qz qw', found " + std::to_string(n));
    TumPose pose;
    const auto t = parse_seconds_to_ns(f[0]);
    if (!t) throw FormatError(path, lines.line_number(), "time is not a number: '" + std::string(f[0]) + "'");
    if (auto out_of_range = range_error("time [ns]", *t, kTimestampNsRange))
      throw FormatError(path, lines.line_number(), *out_of_range);
    pose.timestamp_ns = *t;
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const auto d = parse_double(f[k + 1]);
      if (!d)
        throw FormatError(path, lines.line_number(),
                          "field " + std::to_string(k + 2) + " is not a number: '" + std::string(f[k + 1]) + "'");
      v[k] = *d;
    }
    pose.position_m = {v[0], v[1], v[2]};
    pose.q_world_body = fusion::Quat(v[6], v[3], v[4], v[5]);  // file order x y z w
    poses.push_back(pose);
  }
  return poses;
}

TumWriter::TumWriter(const std::string& path, const std::string& header, TumPrecision precision)
    : out_(path), precision_(precision) {
  std::string& buffer = out_.buffer();
  if (!header.empty()) {
    std::size_t start = 0;
    while (start <= header.size()) {
      const std::size_t nl = header.find('\n', start);
      buffer += "# ";
      buffer.append(header, start, nl == std::string::npos ? std::string::npos : nl - start);
      buffer += '\n';
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
  }
}

void TumWriter::write(const TumPose& p) {
  std::string& buffer = out_.buffer();
  append_ns_as_seconds(buffer, p.timestamp_ns);
  const double values[7] = {p.position_m.x(),   p.position_m.y(),   p.position_m.z(),
                            p.q_world_body.x(), p.q_world_body.y(), p.q_world_body.z(),
                            p.q_world_body.w()};
  for (double v : values) {
    buffer += ' ';
    if (precision_ == TumPrecision::nine_decimals) {
      append_nine_decimals(buffer, v);
    } else {
      append_double(buffer, v);
    }
  }
  buffer += '\n';
  out_.end_line();
}

}  // namespace imud::formats
