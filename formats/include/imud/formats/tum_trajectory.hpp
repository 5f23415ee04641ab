#pragma once
// Orientation (and pose) trajectories as TUM files, one line per pose, readable by evo:
//   t x y z qx qy qz qw
// t in seconds (written with nine decimals, so nanosecond timestamps survive exactly), position in
// metres, q = q_world_body. Note the file's quaternion order is x y z w: that is the TUM format's, and
// it is converted here and nowhere else. Lines starting with '#' are comments; "nan" is allowed (the
// BROAD references use it where markers were lost).

#include "imud/formats/text_file_writer.hpp"
#include "imud/fusion/rotation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace imud::formats {

struct TumPose {
  std::int64_t timestamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  fusion::Quat q_world_body = fusion::Quat::Identity();

  /// False where the file says nan for any quaternion component.
  bool has_orientation() const { return q_world_body.coeffs().allFinite(); }
};

/// Reads a whole TUM file. Throws FormatError with the line number on a malformed line. A last line
/// without a final newline (cut short by a crash or a full disk) is skipped, never an error; its
/// number goes to `cut_last_line` (0 when there is none).
std::vector<TumPose> read_tum_file(const std::string& path, std::size_t* cut_last_line = nullptr);

/// How TumWriter prints numbers. Time always keeps nine decimals (exact to the ns).
enum class TumPrecision {
  exact,          // shortest text that reads back to the same double (recordings, simulator truth)
  nine_decimals,  // quaternion and position with nine decimals: error <= 5e-10, several times faster
};

class TumWriter {
 public:
  /// `header` lines (without '#') are written first as comments.
  explicit TumWriter(const std::string& path, const std::string& header = {},
                     TumPrecision precision = TumPrecision::exact);

  void write(const TumPose& pose);
  bool flush() { return out_.flush(); }

 private:
  TextFileWriter out_;
  TumPrecision precision_;
};

}  // namespace imud::formats
