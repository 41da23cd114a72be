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

/// One hour of the baseline (36 000 steps), the yardstick of BM_AdcsHourAssembly.
void BM_AdcsHourBaseline(benchmark::State& state) { run_adcs_day(state, 3600.0); }
BENCHMARK(BM_AdcsHourBaseline)->Unit(benchmark::kMillisecond);

// One orbit: the Keplerian period of the default orbit (modern Earth, 500 km), rounded to a
// whole number of steps by the run itself.
void BM_AdcsDayBaselineOrbit(benchmark::State& state) {
  const bench::AdcsDayParams params;
  const models::orbit::CentralBody body = models::orbit::earth_modern();
  const double a_m = body.radius_m + params.altitude_m;
  run_adcs_day(state, 2.0 * math::kPi * std::sqrt(a_m * a_m * a_m / body.mu_m3_s2));
}
BENCHMARK(BM_AdcsDayBaselineOrbit)->Unit(benchmark::kMillisecond);

/// One right-hand side of the baseline (the same 17 states, four wheels, gravity gradient):
/// the yardstick for BM_AdcsDayAssemblyRhs.
void BM_AdcsDayBaselineRhs(benchmark::State& state) {
  using namespace bench::adcs_day_detail;
  const bench::AdcsDayParams params;
  const Rhs c = make_rhs(params, models::orbit::earth_modern().mu_m3_s2);
  alignas(64) double x[bench::kAdcsDayStateSize] = {6878e3, 0, 0, 0, 7612.6, 0, 1, 0, 0, 0, 1e-3, -1e-3, 2e-3, 10, -20, 30, -40};
  alignas(64) double dx[bench::kAdcsDayStateSize];
  const Vec4 u(1e-3, -2e-3, 3e-3, -4e-3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    derivatives(c, x, u, dx);
    benchmark::DoNotOptimize(dx);
  }
}
BENCHMARK(BM_AdcsDayBaselineRhs);

}  // namespace

// ---- the same day through the general assembly (scenarios/acs/adcs_day.yaml) --------------------

#include "kosmodyn/scenario/spacecraft_scenario.hpp"
#include "kosmodyn/sim/simulate.hpp"

namespace {

/// Keeps the state on the output grid (every 10 s), as the baseline keeps its rows.
class GridKeeper final : public kosmodyn::sim::Observer {
 public:
  explicit GridKeeper(std::size_t rows) { x_.reserve(rows); }
  void observe(double, const kosmodyn::sim::Vector& x, kosmodyn::sim::OutputReason reason) override {
    if (reason == kosmodyn::sim::OutputReason::Grid) x_.push_back(x[0]);
  }
  double last() const { return x_.empty() ? 0.0 : x_.back(); }

 private:
  std::vector<double> x_;
};

void run_assembly(benchmark::State& state, double duration_s) {
  kosmodyn::sim::RunOptions options;
  const kosmodyn::scenario::SpacecraftSetup setup =
      kosmodyn::scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml", &options);
  options.t_final_s = duration_s;
  for (auto _ : state) {
    kosmodyn::sim::spacecraft::SpacecraftSystem system(setup.model);
    const kosmodyn::sim::Vector x0 = system.initial_state(setup.orbit, setup.q_BI, setup.w_B);
    GridKeeper keeper(static_cast<std::size_t>(duration_s / options.output_interval_s) + 2);
    const kosmodyn::sim::RunResult r = kosmodyn::sim::simulate(system, x0, options, {&keeper});
    benchmark::DoNotOptimize(keeper.last());
    benchmark::DoNotOptimize(r.x_end.data());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(std::round(duration_s / options.integrator.fixed_step_s), benchmark::Counter::kIsIterationInvariantRate);
}

/// The ADCS day through the assembly: the ratio to BM_AdcsDayBaseline is the cost of generality.
void BM_AdcsDayAssembly(benchmark::State& state) { run_assembly(state, 86400.0); }
BENCHMARK(BM_AdcsDayAssembly)->Unit(benchmark::kMillisecond);

/// One hour of it (36 000 steps): short enough to run under callgrind, whose instruction counts
/// do not drift with the host's load (docs/benchmarks.md).
void BM_AdcsHourAssembly(benchmark::State& state) { run_assembly(state, 3600.0); }
BENCHMARK(BM_AdcsHourAssembly)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

struct AdcsParts {
  kosmodyn::scenario::SpacecraftSetup setup;
  kosmodyn::sim::RunOptions options;
  AdcsParts() { setup = kosmodyn::scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml", &options); }
};

/// One right-hand side of the ADCS day's assembly (17 states, 4 wheels, gravity gradient).
void BM_AdcsDayAssemblyRhs(benchmark::State& state) {
  const AdcsParts p;
  kosmodyn::sim::spacecraft::SpacecraftSystem sys(p.setup.model);
  kosmodyn::sim::Vector x = sys.initial_state(p.setup.orbit, p.setup.q_BI, p.setup.w_B);
  kosmodyn::sim::Vector xdot(x.size());
  sys.on_sample(0, 0, 0.0, x);
  for (auto _ : state) {
    sys.derivatives(0.0, x, xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
BENCHMARK(BM_AdcsDayAssemblyRhs);

/// One flight-software tick of the ADCS day (renormalise, truth sensor with Sun and field, PD,
/// distribution, latch).
void BM_AdcsDayAssemblyTick(benchmark::State& state) {
  const AdcsParts p;
  kosmodyn::sim::spacecraft::SpacecraftSystem sys(p.setup.model);
  kosmodyn::sim::Vector x = sys.initial_state(p.setup.orbit, p.setup.q_BI, p.setup.w_B);
  std::int64_t tick = 0;
  for (auto _ : state) {
    sys.on_sample(0, tick, 0.1 * static_cast<double>(tick), x);
    ++tick;
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_AdcsDayAssemblyTick);

}  // namespace

namespace {

/// The hybrid loop's own cost per step with the ADCS day's shape: 17 states, a zero right-hand
/// side, a tick at every 0.1 s RK4 step and five events that never fire. What is left above
/// this in BM_AdcsDayAssembly is the physics and the flight software.
class LoopShape final : public kosmodyn::sim::HybridSystem {
 public:
  std::size_t state_size() const override { return 17; }
  kosmodyn::sim::RhsStatus derivatives(double, const kosmodyn::sim::Vector&, kosmodyn::sim::Vector& xdot) const override {
    xdot.setZero();
    return kosmodyn::sim::RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 5; }
  kosmodyn::sim::EventDecl event_decl(std::size_t) const override { return {"e", kosmodyn::sim::Crossing::Falling}; }
  void event_functions(double, const kosmodyn::sim::Vector&, kosmodyn::sim::Vector& g) const override { g.setOnes(); }
  std::size_t sample_clock_count() const override { return 1; }
  kosmodyn::sim::SampleClockDecl sample_clock(std::size_t) const override { return {"fsw", 0.1}; }
  void on_sample(std::size_t, std::int64_t, double, kosmodyn::sim::Vector&) override {}
  std::vector<kosmodyn::sim::SignalDecl> signals() const override { return {{"x0", "1"}}; }
  void outputs(double, const kosmodyn::sim::Vector& x, kosmodyn::sim::Vector& y) const override { y[0] = x[0]; }
};

void BM_HybridLoopOverheadAdcsShape(benchmark::State& state) {
  LoopShape sys;
  kosmodyn::sim::RunOptions o;
  o.t_final_s = 8640.0;  // a tenth of the day: 86 400 steps
  o.output_interval_s = 10.0;
  o.integrator.method = "rk4";
  o.integrator.fixed_step_s = 0.1;
  const kosmodyn::sim::Vector x0 = kosmodyn::sim::Vector::Ones(17);
  for (auto _ : state) {
    const kosmodyn::sim::RunResult r = kosmodyn::sim::simulate(sys, x0, o, {});
    benchmark::DoNotOptimize(r.x_end.data());
  }
  state.counters["ns_per_step"] = benchmark::Counter(86400.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_HybridLoopOverheadAdcsShape)->Unit(benchmark::kMillisecond);

}  // namespace
