// Rigid-body benchmarks (the rigid_body kind's preset of the spacecraft assembly): one right-hand side evaluation (quaternion, DCM, gyrostat with three
// wheels) and a simulated day (86400 s) of torque-free tumbling at rtol 1e-9 through the hybrid
// loop. Figures: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"
#include "kosmodyn/sim/simulate.hpp"

namespace {

namespace km = kosmodyn::models;
namespace ks = kosmodyn::sim;
namespace mth = kosmodyn::math;

ks::RigidBodySystemConfig bench_config(km::AttitudeRepresentation rep, int wheels) {
  ks::RigidBodySystemConfig c;
  c.name = "hub";
  c.J_B = km::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11);
  c.attitude = rep;
  const km::Vec3 axes[3] = {km::Vec3::UnitX(), km::Vec3::UnitY(), km::Vec3::UnitZ()};
  for (int k = 0; k < wheels; ++k) c.rotors.push_back({"wheel" + std::to_string(k + 1), axes[k], 0.05});
  return c;
}

void run_rhs(benchmark::State& state, km::AttitudeRepresentation rep, int wheels) {
  std::vector<double> Omega(static_cast<std::size_t>(wheels), 100.0);
  ks::spacecraft::SpacecraftSystem sys(kosmodyn::scenario::rigid_body_preset_model(bench_config(rep, wheels), Omega));
  const ks::Vector x = sys.initial_state({}, mth::quat_from_axis_angle(km::Vec3(1, 2, 3), 0.7), km::Vec3(0.1, -0.2, 0.3));
  ks::Vector xdot(x.size());
  for (auto _ : state) {
    sys.derivatives(0.0, x, xdot);
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
}

void BM_RigidBodyRhs_Quaternion(benchmark::State& s) { run_rhs(s, km::AttitudeRepresentation::Quaternion, 0); }
void BM_RigidBodyRhs_Dcm(benchmark::State& s) { run_rhs(s, km::AttitudeRepresentation::Dcm, 0); }
void BM_GyrostatRhs_Quaternion_3Wheels(benchmark::State& s) { run_rhs(s, km::AttitudeRepresentation::Quaternion, 3); }

/// One day of torque-free motion of a tumbling full-tensor body (|w| ~ 0.37 rad/s, so ~5000
/// rotations), rtol 1e-9, atol 1e-12, output every 60 s to a no-op observer.
void run_day(benchmark::State& state, km::AttitudeRepresentation rep, const char* method) {
  ks::spacecraft::SpacecraftSystem sys(kosmodyn::scenario::rigid_body_preset_model(bench_config(rep, 0), {}));
  const ks::Vector x0 = sys.initial_state({}, mth::quat_from_axis_angle(km::Vec3(1, 2, 3), 0.7), km::Vec3(0.1, -0.2, 0.3));
  ks::RunOptions run;
  run.t_final_s = 86400.0;
  run.output_interval_s = 60.0;
  run.integrator.method = method;
  run.integrator.rtol = 1e-9;
  run.integrator.atol = 1e-12;
  ks::RunResult r;
  for (auto _ : state) {
    r = ks::simulate(sys, x0, run, {});
    if (!r.ok) state.SkipWithError(r.failure.c_str());
    benchmark::DoNotOptimize(r.x_end.data());
  }
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evaluations);
}

void BM_RigidBodyDay_Quaternion_Dop853(benchmark::State& s) { run_day(s, km::AttitudeRepresentation::Quaternion, "dop853"); }
void BM_RigidBodyDay_Quaternion_Dopri5(benchmark::State& s) { run_day(s, km::AttitudeRepresentation::Quaternion, "dopri5"); }
void BM_RigidBodyDay_Dcm_Dop853(benchmark::State& s) { run_day(s, km::AttitudeRepresentation::Dcm, "dop853"); }

}  // namespace

BENCHMARK(BM_RigidBodyDay_Quaternion_Dop853)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidBodyDay_Quaternion_Dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidBodyDay_Dcm_Dop853)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidBodyRhs_Quaternion);
BENCHMARK(BM_RigidBodyRhs_Dcm);
BENCHMARK(BM_GyrostatRhs_Quaternion_3Wheels);
