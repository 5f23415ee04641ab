#include "daemon.hpp"

#include "device_runner.hpp"
#include "http_server.hpp"
#include "mqtt_publisher.hpp"
#include "recorder.hpp"
#include "server.hpp"

#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/open_source.hpp"

#include <spdlog/spdlog.h>
#include <asio.hpp>

#include <csignal>
#include <memory>
#include <thread>
#include <vector>

namespace imud::daemon {

namespace {

constexpr auto kFlushInterval = std::chrono::milliseconds(500);

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF,
                                 SIGXCPU, SIGPOLL};

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGALRM: return "SIGALRM";
    case SIGVTALRM: return "SIGVTALRM";
    case SIGPROF: return "SIGPROF";
    case SIGXCPU: return "SIGXCPU";
    case SIGPOLL: return "SIGPOLL";
    default: return "signal";
  }
}

std::shared_ptr<spdlog::logger> daemon_log() {
  static auto l = spdlog::get("daemon") ? spdlog::get("daemon") : spdlog::default_logger();
  return l;
}

void schedule_flush(asio::steady_timer& timer, const std::vector<std::unique_ptr<DeviceRecorder>>& recorders) {
  timer.expires_after(kFlushInterval);
  timer.async_wait([&timer, &recorders](std::error_code ec) {
    if (ec) return;
    for (const auto& r : recorders) r->flush();
    schedule_flush(timer, recorders);
  });
}

// hid:auto stands for every HID device that some decoder claims, each a device of its own with the
// settings given for hid:auto (and its name, numbered). None present at start: hid:auto stays one
// device that waits for the first.
DaemonConfig with_hid_auto_expanded(const DaemonConfig& given) {
  DaemonConfig config = given;
  config.devices.clear();
  for (const DeviceConfig& d : given.devices) {
    std::vector<std::string> uris;
    if (d.uri.starts_with("hid:auto")) uris = drivers::hid::expand_hid_auto(drivers::parse_device_uri(d.uri));
    if (uris.empty()) uris.push_back(d.uri);
    for (std::size_t k = 0; k < uris.size(); ++k) {
      DeviceConfig one = d;
      one.uri = uris[k];
      if (!d.name.empty() && uris.size() > 1) one.name = d.name + "#" + std::to_string(k + 1);
      config.devices.push_back(std::move(one));
    }
  }
  return config;
}

}  // namespace

int run_daemon(const DaemonConfig& given) {
  asio::io_context io(1);
  // Every signal whose default action ends the process (SIGKILL and the crash signals aside) stops
  // imud the same way, so the recordings are flushed and closed whatever stops it; one that comes
  // before the loop runs waits in the signal set.
  asio::signal_set signals(io);
  for (const int sig : kStopSignals) signals.add(sig);
  std::signal(SIGPIPE, SIG_IGN);
  // A file grown past RLIMIT_FSIZE: the write fails with EFBIG and the recorder says so.
  std::signal(SIGXFSZ, SIG_IGN);
  DaemonConfig config;
  try {
    config = with_hid_auto_expanded(given);
  } catch (const std::exception& e) {
    daemon_log()->error("{}", e.what());
    return 1;
  }
  const auto paths = device_paths(config.devices);

  // Check everything that is a mistake in the configuration before anything starts, so it fails at
  // once: bad URIs and parameters (std::invalid_argument), bad tracker settings, simulator scenario
  // files, recordings already there. A device that merely is not there (yet) does not stop imud:
  // its runner logs why and keeps trying to open it (DeviceRunner, RetryPolicy).
  std::vector<std::unique_ptr<drivers::Source>> sources;
  std::vector<drivers::DeviceUri> uris;
  std::vector<DeviceInfo> infos;
  std::vector<std::unique_ptr<DeviceRecorder>> recorders;
  try {
    for (std::size_t i = 0; i < config.devices.size(); ++i) {
      uris.push_back(drivers::parse_device_uri(config.devices[i].uri));
      fusion::Tracker check(config.devices[i].tracker);  // validates the tracker settings
      std::unique_ptr<drivers::Source> source;
      try {
        source = drivers::open_source(uris.back());
      } catch (const std::invalid_argument&) {
        throw;
      } catch (const std::exception&) {
        if (uris.back().scheme == "sim") throw;
        // The runner tries again at once and logs the reason.
      }
      infos.push_back(DeviceInfo{paths[i], source ? source->driver() : uris.back().scheme, std::nullopt});
      sources.push_back(std::move(source));
      if (config.record_dir)
        recorders.push_back(std::make_unique<DeviceRecorder>(*config.record_dir, paths[i], config.devices[i].uri));
    }
  } catch (const std::exception& e) {
    daemon_log()->error("{}", e.what());
    return 1;
  }

  std::unique_ptr<Server> server;
  try {
    server = std::make_unique<Server>(io, config.server, infos);
  } catch (const std::exception& e) {
    daemon_log()->error("{}", e.what());
    return 1;
  }
  for (const auto& ep : server->local_endpoints())
    daemon_log()->info("listening on {}:{}", ep.address().to_string(), ep.port());
  for (const auto& r : recorders) daemon_log()->info("recording into {}", r->directory());
  std::unique_ptr<HttpServer> web;
  if (config.http) {
    try {
      web = std::make_unique<HttpServer>(*config.http, infos);
    } catch (const std::exception& e) {
      daemon_log()->error("{}", e.what());
      return 1;
    }
    daemon_log()->info("live display on {}", web->url());
  }
  // Beside the TCP server and the web hub: its own threads and a bounded queue, so a slow or
  // absent broker never holds up a reader thread (MqttPublisher).
  std::unique_ptr<MqttPublisher> mqtt;
  if (config.mqtt) {
    try {
      mqtt = std::make_unique<MqttPublisher>(*config.mqtt, infos);
    } catch (const std::exception& e) {
      daemon_log()->error("{}", e.what());
      return 1;
    }
    daemon_log()->info("publishing to {}", mqtt->description());
  }

  std::vector<std::unique_ptr<DeviceRunner>> runners;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    DeviceRecorder* recorder = recorders.empty() ? nullptr : recorders[i].get();
    Server* srv = server.get();
    HttpServer* www = web.get();
    MqttPublisher* broker = mqtt.get();
    RunnerSinks sinks;
    sinks.on_device = [&io, srv, www, broker, i](const DeviceInfo& info) {
      if (www) www->set_device(i, info);
      if (broker) broker->set_device(i, info);
      asio::post(io, [srv, i, info] { srv->set_device(i, info); });
    };
    auto in_flight = std::make_shared<std::atomic<std::size_t>>(0);  // reports posted, not yet published
    if (recorder)
      sinks.on_raw = [recorder](std::int64_t receive_ns, std::span<const std::uint8_t> bytes) {
        recorder->write_raw(receive_ns, bytes);
      };
    sinks.on_reports = [&io, srv, www, broker, i, recorder, in_flight](std::shared_ptr<const ReportBatch> batch) {
      if (recorder)
        for (const Report& r : *batch) recorder->write(r.sample, r.estimate);
      // The web server has its own loop and never waits: the TCP clients' loop does not see it.
      if (www) www->publish(i, batch);
      if (broker) broker->publish(i, batch);  // a push into a bounded queue
      in_flight->fetch_add(batch->size(), std::memory_order_relaxed);
      asio::post(io, [srv, i, in_flight, batch = std::move(batch)] {
        in_flight->fetch_sub(batch->size(), std::memory_order_relaxed);
        srv->publish(i, *batch);
      });
    };
    const auto& uri = uris[i];
    if (uri.param("speed") == "max") {
      // As fast as possible, but not faster than the event loop and the clients that read: wait
      // while the loop or a client queue is half full, at most 2 s per sample.
      const std::size_t limit = std::max<std::size_t>(config.server.client_queue_limit / 2, 1);
      // After one wait that gave up (a client that stopped reading), do not wait again until the
      // backlog is back under the limit: that client then fills its queue and is dropped.
      sinks.wait_for_room = [srv, in_flight, limit, gave_up = false](const std::atomic<bool>& stop) mutable {
        auto full = [&] { return in_flight->load(std::memory_order_relaxed) > 256 || srv->backlog() > limit; };
        if (!full()) {
          gave_up = false;
          return;
        }
        if (gave_up) return;
        const auto give_up_at = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (full() && !stop && std::chrono::steady_clock::now() < give_up_at)
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        gave_up = full();
      };
    }
    runners.push_back(std::make_unique<DeviceRunner>(paths[i], std::move(sources[i]),
                                                     config.devices[i].tracker, std::move(sinks),
                                                     [uri] { return drivers::open_source(uri); }));
    // A batch (two lines a report with "imu") must fit in a client queue on top of the half that
    // wait_for_room allows.
    runners.back()->set_max_batch(config.server.client_queue_limit / 8);
  }

  asio::steady_timer flush_timer(io);
  if (!recorders.empty()) schedule_flush(flush_timer, recorders);

  signals.async_wait([&](std::error_code ec, int signal_number) {
    if (ec) return;
    daemon_log()->info("{}: shutting down", signal_name(signal_number));
    for (auto& r : runners) r->stop();
    for (auto& r : recorders) r->close();
    flush_timer.cancel();
    const auto& s = server->stats();
    daemon_log()->info(
        "clients: {} accepted, {} dropped for not reading, {} disconnected, {} refused (too many), {} dropped for "
        "bad requests, {} bad requests",
        s.clients_accepted, s.clients_dropped_slow, s.clients_disconnected, s.clients_refused, s.clients_dropped_bad,
        s.requests_bad);
    server->stop();
    if (web) web->stop();
    if (mqtt) mqtt->stop();  // after the runners: their last presence goes out first
    io.stop();
  });

  if (web) web->start();
  if (mqtt) mqtt->start();
  for (auto& r : runners) r->start();
  io.run();
  for (auto& r : runners) r->stop();
  for (auto& r : recorders) r->close();
  if (web) web->stop();
  if (mqtt) mqtt->stop();
  daemon_log()->info("stopped");
  return 0;
}

}  // namespace imud::daemon
