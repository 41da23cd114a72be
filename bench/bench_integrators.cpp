// Integrator benchmarks: one step, a whole integration, and the hand-written Dormand-Prince
// kernel against ARKODE's ERKStep with the same tableau, for a 7-state rigid body and a
// 60-state oscillator chain. Figures and conclusions: docs/benchmarks.md, docs/integrators.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "../tests/sim/test_systems.hpp"
#include "kosmodyn/sim/audit.hpp"
#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/simulate.hpp"

namespace {

using namespace kosmodyn::sim;
using kosmodyn::sim::testing::Kepler;
using kosmodyn::sim::testing::OscillatorChain;
using kosmodyn::sim::testing::RigidBody7;

struct Load {
  std::unique_ptr<HybridSystem> system;
  Vector x0;
};

/// states == 7: torque-free rigid body (q_BI, w_B); otherwise an oscillator chain of states/2.
Load make_load(int states) {
  Load load;
  if (states == 7) {
    auto body = std::make_unique<RigidBody7>();
    load.x0 = body->initial();
    load.system = std::move(body);
  } else {
    auto chain = std::make_unique<OscillatorChain>(static_cast<std::size_t>(states / 2));
    load.x0 = chain->initial();
    load.system = std::move(chain);
  }
  return load;
}

/// One fixed step (h = 1 ms): the kernel cost, RHS evaluations per step as a counter.
void BM_FixedStep(benchmark::State& state, std::string method) {
  const Load load = make_load(static_cast<int>(state.range(0)));
  IntegratorOptions o;
  o.method = method;
  o.adaptive = false;
  o.fixed_step_s = 1e-3;
  auto stepper = make_stepper(o);
  stepper->reset(*load.system, 0.0, load.x0);
  const double horizon = 1e9;
  for (auto _ : state) {
    stepper->step(horizon);
    benchmark::DoNotOptimize(stepper->x().data());
  }
  const StepperStats s = stepper->stats();
  state.counters["rhs_per_step"] = static_cast<double>(s.rhs_evaluations) / static_cast<double>(s.steps);
  state.SetItemsProcessed(s.steps);
}

/// A whole adaptive integration over 20 s at rtol = atol = tol, from reset to the end.
void BM_Integrate(benchmark::State& state, std::string method, double tol, std::string table) {
  const Load load = make_load(static_cast<int>(state.range(0)));
  IntegratorOptions o;
  o.method = method;
  o.rtol = tol;
  o.atol = tol;
  o.arkode_table = table;
  auto stepper = make_stepper(o);
  StepperStats before{}, after{};
  long runs = 0;
  for (auto _ : state) {
    before = stepper->stats();
    stepper->reset(*load.system, 0.0, load.x0);
    while (stepper->t() < 20.0) stepper->step(20.0);
    benchmark::DoNotOptimize(stepper->x().data());
    after = stepper->stats();
    ++runs;
  }
  state.counters["steps"] = static_cast<double>(after.steps - before.steps);
  state.counters["rhs"] = static_cast<double>(after.rhs_evaluations - before.rhs_evaluations);
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(after.steps - before.steps) * static_cast<double>(runs),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// simulate() with a 0.01 s output grid and the invariant audit: Kepler e = 0.5, 10 orbits.
void BM_SimulateKepler(benchmark::State& state, std::string method) {
  Kepler sys(0.5);
  RunOptions o;
  o.t_final_s = 20.0 * 3.141592653589793;
  o.output_interval_s = 0.01;
  o.integrator.method = method;
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-10;
  long steps = 0;
  for (auto _ : state) {
    InvariantAudit audit(sys);
    const RunResult r = simulate(sys, sys.initial(), o, {&audit});
    steps = r.stats.steps;
    benchmark::DoNotOptimize(r.x_end.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

/// The 7-state rigid body with a 100 Hz rate-damping controller (torque -k w_B held between
/// ticks): the cost of restarting the stepper at every tick.
class SampledRigidBody final : public kosmodyn::sim::testing::QuietSystem {
 public:
  std::size_t state_size() const override { return 7; }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override {
    body_.derivatives(t, x, xdot);
    xdot.segment<3>(4) += torque_B_.cwiseQuotient(J_);
    return RhsStatus::Ok;
  }
  std::size_t sample_clock_count() const override { return 1; }
  SampleClockDecl sample_clock(std::size_t) const override { return {"rate_damper", 0.01}; }
  void on_sample(std::size_t, std::int64_t, double, Vector& x) override { torque_B_ = -2.0 * x.segment<3>(4); }

 private:
  RigidBody7 body_;
  Eigen::Vector3d J_{10.0, 20.0, 30.0};  // as in RigidBody7
  Eigen::Vector3d torque_B_ = Eigen::Vector3d::Zero();
};

/// simulate() over 10 s with the 100 Hz controller (1000 ticks, 1000 restarts).
void BM_SimulateSampled100Hz(benchmark::State& state, std::string method) {
  RunOptions o;
  o.t_final_s = 10.0;
  o.output_interval_s = 0.1;
  o.integrator.method = method;
  o.integrator.rtol = 1e-9;
  o.integrator.atol = 1e-9;
  o.integrator.fixed_step_s = 1e-3;
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    SampledRigidBody sys;
    const RunResult r = simulate(sys, RigidBody7().initial(), o, {});
    steps = r.stats.steps;
    rhs = r.stats.rhs_evaluations;
    benchmark::DoNotOptimize(r.x_end.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs"] = static_cast<double>(rhs);
}

}  // namespace

BENCHMARK_CAPTURE(BM_SimulateSampled100Hz, rk4_1ms, std::string("rk4"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateSampled100Hz, dopri5, std::string("dopri5"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateSampled100Hz, dop853, std::string("dop853"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateSampled100Hz, arkode_dp745, std::string("arkode-erk"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateSampled100Hz, cvode, std::string("cvode"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Integrate, arkode_fehlberg1378_1e12, std::string("arkode-erk"), 1e-12,
                  std::string("ARKODE_FEHLBERG_13_7_8"))->Arg(7)->Arg(60);

// Same tableau (Dormand-Prince 5(4)): hand-written dopri5 vs ARKODE ERKStep.
BENCHMARK_CAPTURE(BM_FixedStep, rk4, std::string("rk4"))->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_FixedStep, dopri5, std::string("dopri5"))->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_FixedStep, arkode_dp745, std::string("arkode-erk"))->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_FixedStep, dop853, std::string("dop853"))->Arg(7)->Arg(60);

BENCHMARK_CAPTURE(BM_Integrate, dopri5_1e9, std::string("dopri5"), 1e-9, std::string())->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_Integrate, arkode_dp745_1e9, std::string("arkode-erk"), 1e-9, std::string())->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_Integrate, dop853_1e9, std::string("dop853"), 1e-9, std::string())->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_Integrate, dop853_1e12, std::string("dop853"), 1e-12, std::string())->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_Integrate, arkode_verner856_1e12, std::string("arkode-erk"), 1e-12,
                  std::string("ARKODE_VERNER_8_5_6"))->Arg(7)->Arg(60);
BENCHMARK_CAPTURE(BM_Integrate, cvode_1e9, std::string("cvode"), 1e-9, std::string())->Arg(7)->Arg(60);

BENCHMARK_CAPTURE(BM_SimulateKepler, dopri5, std::string("dopri5"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateKepler, dop853, std::string("dop853"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateKepler, arkode_dp745, std::string("arkode-erk"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateKepler, cvode, std::string("cvode"))->Unit(benchmark::kMillisecond);

// ---- ARKODE without the kosmodyn wrapper -------------------------------------------------
// The same 60-state chain written straight on N_Vector data, ERKStep fixed step with the
// Dormand-Prince table, so that the wrapper's copies and checks can be told apart from the
// library's own per-step cost.
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

namespace {

int raw_chain_rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
  const long pairs = *static_cast<const long*>(user_data);
  const sunrealtype* x = N_VGetArrayPointer(y);
  sunrealtype* f = N_VGetArrayPointer(ydot);
  for (long i = 0; i < pairs; ++i) {
    const double w = 1.0 + 0.1 * static_cast<double>(i);
    const double coupling = 0.01 * (x[2 * ((i + 1) % pairs)] - x[2 * i]);
    f[2 * i] = x[2 * i + 1];
    f[2 * i + 1] = -w * w * x[2 * i] + coupling;
  }
  return 0;
}

void BM_FixedStepArkodeRaw(benchmark::State& state) {
  long pairs = state.range(0) / 2;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(2 * pairs, ctx);
  const Vector x0 = OscillatorChain(static_cast<std::size_t>(pairs)).initial();
  for (long i = 0; i < 2 * pairs; ++i) N_VGetArrayPointer(y)[i] = x0[i];
  void* mem = ERKStepCreate(raw_chain_rhs, 0.0, y, ctx);
  ERKStepSetUserData(mem, &pairs);
  ERKStepSetTableName(mem, "ARKODE_DORMAND_PRINCE_7_4_5");
  ERKStepSetFixedStep(mem, 1e-3);
  ERKStepSetStopTime(mem, 1e9);
  sunrealtype t = 0.0;
  for (auto _ : state) {
    ERKStepEvolve(mem, 1e9, y, &t, ARK_ONE_STEP);
    benchmark::DoNotOptimize(N_VGetArrayPointer(y));
  }
  long steps = 0, nfe = 0;
  ERKStepGetNumSteps(mem, &steps);
  ERKStepGetNumRhsEvals(mem, &nfe);
  state.counters["rhs_per_step"] = static_cast<double>(nfe) / static_cast<double>(steps);
  ERKStepFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

}  // namespace

BENCHMARK(BM_FixedStepArkodeRaw)->Arg(6)->Arg(60);
