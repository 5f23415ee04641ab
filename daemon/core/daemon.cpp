#include "daemon.hpp"

#include "device_runner.hpp"
#include "http_server.hpp"
#include "mqtt_publisher.hpp"
#include "named_logs.hpp"
#include "recorder.hpp"
#include "report_sink.hpp"
#include "server.hpp"

#include "imud/drivers/hid/hid_source.hpp"
#include "imud/drivers/open_source.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <vector>

namespace imud::daemon {

namespace {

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

/// ?TARE from any client, to the device's runner (which applies it on its own thread).
class RunnerControl final : public DeviceControl {
 public:
  explicit RunnerControl(const std::vector<std::unique_ptr<DeviceRunner>>& runners) : runners_(runners) {}
  std::optional<std::string> tare(std::size_t device, const TareCommand& command) override {
    if (device >= runners_.size()) return std::string("TARE: no such device");
    return runners_[device]->request_tare(command);
  }

 private:
  const std::vector<std::unique_ptr<DeviceRunner>>& runners_;
};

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
  // its runner logs why and keeps trying to open it (DeviceRunner, Backoff).
  std::vector<std::unique_ptr<drivers::Source>> sources;
  std::vector<drivers::DeviceUri> uris;
  std::vector<DeviceInfo> infos;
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
        // The simulator is always there: what fails to open it (a scenario file) is a mistake.
        if (uris.back().scheme == "sim") throw;
        // The runner tries again at once and logs the reason.
      }
      infos.push_back(DeviceInfo{paths[i], source ? source->driver() : uris.back().scheme, std::nullopt});
      sources.push_back(std::move(source));
    }
  } catch (const std::exception& e) {
    daemon_log()->error("{}", e.what());
    return 1;
  }

  // The publishers, in the order they stop: the recording is closed first, MQTT last so that the
  // devices' last presence goes out. Each takes every device event from the reader threads without
  // waiting (ReportSink).
  std::vector<std::unique_ptr<ReportSink>> sinks;
  try {
    if (config.record_dir) {
      std::vector<std::string> device_uris;
      for (const DeviceConfig& d : config.devices) device_uris.push_back(d.uri);
      auto recorder = std::make_unique<Recorder>(*config.record_dir, paths, device_uris);
      for (const auto& d : recorder->directories()) daemon_log()->info("recording into {}", d);
      sinks.push_back(std::move(recorder));
    }
    auto tcp = std::make_unique<Server>(io, config.server, infos);
    for (const auto& ep : tcp->local_endpoints())
      daemon_log()->info("listening on {}:{}", ep.address().to_string(), ep.port());
    sinks.push_back(std::move(tcp));
    if (config.http) {
      auto web = std::make_unique<HttpServer>(*config.http, infos);
      daemon_log()->info("live display on {}", web->url());
      sinks.push_back(std::move(web));
    }
    if (config.mqtt) {
      auto mqtt = std::make_unique<MqttPublisher>(*config.mqtt, infos);
      daemon_log()->info("publishing to {}", mqtt->description());
      sinks.push_back(std::move(mqtt));
    }
  } catch (const std::exception& e) {
    daemon_log()->error("{}", e.what());
    return 1;
  }

  if (config.state_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*config.state_dir, ec);
    if (ec || !std::filesystem::is_directory(*config.state_dir, ec)) {
      daemon_log()->error("state directory {}: {}", *config.state_dir, ec ? ec.message() : "not a directory");
      return 1;
    }
    daemon_log()->info("device state in {} (written every {} s while a device runs)", *config.state_dir, config.state_save_interval_s);
  }
  std::vector<std::unique_ptr<DeviceRunner>> runners;
  RunnerControl control(runners);
  for (const auto& s : sinks) s->set_control(&control);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    RunnerSinks to_sinks;
    to_sinks.on_device = [&sinks, i](const DeviceInfo& info) {
      for (const auto& s : sinks) s->set_device(i, info);
    };
    to_sinks.on_reports = [&sinks, i](std::shared_ptr<const ReportBatch> batch) {
      for (const auto& s : sinks) s->publish(i, batch);
    };
    if (std::any_of(sinks.begin(), sinks.end(), [](const auto& s) { return s->wants_raw(); }))
      to_sinks.on_raw = [&sinks, i](std::int64_t receive_ns, std::span<const std::uint8_t> bytes) {
        for (const auto& s : sinks) s->record_raw(i, receive_ns, bytes);
      };
    // A source that is not real time goes as fast as the sinks that must not lose its reports take
    // them: at most 2 s per wait, and after a wait that gave up (a client that stopped reading) not
    // again until they have room, so that client fills its queue and is dropped.
    // (The runner asks only for a source that says it is unpaced, drivers::Pacing.)
    to_sinks.wait_for_room = [&sinks, gave_up = false](const std::atomic<bool>& stop) mutable {
      const auto now = std::chrono::steady_clock::now();
      const auto deadline = gave_up ? now : now + std::chrono::seconds(2);
      bool room = true;
      for (const auto& s : sinks) room = s->wait_for_room(deadline, stop) && room;
      gave_up = !room;
    };
    const drivers::DeviceUri uri = uris[i];
    runners.push_back(std::make_unique<DeviceRunner>(paths[i], std::move(sources[i]), config.devices[i].tracker,
                                                     std::move(to_sinks), [uri] { return drivers::open_source(uri); }));
    // A batch (two lines a report with "imu") must fit in a client queue on top of the half that
    // wait_for_room allows.
    runners.back()->set_max_batch(config.server.client_queue_limit / 8);
    runners.back()->set_declination(config.devices[i].declination_deg);
    if (config.state_dir) runners.back()->set_state_dir(*config.state_dir);
    runners.back()->set_state_save_interval(std::chrono::milliseconds(std::llround(config.state_save_interval_s * 1e3)));
  }

  signals.async_wait([&](boost::system::error_code ec, int signal_number) {
    if (ec) return;
    daemon_log()->info("{}: shutting down", signal_name(signal_number));
    io.stop();
  });

  for (const auto& s : sinks) s->start();
  for (auto& r : runners) r->start();
  io.run();
  // The devices first, so nothing is published after a sink stopped; then each sink in turn.
  for (auto& r : runners) r->stop();
  for (const auto& s : sinks) s->stop();
  daemon_log()->info("stopped");
  return 0;
}

}  // namespace imud::daemon
