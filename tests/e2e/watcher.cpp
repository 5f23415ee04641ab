#include "watcher.hpp"

#include <cmath>

namespace imud::e2e {

void Watcher::run() {
  while (!stop_) {
    std::optional<std::string> line;
    try {
      line = client_.tcp.read_line(200ms);
    } catch (const std::exception&) {
      return;  // the daemon closed the connection
    }
    if (!line) continue;
    const json j = json::parse(*line, nullptr, false);
    std::lock_guard lock(mutex);
    if (j.is_discarded() || line->find("null") != std::string::npos || line->find("nan") != std::string::npos) {
      ++bad_lines;
      continue;
    }
    const std::string cls = j.value("class", "");
    if (cls == "DEVICE") devices[j.value("path", "")].push_back(j);
    if (cls != "ATT") continue;
    double norm2 = 0;
    for (const auto& v : j["q_world_body"]) norm2 += v.get<double>() * v.get<double>();
    if (!(std::abs(norm2 - 1.0) < 1e-6)) ++bad_lines;
    att_t_ns[j.value("device", "")].push_back(j.value("imud_t_ns", std::int64_t{0}));
    if (const auto flags = j.find("imud_flags"); flags != j.end() && flags->is_array())
      for (const auto& f : *flags)
        if (f == "clock_restart") ++clock_restarts[j.value("device", "")];
  }
}

long gaps_in(const std::vector<std::int64_t>& t_ns, std::int64_t step_ns) {
  long gaps = 0;
  for (std::size_t i = 1; i < t_ns.size(); ++i)
    if (t_ns[i] - t_ns[i - 1] != step_ns) ++gaps;
  return gaps;
}

bool strictly_increasing(const std::vector<std::int64_t>& t_ns) {
  for (std::size_t i = 1; i < t_ns.size(); ++i)
    if (t_ns[i] <= t_ns[i - 1]) return false;
  return true;
}

}  // namespace imud::e2e
