// Speed of the spatial formation model (docs/benchmarks.md): one right-hand side, and the whole
// Fig. 5 deployment (2500 s) per integrator at rtol 1e-8.
#include <benchmark/benchmark.h>

#include <string>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

using namespace kosmodyn;

namespace {

// The repository root from this file's compile-time path (CMake passes absolute paths), so the
// benchmark finds scenarios/ without a CMake definition.
std::string source_dir() {
  std::string f = __FILE__;
  return f.substr(0, f.rfind("/bench/"));
}
#define KOSMODYN_SOURCE_DIR_BENCH source_dir()

scenario::TetherSpatialCampaign fig5() {
  return scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR_BENCH) + "/scenarios/paper/fig5.yaml");
}

void BM_SpatialRhsFig5(benchmark::State& state) {
  const auto c = fig5();
  auto p = scenario::prepare_tether_spatial_run(c, 0);
  auto& sys = p.job->system();
  const sim::Vector x = p.job->initial_state();
  sim::Vector xd(x.size());
  for (auto _ : state) {
    sys.derivatives(10.0, x, xd);
    benchmark::DoNotOptimize(xd.data());
  }
}
BENCHMARK(BM_SpatialRhsFig5);

// Loading the Fig. 5 file: parsing, checking and building the deployers' nominal program (the
// planar model of part 1 at rtol 1e-10), which every run of the campaign then shares.
void BM_Fig5LoadAndPlan(benchmark::State& state) {
  for (auto _ : state) {
    auto c = fig5();
    benchmark::DoNotOptimize(c.nominal_program.get());
  }
}
BENCHMARK(BM_Fig5LoadAndPlan)->Unit(benchmark::kMillisecond);

// What a run costs besides its integration: compiling the case from the campaign (dispersions,
// the model, the deployers) and building the job and its system, i.e. a run to t = 1 ms.
void BM_Fig5RunSetup(benchmark::State& state) {
  auto c = fig5();
  c.common.run.t_final_s = 1e-3;
  for (auto _ : state) {
    auto row = scenario::run_tether_spatial_once(c, 0);
    benchmark::DoNotOptimize(row);
  }
}
BENCHMARK(BM_Fig5RunSetup)->Unit(benchmark::kMicrosecond);

void BM_Fig5Deployment(benchmark::State& state, const std::string& method, const std::string& file) {
  auto c = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR_BENCH) + "/scenarios/paper/" + file);
  c.common.integrator.method = method;
  c.common.integrator.rtol = 1e-8;
  c.common.integrator.atol = 1e-9;
  c.common.run.output_interval_s = 10.0;
  double steps = 0, rhs = 0;
  for (auto _ : state) {
    auto row = scenario::run_tether_spatial_once(c, 0);
    if (!row["success"].get<bool>()) state.SkipWithError(("run failed: " + row["reason"].get<std::string>()).c_str());
    steps = row["metrics"]["steps"].get<double>();
    rhs = row["metrics"]["rhs_evaluations"].get<double>();
  }
  state.counters["steps"] = steps;
  state.counters["rhs_evaluations"] = rhs;
}
// The IMEX phase alone (issue 18 §5, session 10): the Fig. 5 deployment cut at t2 = 600 s, where
// the reels are held and imex-dop853 hands over to dop853.
void BM_Fig5ImexPhase(benchmark::State& state) {
  auto c = fig5();
  c.common.integrator.method = "imex-dop853";
  c.common.integrator.rtol = 1e-8;
  c.common.integrator.atol = 1e-9;
  c.common.run.output_interval_s = 10.0;
  c.common.run.t_final_s = 600.0;
  double steps = 0, rhs = 0;
  for (auto _ : state) {
    auto row = scenario::run_tether_spatial_once(c, 0);
    steps = row["metrics"]["steps"].get<double>();
    rhs = row["metrics"]["rhs_evaluations"].get<double>();
  }
  state.counters["steps"] = steps;
  state.counters["rhs_evaluations"] = rhs;
}
BENCHMARK(BM_Fig5ImexPhase)->Unit(benchmark::kMillisecond)->Iterations(5);

BENCHMARK_CAPTURE(BM_Fig5Deployment, dopri5, std::string("dopri5"), std::string("fig5.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Fig5Deployment, dop853, std::string("dop853"), std::string("fig5.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Fig5Deployment, imex_dop853, std::string("imex-dop853"), std::string("fig5.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Fig5Deployment, imex_ark, std::string("imex-ark"), std::string("fig5.yaml"))->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Fig5Deployment, arkode_erk, std::string("arkode-erk"), std::string("fig5.yaml"))->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Fig5Deployment, fig6_dop853, std::string("dop853"), std::string("fig6.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Fig5Deployment, fig6_dopri5, std::string("dopri5"), std::string("fig6.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Fig5Deployment, fig6_imex_dop853, std::string("imex-dop853"), std::string("fig6.yaml"))->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
