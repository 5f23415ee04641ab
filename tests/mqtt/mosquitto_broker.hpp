#pragma once
// Test helpers for the MQTT suite: Debian's mosquitto broker as a child process on a loopback port
// of the test's own, and a subscriber (libmosquitto, its own loop thread) that keeps what it gets.

#include "imud_process.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

struct mosquitto;

namespace imud::mqtt_test {

using namespace std::chrono_literals;

/// A loopback port nobody listens on now (bound, read, closed: the kernel hands out a fresh one).
std::uint16_t free_loopback_port();
/// Whether something accepts TCP connections on 127.0.0.1:port.
bool accepts_connections(std::uint16_t port);

class MosquittoBroker {
 public:
  /// Writes DIR/mosquitto.conf for an anonymous listener on 127.0.0.1:port (port 0: a free one),
  /// then `more_listeners` (settings are per listener); start() runs it.
  explicit MosquittoBroker(const e2e::ScratchDir& dir, std::uint16_t port = 0, const std::string& more_listeners = {});
  ~MosquittoBroker();
  /// Starts mosquitto and waits until it accepts connections (fails the test after 10 s).
  void start();
  /// SIGTERM, then waits for it to exit.
  void stop();
  /// SIGSTOP / SIGCONT: a broker that holds its connections but reads nothing.
  void signal(int sig);
  std::uint16_t port() const { return port_; }
  std::string uri(const std::string& prefix) const { return "mqtt://127.0.0.1:" + std::to_string(port_) + "/" + prefix; }

 private:
  std::uint16_t port_;
  std::string conf_;
  std::string log_;
  std::unique_ptr<e2e::ImudProcess> process_;
  int starts_ = 0;
};

struct MqttMessage {
  std::string topic;
  std::string payload;
  bool retained = false;
  std::int64_t received_steady_ns = 0;
};

class MqttSubscriber {
 public:
  /// Connects to 127.0.0.1:port and subscribes to `filter` (again after every reconnect).
  MqttSubscriber(std::uint16_t port, std::string filter);
  ~MqttSubscriber();
  /// Waits until the broker acknowledged the subscription (since the last connection).
  bool wait_subscribed(std::chrono::milliseconds timeout = 10s);
  /// Waits until `done(messages)` holds; false on timeout.
  bool wait_for(const std::function<bool(const std::vector<MqttMessage>&)>& done,
                std::chrono::milliseconds timeout = 20s);
  std::vector<MqttMessage> messages() const;

 private:
  mosquitto* mosq_ = nullptr;
  std::string filter_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<MqttMessage> messages_;
  bool subscribed_ = false;
};

/// Messages on exactly `topic`.
std::vector<MqttMessage> on_topic(const std::vector<MqttMessage>& all, const std::string& topic);

}  // namespace imud::mqtt_test
