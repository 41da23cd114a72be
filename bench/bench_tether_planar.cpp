// Planar tether deployment: one nominal-program run (paper Table 1, k_theta = -100, 2500 s,
// dopri5 rtol 1e-10, 0.5 s output grid) and one design solve (t1 and k_v free from Table 1
// +20 %, l_end = 1000 m within 1 cm, residual speed <= 0.0758 m/s). Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "kosmodyn/sim/planar_deployment_system.hpp"
#include "kosmodyn/sim/program_designer.hpp"

namespace {

void BM_TetherPlanarNominalRun(benchmark::State& state) {
  kosmodyn::sim::PlanarDeploymentConfig c;  // paper Table 1
  c.initial.l0_m = 0.2;
  const auto options = kosmodyn::sim::default_planar_run_options(2500.0);
  long steps = 0;
  for (auto _ : state) {
    const auto r = kosmodyn::sim::run_planar_deployment(c, options);
    steps = r.run.stats.steps;
    benchmark::DoNotOptimize(r.end_of_braking_length_m);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_TetherPlanarNominalRun)->Unit(benchmark::kMillisecond);

void BM_TetherPlanarDesignSolve(benchmark::State& state) {
  kosmodyn::sim::DesignRequest q;
  q.start.initial.l0_m = 0.2;
  q.start.program.t1_s = 240.0;
  q.start.program.brake_gain_kgps = 0.2424;
  q.start.targets.residual_speed_bound_mps = 0.0758;
  q.run_options = kosmodyn::sim::default_planar_run_options(20000.0);
  q.free = {{kosmodyn::sim::DesignParameter::T1}, {kosmodyn::sim::DesignParameter::BrakeGain}};
  int sims = 0;
  for (auto _ : state) {
    const auto d = kosmodyn::sim::design_program(q);
    sims = d.simulations;
    benchmark::DoNotOptimize(d.feasible);
  }
  state.counters["simulations"] = sims;
}
BENCHMARK(BM_TetherPlanarDesignSolve)->Unit(benchmark::kMillisecond);

}  // namespace
