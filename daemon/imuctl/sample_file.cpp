#include "sample_file.hpp"

#include "imud/drivers/open_source.hpp"
#include "imud/drivers/raw_capture.hpp"
#include "imud/drivers/tlog.hpp"
#include "imud/formats/euroc_csv.hpp"

#include <chrono>
#include <memory>

namespace imud::imuctl {

std::vector<fusion::ImuSample> read_sample_file(const std::string& path) {
  std::vector<fusion::ImuSample> out;
  fusion::ImuSample s;
  if (drivers::is_tlog(path) || drivers::is_raw_capture(path)) {
    const auto source = drivers::open_source(drivers::parse_device_uri("replay:" + path + "?speed=max"));
    while (true) {
      const auto status = source->read(s, std::chrono::milliseconds(100));
      if (status == drivers::ReadStatus::end) break;
      if (status == drivers::ReadStatus::sample) out.push_back(s);
    }
    return out;
  }
  formats::EurocCsvReader csv(path);
  while (csv.next(s)) out.push_back(s);
  return out;
}

}  // namespace imud::imuctl
