// The valve's thrust ramps (book Fig. 1.43, solid line; models/actuators/thruster_ramp.hpp) as
// pure functions: continuity at every valve reversal, the phase ends, and the integral of the
// level against quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "kosmodyn/models/actuators/thruster_ramp.hpp"

namespace kosmodyn {
namespace {

namespace act = models::actuators;

TEST(ThrusterRamp, AReversalMidRampStartsFromTheLevelReached) {
  const act::ThrusterRamp r{0.1, 0.2, 0.25, 0.05};
  act::RampState s;  // off
  s = act::ramp_valve(r, s, 1.0, true);
  EXPECT_EQ(s.phase, act::RampPhase::Rising);
  EXPECT_NEAR(act::ramp_phase_end_s(r, s), 1.1, 1e-15);
  // closed 40 ms into the rise, at level 0.4: the fall starts there and reaches 0.25 in 0.15 x 0.2 s
  const double f_close = act::ramp_level(r, s, 1.04);
  EXPECT_NEAR(f_close, 0.4, 1e-14);
  s = act::ramp_valve(r, s, 1.04, false);
  EXPECT_EQ(s.phase, act::RampPhase::Falling);
  EXPECT_EQ(act::ramp_level(r, s, 1.04), f_close);
  EXPECT_NEAR(act::ramp_phase_end_s(r, s), 1.04 + 0.15 * 0.2, 1e-15);
  // reopened 10 ms into the fall (level 0.35): the rise resumes from 0.35, full 65 ms later
  const double f_reopen = act::ramp_level(r, s, 1.05);
  EXPECT_NEAR(f_reopen, 0.35, 1e-14);
  s = act::ramp_valve(r, s, 1.05, true);
  EXPECT_EQ(act::ramp_level(r, s, 1.05), f_reopen);
  EXPECT_NEAR(act::ramp_phase_end_s(r, s), 1.05 + 0.65 * 0.1, 1e-15);
  // the tail-off is continuous with the fall's end, and ends at the cut-off
  s = act::ramp_next(r, s, 1.115);
  EXPECT_EQ(s.phase, act::RampPhase::Open);
  s = act::ramp_valve(r, s, 2.0, false);
  const double t5 = act::ramp_phase_end_s(r, s);
  EXPECT_NEAR(t5, 2.0 + 0.75 * 0.2, 1e-15);
  const double before = act::ramp_level(r, s, t5);
  s = act::ramp_next(r, s, t5);
  EXPECT_EQ(s.phase, act::RampPhase::Tail);
  EXPECT_NEAR(act::ramp_level(r, s, t5), before, 1e-15);  // t5 is rounded: a jump of an ulp at most
  EXPECT_NEAR(act::ramp_level(r, s, act::ramp_phase_end_s(r, s)), act::kTailCutoff, 1e-18);
  // closing inside the tail-off of an earlier pulse (the level below tail_fraction) stays in a tail
  act::RampState low{act::RampPhase::Rising, 0.0, 0.0};
  low = act::ramp_valve(r, low, 0.01, false);  // level 0.1 < 0.25
  EXPECT_EQ(low.phase, act::RampPhase::Tail);
  EXPECT_NEAR(low.level_start, 0.1, 1e-15);
}

TEST(ThrusterRamp, TheIntegralOfEachPhaseMatchesQuadrature) {
  // Simpson's rule with 2000 panels on each smooth phase: exact for the linear ones, 1e-13 for the
  // exponential tail (error ~ h^4 f'''' / 180 with h = 1e-4 s, f'''' ~ 0.25 / 0.05^4).
  const act::ThrusterRamp r{0.1, 0.2, 0.25, 0.05};
  const act::RampState phases[] = {{act::RampPhase::Rising, 1.0, 0.3}, {act::RampPhase::Falling, 2.0, 0.9}, {act::RampPhase::Tail, 3.0, 0.25},
                                   {act::RampPhase::Open, 4.0, 1.0}};
  for (const act::RampState& s : phases) {
    const double t0 = s.t_start_s, t1 = std::min(act::ramp_phase_end_s(r, s), s.t_start_s + 0.2);
    const int n = 2000;
    const double h = (t1 - t0) / n;
    double sum = act::ramp_level(r, s, t0) + act::ramp_level(r, s, t1);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * act::ramp_level(r, s, t0 + i * h);
    EXPECT_NEAR(act::ramp_integral_s(r, s, t0, t1), sum * h / 3.0, 1e-13) << static_cast<int>(s.phase);
  }
}

TEST(ThrusterRamp, InconsistentRampsAreRefusedByName) {
  auto message = [](const act::ThrusterRamp& r) -> std::string {
    try {
      act::validate(r, "jet");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_EQ(message({0.1, 0.2, 0.3, 0.0}), "thruster 'jet': ramp: a tail_fraction > 0 needs a tail_time_constant > 0 s");
  EXPECT_EQ(message({-0.1, 0.2, 0.0, 0.0}), "thruster 'jet': ramp: rise_time must be finite and >= 0 s");
  EXPECT_EQ(message({0.1, 0.2, 1.0, 0.1}), "thruster 'jet': ramp: tail_fraction must be in [0, 1)");
  EXPECT_EQ(message({0.1, 0.2, 0.0, 0.0}), "(accepted)");
  EXPECT_FALSE((act::ThrusterRamp{}).any());
}

}  // namespace
}  // namespace kosmodyn
