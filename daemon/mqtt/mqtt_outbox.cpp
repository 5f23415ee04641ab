#include "mqtt_outbox.hpp"

#include <algorithm>

namespace imud::daemon {

MqttOutbox::MqttOutbox(std::size_t device_count, std::size_t report_limit)
    : devices_(device_count), limit_(std::max<std::size_t>(report_limit, 1)) {}

void MqttOutbox::push_reports(std::size_t device, std::shared_ptr<const ReportBatch> batch) {
  if (!batch || batch->empty()) return;
  {
    std::lock_guard lock(mutex_);
    Batch b{device, std::move(batch), 0};
    if (b.reports->size() > limit_) {  // larger than the whole queue: keep its newest reports
      b.first = b.reports->size() - limit_;
      dropped_ += b.first;
    }
    std::size_t incoming = b.reports->size() - b.first;
    // Make room by dropping from the oldest batch, report by report.
    while (queued_ + incoming > limit_ && !batches_.empty()) {
      Batch& oldest = batches_.front();
      const std::size_t in_oldest = oldest.reports->size() - oldest.first;
      const std::size_t drop = std::min(in_oldest, queued_ + incoming - limit_);
      oldest.first += drop;
      queued_ -= drop;
      dropped_ += drop;
      if (oldest.first == oldest.reports->size()) batches_.pop_front();
    }
    queued_ += incoming;
    batches_.push_back(std::move(b));
  }
  cv_.notify_one();
}

void MqttOutbox::set_device(std::size_t device, const DeviceInfo& info) {
  {
    std::lock_guard lock(mutex_);
    if (device >= devices_.size()) return;
    devices_[device] = info;
  }
  cv_.notify_one();
}

MqttOutbox::Work MqttOutbox::take(std::chrono::milliseconds timeout) {
  Work work;
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] {
    return woken_ || !batches_.empty() || std::any_of(devices_.begin(), devices_.end(), [](const auto& d) {
             return d.has_value();
           });
  });
  woken_ = false;
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    if (devices_[i]) work.devices.emplace_back(i, std::move(*devices_[i]));
    devices_[i].reset();
  }
  work.batches.assign(std::make_move_iterator(batches_.begin()), std::make_move_iterator(batches_.end()));
  batches_.clear();
  queued_ = 0;
  return work;
}

void MqttOutbox::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  cv_.notify_one();
}

std::uint64_t MqttOutbox::dropped_reports() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::size_t MqttOutbox::queued_reports() const {
  std::lock_guard lock(mutex_);
  return queued_;
}

}  // namespace imud::daemon
