#include "imud/drivers/hid/hid_replay.hpp"

#include <stdexcept>

namespace imud::drivers::hid {

namespace {

HidRecording load(const std::string& uri_text, const std::string& path) {
  try {
    return read_hid_recording(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("device '" + uri_text + "': " + e.what());
  }
}

}  // namespace

HidReplaySource::HidReplaySource(std::string uri_text, const std::string& path, ReplayOptions options)
    : uri_(std::move(uri_text)), pacing_(options.speed ? Pacing::paced : Pacing::unpaced) {
  if (options.loop) throw std::invalid_argument("device '" + uri_ + "': loop=1 is not supported for HID recordings");
  playback_ = std::make_unique<HidPlayback>(load(uri_, path), options.speed);
  HidSourceOptions source_options;
  // The decoder is chosen from the recorded device as it was for the live one. An unplug in the
  // recording is over at once: the absence was not recorded.
  source_options.first_backoff = std::chrono::milliseconds(1);
  source_options.max_backoff = std::chrono::milliseconds(1);
  source_ = std::make_unique<HidSource>(uri_, source_options, playback_->opener());
}

ReadStatus HidReplaySource::read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) {
  if (ended_) return ReadStatus::end;
  const ReadStatus status = source_->read(sample, timeout);
  if (status == ReadStatus::sample) return status;
  // The playback device says it is finished once its last report was read and it waited once more.
  if (playback_->finished()) {
    ended_ = true;
    return ReadStatus::end;
  }
  return status;
}

}  // namespace imud::drivers::hid
