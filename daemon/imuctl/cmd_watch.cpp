// imuctl watch [HOST:PORT]: a live terminal view of every device, redrawn in place (plain ANSI
// cursor moves, so it works over ssh); reconnects when the daemon goes away.

#include "commands.hpp"
#include "option_range.hpp"
#include "stop_signal.hpp"

#include "listen_address.hpp"
#include "tcp_client.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <thread>

namespace imud::imuctl {

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;


struct WatchOptions {
  std::string address = "127.0.0.1:2948";
  double rate_hz = 30;
  std::string frame = "ENU";
};

struct DeviceView {
  json att;                      // latest ATT
  std::string driver;
  bool active = true;
  std::deque<Clock::time_point> arrivals;  // last second of ATT arrivals, for the message rate
};

double num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string flags_text(const json& att) {
  std::string out;
  if (const auto it = att.find("imud_flags"); it != att.end() && it->is_array())
    for (const auto& f : *it) out += (out.empty() ? "" : " ") + f.get<std::string>();
  return out.empty() ? "ok" : out;
}

void draw(const std::string& address, const std::string& state, const std::map<std::string, DeviceView>& devices) {
  std::string s = "\x1b[H";  // home; each line clears its own rest, then the rest of the screen
  auto line = [&s](const std::string& text) { s += text + "\x1b[K\n"; };
  char buf[256];
  line("imud at " + address + " - " + state + "   (Ctrl-C quits)");
  line("");
  if (devices.empty()) line("no devices yet");
  for (const auto& [path, d] : devices) {
    std::snprintf(buf, sizeof buf, "%s  [%s]%s  %zu msg/s", path.c_str(), d.driver.c_str(),
                  d.active ? "" : "  (gone)", d.arrivals.size());
    line(buf);
    const json& a = d.att;
    if (a.is_null()) {
      line("  waiting for data");
      line("");
      continue;
    }
    const auto q = a.value("q_world_body", json::array());
    if (q.is_array() && q.size() == 4)
      std::snprintf(buf, sizeof buf, "  q_world_body  w %+8.5f  x %+8.5f  y %+8.5f  z %+8.5f   (%s)", q[0].get<double>(),
                    q[1].get<double>(), q[2].get<double>(), q[3].get<double>(),
                    a.value("imud_frame", std::string("ENU")).c_str());
    else
      std::snprintf(buf, sizeof buf, "  q_world_body  -");
    line(buf);
    std::snprintf(buf, sizeof buf, "  roll %+8.2f°  pitch %+8.2f°  yaw %+8.2f°  heading %7.2f°", num(a, "roll"),
                  num(a, "pitch"), num(a, "yaw"), num(a, "heading"));
    line(buf);
    std::snprintf(buf, sizeof buf, "  gyro  %+9.3f %+9.3f %+9.3f °/s   acc %+8.3f %+8.3f %+8.3f m/s²", num(a, "gyro_x"),
                  num(a, "gyro_y"), num(a, "gyro_z"), num(a, "acc_x"), num(a, "acc_y"), num(a, "acc_z"));
    line(buf);
    const auto bias = a.value("imud_gyro_bias", json::array());
    if (bias.is_array() && bias.size() == 3)
      std::snprintf(buf, sizeof buf, "  bias  %+9.4f %+9.4f %+9.4f °/s   status %s", bias[0].get<double>(),
                    bias[1].get<double>(), bias[2].get<double>(), flags_text(a).c_str());
    else
      std::snprintf(buf, sizeof buf, "  status %s", flags_text(a).c_str());
    line(buf);
    line("");
  }
  s += "\x1b[J";
  std::fputs(s.c_str(), stdout);
  std::fflush(stdout);
}

int run_watch(const WatchOptions& o) {
  const auto address = daemon::parse_listen_address(o.address);
  if (!address) {
    std::fprintf(stderr, "imuctl: '%s' is not HOST:PORT\n", o.address.c_str());
    return 2;
  }
  install_stop_signals();
  std::fputs("\x1b[?25l\x1b[2J", stdout);  // hide the cursor, clear once
  std::map<std::string, DeviceView> devices;
  std::string state = "connecting";
  auto last_draw = Clock::time_point{};
  while (!stop_requested()) {
    daemon::TcpLineClient client;
    try {
      client.connect(address->host, address->port, std::chrono::seconds(2));
      json watch{{"enable", true}, {"json", true}, {"rate", o.rate_hz}, {"frame", o.frame}};
      client.send("?WATCH=" + watch.dump() + ";\n");
      state = "connected";
      while (!stop_requested()) {
        const auto text = client.read_line(std::chrono::milliseconds(100));
        const auto now = Clock::now();
        if (text) {
          const json j = json::parse(*text, nullptr, false);
          const std::string cls = j.is_object() ? j.value("class", "") : "";
          if (cls == "ATT") {
            auto& d = devices[j.value("device", "?")];
            d.att = j;
            d.active = true;
            d.arrivals.push_back(now);
          } else if (cls == "DEVICES") {
            for (const auto& dev : j.value("devices", json::array())) {
              auto& d = devices[dev.value("path", "?")];
              d.driver = dev.value("driver", "");
              d.active = !dev.contains("activated") || !dev["activated"].is_number();
            }
          } else if (cls == "DEVICE") {
            auto& d = devices[j.value("path", "?")];
            d.driver = j.value("driver", d.driver);
            d.active = !j.contains("activated") || !j["activated"].is_number();
          }
        }
        for (auto& [path, d] : devices)
          while (!d.arrivals.empty() && now - d.arrivals.front() > std::chrono::seconds(1)) d.arrivals.pop_front();
        if (now - last_draw >= std::chrono::milliseconds(100)) {
          draw(o.address, state, devices);
          last_draw = now;
        }
      }
    } catch (const std::exception& e) {
      state = std::string(e.what()) + "; retrying every second";
      for (auto& [path, d] : devices) d.arrivals.clear();
      draw(o.address, state, devices);
      for (int i = 0; i < 10 && !stop_requested(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  std::fputs("\x1b[?25h\n", stdout);  // cursor back
  return 0;
}

}  // namespace

void add_watch_command(CLI::App& app) {
  auto options = std::make_shared<WatchOptions>();
  auto* cmd = app.add_subcommand("watch", "Live terminal view of a running imud");
  cmd->add_option("address", options->address, "imud's HOST:PORT")->capture_default_str();
  cmd->add_option("--rate", options->rate_hz, "updates per second asked from the daemon")
      ->check(imud::imuctl::in_range(imud::daemon::ranges::kMessageRate_Hz))
      ->capture_default_str();
  cmd->add_option("--frame", options->frame, "world frame of the angles")->check(CLI::IsMember({"ENU", "NED"}));
  cmd->callback([options] { exit_code() = run_watch(*options); });
}

}  // namespace imud::imuctl
