// Recorded HID report streams (the text format of tests/data/hid/*.hidrec): parsed or refused
// with std::runtime_error (std::invalid_argument included), nothing else.

#include "fuzz_util.hpp"

#include "imud/drivers/hid/hid_recording.hpp"

#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto recording =
        imud::drivers::hid::parse_hid_recording(std::string(imud::fuzz::text_of(data, size)), "fuzz.hidrec");
    for (const auto& segment : recording.segments)
      for (const auto& report : segment) imud::fuzz::require(report.bytes.size() <= size);
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
