#include "mqtt_publisher.hpp"

#include "imud/drivers/backoff.hpp"
#include "imud/drivers/log_budget.hpp"
#include "mqtt_outbox.hpp"
#include "mqtt_topics.hpp"
#include "report_decimator.hpp"

#include <mosquitto.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

namespace imud::daemon {

namespace {

using Clock = std::chrono::steady_clock;

std::shared_ptr<spdlog::logger> mqtt_log() {
  static auto l = spdlog::get("mqtt") ? spdlog::get("mqtt") : spdlog::default_logger();
  return l;
}

/// How long stop() goes on sending what is queued before it gives up on a slow broker.
constexpr auto kStopFlushBudget = std::chrono::seconds(1);
/// Rate limit of the "not keeping up" warning (STYLE: at most once a second).
constexpr auto kDropLogInterval = std::chrono::seconds(1);
/// Status messages (presence, last will) matter more than one estimate: at least QoS 1.
constexpr int kMinStatusQos = 1;
constexpr std::string_view kOnline = "online";
constexpr std::string_view kOffline = "offline";

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return buf;
}

/// The line functions end each object with CR LF for the TCP stream; an MQTT payload is the object.
std::string_view without_line_end(const std::string& line) {
  std::string_view v(line);
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.remove_suffix(1);
  return v;
}

void init_library_once() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });
}

}  // namespace

// Why two threads of our own and not mosquitto_loop_start(): libmosquitto's own loop thread
// (mosquitto_loop_forever) ends for good on some errors (a host name that does not resolve, a TLS
// failure), and its outgoing queue has no bound (the client library has no max_queued_messages;
// that is a broker setting). So the network thread here runs mosquitto_loop() itself and reconnects
// on every error with its own backoff, and the publisher thread takes reports from a queue imud
// bounds (MqttOutbox), formats them, and hands libmosquitto at most queue_limit messages that it
// has not yet written or had acknowledged (counted through on_publish). The reader threads only
// touch MqttOutbox.
struct MqttPublisher::Impl {
  MqttOptions options;
  std::vector<DeviceInfo> devices;  // publisher thread's copy (statuses)
  std::vector<bool> announced;      // its runner has said present or gone at least once
  std::vector<MqttDeviceTopics> topics;
  std::string hostname_level;
  std::string daemon_status_topic;
  std::string client_id;
  MqttOutbox outbox;
  ReportDecimator att_decimator;
  ReportDecimator imu_decimator;
  mosquitto* mosq = nullptr;

  std::thread net_thread;
  std::thread pub_thread;
  bool started = false;
  std::atomic<bool> stop_net{false};
  std::atomic<bool> stop_pub{false};
  std::atomic<bool> connected{false};
  std::atomic<bool> announce{false};        // (re)connected: publish online and every device's status
  std::atomic<bool> reset_backoff{false};
  bool refused = false;                     // network thread: the broker answered the CONNECT with a refusal
  std::atomic<std::int64_t> in_library{0};  // handed to libmosquitto, not yet written / acknowledged

  std::mutex wait_mutex;
  std::condition_variable room_cv;  // in_library went down, or stop
  std::condition_variable net_cv;   // stop during a backoff wait

  std::atomic<std::uint64_t> published{0}, dropped_not_connected{0}, dropped_rejected{0}, connections{0};
  std::uint64_t dropped_logged = 0;
  LogBudget drop_log{1, kDropLogInterval};  // each line has the total so far
  Clock::time_point disconnected_at = Clock::now();
  std::uint64_t dropped_at_disconnect = 0;
  std::string last_failure;  // the net thread logs each distinct reason once
  std::string line;          // reused for every message

  Impl(const MqttOptions& o, std::vector<DeviceInfo> d)
      : options(o),
        devices(std::move(d)),
        hostname_level(mqtt_topic_level(o.hostname.empty() ? host_name() : o.hostname)),
        daemon_status_topic(mqtt_daemon_status_topic(o.broker.prefix, hostname_level)),
        outbox(devices.size(), o.queue_limit),
        att_decimator(devices.size()),
        imu_decimator(devices.size()) {
    announced.assign(devices.size(), false);
    std::vector<std::string> paths;
    for (const auto& info : devices) paths.push_back(info.path);
    for (const auto& level : mqtt_device_levels(paths))
      topics.push_back(mqtt_device_topics(options.broker.prefix, hostname_level, level));
    client_id = options.client_id.empty() ? "imud-" + hostname_level + "-" + std::to_string(::getpid())
                                          : options.client_id;
    init_library_once();
    mosq = mosquitto_new(client_id.c_str(), true, this);
    if (!mosq) throw std::runtime_error("mqtt: cannot create a client: " + std::string(std::strerror(errno)));
    try {
      configure();
    } catch (...) {
      mosquitto_destroy(mosq);
      throw;
    }
  }

  ~Impl() {
    if (mosq) mosquitto_destroy(mosq);
  }

  void configure() {
    mosquitto_threaded_set(mosq, true);  // publishes come from the publisher thread, the loop runs on ours
    mosquitto_int_option(mosq, MOSQ_OPT_TCP_NODELAY, 1);  // an estimate is small and wants to go now
    const auto check = [](int rc, const std::string& what) {
      if (rc != MOSQ_ERR_SUCCESS) throw std::runtime_error("mqtt: " + what + ": " + mosquitto_strerror(rc));
    };
    check(mosquitto_will_set(mosq, daemon_status_topic.c_str(), static_cast<int>(kOffline.size()), kOffline.data(),
                             std::max(options.qos, kMinStatusQos), true),
          "last will");
    if (!options.username.empty())
      check(mosquitto_username_pw_set(mosq, options.username.c_str(),
                                      options.password.empty() ? nullptr : options.password.c_str()),
            "username and password");
    const bool tls = options.broker.tls || !options.ca_file.empty() || !options.cert_file.empty();
    if (tls) {
      if (options.cert_file.empty() != options.key_file.empty())
        throw std::runtime_error("mqtt: a client certificate needs both cert_file and key_file");
      for (const auto& [key, file] : {std::pair{"ca_file", &options.ca_file}, std::pair{"cert_file", &options.cert_file},
                                      std::pair{"key_file", &options.key_file}})
        if (!file->empty() && ::access(file->c_str(), R_OK) != 0)
          throw std::runtime_error("mqtt." + std::string(key) + " " + *file + ": " + std::strerror(errno));
      const char* ca_file = options.ca_file.empty() ? nullptr : options.ca_file.c_str();
      const char* ca_path = ca_file ? nullptr : "/etc/ssl/certs";  // the system's trusted CAs
      check(mosquitto_tls_set(mosq, ca_file, ca_path, options.cert_file.empty() ? nullptr : options.cert_file.c_str(),
                              options.key_file.empty() ? nullptr : options.key_file.c_str(), nullptr),
            "TLS settings (are ca_file, cert_file and key_file readable PEM files?)");
    }
    mosquitto_connect_callback_set(mosq, [](mosquitto*, void* self, int rc) { static_cast<Impl*>(self)->on_connect(rc); });
    mosquitto_disconnect_callback_set(mosq,
                                      [](mosquitto*, void* self, int rc) { static_cast<Impl*>(self)->on_disconnect(rc); });
    mosquitto_publish_callback_set(mosq, [](mosquitto*, void* self, int) { static_cast<Impl*>(self)->on_published(); });
  }

  std::string broker_url() const {
    const auto& b = options.broker;
    const bool v6 = b.host.find(':') != std::string::npos;
    return std::string(b.tls ? "mqtts://" : "mqtt://") + (v6 ? "[" + b.host + "]" : b.host) + ":" +
           std::to_string(b.port);
  }

  // ---- libmosquitto callbacks (network thread) ----

  void on_connect(int rc) {
    if (rc != 0) {
      note_failure(std::string("the broker refused the connection: ") + mosquitto_connack_string(rc));
      refused = true;  // the loop's own error for this attempt ("connection refused") says no more
      return;
    }
    if (options.qos == 0) in_library = 0;  // what the library dropped with the old connection
    connected = true;
    const auto n = ++connections;
    const std::uint64_t dropped = dropped_not_connected.load();
    if (n == 1)
      mqtt_log()->info("connected to {} as {}", broker_url(), client_id);
    else
      mqtt_log()->info("reconnected to {} after {:.1f} s; {} messages dropped while disconnected", broker_url(),
                       std::chrono::duration<double>(Clock::now() - disconnected_at).count(),
                       dropped - dropped_at_disconnect);
    last_failure.clear();
    reset_backoff = true;
    announce = true;
    outbox.wake();
  }

  void on_disconnect(int rc) {
    if (options.qos == 0) in_library = 0;
    room_cv.notify_all();
    if (!connected.exchange(false)) return;
    disconnected_at = Clock::now();
    dropped_at_disconnect = dropped_not_connected.load();
    if (!stop_net)
      mqtt_log()->warn("lost the connection to {} ({}); reconnecting (every {} s at most)", broker_url(),
                       rc == 0 ? "disconnected" : mosquitto_strerror(rc), options.retry_max_s);
  }

  void on_published() {
    // Clamp at zero: after a reconnect the count restarts while late callbacks may still come.
    auto v = in_library.load();
    while (v > 0 && !in_library.compare_exchange_weak(v, v - 1)) {
    }
    room_cv.notify_one();
  }

  // ---- network thread ----

  void note_failure(const std::string& why) {
    if (why == last_failure) {
      mqtt_log()->debug("still cannot connect to {}: {}", broker_url(), why);
      return;
    }
    mqtt_log()->error("cannot connect to {}: {}; retrying (every {} s at most)", broker_url(), why,
                      options.retry_max_s);
    last_failure = why;
  }

  static std::string error_text(int rc, int saved_errno) {
    if (rc == MOSQ_ERR_ERRNO) return std::strerror(saved_errno);
    return mosquitto_strerror(rc);
  }

  void net_loop() {
    const auto ms = [](double s) { return std::chrono::milliseconds(std::llround(s * 1000.0)); };
    Backoff backoff(ms(options.retry_initial_s), ms(options.retry_max_s));
    bool first = true;
    const auto wait_backoff = [&] {
      std::unique_lock lock(wait_mutex);
      net_cv.wait_for(lock, backoff.next(), [&] { return stop_net.load(); });
    };
    const auto stop_deadline = [&] { return Clock::now() + kStopFlushBudget; };
    std::optional<Clock::time_point> give_up_at;
    while (true) {
      if (stop_net) {
        if (!give_up_at) give_up_at = stop_deadline();
        if (mosquitto_socket(mosq) < 0 || Clock::now() > *give_up_at) break;
      }
      if (reset_backoff.exchange(false)) backoff.reset();
      if (mosquitto_socket(mosq) < 0) {
        if (stop_net) break;
        const int rc = first ? mosquitto_connect_async(mosq, options.broker.host.c_str(), options.broker.port,
                                                       options.keepalive_s)
                             : mosquitto_reconnect_async(mosq);
        const int saved_errno = errno;
        first = false;
        if (rc != MOSQ_ERR_SUCCESS) {
          note_failure(error_text(rc, saved_errno));
          wait_backoff();
          continue;
        }
      }
      const int rc = mosquitto_loop(mosq, 1000, 1);
      const int saved_errno = errno;
      if (rc != MOSQ_ERR_SUCCESS && !stop_net) {
        // The library closed the socket (and called on_disconnect when it had been connected).
        if (!connected && !std::exchange(refused, false)) note_failure(error_text(rc, saved_errno));
        wait_backoff();
      }
    }
  }

  // ---- publisher thread ----

  /// Hands one message to libmosquitto. Reports wait (boundedly) for room in the library instead
  /// of growing its queue; meanwhile the outbox fills and drops its oldest reports.
  void send(const std::string& topic, std::string_view payload, int qos, bool retain) {
    if (!connected && qos == 0) {
      ++dropped_not_connected;
      return;
    }
    {
      std::unique_lock lock(wait_mutex);
      const auto limit = static_cast<std::int64_t>(std::max<std::size_t>(options.queue_limit, 1));
      while (in_library.load() >= limit) {
        if (stop_pub && Clock::now() > stop_pub_deadline) break;
        room_cv.wait_for(lock, std::chrono::milliseconds(100));
        if (!connected && qos == 0) break;
        log_drops();  // the outbox overflows meanwhile: say so now, not when the broker is back
      }
    }
    if (!connected && qos == 0) {
      ++dropped_not_connected;
      return;
    }
    const int rc = mosquitto_publish(mosq, nullptr, topic.c_str(), static_cast<int>(payload.size()), payload.data(),
                                     qos, retain);
    if (rc == MOSQ_ERR_SUCCESS) {
      ++in_library;
      ++published;
    } else if (rc == MOSQ_ERR_NO_CONN) {
      ++dropped_not_connected;
    } else {
      ++dropped_rejected;
      mqtt_log()->debug("{}: not published: {}", topic, mosquitto_strerror(rc));
    }
  }

  void send_status(std::size_t device) {
    line = to_line(device_object(devices[device]));
    send(topics[device].status, without_line_end(line), std::max(options.qos, kMinStatusQos), true);
  }

  void send_report(std::size_t device, const Report& r) {
    const auto t_in = options.timing ? std::optional(r.t_in_ns) : std::nullopt;
    const std::string& path = devices[device].path;
    if (r.estimate && att_decimator.due(device, r.sample.timestamp_ns, options.att_rate_hz)) {
      att_line(line, path, *r.estimate, WorldFrame::enu, r.unix_ns, t_in);
      send(topics[device].att, without_line_end(line), options.qos, false);
    }
    if (options.imu && imu_decimator.due(device, r.sample.timestamp_ns, options.imu_rate_hz)) {
      imu_line(line, path, r.sample, r.unix_ns, t_in);
      send(topics[device].imu, without_line_end(line), options.qos, false);
    }
  }

  void log_drops() {
    const std::uint64_t dropped = outbox.dropped_reports();
    if (dropped <= dropped_logged || !drop_log.allow()) return;
    mqtt_log()->warn("{}: not keeping up: {} reports dropped so far (queue of {} full)", broker_url(), dropped,
                     options.queue_limit);
    dropped_logged = dropped;
  }

  Clock::time_point stop_pub_deadline{};

  void pub_loop() {
    while (true) {
      const bool stopping = stop_pub;
      auto work = outbox.take(stopping ? std::chrono::milliseconds(0) : std::chrono::milliseconds(1000));
      for (auto& [i, info] : work.devices) {
        devices[i] = std::move(info);
        announced[i] = true;
      }
      if (connected && announce.exchange(false)) {
        send(daemon_status_topic, kOnline, std::max(options.qos, kMinStatusQos), true);
        // Not before the runner has spoken: a device being opened is not "gone".
        for (std::size_t i = 0; i < devices.size(); ++i)
          if (announced[i]) send_status(i);
      } else if (connected) {
        for (const auto& [i, info] : work.devices) send_status(i);
      }
      for (const auto& b : work.batches)
        for (std::size_t k = b.first; k < b.reports->size(); ++k) send_report(b.device, (*b.reports)[k]);
      log_drops();
      if (stopping && work.empty()) break;
      if (stopping && Clock::now() > stop_pub_deadline) break;
    }
  }
};

MqttPublisher::MqttPublisher(const MqttOptions& options, std::vector<DeviceInfo> devices)
    : impl_(std::make_unique<Impl>(options, std::move(devices))) {}

MqttPublisher::~MqttPublisher() { stop(); }

void MqttPublisher::start() {
  if (impl_->started) return;
  impl_->started = true;
  impl_->net_thread = std::thread([this] { impl_->net_loop(); });
  impl_->pub_thread = std::thread([this] { impl_->pub_loop(); });
}

void MqttPublisher::publish(std::size_t device, std::shared_ptr<const ReportBatch> batch) {
  impl_->outbox.push_reports(device, std::move(batch));
}

void MqttPublisher::set_device(std::size_t device, const DeviceInfo& info) { impl_->outbox.set_device(device, info); }

void MqttPublisher::stop() {
  Impl& m = *impl_;
  if (!m.started) return;
  m.started = false;
  m.stop_pub_deadline = Clock::now() + kStopFlushBudget;
  m.stop_pub = true;
  m.outbox.wake();
  m.room_cv.notify_all();
  m.pub_thread.join();
  // A clean exit sends no last will: say "offline" ourselves, wait (briefly) until it is written.
  if (m.connected) {
    m.send(m.daemon_status_topic, kOffline, std::max(m.options.qos, kMinStatusQos), true);
    std::unique_lock lock(m.wait_mutex);
    m.room_cv.wait_for(lock, kStopFlushBudget, [&] { return m.in_library.load() == 0 || !m.connected; });
  }
  m.stop_net = true;  // first: the network thread must not reconnect once the disconnect is done
  mosquitto_disconnect(m.mosq);
  m.net_cv.notify_all();
  m.net_thread.join();
  const MqttStats s = stats();
  mqtt_log()->info("{} messages published, {} dropped (queue full {}, not connected {}, rejected {}), {} connections",
                   s.published, s.dropped_queue_full + s.dropped_not_connected + s.dropped_rejected,
                   s.dropped_queue_full, s.dropped_not_connected, s.dropped_rejected, s.connections);
}

MqttStats MqttPublisher::stats() const {
  return MqttStats{impl_->published.load(), impl_->outbox.dropped_reports(), impl_->dropped_not_connected.load(),
                   impl_->dropped_rejected.load(), impl_->connections.load()};
}

std::string MqttPublisher::description() const {
  return impl_->broker_url() + ", topics " + impl_->options.broker.prefix + "/" + impl_->hostname_level + "/…";
}

}  // namespace imud::daemon
