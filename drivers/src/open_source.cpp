#include "imud/drivers/open_source.hpp"

#include "imud/drivers/hid/hid_replay.hpp"
#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/raw_capture.hpp"
#include "imud/drivers/replay_source.hpp"
#include "imud/drivers/serial/serial_source.hpp"
#include "imud/drivers/sim_source.hpp"
#include "imud/formats/regular_file.hpp"
#include "imud/drivers/tlog.hpp"

#include <stdexcept>

namespace imud::drivers {

std::vector<std::string> supported_schemes() { return {"sim", "replay", "serial", "hid"}; }

std::unique_ptr<Source> open_source(const DeviceUri& uri) {
  if (uri.scheme == "replay") {
    // A device or a FIFO would be read without end or block the start: a mistake, refused at once.
    if (const auto what = formats::not_a_regular_file(uri.path))
      throw std::invalid_argument("device '" + uri.text + "': " + *what + " (replay reads recorded files)");
    if (is_tlog(uri.path)) return make_tlog_source(uri);
    if (is_raw_capture(uri.path))
      return std::make_unique<RawCaptureSource>(uri.text, uri.path, parse_replay_options(uri));
    if (hid::is_hid_recording(uri.path))
      return std::make_unique<hid::HidReplaySource>(uri.text, uri.path, parse_replay_options(uri));
    return std::make_unique<ReplaySource>(uri.text, uri.path, parse_replay_options(uri));
  }
  if (uri.scheme == "sim") return make_sim_source(uri);
  if (uri.scheme == "serial") return make_serial_source(uri);
  if (uri.scheme == "hid") return hid::make_hid_source(uri);
  std::string known;
  for (const auto& s : supported_schemes()) known += (known.empty() ? "" : ", ") + s + ":";
  throw std::invalid_argument("device '" + uri.text + "': unknown scheme '" + uri.scheme + "' (known: " + known + ")");
}

}  // namespace imud::drivers
