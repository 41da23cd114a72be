// The planar nominal program as the spatial cases plan it (scenario planar_program_for ->
// sim::build_nominal_trajectory, dopri5 at rtol = atol = 1e-10, a 0.5 s table): its accuracy
// against a much tighter integration by another method, and the evaluation shortcuts of the
// table's recording (issue 18 §5: the tension memo, the reserved and moved table), which must
// not change a bit of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kosmodyn/models/tether_planar.hpp"
#include "kosmodyn/sim/planar_deployment_system.hpp"

using namespace kosmodyn;

namespace {
constexpr double kPi = 3.14159265358979323846;

/// The program of scenarios/paper/fig5.yaml (Table 1 with the design hub J = 320 kg m^2,
/// l0 = nominal.l0 = 0.01 m), configured as planar_program_for does.
sim::PlanarDeploymentConfig fig5_program() {
  sim::PlanarDeploymentConfig c;
  c.model.satellite_count = 3;
  c.model.hub_inertia_kgm2 = 320.0;
  c.model.hub_radius_m = 2.0;
  c.model.satellite_mass_kg = 20.0;
  c.program.thrust_N = 2.0;
  c.program.thrust_angle_rad = kPi / 3.0;
  c.program.t1_s = 200.0;
  c.program.t2_s = 600.0;
  c.program.brake_gain_kgps = 0.202;
  c.program.hub_gain_kgm2ps = -100.0;
  c.program.omega_end_radps = 0.1;
  c.initial.l0_m = 0.01;
  c.initial.separation_speed_mps = 0.1;
  c.initial.omega0_radps = 0.1;
  c.stop_at_t_end = true;
  return c;
}

/// planar_program_horizon_s(600) = 600 + max(6000, 1e4).
constexpr double kHorizon_s = 10600.0;

sim::NominalRun plan(const std::string& method, double tol) {
  sim::RunOptions o = sim::default_planar_run_options(kHorizon_s);
  o.output_interval_s = 0.5;
  o.integrator.method = method;
  o.integrator.rtol = tol;
  o.integrator.atol = tol;
  return sim::build_nominal_trajectory(fig5_program(), o);
}

struct TableDifference {
  double l = 0, l_dot = 0, tension = 0, theta_dot = 0, theta_t_dot = 0;
  std::size_t compared = 0;
};

/// Largest differences over the samples at equal times (both tables have the 0.5 s grid and the
/// samples at t1 and t2; the two samples at each run's own t_end, before and after the event,
/// are compared apart, through t_end).
TableDifference difference(const control::NominalTrajectory& a, const control::NominalTrajectory& b) {
  TableDifference d;
  const auto& A = a.samples();
  const auto& B = b.samples();
  for (std::size_t k = 0; k + 2 < std::min(A.size(), B.size()); ++k) {
    if (A[k].t_s != B[k].t_s) continue;
    d.l = std::max(d.l, std::abs(A[k].l_m - B[k].l_m));
    d.l_dot = std::max(d.l_dot, std::abs(A[k].l_dot_mps - B[k].l_dot_mps));
    d.tension = std::max(d.tension, std::abs(A[k].tension_N - B[k].tension_N));
    d.theta_dot = std::max(d.theta_dot, std::abs(A[k].theta_dot_radps - B[k].theta_dot_radps));
    d.theta_t_dot = std::max(d.theta_t_dot, std::abs(A[k].theta_t_dot_radps - B[k].theta_t_dot_radps));
    ++d.compared;
  }
  return d;
}
}  // namespace

// The reference is dop853 at rtol = atol = 1e-13, an 8th-order method other than the plan's
// dopri5; its own error, taken as its distance to dop853 at 1e-14, is below 1e-9 m, 1e-9 N
// (measured 3.3e-10 m, 4.6e-10 N), so it is a reference for the plan's errors of ~1e-8.
// The plan's limits are its requested accuracy, rtol 1e-10 of the 1000 m tether (1e-7 m) and
// of t_end (2e-7 s), and for the rates and the tension 3x the errors measured on this
// configuration (2026-12-25: 6.2e-10 m/s, 2.8e-9 N, 5.5e-9 1/s, 4.6e-11 1/s, t_end 2.7e-8 s),
// which are 6-55 times rtol of their scales because the hub's alignment loop (k_theta = -100,
// J = 320: 3.2 s) and the free reel's brake law pass the state error into them. They guard
// what a cheaper integration of the plan must keep (docs/benchmarks.md, issue 18 §5, plan18).
TEST(PlanarTable, Fig5ProgramAgreesWithATightReference) {
  const sim::NominalRun ref = plan("dop853", 1e-13);
  const sim::NominalRun ref2 = plan("dop853", 1e-14);
  const sim::NominalRun p = plan("dopri5", 1e-10);  // default_planar_run_options' integrator
  ASSERT_TRUE(p.result.completed) << p.result.failure;
  const TableDifference self = difference(ref.trajectory, ref2.trajectory);
  EXPECT_LT(self.l, 1e-9);
  EXPECT_LT(self.tension, 1e-9);
  EXPECT_LT(std::abs(ref.result.t_end_s - ref2.result.t_end_s), 1e-9);

  ASSERT_EQ(p.trajectory.samples().size(), ref.trajectory.samples().size());
  const TableDifference d = difference(p.trajectory, ref.trajectory);
  EXPECT_EQ(d.compared + 2, p.trajectory.samples().size());  // every sample but t_end's two
  std::printf("plan vs reference: |dl| %.3g m, |dl_dot| %.3g m/s, |dT| %.3g N, |dw| %.3g 1/s, |dw_t| %.3g 1/s, "
              "t2 %.17g vs %.17g, t_end %.12f vs %.12f s\n",
              d.l, d.l_dot, d.tension, d.theta_dot, d.theta_t_dot, p.result.end_of_braking_time_s,
              ref.result.end_of_braking_time_s, p.result.t_end_s, ref.result.t_end_s);
  RecordProperty("max_dl_m", std::to_string(d.l));
  RecordProperty("t_end_error_s", std::to_string(p.result.t_end_s - ref.result.t_end_s));
  EXPECT_LT(d.l, 1e-7);
  EXPECT_LT(d.l_dot, 2e-9);
  EXPECT_LT(d.tension, 9e-9);
  EXPECT_LT(d.theta_dot, 1.7e-8);
  EXPECT_LT(d.theta_t_dot, 1.4e-10);
  EXPECT_EQ(p.result.end_of_braking_time_s, 600.0);  // t2 is a time event: exact in both
  EXPECT_EQ(ref.result.end_of_braking_time_s, 600.0);
  EXPECT_NEAR(p.result.t_end_s, ref.result.t_end_s, 2e-7);
}

// The table's tension comes from the system's tension(), which keeps the last states it was
// asked for (the memo): after a mode change at the same state it must give the new mode's
// value, computed here from the model's functions directly.
TEST(PlanarTable, TensionMemoFollowsTheReelLock) {
  sim::PlanarDeploymentConfig c = fig5_program();
  sim::PlanarDeploymentSystem sys(c);
  sim::Vector x(6);
  x << 900.0, 1.0, 1.1, 0.05, 0.11, 0.09;  // l, theta, theta_t, l_dot, theta_dot, theta_t_dot
  const double free_expected = control::brake_force(c.program, c.model.satellite_mass_kg, x[0], x[3],
                                                    c.model.hub_radius_m, x[4], x[5]);
  EXPECT_EQ(sys.tension(500.0, x), free_expected);
  EXPECT_EQ(sys.tension(500.0, x), free_expected);  // a memo hit: the same bits
  // t2: the reel locks (handle_event arrests l_dot in its own copy of the state).
  sim::Vector x_event = x;
  ASSERT_EQ(sys.handle_event(sim::PlanarDeploymentSystem::kEventT2, 600.0, x_event), sim::EventOutcome::Continue);
  ASSERT_TRUE(sys.reel_locked());
  models::TetherPlanarState s;
  s.q = x.head<3>();
  s.q_dot = x.tail<3>();
  models::TetherPlanarInputs u;
  u.thrust_N = c.program.thrust_N;  // arc 3: thrust on, reel held
  u.thrust_angle_rad = c.program.thrust_angle_rad;
  u.hub_torque_Nm = control::hub_torque(c.program, x[4], x[5]);
  const double locked_expected = models::locked_reel_accelerations(c.model, s, u).tension_N;
  ASSERT_NE(locked_expected, free_expected);
  EXPECT_EQ(sys.tension(600.0, x), locked_expected);  // the same state bits, the new mode
  // More states than the memo holds, then the first again: recomputed, the same value.
  for (int k = 1; k <= 20; ++k) {
    sim::Vector y = x;
    y[0] += k;
    (void)sys.tension(600.0, y);
  }
  EXPECT_EQ(sys.tension(600.0, x), locked_expected);
  // reset(): back to the free reel at the same state.
  sys.reset();
  EXPECT_EQ(sys.tension(0.0, x), free_expected);
}

// build_nominal_trajectory (the recorder with its reserved table, handed over by move) gives
// the table of a plain recorder on a run of its own, sample for sample, bit for bit.
TEST(PlanarTable, ReservedAndMovedTableIsThePlainRecordersTable) {
  const sim::PlanarDeploymentConfig c = fig5_program();
  sim::RunOptions o = sim::default_planar_run_options(kHorizon_s);
  const sim::NominalRun built = sim::build_nominal_trajectory(c, o);
  sim::PlanarDeploymentSystem sys(c);
  sim::NominalTrajectoryRecorder plain(sys);
  const auto r = sim::run_planar_deployment(sys, o, {&plain});
  ASSERT_TRUE(r.completed) << r.failure;
  const auto& A = built.trajectory.samples();
  const auto& B = plain.samples();
  ASSERT_EQ(A.size(), B.size());
  ASSERT_GT(A.size(), 3000u);  // t_end ~1712 s at 0.5 s
  for (std::size_t k = 0; k < A.size(); ++k) {
    ASSERT_EQ(A[k].t_s, B[k].t_s) << k;
    ASSERT_EQ(A[k].l_m, B[k].l_m) << k;
    ASSERT_EQ(A[k].l_dot_mps, B[k].l_dot_mps) << k;
    ASSERT_EQ(A[k].tension_N, B[k].tension_N) << k;
    ASSERT_EQ(A[k].theta_dot_radps, B[k].theta_dot_radps) << k;
    ASSERT_EQ(A[k].theta_t_dot_radps, B[k].theta_t_dot_radps) << k;
    ASSERT_EQ(A[k].phase, B[k].phase) << k;
    ASSERT_EQ(A[k].reel_locked, B[k].reel_locked) << k;
  }
}
