// ns per sample for each filter alone (the OrientationFilter::update call) and for the whole
// tracker (remap, input rules, rest detection, bias, filter, estimate).
#include "imud/fusion/complementary_filter.hpp"
#include "imud/fusion/gyro_filter.hpp"
#include "imud/fusion/layered_filter.hpp"
#include "imud/fusion/tracker.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {
using namespace imud::fusion;

// A smooth rotation sampled at 400 Hz, with the ideal accelerometer and magnetometer it implies.
std::vector<ImuSample> make_samples() {
  std::vector<ImuSample> samples(4096);
  Quat q = Quat::Identity();
  const Vec3 m_world(0.0, 20.0, -40.0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = static_cast<double>(k) * 0.0025;
    ImuSample& s = samples[k];
    s.timestamp_ns = static_cast<std::int64_t>(k) * 2'500'000;
    s.gyro_rad_s = Vec3(1.0 * std::sin(2.0 * t), 0.8 * std::cos(1.3 * t), 0.5 * std::sin(0.7 * t));
    q = integrate_exponential(q, s.gyro_rad_s, 0.0025);
    s.accel_m_s2 = q.conjugate() * Vec3(0.0, 0.0, kStandardGravity_m_s2);
    s.mag_uT = q.conjugate() * m_world;
  }
  return samples;
}

void run_filter(benchmark::State& state, OrientationFilter& filter, bool with_mag) {
  const auto samples = make_samples();
  filter.initialize(Quat::Identity());
  std::size_t k = 0;
  for (auto _ : state) {
    const ImuSample& s = samples[k];
    FilterStep step;
    step.dt_s = 0.0025;
    step.omega_body_rad_s = s.gyro_rad_s;
    step.accel_m_s2 = &*s.accel_m_s2;
    step.mag_uT = with_mag ? &*s.mag_uT : nullptr;
    filter.update(step);
    benchmark::DoNotOptimize(filter.q_world_body());
    k = (k + 1) & (samples.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_GyroFilter(benchmark::State& state) {
  GyroFilter filter;
  run_filter(state, filter, false);
}
void BM_ComplementaryFilter6D(benchmark::State& state) {
  ComplementaryFilter filter;
  run_filter(state, filter, false);
}
void BM_ComplementaryFilter9D(benchmark::State& state) {
  ComplementaryFilter filter;
  run_filter(state, filter, true);
}
void BM_LayeredFilter6D(benchmark::State& state) {
  LayeredFilter filter;
  run_filter(state, filter, false);
}
void BM_LayeredFilter9D(benchmark::State& state) {
  LayeredFilter filter;
  run_filter(state, filter, true);
}

void BM_Tracker(benchmark::State& state, const char* filter_name) {
  auto samples = make_samples();
  TrackerConfig config;
  config.filter = filter_name;
  Tracker tracker(config);
  std::size_t k = 0;
  std::int64_t t_ns = 0;
  for (auto _ : state) {
    ImuSample s = samples[k];
    s.timestamp_ns = t_ns;
    t_ns += 2'500'000;
    benchmark::DoNotOptimize(tracker.update(s));
    k = (k + 1) & (samples.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
}  // namespace

BENCHMARK(BM_GyroFilter);
BENCHMARK(BM_ComplementaryFilter6D);
BENCHMARK(BM_ComplementaryFilter9D);
BENCHMARK(BM_LayeredFilter6D);
BENCHMARK(BM_LayeredFilter9D);
BENCHMARK_CAPTURE(BM_Tracker, gyro, "gyro");
BENCHMARK_CAPTURE(BM_Tracker, complementary, "complementary");
BENCHMARK_CAPTURE(BM_Tracker, layered, "layered");
