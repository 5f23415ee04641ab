#pragma once
// IMU samples as EuRoC-style CSV, the format of EuRoC and TUM-VI `imu0/data.csv`:
//   #timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],
//    a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2][,m_RS_S_x [uT],m_RS_S_y [uT],m_RS_S_z [uT]]
// Seven columns (gyro + accel) or ten (+ magnetometer in µT). Lines starting with '#' are comments;
// blank lines are ignored. Columns are fixed by position, as in those datasets.

#include "imud/formats/line_reader.hpp"
#include "imud/formats/text_file_writer.hpp"
#include "imud/fusion/imu_sample.hpp"

#include <string>

namespace imud::formats {

struct CsvReadOptions {
  /// false: the first malformed line throws FormatError with its line number.
  /// true: malformed lines are skipped and counted (skipped_lines()).
  bool skip_bad_lines = false;
};

class EurocCsvReader {
 public:
  explicit EurocCsvReader(const std::string& path, CsvReadOptions options = {});
  /// Next sample; false at end of file. A last line without a final newline is skipped as cut short
  /// (and counted), never an error: see cut_last_line().
  bool next(fusion::ImuSample& sample);
  std::size_t skipped_lines() const { return skipped_lines_; }
  /// The first skipped line's number and reason, for a summary message; empty if none.
  const std::string& first_skip_reason() const { return first_skip_reason_; }
  const std::string& path() const { return lines_.path(); }
  /// The number of the last line when it was skipped for having no final newline; 0 otherwise.
  std::size_t cut_last_line() const { return cut_last_line_; }

 private:
  /// Empty string on success, else why the line is malformed.
  std::string parse_line(std::string_view line, fusion::ImuSample& sample) const;

  LineReader lines_;
  CsvReadOptions options_;
  std::size_t skipped_lines_ = 0;
  std::size_t cut_last_line_ = 0;
  std::string first_skip_reason_;
};

/// Writes samples; the magnetometer columns are written when `with_mag` (empty fields never: a
/// sample without a magnetometer reading gets nan there).
class EurocCsvWriter {
 public:
  EurocCsvWriter(const std::string& path, bool with_mag);

  void write(const fusion::ImuSample& sample);
  /// Hands buffered lines to the OS (a crash after this loses nothing written before it).
  bool flush() { return out_.flush(); }

 private:
  TextFileWriter out_;
  bool with_mag_;
};

}  // namespace imud::formats
