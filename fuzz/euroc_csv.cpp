// EuRoC-style IMU CSV: the reader throws FormatError on the first bad line or, when skipping,
// counts it; what it read, written back and read again, is the same to the bit (NaN stays NaN).

#include "fuzz_util.hpp"

#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/format_error.hpp"

#include <vector>

namespace {

using imud::fusion::ImuSample;
using imud::fuzz::require;
using imud::fuzz::same_vector;

std::vector<ImuSample> read_all(const std::string& path, bool skip_bad_lines) {
  imud::formats::EurocCsvReader reader(path, {.skip_bad_lines = skip_bad_lines});
  std::vector<ImuSample> samples;
  ImuSample s;
  while (reader.next(s)) samples.push_back(s);
  return samples;
}

/// The writer always writes the columns it has, with nan for a vector the sample lacks.
bool reads_back(const std::optional<Eigen::Vector3d>& written, const std::optional<Eigen::Vector3d>& read) {
  if (!read) return false;
  return written ? same_vector(*written, *read) : read->array().isNaN().all();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static imud::fuzz::InputFile input("input.csv"), output("output.csv");
  input.write(data, size);
  try {
    (void)read_all(input.path(), false);
  } catch (const imud::formats::FormatError&) {
  }
  const auto samples = read_all(input.path(), true);

  bool with_mag = false;
  for (const auto& s : samples) with_mag = with_mag || s.mag_uT.has_value();
  {
    imud::formats::EurocCsvWriter writer(output.path(), with_mag);
    for (const auto& s : samples) writer.write(s);
    require(writer.flush());
  }
  const auto again = read_all(output.path(), false);  // a bad line here is a writer bug: it throws
  require(again.size() == samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    require(again[i].timestamp_ns == samples[i].timestamp_ns);
    require(same_vector(again[i].gyro_rad_s, samples[i].gyro_rad_s));
    require(reads_back(samples[i].accel_m_s2, again[i].accel_m_s2));
    require(with_mag ? reads_back(samples[i].mag_uT, again[i].mag_uT) : !again[i].mag_uT);
  }
  return 0;
}
