// imud_mqtt_probe: measures imud's MQTT output from a subscriber (not part of the daemon).
//   imud_mqtt_probe PORT TOPIC_FILTER SECONDS [WARMUP_SECONDS]
// Subscribes to TOPIC_FILTER on the broker at 127.0.0.1:PORT (QoS 0), waits WARMUP_SECONDS
// (default 2), then for SECONDS counts messages and, for those with imud_t_in_ns (`timing = true`
// in [mqtt]; steady_clock = CLOCK_MONOTONIC, the same clock here on the same machine), the latency
// from the sample entering the tracker to the message reaching this subscriber: p50 / p99 / max.
// Also how many distinct topics sent messages, and the fewest and most messages of one topic.

#include <mosquitto.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// The integer after "KEY": in a JSON text, without parsing the whole object.
bool find_int(const char* text, std::size_t len, const char* key, long long& out) {
  const std::string_view v(text, len);
  const auto at = v.find(key);
  if (at == std::string_view::npos) return false;
  out = std::strtoll(text + at + std::strlen(key), nullptr, 10);
  return true;
}

struct Probe {
  std::string filter;
  std::atomic<bool> measuring{false};
  std::mutex mutex;
  std::vector<long long> latency_ns;
  std::map<std::string, long long> count;
  long long messages = 0;
};

double percentile(std::vector<long long>& v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return static_cast<double>(v[k]) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: imud_mqtt_probe PORT TOPIC_FILTER SECONDS [WARMUP_SECONDS]\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  Probe probe;
  probe.filter = argv[2];
  const double seconds = std::atof(argv[3]);
  const double warmup = argc > 4 ? std::atof(argv[4]) : 2.0;

  mosquitto_lib_init();
  mosquitto* mosq = mosquitto_new(nullptr, true, &probe);
  mosquitto_connect_callback_set(mosq, [](mosquitto* m, void* self, int rc) {
    if (rc == 0) mosquitto_subscribe(m, nullptr, static_cast<Probe*>(self)->filter.c_str(), 0);
  });
  mosquitto_message_callback_set(mosq, [](mosquitto*, void* self, const mosquitto_message* m) {
    const long long now = monotonic_ns();
    auto* p = static_cast<Probe*>(self);
    if (!p->measuring) return;
    const auto* text = static_cast<const char*>(m->payload);
    const auto len = static_cast<std::size_t>(m->payloadlen);
    std::lock_guard lock(p->mutex);
    ++p->messages;
    ++p->count[m->topic];
    long long t_in = 0;
    if (find_int(text, len, "\"imud_t_in_ns\":", t_in)) p->latency_ns.push_back(now - t_in);
  });
  if (mosquitto_connect(mosq, "127.0.0.1", port, 30) != MOSQ_ERR_SUCCESS) {
    std::fprintf(stderr, "imud_mqtt_probe: cannot connect to 127.0.0.1:%d\n", port);
    return 1;
  }
  mosquitto_loop_start(mosq);
  std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
  const long long start = monotonic_ns();
  probe.measuring = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  probe.measuring = false;
  const double elapsed_s = static_cast<double>(monotonic_ns() - start) / 1e9;
  mosquitto_disconnect(mosq);
  mosquitto_loop_stop(mosq, false);

  std::lock_guard lock(probe.mutex);
  long long min_count = -1, max_count = 0;
  for (const auto& [topic, n] : probe.count) {
    min_count = min_count < 0 ? n : std::min(min_count, n);
    max_count = std::max(max_count, n);
  }
  std::printf("messages %lld in %.1f s: %.0f msg/s over %zu topics (per topic %lld..%lld)\n", probe.messages,
              elapsed_s, static_cast<double>(probe.messages) / elapsed_s, probe.count.size(), min_count, max_count);
  if (!probe.latency_ns.empty()) {
    auto& v = probe.latency_ns;
    const double p50 = percentile(v, 0.5), p99 = percentile(v, 0.99);
    const double max = static_cast<double>(*std::max_element(v.begin(), v.end())) / 1e6;
    std::printf("latency (tracker in -> subscriber) p50 %.3f ms  p99 %.3f ms  max %.3f ms  (%zu samples)\n", p50, p99,
                max, v.size());
  } else {
    std::printf("no imud_t_in_ns in the messages: set timing = true in [mqtt]\n");
  }
  mosquitto_destroy(mosq);
  mosquitto_lib_cleanup();
  return 0;
}
