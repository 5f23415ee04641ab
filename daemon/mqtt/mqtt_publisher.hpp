#pragma once
// Publishes every device's reports to an MQTT broker (PROTOCOL.md, "MQTT"): ATT objects to
// PREFIX/HOSTNAME/DEVICE/att, IMU objects to …/imu when asked, the retained DEVICE object to
// …/status, and the daemon's own presence (retained "online", last will "offline") to
// PREFIX/HOSTNAME/status. libmosquitto stays inside the .cpp.
//
// The reader threads only push into a bounded queue (MqttOutbox); a publisher thread formats and
// hands messages to libmosquitto, and a network thread runs libmosquitto's loop, reconnecting with
// backoff. A slow or absent broker costs dropped (counted) messages, never a wait for a tracker or
// for the TCP and web clients.

#include "gpsd_protocol.hpp"
#include "mqtt_options.hpp"
#include "report.hpp"
#include "report_sink.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace imud::daemon {

struct MqttStats {
  std::uint64_t published = 0;               // messages libmosquitto took
  std::uint64_t dropped_queue_full = 0;      // reports dropped from imud's queue (broker too slow)
  std::uint64_t dropped_not_connected = 0;   // QoS 0 messages while there was no broker connection
  std::uint64_t dropped_rejected = 0;        // messages libmosquitto refused (e.g. too large)
  std::uint64_t connections = 0;             // successful connections (1 + reconnects)
};

class MqttPublisher final : public ReportSink {
 public:
  /// Throws std::runtime_error for settings libmosquitto refuses (an unreadable CA file, a
  /// certificate without its key). Connects only at start(), and never fails for a broker that is
  /// not there: it keeps trying.
  MqttPublisher(const MqttOptions& options, std::vector<DeviceInfo> devices);
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  void start() override;
  /// Any thread; a lock and a push, never a wait on the broker.
  void publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) override;
  void set_device(std::size_t device, const DeviceInfo& info) override;
  /// Sends what is queued (at most ~1 s more), announces "offline", disconnects, logs the counts.
  void stop() override;

  MqttStats stats() const;
  /// "mqtt://HOST:PORT, topics PREFIX/HOSTNAME/…", for the start-up log line.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace imud::daemon
