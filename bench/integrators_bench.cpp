// ns per integration step for each method, on a rate that changes every sample.
#include "imud/fusion/integrators.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

namespace {
using imud::fusion::IntegratorKind;
using imud::fusion::Quat;
using imud::fusion::Vec3;

// A precomputed table of rates, so the benchmark measures integration and not rate synthesis.
std::array<Vec3, 1024> make_rates() {
  std::array<Vec3, 1024> rates{};
  for (std::size_t k = 0; k < rates.size(); ++k) {
    const double t = static_cast<double>(k) * 0.0025;
    rates[k] = Vec3(3.0 * std::sin(2.0 * t), 2.0 * std::cos(1.3 * t), 1.5 * std::sin(0.7 * t + 1.0));
  }
  return rates;
}

void BM_Integrator(benchmark::State& state, IntegratorKind kind) {
  const auto rates = make_rates();
  imud::fusion::Integrator integrator(kind);
  Quat q = Quat::Identity();
  std::size_t k = 0;
  for (auto _ : state) {
    q = integrator.step(q, rates[k], 0.0025);
    k = (k + 1) & (rates.size() - 1);
    benchmark::DoNotOptimize(q);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
}  // namespace

BENCHMARK_CAPTURE(BM_Integrator, euler, IntegratorKind::euler);
BENCHMARK_CAPTURE(BM_Integrator, exponential, IntegratorKind::exponential);
BENCHMARK_CAPTURE(BM_Integrator, coning, IntegratorKind::coning);
