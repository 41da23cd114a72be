// The hybrid loop: sampled clocks (zero-order hold), output grid, failures, isolation of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "kosmodyn/sim/audit.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "test_systems.hpp"

namespace kosmodyn::sim {
namespace {

using namespace kosmodyn::sim::testing;

std::string label(const std::string& m) {
  std::string s = m;
  for (char& ch : s) if (ch == '-') ch = '_';
  return s;
}

const std::vector<std::string> kMethods = {"rk4", "dopri5", "dop853", "cvode", "arkode-erk", "imex-ark", "imex-dop853"};

/// Records every observation.
class Recorder final : public Observer {
 public:
  struct Row {
    double t;
    Vector x;
    OutputReason reason;
  };
  void observe(double t, const Vector& x, OutputReason reason) override { rows.push_back({t, x, reason}); }
  std::vector<Row> of(OutputReason reason) const {
    std::vector<Row> out;
    for (const Row& r : rows) if (r.reason == reason) out.push_back(r);
    return out;
  }
  std::vector<Row> rows;
};

class EveryStepperSim : public ::testing::TestWithParam<std::string> {};

// x' = u, u = -k x held from each tick (k = 2, T = 0.1): at the ticks x_n = (1 - k T)^n x_0
// exactly (the exact discrete-time recursion; constant derivative between ticks, which every
// method integrates without truncation error). 50 ticks, asserted to 1e-12.
TEST_P(EveryStepperSim, ZeroOrderHoldMatchesDiscreteRecursion) {
  SampledIntegrator plant(2.0, 0.1);
  RunOptions o;
  o.integrator.method = GetParam();
  o.integrator.fixed_step_s = 0.03;  // rk4: not a divisor of T, the last step lands on the tick
  o.t_final_s = 5.0;
  o.output_interval_s = 0.25;
  Recorder rec;
  Vector x0(1);
  x0 << 1.0;
  const RunResult r = simulate(plant, x0, o, {&rec});
  ASSERT_TRUE(r.ok) << r.failure;
  const auto samples = rec.of(OutputReason::Sample);
  ASSERT_EQ(samples.size(), 51u);  // ticks 0..50 (t_final = 50 T is a tick)
  double worst = 0.0;
  for (std::size_t n = 0; n < samples.size(); ++n) {
    EXPECT_DOUBLE_EQ(samples[n].t, 0.1 * static_cast<double>(n));
    EXPECT_NEAR(samples[n].x[0], std::pow(0.8, static_cast<double>(n)), 1e-12) << GetParam() << " tick " << n;
    worst = std::max(worst, std::abs(samples[n].x[0] - std::pow(0.8, static_cast<double>(n))));
  }
  std::printf("  %s: ZOH worst deviation from (1 - kT)^n: %.2e\n", GetParam().c_str(), worst);
  EXPECT_EQ(plant.last_tick(), 50);
  // Between ticks x is linear: the grid point t = 0.25 lies in tick 2's hold (u = -2 x_2).
  const auto grid = rec.of(OutputReason::Grid);
  ASSERT_EQ(grid.size(), 20u);
  EXPECT_NEAR(grid[0].x[0], 0.64 - 2.0 * 0.64 * 0.05, 1e-12);
}

// x' = x^2 from 1 blows up at t = 1: ok == false, one line "t = <~1> s: ..." naming the state.
TEST_P(EveryStepperSim, BlowUpIsReportedWithTimeAndComponent) {
  BlowUp sys;
  RunOptions o;
  o.integrator.method = GetParam();
  o.integrator.rtol = 1e-8;
  o.integrator.atol = 1e-8;
  o.integrator.fixed_step_s = 1e-3;
  o.t_final_s = 2.0;
  Vector x0(1);
  x0 << 1.0;
  const RunResult r = simulate(sys, x0, o, {});
  EXPECT_FALSE(r.ok);
  std::printf("  %s: %s\n", GetParam().c_str(), r.failure.c_str());
  double t_fail = 0.0;
  ASSERT_EQ(std::sscanf(r.failure.c_str(), "t = %lf s:", &t_fail), 1) << r.failure;
  // Adaptive methods stop where the step size collapses (1 - t ~ 1e-7 .. 1e-13); rk4 at
  // h = 1e-3 overflows within a few steps after t = 1.
  EXPECT_NEAR(t_fail, 1.0, GetParam() == "rk4" ? 0.01 : 1e-4) << r.failure;
  EXPECT_NEAR(r.t_end_s, t_fail, 1e-6);
  EXPECT_NE(r.failure.find("blowup.x"), std::string::npos) << r.failure;
  EXPECT_EQ(r.failure.find('\n'), std::string::npos);
}

// y' = sqrt(x), x = 0.5 - t: NaN once t > 0.5; the message names tank.outflow and a time ~0.5.
TEST_P(EveryStepperSim, NanDerivativeIsReportedWithComponent) {
  NanAfterHalf sys;
  RunOptions o;
  o.integrator.method = GetParam();
  o.integrator.fixed_step_s = 1e-3;
  o.t_final_s = 1.0;
  Vector x0(2);
  x0 << 0.5, 0.0;
  const RunResult r = simulate(sys, x0, o, {});
  EXPECT_FALSE(r.ok);
  std::printf("  %s: %s\n", GetParam().c_str(), r.failure.c_str());
  double t_fail = 0.0;
  ASSERT_EQ(std::sscanf(r.failure.c_str(), "t = %lf s:", &t_fail), 1) << r.failure;
  EXPECT_NEAR(t_fail, 0.5, 2e-3) << r.failure;
  EXPECT_NE(r.failure.find("tank.outflow"), std::string::npos) << r.failure;
}

// Two runs of the same system type, stepped alternately, must equal the separate runs bit for
// bit (no hidden shared state in steppers or systems).
TEST_P(EveryStepperSim, InterleavedRunsEqualSeparateRuns) {
  const Kepler a(0.3), b(0.6);
  IntegratorOptions o;
  o.method = GetParam();
  o.fixed_step_s = 1e-2;
  const double t_end = 5.0;
  auto separate = [&](const Kepler& sys) {
    auto s = make_stepper(o);
    s->reset(sys, 0.0, sys.initial());
    while (s->t() < t_end) s->step(t_end);
    return Vector(s->x());
  };
  const Vector xa = separate(a), xb = separate(b);
  auto sa = make_stepper(o), sb = make_stepper(o);
  sa->reset(a, 0.0, a.initial());
  sb->reset(b, 0.0, b.initial());
  Vector mid_a, mid_b;
  while (sa->t() < t_end || sb->t() < t_end) {
    if (sa->t() < t_end) sa->step(t_end);
    if (sb->t() < t_end) sb->step(t_end);
    sa->interpolate(0.5 * (sa->t_prev() + sa->t()), mid_a);  // dense output work in between
    sb->interpolate(0.5 * (sb->t_prev() + sb->t()), mid_b);
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(sa->x()[i], xa[i]) << GetParam();
    EXPECT_EQ(sb->x()[i], xb[i]) << GetParam();
  }
}

// reset() discards history: a used stepper reset to the start repeats a fresh one bit for bit
// (restart() may keep the step size; simulate() uses it only inside a run).
TEST_P(EveryStepperSim, ResetDiscardsHistory) {
  const Kepler sys(0.5), other(0.1);
  IntegratorOptions o;
  o.method = GetParam();
  o.fixed_step_s = 1e-2;
  auto fresh = make_stepper(o), used = make_stepper(o);
  used->reset(other, 0.0, other.initial());
  for (int i = 0; i < 7; ++i) used->step(100.0);
  used->reset(sys, 0.0, sys.initial());
  fresh->reset(sys, 0.0, sys.initial());
  for (int i = 0; i < 5; ++i) {
    fresh->step(100.0);
    used->step(100.0);
    ASSERT_EQ(fresh->t(), used->t()) << GetParam() << " step " << i;
    for (int j = 0; j < 6; ++j) ASSERT_EQ(fresh->x()[j], used->x()[j]) << GetParam() << " step " << i;
  }
}

// The same with whole simulate() runs (events, grid) in two threads at once.
TEST_P(EveryStepperSim, ConcurrentRunsEqualSequentialRuns) {
  RunOptions o;
  o.integrator.method = GetParam();
  o.integrator.fixed_step_s = 1e-3;
  o.t_final_s = 20.0;
  Vector x0(2);
  x0 << 10.0, 0.0;
  auto run = [&o, &x0](RunResult* out) {
    BouncingBall ball(9.81, 0.7, 5);
    *out = simulate(ball, x0, o, {});
  };
  RunResult seq1, seq2, par1, par2;
  run(&seq1);
  run(&seq2);
  std::thread t1(run, &par1), t2(run, &par2);
  t1.join();
  t2.join();
  ASSERT_TRUE(seq1.ok && par1.ok && par2.ok);
  ASSERT_EQ(par1.events.size(), seq1.events.size());
  for (std::size_t k = 0; k < seq1.events.size(); ++k) {
    EXPECT_EQ(par1.events[k].t_s, seq1.events[k].t_s);
    EXPECT_EQ(par2.events[k].t_s, seq1.events[k].t_s);
  }
  EXPECT_EQ(par1.x_end, seq1.x_end);
  EXPECT_EQ(par2.x_end, seq2.x_end);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryStepperSim, ::testing::ValuesIn(kMethods),
                         [](const auto& info) { return label(info.param); });

/// x' = 0 (nothing to integrate): the grid must still be exact.
class Constant final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot[0] = 0.0;
    return RhsStatus::Ok;
  }
};

class GridTimes final : public Observer {
 public:
  void observe(double t, const Vector&, OutputReason reason) override {
    if (reason == OutputReason::Grid) times.push_back(t);
  }
  std::vector<double> times;
};

// 1e6 grid outputs of interval 0.1 from t0 = 3: each time is t0 + k * 0.1 computed from the
// integer k (a running sum t += 0.1 would be ~1e-7 s off by the end).
TEST(Simulate, GridTimesDoNotDrift) {
  Constant sys;
  RunOptions o;
  o.t0_s = 3.0;
  o.output_interval_s = 0.1;
  o.t_final_s = 3.0 + 1e5;
  GridTimes grid;
  grid.times.reserve(1'000'001);
  Vector x0(1);
  x0 << 1.0;
  const RunResult r = simulate(sys, x0, o, {&grid});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(grid.times.size(), 1'000'000u);
  double worst = 0.0;
  for (std::size_t k = 0; k < grid.times.size(); ++k) {
    worst = std::max(worst, std::abs(grid.times[k] - (3.0 + static_cast<double>(k + 1) * 0.1)));
  }
  EXPECT_EQ(worst, 0.0);
  EXPECT_EQ(grid.times.back(), 3.0 + 1e5);
  EXPECT_EQ(r.t_end_s, 3.0 + 1e5);
}

// Two event functions crossing zero at the same instant both fire, once each.
class TwoLevels final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot[0] = 1.0;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 2; }
  EventDecl event_decl(std::size_t i) const override { return {i == 0 ? "a" : "b", Crossing::Rising}; }
  void event_functions(double, const Vector& x, Vector& g) const override {
    g[0] = x[0] - 0.7;
    g[1] = 2.0 * (x[0] - 0.7);
  }
};

TEST(Simulate, SimultaneousEventsFireTogether) {
  for (const std::string& m : kMethods) {
    TwoLevels sys;
    RunOptions o;
    o.integrator.method = m;
    o.t_final_s = 2.0;
    Vector x0(1);
    x0 << 0.0;
    const RunResult r = simulate(sys, x0, o, {});
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.events.size(), 2u) << m;
    EXPECT_EQ(r.events[0].t_s, r.events[1].t_s) << m;
    EXPECT_NEAR(r.events[0].t_s, 0.7, 1e-9) << m;
    EXPECT_EQ(r.events[0].name, "a");
    EXPECT_EQ(r.events[1].name, "b");
  }
}

// A relay without hysteresis, x' = u, u flipped at x = 0 (Either): after the first switch at
// t = 1 the state slides on x = 0 and the switches pile up (Zeno). That is a failure with the
// event's name, not a hang and not a silent drift off the switching surface.
class SlidingRelay final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot[0] = u_;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"relay.sliding", Crossing::Either}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0]; }
  EventOutcome handle_event(std::size_t, double, Vector&) override {
    u_ = -u_;
    return EventOutcome::Continue;
  }

 private:
  double u_ = 1.0;
};

TEST(Simulate, ZenoIsAFailureNotAHang) {
  for (const std::string& m : kMethods) {
    SlidingRelay sys;
    RunOptions o;
    o.integrator.method = m;
    o.t_final_s = 2.0;
    Vector x0(1);
    x0 << -1.0;
    const RunResult r = simulate(sys, x0, o, {});
    EXPECT_FALSE(r.ok) << m;
    EXPECT_NE(r.failure.find("relay.sliding"), std::string::npos) << m << ": " << r.failure;
    EXPECT_NEAR(r.t_end_s, 1.0, 1e-6) << m;
    std::printf("  %s: %s\n", m.c_str(), r.failure.c_str());
  }
}

// max_steps reached: a failure with the time, the step size and the component.
TEST(Simulate, TooManyStepsIsReported) {
  for (const std::string& m : kMethods) {
    Kepler sys(0.5);
    RunOptions o;
    o.integrator.method = m;
    o.integrator.max_steps = 10;
    o.integrator.fixed_step_s = 1e-3;
    o.t_final_s = 10.0;
    const RunResult r = simulate(sys, sys.initial(), o, {});
    EXPECT_FALSE(r.ok) << m;
    EXPECT_NE(r.failure.find("too many steps (max_steps = 10)"), std::string::npos) << m << ": " << r.failure;
    EXPECT_NE(r.failure.find("h = "), std::string::npos) << r.failure;
    EXPECT_EQ(r.stats.steps, 10) << m;
    if (m != "rk4") {
      EXPECT_NE(r.failure.find("kepler."), std::string::npos) << m << ": " << r.failure;
    }
  }
}

TEST(Simulate, InconsistentOptionsThrow) {
  Constant sys;
  Vector x0(1);
  x0 << 0.0;
  RunOptions o;
  o.t_final_s = -1.0;
  EXPECT_THROW(simulate(sys, x0, o, {}), std::invalid_argument);
  o = RunOptions{};
  o.output_interval_s = 0.0;
  EXPECT_THROW(simulate(sys, x0, o, {}), std::invalid_argument);
  o = RunOptions{};
  o.integrator.method = "euler";
  try {
    simulate(sys, x0, o, {});
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dop853"), std::string::npos) << e.what();
  }
  o = RunOptions{};
  EXPECT_THROW(simulate(sys, Vector(2), o, {}), std::invalid_argument);
  o.integrator.rtol = -1.0;
  EXPECT_THROW(simulate(sys, x0, o, {}), std::invalid_argument);
}

// Stiff spring-damper, eigenvalues -1 and -1e5, on [0, 1]: CVODE (BDF) needs far fewer steps
// than dopri5 (stability-limited at h ~ 3.3e-5) and matches the closed form.
TEST(Simulate, StiffProblemCvodeFarFewerStepsThanDopri5) {
  StiffDamper sys(1e5);
  Vector x0(2);
  x0 << 1.0, 0.0;
  RunOptions o;
  o.t_final_s = 1.0;
  o.integrator.rtol = 1e-8;
  o.integrator.atol = 1e-10;
  o.integrator.method = "cvode";
  const RunResult rc = simulate(sys, x0, o, {});
  o.integrator.method = "dopri5";
  const RunResult rd = simulate(sys, x0, o, {});
  ASSERT_TRUE(rc.ok && rd.ok);
  std::printf("  cvode %ld steps (%ld RHS, %ld Jacobians), dopri5 %ld steps (%ld RHS)\n", rc.stats.steps,
              rc.stats.rhs_evaluations, rc.stats.jacobian_evaluations, rd.stats.steps, rd.stats.rhs_evaluations);
  EXPECT_LT(rc.stats.steps * 20, rd.stats.steps);
  EXPECT_GT(rc.stats.jacobian_evaluations, 0);
  EXPECT_NEAR(rc.x_end[0], sys.exact_x(1.0), 1e-7);
  EXPECT_NEAR(rd.x_end[0], sys.exact_x(1.0), 1e-7);
}

/// Robertson's chemical kinetics (Hairer & Wanner, Solving ODEs II, IV.1): rate constants
/// 0.04, 1e4, 3e7; y1 + y2 + y3 = 1 is conserved.
class Robertson final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 3; }
  std::string state_name(std::size_t i) const override { return "robertson.y" + std::to_string(i + 1); }
  void absolute_tolerance_scale(Vector& scale) const override {
    scale.setOnes(3);
    scale[1] = 1e-4;  // y2 stays below 4e-5
  }
  RhsStatus derivatives(double, const Vector& y, Vector& f) const override {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
    return RhsStatus::Ok;
  }
};

// Robertson to t = 40: CVODE at rtol 1e-8 against dopri5 at rtol 1e-11 (an independent method,
// stability-limited to ~1e5 steps), and the conservation of y1 + y2 + y3.
TEST(Simulate, RobertsonCvodeAgreesWithExplicitReference) {
  Robertson sys;
  Vector y0(3);
  y0 << 1.0, 0.0, 0.0;
  RunOptions o;
  o.t_final_s = 40.0;
  o.output_interval_s = 40.0;
  o.integrator.method = "cvode";
  o.integrator.rtol = 1e-8;
  o.integrator.atol = 1e-10;
  const RunResult rc = simulate(sys, y0, o, {});
  o.integrator.method = "dopri5";
  o.integrator.rtol = 1e-11;
  o.integrator.atol = 1e-13;
  const RunResult rd = simulate(sys, y0, o, {});
  ASSERT_TRUE(rc.ok && rd.ok) << rc.failure << rd.failure;
  std::printf("  Robertson t = 40: cvode %ld steps, dopri5 %ld steps; y = %.10f %.6e %.10f\n", rc.stats.steps,
              rd.stats.steps, rc.x_end[0], rc.x_end[1], rc.x_end[2]);
  EXPECT_NEAR(rc.x_end[0], rd.x_end[0], 1e-6);
  EXPECT_NEAR(rc.x_end[1], rd.x_end[1], 1e-6 * rd.x_end[1]);
  EXPECT_NEAR(rc.x_end[2], rd.x_end[2], 1e-6);
  EXPECT_NEAR(rc.x_end.sum(), 1.0, 1e-12);
  EXPECT_LT(rc.stats.steps * 50, rd.stats.steps);
}

// The audit against closed forms: a free particle under a constant force F (m = 1) at offset
// y0 = 1: E = (1 + F t)^2 / 2, H_I = (0, 0, -(1 + F t)), so over t in [0, 2] with F = 0.5 the
// relative drifts are (1 + F T)^2 - 1 = 3 (energy) and F T = 1 (|H| and H).
class PushedParticle final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 6; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot.head<3>() = x.segment<3>(3);
    xdot.segment<3>(3) = Eigen::Vector3d(0.5, 0.0, 0.0);
    return RhsStatus::Ok;
  }
  bool has_invariants() const override { return true; }
  double energy(double, const Vector& x) const override { return 0.5 * x.segment<3>(3).squaredNorm(); }
  Eigen::Vector3d angular_momentum_I(double, const Vector& x) const override {
    return Eigen::Vector3d(x.head<3>()).cross(Eigen::Vector3d(x.segment<3>(3)));
  }
};

TEST(Audit, DriftsMatchClosedForm) {
  PushedParticle sys;
  Vector x0(6);
  x0 << 0.0, 1.0, 0.0, 1.0, 0.0, 0.0;
  RunOptions o;
  o.t_final_s = 2.0;
  InvariantAudit audit(sys, true);
  const RunResult r = simulate(sys, x0, o, {&audit});
  ASSERT_TRUE(r.ok);
  const AuditReport& a = audit.report();
  ASSERT_TRUE(a.available);
  EXPECT_EQ(a.samples, 22u);  // Initial, 20 grid, Final
  EXPECT_NEAR(a.energy0_J, 0.5, 1e-15);
  EXPECT_NEAR(a.max_energy_drift_relative, 3.0, 1e-12);
  EXPECT_NEAR(a.max_energy_drift_J, 1.5, 1e-12);
  EXPECT_NEAR(a.max_H_norm_drift_relative, 1.0, 1e-12);
  EXPECT_NEAR(a.max_H_vector_drift_relative, 1.0, 1e-12);
  EXPECT_NEAR(a.t_max_energy_drift_s, 2.0, 1e-15);
}

// Kepler e = 0.5 over 10 orbits with dop853 at rtol 1e-12: energy and H are conserved by the
// physics; the audit sees only the integration error (< 1e-10 relative).
TEST(Audit, KeplerInvariantsHeldByDop853) {
  Kepler sys(0.5);
  RunOptions o;
  o.t_final_s = 20.0 * M_PI;
  o.integrator.method = "dop853";
  o.integrator.rtol = 1e-12;
  o.integrator.atol = 1e-12;
  InvariantAudit audit(sys);
  const RunResult r = simulate(sys, sys.initial(), o, {&audit});
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(audit.report().energy0_J, -0.5, 1e-15);  // E = -mu / (2 a)
  EXPECT_LT(audit.report().max_energy_drift_relative, 1e-10);
  EXPECT_LT(audit.report().max_H_vector_drift_relative, 1e-10);
  std::printf("  Kepler 10 orbits dop853: energy drift %.2e, H drift %.2e\n",
              audit.report().max_energy_drift_relative, audit.report().max_H_vector_drift_relative);
  // No invariants: an empty report.
  BlowUp no_invariants;
  InvariantAudit empty(no_invariants);
  empty.observe(0.0, Vector::Ones(1), OutputReason::Initial);
  EXPECT_FALSE(empty.report().available);
}


/// An observer that fails (as the CSV recorder does on a non-finite signal) at the first grid
/// output after t_fail, i.e. part-way through a step that produced several grid rows.
class FailingObserver final : public Observer {
 public:
  explicit FailingObserver(double t_fail) : t_fail_(t_fail) {}
  void observe(double t, const Vector& x, OutputReason reason) override {
    if (reason == OutputReason::Grid && t > t_fail_) throw IntegrationError(t, "observer refused the row");
    rows.push_back({t, x, reason});
  }
  std::vector<Recorder::Row> rows;

 private:
  double t_fail_;
};

// After an observer failure the loop's rows never go back in time: the Final row (the last
// accepted state) is dropped when grid rows past it were already delivered. Steps of the
// adaptive methods on this slow oscillator span many 0.01 s grid intervals.
TEST(Simulate, FailureInsideGridOutputsNeverGoesBackInTime) {
  for (const std::string method : {"dopri5", "dop853"}) {
    Oscillator osc(0.1, Crossing::Either, 5.0);
    RunOptions o;
    o.integrator.method = method;
    o.integrator.rtol = 1e-6;
    o.t_final_s = 100.0;
    o.output_interval_s = 0.01;
    FailingObserver obs(10.0);
    Vector x0(2);
    x0 << 1.0, 0.0;
    const RunResult r = simulate(osc, x0, o, {&obs});
    EXPECT_FALSE(r.ok) << method;
    EXPECT_NE(r.failure.find("observer refused the row"), std::string::npos) << r.failure;
    ASSERT_GT(obs.rows.size(), 2u);
    for (std::size_t i = 1; i < obs.rows.size(); ++i)
      EXPECT_GE(obs.rows[i].t, obs.rows[i - 1].t) << method << " row " << i;
    EXPECT_NEAR(obs.rows.back().t, 10.0, 0.01 + 1e-9) << method;
  }
}

}  // namespace
}  // namespace kosmodyn::sim
