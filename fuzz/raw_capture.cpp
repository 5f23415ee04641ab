// Raw captures (`imud --record`'s raw.bin): a file either is refused when opened (not a capture,
// a header naming a bad URI or protocol: std::invalid_argument) or replays to its end, through
// the protocol its header names or the one detected from its bytes, giving only finite samples.

#include "fuzz_util.hpp"

#include "imud/drivers/raw_capture.hpp"

#include <optional>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imud;
  static fuzz::InputFile input("raw.bin");
  input.write(data, size);
  std::optional<drivers::RawCaptureSource> source;
  try {
    source.emplace("replay:" + input.path(), input.path(), drivers::ReplayOptions{.speed = std::nullopt});
  } catch (const std::invalid_argument&) {
    return 0;
  }
  fusion::ImuSample sample;
  // Every read of the file consumes a record or ends it, so the loop is bounded by the input.
  for (std::size_t reads = 0; reads <= size + 1; ++reads) {
    const auto status = source->read(sample, std::chrono::milliseconds(0));
    if (status == drivers::ReadStatus::end) return 0;
    fuzz::require(status == drivers::ReadStatus::sample);
    fuzz::require(fuzz::sample_is_finite(sample));
  }
  fuzz::require(false);  // more samples than bytes: the reader is not advancing
  return 0;
}
