// The program designer (paper's parametric problem). Expected values: the targets themselves
// (l_end = 1000 m within 1 cm, residual speed bounds, omega_end = 0.1 1/s), checked on an
// independent verification run of the designed program, and the perfectly aligned closed
// form for the 1-D case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/program_designer.hpp"

using namespace kosmodyn;
using sim::DesignParameter;
using sim::DesignRequest;
using sim::DesignResult;

namespace {
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
DesignRequest perturbed_table1(int satellites = 3) {
  DesignRequest q;
  q.start.initial.l0_m = 0.2;
  q.start.model.satellite_count = satellites;
  // Table 1 with t1 and k_v perturbed by +20 % (the test case).
  q.start.program.t1_s = 1.2 * 200.0;
  q.start.program.brake_gain_kgps = 1.2 * 0.202;
  q.start.targets.l_end_m = 1000.0;
  q.start.targets.l_end_tolerance_m = 0.01;
  // Table 1's residual speed at the end of braking: 0.0758 m/s (aligned closed form, digest §11).
  q.start.targets.residual_speed_bound_mps = 0.0758;
  q.run_options = sim::default_planar_run_options(20000.0);
  return q;
}

// An independent run of the designed program (not the designer's own verification object).
sim::PlanarDeploymentResult rerun(const DesignResult& d) {
  sim::PlanarDeploymentConfig c = d.designed;
  return sim::run_planar_deployment(c, sim::default_planar_run_options(20000.0));
}

void expect_meets_targets(const DesignResult& d, double speed_bound) {
  ASSERT_TRUE(d.feasible) << d.message;
  const auto r = rerun(d);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_NEAR(r.end_of_braking_length_m, 1000.0, 0.01);
  EXPECT_LE(r.end_of_braking_speed_mps, speed_bound);
  EXPECT_GE(r.end_of_braking_speed_mps, 0.0);
  EXPECT_NEAR(r.theta_t_dot_at_t_end_radps, 0.1, 1e-9);
  EXPECT_NEAR(r.theta_dot_at_t_end_radps, 0.1, 1e-6);
  for (const auto& v : r.verdicts) EXPECT_TRUE(v.satisfied) << v.name << ": " << v.detail;
  ::testing::Test::RecordProperty("l_minus_l_end_m", sci(r.end_of_braking_length_m - 1000.0));
  ::testing::Test::RecordProperty("residual_speed_mps", sci(r.end_of_braking_speed_mps));
  ::testing::Test::RecordProperty("simulations", sci(d.simulations));
  std::string ch;
  for (const auto& c : d.changes) ch += c.name + "=" + sci(c.after) + " ";
  ::testing::Test::RecordProperty("designed", ch);
}
}  // namespace

TEST(ProgramDesigner, OneFreeParameterClosesTheLengthExactly) {
  DesignRequest q = perturbed_table1();
  q.start.targets.residual_speed_bound_mps = 0.2;
  q.free = {{DesignParameter::T1}};
  const DesignResult d = sim::design_program(q);
  expect_meets_targets(d, 0.2);
  EXPECT_LT(std::fabs(d.verification.end_of_braking_length_m - 1000.0), 1e-5);
  ASSERT_EQ(d.changes.size(), 1u);
  EXPECT_EQ(d.changes[0].name, "t1");
  EXPECT_EQ(d.changes[0].before, 240.0);
  // Aligned estimate of the t1 that closes l(t2) = 1000 m for k_v = 0.2424 (l0 = 0.2): ~240 s;
  // the start-up transient moves it by a few seconds.
  EXPECT_NEAR(d.changes[0].after, 240.0, 10.0);
  EXPECT_LT(d.simulations, 40);
  std::printf("[measured] t1 only: l(t2) - 1000 = %.2e m, %d runs\n", d.verification.end_of_braking_length_m - 1000.0, d.simulations);
}

TEST(ProgramDesigner, T1AndKvFreeReachesTheTargetsWithNoMoreResidualSpeedThanTable1) {
  DesignRequest q = perturbed_table1();
  q.free = {{DesignParameter::T1}, {DesignParameter::BrakeGain}};
  const DesignResult d = sim::design_program(q);
  expect_meets_targets(d, 0.0758);
  // It minimises the residual speed: along the family l(t2) = 1000 m the aligned closed form
  // has its minimum 0.035 m/s near t1 = 325 s, k_v = 0.33 kg/s (docs/tether_planar.md).
  EXPECT_LT(d.verification.end_of_braking_speed_mps, 0.04);
  EXPECT_NEAR(d.verification.arrest_impulse_Ns, 20.0 * d.verification.end_of_braking_speed_mps, 1e-3);
  std::printf("[measured] t1, k_v: l(t2) - 1000 = %.2e m, residual %.4f m/s, %d runs\n", d.verification.end_of_braking_length_m - 1000.0,
              d.verification.end_of_braking_speed_mps, d.simulations);
}

TEST(ProgramDesigner, T2FreeAsWellMeetsAMillimetrePerSecondBound) {
  DesignRequest q = perturbed_table1();
  q.start.targets.residual_speed_bound_mps = 1e-3;
  q.free = {{DesignParameter::T1}, {DesignParameter::BrakeGain}, {DesignParameter::T2}};
  const DesignResult d = sim::design_program(q);
  expect_meets_targets(d, 1e-3);
  std::printf("[measured] t1, k_v, t2: l(t2) - 1000 = %.2e m, residual %.2e m/s, %d runs\n", d.verification.end_of_braking_length_m - 1000.0,
              d.verification.end_of_braking_speed_mps, d.simulations);
}

TEST(ProgramDesigner, FourAndFiveSatellites) {
  for (int n : {4, 5}) {
    DesignRequest q = perturbed_table1(n);
    q.free = {{DesignParameter::T1}, {DesignParameter::BrakeGain}};
    const DesignResult d = sim::design_program(q);
    expect_meets_targets(d, 0.0758);
    EXPECT_EQ(d.designed.model.satellite_count, n);
  }
}

TEST(ProgramDesigner, NamesTheBindingConstraintWhenInfeasible) {
  {
    // A deployer that cannot brake below 5 N: the tension of the nominal program is ~0.3 N in arc 2.
    DesignRequest q = perturbed_table1();
    q.start.targets.residual_speed_bound_mps = 0.2;
    q.start.targets.tension_min_N = 5.0;
    q.free = {{DesignParameter::T1}};
    const DesignResult d = sim::design_program(q);
    EXPECT_FALSE(d.feasible);
    EXPECT_EQ(d.binding_constraint, "tension >= F_min");
    EXPECT_NE(d.message.find("tension"), std::string::npos) << d.message;
  }
  {
    // 20 km cannot be reached by t2 = 600 s with t1 < t2.
    DesignRequest q = perturbed_table1();
    q.start.targets.l_end_m = 20000.0;
    q.free = {{DesignParameter::T1}};
    const DesignResult d = sim::design_program(q);
    EXPECT_FALSE(d.feasible);
    EXPECT_EQ(d.binding_constraint, "l(t2) = l_end");
    EXPECT_NE(d.message.find("not reachable"), std::string::npos) << d.message;
  }
  {
    // One free parameter cannot also lower the residual speed below 1 mm/s.
    DesignRequest q = perturbed_table1();
    q.start.targets.residual_speed_bound_mps = 1e-3;
    q.free = {{DesignParameter::T1}};
    const DesignResult d = sim::design_program(q);
    EXPECT_FALSE(d.feasible);
    EXPECT_EQ(d.binding_constraint, "l_dot(t2) = 0 (residual speed within bound)");
  }
}

TEST(ProgramDesigner, RejectsMalformedRequests) {
  DesignRequest q = perturbed_table1();
  EXPECT_THROW(sim::design_program(q), std::invalid_argument);  // nothing free
  q.free = {{DesignParameter::T1}, {DesignParameter::T1}};
  EXPECT_THROW(sim::design_program(q), std::invalid_argument);  // duplicate
  q.free = {{DesignParameter::T1, 300.0, 400.0}};
  EXPECT_THROW(sim::design_program(q), std::invalid_argument);  // start 240 s outside the bounds
  EXPECT_THROW(sim::parameter_from_name("tau1"), std::invalid_argument);
  EXPECT_EQ(sim::parameter_from_name("k_v"), DesignParameter::BrakeGain);
}
