// TUM trajectories: the reader returns poses or throws FormatError; what it read, written back
// (exact precision) and read again, is the same to the bit, timestamps to the nanosecond.

#include "fuzz_util.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/formats/tum_trajectory.hpp"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  static fuzz::InputFile input("input.tum"), output("output.tum");
  input.write(data, size);
  std::vector<formats::TumPose> poses;
  try {
    poses = formats::read_tum_file(input.path());
  } catch (const formats::FormatError&) {
    return 0;
  }
  {
    formats::TumWriter writer(output.path(), "fuzz\nround trip");
    for (const auto& p : poses) writer.write(p);
    fuzz::require(writer.flush());
  }
  const auto again = formats::read_tum_file(output.path());  // a bad line here is a writer bug: it throws
  fuzz::require(again.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    fuzz::require(again[i].timestamp_ns == poses[i].timestamp_ns);
    fuzz::require(fuzz::same_vector(again[i].position_m, poses[i].position_m));
    for (int k = 0; k < 4; ++k)
      fuzz::require(fuzz::same_double(again[i].q_world_body.coeffs()[k], poses[i].q_world_body.coeffs()[k]));
  }
  return 0;
}
