// Event location in the hybrid loop against closed-form switching times, for every stepper.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/simulate.hpp"
#include "test_systems.hpp"

namespace kosmodyn::sim {
namespace {

using testing::BouncingBall;
using testing::Oscillator;
using testing::RelayOscillator;

std::string label(const std::string& m) {
  std::string s = m;
  for (char& ch : s) if (ch == '-') ch = '_';
  return s;
}

RunOptions tight_options(const std::string& method) {
  RunOptions o;
  o.integrator.method = method;
  o.integrator.rtol = 1e-12;
  o.integrator.atol = 1e-12;
  o.integrator.fixed_step_s = 1e-3;
  o.event_time_tolerance_s = 1e-11;
  return o;
}

/// Counts observations by reason.
class ReasonCounter final : public Observer {
 public:
  void observe(double t, const Vector& x, OutputReason reason) override {
    ++count[static_cast<int>(reason)];
    last_t = t;
    last_x = x;
  }
  int count[6] = {0, 0, 0, 0, 0, 0};
  double last_t = 0.0;
  Vector last_x;
};

class EveryStepper : public ::testing::TestWithParam<std::string> {};

// Bouncing ball, g = 9.81, e = 0.8, h0 = 10 m, 6 impacts (closed form: t1 = sqrt(2 h0 / g),
// flights of 2 e^k v1 / g). Piecewise quadratic motion: the RK methods integrate it exactly, so
// the located times must match to 1e-9 s; CVODE's BDF approximates it to its tolerance.
TEST_P(EveryStepper, BouncingBallImpactTimes) {
  BouncingBall ball(9.81, 0.8, 6);
  const double h0 = 10.0;
  const std::vector<double> expected = ball.impact_times(h0);
  RunOptions o = tight_options(GetParam());
  o.t_final_s = 100.0;
  Vector x0(2);
  x0 << h0, 0.0;
  ReasonCounter counter;
  const RunResult r = simulate(ball, x0, o, {&counter});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.events.size(), expected.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_NEAR(r.events[k].t_s, expected[k], 1e-9) << GetParam() << " impact " << k;
    EXPECT_EQ(r.events[k].name, "ball.impact");
    worst = std::max(worst, std::abs(r.events[k].t_s - expected[k]));
  }
  std::printf("  %s: worst impact-time error %.2e s, %ld steps\n", GetParam().c_str(), worst, r.stats.steps);
  // The 6th impact returns Stop: the run ends there.
  EXPECT_DOUBLE_EQ(r.t_end_s, r.events.back().t_s);
  EXPECT_EQ(counter.count[static_cast<int>(OutputReason::EventBefore)], 6);
  EXPECT_EQ(counter.count[static_cast<int>(OutputReason::EventAfter)], 6);
  EXPECT_EQ(counter.count[static_cast<int>(OutputReason::Initial)], 1);
  EXPECT_EQ(counter.count[static_cast<int>(OutputReason::Final)], 1);
}

// Relay oscillator x'' = -u with hysteresis at +-a = 0.5, from x = a, v = 0, u = +1: 8
// switchings, each arc a parabola with closed-form end (quadratic formula).
TEST_P(EveryStepper, RelaySwitchingTimes) {
  RelayOscillator relay(0.5);
  const std::vector<double> expected = relay.switching_times(0.5, 0.0, 8);
  RunOptions o = tight_options(GetParam());
  o.t_final_s = expected.back() + 0.5 * (expected[7] - expected[6]);
  Vector x0(2);
  x0 << 0.5, 0.0;
  const RunResult r = simulate(relay, x0, o, {});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.events.size(), expected.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_NEAR(r.events[k].t_s, expected[k], 1e-9) << GetParam() << " switch " << k;
    EXPECT_EQ(r.events[k].index, k % 2 == 0 ? 0u : 1u);
    worst = std::max(worst, std::abs(r.events[k].t_s - expected[k]));
  }
  std::printf("  %s: worst relay switching-time error %.2e s\n", GetParam().c_str(), worst);
}

// x = cos t on [0, 10]: falling zeros at pi/2, 5 pi/2; rising zero at 3 pi/2. A Rising-only
// event fires once, a Falling-only twice, Either three times, each at the exact zero.
TEST_P(EveryStepper, EventDirectionIsRespected) {
  struct Case {
    Crossing direction;
    std::vector<double> times;
  };
  const Case cases[] = {{Crossing::Rising, {1.5 * M_PI}},
                        {Crossing::Falling, {0.5 * M_PI, 2.5 * M_PI}},
                        {Crossing::Either, {0.5 * M_PI, 1.5 * M_PI, 2.5 * M_PI}}};
  for (const Case& c : cases) {
    Oscillator osc(1.0, c.direction);
    RunOptions o = tight_options(GetParam());
    o.t_final_s = 10.0;
    Vector x0(2);
    x0 << 1.0, 0.0;
    const RunResult r = simulate(osc, x0, o, {});
    ASSERT_TRUE(r.ok) << r.failure;
    ASSERT_EQ(r.events.size(), c.times.size()) << GetParam();
    // cos t is not piecewise polynomial: the located time carries the integration error
    // (rtol 1e-12; rk4 at h = 1e-3 has ~1e-12 global error), far inside 1e-9.
    for (std::size_t k = 0; k < c.times.size(); ++k) EXPECT_NEAR(r.events[k].t_s, c.times[k], 1e-9);
  }
}

// An event function that is exactly zero at the start (x(0) = 0 on the level) must not fire at
// t0, and fires at the next genuine crossing: x = sin t, level 0, Either: pi, 2 pi, 3 pi.
TEST_P(EveryStepper, ZeroAtStartIsNotAnEvent) {
  Oscillator osc(1.0, Crossing::Either);
  RunOptions o = tight_options(GetParam());
  o.t_final_s = 10.0;
  Vector x0(2);
  x0 << 0.0, 1.0;
  const RunResult r = simulate(osc, x0, o, {});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.events.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.events[k].t_s, (k + 1) * M_PI, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryStepper,
                         ::testing::Values("rk4", "dopri5", "dop853", "cvode", "arkode-erk", "imex-ark", "imex-dop853"),
                         [](const auto& info) { return label(info.param); });

}  // namespace
}  // namespace kosmodyn::sim

namespace kosmodyn::sim {
namespace {

/// x' = 1 (x = t) with the event g = (x - 1)(x - 1.05): negative only on (1, 1.05), an
/// excursion far shorter than the fixed 0.4 s steps, whose ends (0.8, 1.2) both see g > 0.
class ShortExcursion final : public testing::UnitRate {
 public:
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"dip", Crossing::Falling}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = (x[0] - 1.0) * (x[0] - 1.05); }
  EventOutcome handle_event(std::size_t, double, Vector&) override { return EventOutcome::Continue; }
};

RunResult run_short_excursion(double output_interval_s) {
  ShortExcursion sys;
  RunOptions o;
  o.integrator.method = "rk4";
  o.integrator.fixed_step_s = 0.4;
  o.t_final_s = 2.0;
  o.output_interval_s = output_interval_s;
  Vector x0(1);
  x0 << 0.0;
  return simulate(sys, x0, o, {});
}

// A crossing that a step's end points miss is found where it covers an output grid time: the
// recorded state must not contradict the discrete state. rk4 and its Hermite dense output are
// exact for x = t, so the located time is the root 1.0 to the event tolerance (1e-10 s).
TEST(ExcursionInsideAStep, FoundAtAGridTime) {
  const RunResult r = run_short_excursion(0.01);  // grid time 1.01 lies in (1, 1.05)
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t_s, 1.0, 1e-9);
}

// The stated limit: with no grid time inside the excursion, it stays unseen (docs/integrators.md).
TEST(ExcursionInsideAStep, NotSeenWithoutAGridTimeInside) {
  const RunResult r = run_short_excursion(0.5);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.events.empty());
}

}  // namespace
}  // namespace kosmodyn::sim
