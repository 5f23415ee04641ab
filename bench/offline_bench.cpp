// ns per sample of the whole offline pass (fusion/offline_smoother.hpp: both tracker passes and the
// combination) over a recording of a minute and of an hour at 1 kHz, against the online tracker on
// the same minute.
#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/rotation.hpp"
#include "imud/fusion/tracker.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {
using namespace imud::fusion;

// A smooth rotation sampled at 1 kHz for 60 s, with the ideal accelerometer and magnetometer it
// implies, and a still first second (a rest, as most recordings start).
std::vector<ImuSample> make_recording(std::size_t minutes) {
  constexpr double kDt = 0.001;
  std::vector<ImuSample> samples(minutes * 60'000);
  Quat q = Quat::Identity();
  const Vec3 m_world(0.0, 20.0, -40.0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    ImuSample& s = samples[k];
    s.timestamp_ns = static_cast<std::int64_t>(k) * 1'000'000;
    const double on = t < 1.0 ? 0.0 : 1.0;
    s.gyro_rad_s = on * Vec3(1.0 * std::sin(2.0 * t), 0.8 * std::cos(1.3 * t), 0.5 * std::sin(0.7 * t));
    q = (q * exp_rotation_vector(s.gyro_rad_s * kDt)).normalized();
    s.accel_m_s2 = q.conjugate() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
    s.mag_uT = q.conjugate() * m_world;
  }
  return samples;
}

void BM_Offline(benchmark::State& state) {
  const auto samples = make_recording(static_cast<std::size_t>(state.range(0)));
  OfflineParams params;
  for (auto _ : state) {
    std::size_t n = 0;
    smooth_offline(samples, params, [&n](std::size_t, const Estimate& e) {
      benchmark::DoNotOptimize(e.q_world_body);
      ++n;
    });
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * samples.size()));
}

void BM_OnlineTracker(benchmark::State& state) {
  const auto samples = make_recording(1);
  for (auto _ : state) {
    Tracker tracker(TrackerConfig{});
    for (const ImuSample& s : samples) {
      auto e = tracker.update(s);
      benchmark::DoNotOptimize(e);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * samples.size()));
}

}  // namespace

// Minutes of recording: the hour is the length (1 GB of samples and results; three iterations).
BENCHMARK(BM_Offline)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Offline)->Arg(60)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnlineTracker)->Unit(benchmark::kMillisecond);
