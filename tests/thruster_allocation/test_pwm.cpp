// Pulse-width modulation of the thrusts (control/thruster_allocation, F26; book [E10.6]): on-times
// t = f/P T, the maximum on-time, the minimum impulse bit (drop or round up) and the carried
// remainder, whose mean impulse over many periods equals the commanded one within the bound
// |carry| < t_min that the rule guarantees (derived in docs/thrusters.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "kosmodyn/control/thruster_allocation.hpp"

namespace kosmodyn::control {
namespace {

ThrustVector vec(std::initializer_list<double> v) {
  ThrustVector x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

template <class F>
void expect_invalid(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Pwm, OnTimeIsThrustOverPTimesThePeriodCappedAtTheMaximum) {
  PwmParams prm;
  prm.period_s = 0.2;
  prm.min_on_time_s = 0.01;
  prm.max_on_time_s = 0.15;
  const ThrustVector P = vec({4.0, 4.0, 4.0, 2.0});
  const auto out = pwm_on_times(prm, vec({0.0, 2.0, 4.0, 0.5}), P, pwm_initial_carry(4));
  EXPECT_EQ(out.on_time_s(0), 0.0);
  EXPECT_NEAR(out.on_time_s(1), 0.1, 1e-16);   // 2/4 * 0.2
  EXPECT_NEAR(out.on_time_s(2), 0.15, 0.0);    // 0.2 capped at t_max
  EXPECT_NEAR(out.lost_on_time_s(2), 0.05, 1e-16);
  EXPECT_EQ(out.carry.owed_on_time_s(2), 0.0);  // saturation is not carried (no wind-up)
  EXPECT_NEAR(out.on_time_s(3), 0.05, 1e-16);  // 0.5/2 * 0.2
  EXPECT_NEAR(out.impulse_Ns(1), 0.4, 1e-15);  // P t
  EXPECT_NEAR(out.impulse_Ns(3), 0.1, 1e-16);
}

// f = 0.03 P, T = 1 s, t_min = 0.05 s: f/P T = 0.03 s is below the minimum impulse bit.
TEST(Pwm, DropWithoutCarryLosesASmallCommandAndWithCarryFiresEverySecondPeriod) {
  PwmParams prm;
  prm.period_s = 1.0;
  prm.min_on_time_s = 0.05;
  prm.rule = MinimumImpulseRule::Drop;
  const ThrustVector P = vec({1.0}), f = vec({0.03});
  prm.carry_remainder = false;
  PwmCarry carry = pwm_initial_carry(1);
  for (int k = 0; k < 10; ++k) {
    const auto out = pwm_on_times(prm, f, P, carry);
    EXPECT_EQ(out.on_time_s(0), 0.0);
    carry = out.carry;
  }
  // with the carry: 0.03 owed, then 0.06 >= t_min fires, and so on (closed form).
  prm.carry_remainder = true;
  carry = pwm_initial_carry(1);
  for (int k = 0; k < 10; ++k) {
    const auto out = pwm_on_times(prm, f, P, carry);
    EXPECT_NEAR(out.on_time_s(0), k % 2 == 0 ? 0.0 : 0.06, 1e-15) << k;
    EXPECT_NEAR(out.carry.owed_on_time_s(0), k % 2 == 0 ? 0.03 : 0.0, 1e-15) << k;
    carry = out.carry;
  }
}

TEST(Pwm, RoundUpWithCarryFiresThreeMinimumPulsesInFivePeriods) {
  // Same command, rounded up: d = 0.03 -> 0.05 (owe -0.02); 0.01 -> 0.05 (-0.04); -0.01 -> 0
  // (-0.01); 0.02 -> 0.05 (-0.03); 0.00 -> 0 (0): 3 x 0.05 = 5 x 0.03 per 5 periods (by hand).
  PwmParams prm;
  prm.period_s = 1.0;
  prm.min_on_time_s = 0.05;
  prm.rule = MinimumImpulseRule::RoundUp;
  const double expected[] = {0.05, 0.05, 0.0, 0.05, 0.0};
  PwmCarry carry = pwm_initial_carry(1);
  for (int k = 0; k < 20; ++k) {
    const auto out = pwm_on_times(prm, vec({0.03}), vec({1.0}), carry);
    EXPECT_NEAR(out.on_time_s(0), expected[k % 5], 1e-15) << k;
    EXPECT_NEAR(out.impulse_Ns(0), expected[k % 5], 1e-15) << k;
    carry = out.carry;
  }
  // without carry every period rounds up: 0.05 s, 5/3 of the command
  prm.carry_remainder = false;
  const auto out = pwm_on_times(prm, vec({0.03}), vec({1.0}), pwm_initial_carry(1));
  EXPECT_EQ(out.on_time_s(0), 0.05);
}

// Mean impulse over N periods: sum P t = sum f T + P (carry_0 - carry_N), |carry| < t_min, so the
// mean thrust error is below P t_min / (N T) when no period saturates.
TEST(Pwm, CarriedRemainderKeepsTheMeanImpulse) {
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> frac(0.0, 0.2);  // small commands: the bit matters
  const ThrustVector P = vec({2.0, 5.0, 1.0});
  const int N = 10000;
  for (auto rule : {MinimumImpulseRule::Drop, MinimumImpulseRule::RoundUp}) {
    PwmParams prm;
    prm.period_s = 0.5;
    prm.min_on_time_s = 0.04;
    prm.rule = rule;
    PwmCarry carry = pwm_initial_carry(3);
    Eigen::Vector3d commanded = Eigen::Vector3d::Zero(), delivered = Eigen::Vector3d::Zero();
    double worst_carry = 0.0;
    for (int k = 0; k < N; ++k) {
      const ThrustVector f = vec({P(0) * frac(rng), P(1) * frac(rng), P(2) * frac(rng)});
      const auto out = pwm_on_times(prm, f, P, carry);
      for (int i = 0; i < 3; ++i) {
        commanded(i) += f(i) * prm.period_s;
        delivered(i) += out.impulse_Ns(i);
        ASSERT_TRUE(out.on_time_s(i) == 0.0 || out.on_time_s(i) >= prm.min_on_time_s);
        worst_carry = std::max(worst_carry, std::abs(out.carry.owed_on_time_s(i)));
      }
      carry = out.carry;
    }
    EXPECT_LT(worst_carry, prm.min_on_time_s);
    for (int i = 0; i < 3; ++i) {
      const double mean_err = std::abs(delivered(i) - commanded(i)) / (N * prm.period_s);
      EXPECT_LE(mean_err, P(i) * prm.min_on_time_s / (N * prm.period_s) * (1 + 1e-9)) << i;
      std::printf("rule %s thruster %d: mean thrust %.9f N commanded %.9f N (error %.2e N, bound %.2e N)\n",
                  rule == MinimumImpulseRule::Drop ? "drop" : "round-up", i, delivered(i) / (N * prm.period_s),
                  commanded(i) / (N * prm.period_s), mean_err, P(i) * prm.min_on_time_s / (N * prm.period_s));
    }
  }
}

TEST(Pwm, BadParametersAreRefused) {
  PwmParams prm;
  prm.period_s = 0.1;
  const auto c = pwm_initial_carry(1);
  const ThrustVector P = vec({1.0});
  expect_invalid([&] { PwmParams q = prm; q.period_s = 0; pwm_on_times(q, vec({0.5}), P, c); }, "period_s must be finite and > 0");
  expect_invalid([&] { PwmParams q = prm; q.max_on_time_s = 0.2; pwm_on_times(q, vec({0.5}), P, c); }, "max_on_time_s must be in (0, period_s]");
  expect_invalid([&] { PwmParams q = prm; q.min_on_time_s = 0.05; q.max_on_time_s = 0.02; pwm_on_times(q, vec({0.5}), P, c); },
                 "min_on_time_s must be <= max_on_time_s");
  expect_invalid([&] { pwm_on_times(prm, vec({1.5}), P, c); }, "thrust_N must be in [0, max_thrust_N], got 1.5");
  expect_invalid([&] { pwm_on_times(prm, vec({-0.1}), P, c); }, "thrust_N must be in [0, max_thrust_N]");
  expect_invalid([&] { pwm_on_times(prm, vec({NAN}), P, c); }, "thrust_N must be in [0, max_thrust_N], got nan");
  expect_invalid([&] { pwm_on_times(prm, vec({0.5, 0.5}), P, c); }, "same size");
  expect_invalid([] { pwm_initial_carry(0); }, "n_thrusters must be 1..32");
}

}  // namespace
}  // namespace kosmodyn::control
