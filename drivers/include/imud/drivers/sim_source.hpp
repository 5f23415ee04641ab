#pragma once
// sim:NAME or sim:FILE.toml — the simulator as a device: runs a scenario (a built-in name or a
// scenario file, see imud/sim/builtin_scenarios.hpp) and returns its IMU samples, timestamped in ns
// by the simulator's clock (starting at 0).
//   ?speed=1 (default) paced to real time; ?speed=N N times faster; ?speed=max as fast as possible
//   ?rate=HZ IMU sample rate   ?seed=N noise seed   ?ideal=1 noise-free   ?duration=S stop after S s
//   ?burst_ms=N delivery interval (default 10; 0: every sample at its own time)
// Paced samples are delivered in bursts, as a USB IMU delivers packets: a sample is due at
// start + t / speed, and becomes readable at the first burst tick (start + k · burst_ms) at or
// after that, together with every other sample due by then. So a 1 kHz simulator wakes its reader
// 100 times a second (with the default 10 ms), not 1000, and the reader handles a batch per wakeup.
// A scenario whose run.duration is "forever" (all built-ins) never ends; a bounded one ends with
// ReadStatus::end.

#include "imud/drivers/device_uri.hpp"
#include "imud/drivers/source.hpp"
#include "imud/sim/scenario.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace imud::sim {
class Simulation;
}

namespace imud::drivers {

struct SimSourceOptions {
  std::optional<double> speed = 1.0;  // nullopt: as fast as possible
  std::optional<double> rate_hz;
  std::optional<std::uint64_t> seed;
  bool ideal = false;
  std::optional<double> duration_s;
  std::chrono::milliseconds burst{10};  // delivery interval of paced samples; 0: one at a time
};

/// Reads the URI's parameters; throws std::invalid_argument naming the URI for bad values or
/// unknown parameters.
SimSourceOptions parse_sim_options(const DeviceUri& uri);

class SimSource final : public Source {
 public:
  /// The options' rate, seed, ideal and duration override the scenario's.
  SimSource(std::string uri_text, sim::Scenario scenario, const SimSourceOptions& options = {});
  ~SimSource() override;

  ReadStatus read(fusion::ImuSample& sample, std::chrono::milliseconds timeout) override;
  const std::string& uri() const override { return uri_; }
  std::string driver() const override { return "sim"; }
  Pacing pacing() const override { return speed_ ? Pacing::paced : Pacing::unpaced; }

  /// The running simulation (true state, for tests and ground truth).
  const sim::Simulation& simulation() const { return *sim_; }

 private:
  std::string uri_;
  std::optional<double> speed_;
  std::chrono::steady_clock::duration burst_;
  std::unique_ptr<sim::Simulation> sim_;
  std::optional<fusion::ImuSample> pending_;  // produced but not yet due
  bool started_ = false;
  std::chrono::steady_clock::time_point wall_start_;
};

/// sim:NAME or sim:FILE.toml with the parameters above. Throws std::invalid_argument for bad
/// parameters or an unknown built-in name, sim::ScenarioError for a bad scenario file.
std::unique_ptr<Source> make_sim_source(const DeviceUri& uri);

}  // namespace imud::drivers
