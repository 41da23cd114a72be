// Time of the hand-written ADCS-day baseline (bench/adcs_day_baseline.hpp): one day of RK4 at
// 0.1 s with the 10 Hz PD tick (864 000 steps), and one orbit. The general spacecraft assembly is
// timed against BM_AdcsDayBaseline (goal: within 1.75x).
#include <benchmark/benchmark.h>

#include <cmath>

#include "adcs_day_baseline.hpp"

namespace {
using namespace kosmodyn;

void run_adcs_day(benchmark::State& state, double duration_s) {
  const bench::AdcsDayParams params;
  const double steps = std::round(duration_s / params.step_s);
  for (auto _ : state) {
    bench::AdcsDayBaselineResult r = bench::run_adcs_day_baseline(params, duration_s);
    benchmark::DoNotOptimize(r.checksum);
    benchmark::DoNotOptimize(r.x.back().data());
  }
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_AdcsDayBaseline(benchmark::State& state) { run_adcs_day(state, 86400.0); }
BENCHMARK(BM_AdcsDayBaseline)->Unit(benchmark::kMillisecond);

// One orbit: the Keplerian period of the default orbit (modern Earth, 500 km), rounded to a
// whole number of steps by the run itself.
void BM_AdcsDayBaselineOrbit(benchmark::State& state) {
  const bench::AdcsDayParams params;
  const models::orbit::CentralBody body = models::orbit::earth_modern();
  const double a_m = body.radius_m + params.altitude_m;
  run_adcs_day(state, 2.0 * math::kPi * std::sqrt(a_m * a_m * a_m / body.mu_m3_s2));
}
BENCHMARK(BM_AdcsDayBaselineOrbit)->Unit(benchmark::kMillisecond);

}  // namespace
