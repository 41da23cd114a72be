// Dense output accuracy, RhsStatus::Retry, and sample ticks interleaved with events.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/simulate.hpp"
#include "test_systems.hpp"

namespace kosmodyn::sim {
namespace {

using namespace kosmodyn::sim::testing;

const std::vector<std::string> kMethods = {"rk4", "dopri5", "dop853", "cvode", "arkode-erk", "imex-ark", "imex-dop853"};

std::string label(const std::string& m) {
  std::string s = m;
  for (char& ch : s) if (ch == '-') ch = '_';
  return s;
}

class Dense : public ::testing::TestWithParam<std::string> {};

// Kepler e = 0.3, one period: the dense output at 7 interior points of every step is compared
// with the closed form. Its error may exceed the step-end error only by a modest factor
// (the continuous extensions are one order below the method; within 10x + 1e-12 here).
TEST_P(Dense, InteriorPointsAsAccurateAsStepEnds) {
  const Kepler sys(0.3);
  IntegratorOptions o;
  o.method = GetParam();
  o.rtol = 1e-9;
  o.atol = 1e-9;
  o.fixed_step_s = 2e-3;
  auto s = make_stepper(o);
  s->reset(sys, 0.0, sys.initial());
  const double T = 2.0 * M_PI;
  double end_error = 0.0, interior_error = 0.0;
  Vector x;
  while (s->t() < T) {
    s->step(T);
    end_error = std::max(end_error, (s->x() - sys.exact(s->t())).norm());
    for (int j = 1; j <= 7; ++j) {
      const double t = s->t_prev() + (s->t() - s->t_prev()) * j / 8.0;
      s->interpolate(t, x);
      interior_error = std::max(interior_error, (x - sys.exact(t)).norm());
    }
  }
  std::printf("  %s: max error at step ends %.2e, inside steps %.2e (%ld steps)\n", GetParam().c_str(),
              end_error, interior_error, s->stats().steps);
  EXPECT_LT(interior_error, 10.0 * end_error + 1e-12) << GetParam();
  EXPECT_THROW(s->interpolate(s->t() + 1.0, x), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Methods, Dense, ::testing::ValuesIn(kMethods),
                         [](const auto& info) { return label(info.param); });

/// x' = -50 x, x(0) = 1, and x < 0 is outside the domain (the RHS returns Retry).
class PositiveDecay final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  std::string state_name(std::size_t) const override { return "decay.x"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    if (x[0] < 0.0) {
      ++refusals;
      return RhsStatus::Retry;
    }
    xdot[0] = -50.0 * x[0];
    return RhsStatus::Ok;
  }
  mutable long refusals = 0;
};

// An adaptive method started with a far too large step (0.5 s, first stage at x = -4) is
// refused, shrinks and still reaches the closed form e^{-50 t}.
TEST(Retry, AdaptiveStepShrinksAndSucceeds) {
  for (const char* m : {"dopri5", "dop853", "cvode"}) {
    PositiveDecay sys;
    RunOptions o;
    o.integrator.method = m;
    o.integrator.initial_step_s = 0.5;
    o.integrator.rtol = 1e-10;
    o.integrator.atol = 1e-14;
    o.t_final_s = 0.2;
    Vector x0(1);
    x0 << 1.0;
    const RunResult r = simulate(sys, x0, o, {});
    ASSERT_TRUE(r.ok) << m << ": " << r.failure;
    EXPECT_GT(sys.refusals, 0) << m;
    EXPECT_GT(r.stats.rejected_steps, 0) << m;
    EXPECT_NEAR(r.x_end[0], std::exp(-10.0), 1e-9 * std::exp(-10.0) * 100) << m;
  }
}

// ARKODE 6.4.1's ERKStep does not recover from a refused stage (ARK_UNREC_RHSFUNC_ERR,
// "no recovery is possible"): documented in docs/integrators.md; the failure must say so.
TEST(Retry, ArkodeErkReportsRefusal) {
  PositiveDecay sys;
  RunOptions o;
  o.integrator.method = "arkode-erk";
  o.integrator.initial_step_s = 0.5;
  o.t_final_s = 0.2;
  Vector x0(1);
  x0 << 1.0;
  const RunResult r = simulate(sys, x0, o, {});
  if (!r.ok) {
    EXPECT_NE(r.failure.find("refused"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("Retry"), std::string::npos) << r.failure;
  } else {
    EXPECT_NEAR(r.x_end[0], std::exp(-10.0), 1e-6);
  }
}

// rk4 cannot shrink: a refusal is a failure saying so, at the time of the refused step.
TEST(Retry, FixedStepFailsWithMessage) {
  PositiveDecay sys;
  RunOptions o;
  o.integrator.method = "rk4";
  o.integrator.fixed_step_s = 0.05;  // h lambda = 2.5: the second stage is at x = -0.25
  o.t_final_s = 1.0;
  Vector x0(1);
  x0 << 1.0;
  const RunResult r = simulate(sys, x0, o, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("Retry"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("fixed step"), std::string::npos) << r.failure;
  EXPECT_EQ(r.failure.rfind("t = 0.000000 s:", 0), 0u) << r.failure;
}

/// The bouncing ball with a 10 Hz "altimeter" sampling h at its ticks.
class SampledBall final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 2; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -9.81;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"ball.impact", Crossing::Falling}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0]; }
  EventOutcome handle_event(std::size_t, double, Vector& x) override {
    x[1] = -0.8 * x[1];
    return EventOutcome::Continue;
  }
  std::size_t sample_clock_count() const override { return 1; }
  SampleClockDecl sample_clock(std::size_t) const override { return {"altimeter", 0.1}; }
  void on_sample(std::size_t, std::int64_t tick, double t, Vector& x) override {
    ticks.push_back(tick);
    times.push_back(t);
    heights.push_back(x[0]);
  }
  std::vector<std::int64_t> ticks;
  std::vector<double> times, heights;
};

/// Closed-form height of the ball (h0 = 10, g = 9.81, e = 0.8) at time t.
double ball_height(double t) {
  const double g = 9.81, e = 0.8;
  double t_impact = std::sqrt(2.0 * 10.0 / g);
  if (t <= t_impact) return 10.0 - 0.5 * g * t * t;
  double v = e * std::sqrt(2.0 * g * 10.0);
  for (;;) {
    const double flight = 2.0 * v / g;
    if (t <= t_impact + flight) {
      const double tau = t - t_impact;
      return v * tau - 0.5 * g * tau * tau;
    }
    t_impact += flight;
    v *= e;
  }
}

// Ticks keep their exact times t = k * 0.1 across impacts (events restart the stepper, ticks
// do not drift), and the sampled heights follow the closed-form trajectory.
TEST(Clocks, TicksAndEventsInterleave) {
  for (const std::string& m : kMethods) {
    SampledBall ball;
    RunOptions o;
    o.integrator.method = m;
    o.integrator.rtol = 1e-12;
    o.integrator.atol = 1e-12;
    o.integrator.fixed_step_s = 7e-3;
    o.t_final_s = 6.0;
    Vector x0(2);
    x0 << 10.0, 0.0;
    const RunResult r = simulate(ball, x0, o, {});
    ASSERT_TRUE(r.ok) << m << ": " << r.failure;
    EXPECT_EQ(r.events.size(), 3u) << m;  // impacts at 1.43, 3.72, 5.54 s
    ASSERT_EQ(ball.ticks.size(), 61u) << m;
    double worst = 0.0;
    for (std::size_t k = 0; k < ball.ticks.size(); ++k) {
      EXPECT_EQ(ball.ticks[k], static_cast<std::int64_t>(k));
      EXPECT_EQ(ball.times[k], 0.1 * static_cast<double>(k));
      worst = std::max(worst, std::abs(ball.heights[k] - ball_height(ball.times[k])));
    }
    EXPECT_LT(worst, 1e-8) << m;
  }
}

/// x' = 1 from 0, an event at x = 0.7 and a 10 Hz clock: the event, tick 7 (7 * 0.1 =
/// 0.7000000000000001) and t_final = 0.7 all fall on one instant. No failure, no lost tick.
class CoincidingInstants final : public testing::UnitRate {
 public:
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"level", Crossing::Rising}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0] - 0.7; }
  std::size_t sample_clock_count() const override { return 1; }
  SampleClockDecl sample_clock(std::size_t) const override { return {"clock", 0.1}; }
  void on_sample(std::size_t, std::int64_t tick, double, Vector&) override { last_tick = tick; }
  std::int64_t last_tick = -1;
};

TEST(Clocks, EventTickAndEndAtOneInstant) {
  for (const std::string& m : kMethods) {
    for (double t_final : {0.7, 0.7000000000000001, 1.0}) {
      CoincidingInstants sys;
      RunOptions o;
      o.integrator.method = m;
      o.t_final_s = t_final;
      Vector x0(1);
      x0 << 0.0;
      const RunResult r = simulate(sys, x0, o, {});
      ASSERT_TRUE(r.ok) << m << " t_final " << t_final << ": " << r.failure;
      // An event exactly at t_final may fall on either side of the end by rounding of x
      // (cvode ends at x = 0.7 - 1 ulp, also for t_final one ulp later); with t_final = 1 it
      // must be there, once.
      if (t_final < 0.71 && r.events.empty()) continue;
      ASSERT_EQ(r.events.size(), 1u) << m << " t_final " << t_final;
      EXPECT_NEAR(r.events[0].t_s, 0.7, 1e-9) << m;
      EXPECT_EQ(sys.last_tick, t_final == 1.0 ? 10 : 7) << m << " t_final " << t_final;
      EXPECT_NEAR(r.x_end[0], t_final, 1e-9) << m;
    }
  }
}

}  // namespace
}  // namespace kosmodyn::sim
