#pragma once
// replay:FILE of a HID recording (hid_recording.hpp, recognised by its first line): the recorded
// reports run through HidSource, the device loop and decoders a live device runs, so a user's
// recording gives the samples their device gave. Reports with a receive time (`at=`, as imud
// --record writes them) hand it to the decoder as the live read did; reports without one (a
// hand-written or synthesised recording) get the host clock's. `?speed=` paces by the recorded
// delays (default 1, or max); `?loop=` is refused. A `gone` in the recording is an unplug: the
// device is announced gone and comes back with the next segment.

#include "imud/drivers/hid/hid_recording.hpp"
#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/replay_source.hpp"
#include "imud/drivers/source.hpp"

#include <memory>
#include <string>

namespace imud::drivers::hid {

class HidReplaySource final : public Source {
 public:
  /// Throws std::invalid_argument for a file that is not a HID recording (naming its line), and
  /// for ?loop=1.
  HidReplaySource(std::string uri_text, const std::string& path, ReplayOptions options);

  ReadStatus read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) override;
  const std::string& uri() const override { return uri_; }
  std::string driver() const override { return source_->driver(); }
  bool connected() const override { return source_->connected(); }
  Pacing pacing() const override { return pacing_; }
  /// Recording a replay writes the reports again (with their receive times).
  void set_raw_sink(RawSink sink) override { source_->set_raw_sink(std::move(sink)); }

  HidSourceCounters counters() const { return source_->counters(); }

 private:
  std::string uri_;
  std::unique_ptr<HidPlayback> playback_;
  std::unique_ptr<HidSource> source_;
  bool ended_ = false;
  Pacing pacing_ = Pacing::paced;
};

}  // namespace imud::drivers::hid
