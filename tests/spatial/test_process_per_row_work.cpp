// The process part of issue 18 §5 (docs/benchmarks.md, "Issue 18 §5, the process part (session
// 10, proc10)"): SpatialFormationSystem::outputs and symmetry_error_rad keep a workspace, so a
// row allocates nothing after the first (design.md, convention 10), and the planar model takes
// the thrust angle's cos and sin from the caller when they belong to that angle.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"

#include <cmath>
#include <string>

#include "kosmodyn/models/tether_planar.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/spatial_formation_system.hpp"

using namespace kosmodyn;

namespace {

Eigen::Index signal_index(const sim::SpatialFormationSystem& sys, const std::string& name) {
  const auto s = sys.signals();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return static_cast<Eigen::Index>(i);
  ADD_FAILURE() << "no signal " << name;
  return 0;
}

}  // namespace

TEST(SpatialOutputsNoAllocation, Fig5RowsAllocateNothingAfterTheFirst) {
  const auto camp = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5.yaml");
  const auto c = scenario::compile_tether_spatial(camp.spec);
  sim::SpatialFormationSystem sys(c.model, c.program, c.deployers);
  sim::Vector x = sys.initial_state(c.ic);
  sim::Vector y(static_cast<Eigen::Index>(sys.signals().size()));
  sys.outputs(0.0, x, y);  // the first row sizes the workspace
  g_allocations = 0;
  g_armed = true;
  double sum = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.5 * i;
    sys.outputs(t, x, y);
    sum += y[0] + sys.symmetry_error_rad(x);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0) << "outputs / symmetry_error_rad allocate per row";
  EXPECT_TRUE(std::isfinite(sum));

  // The workspace gives what the allocating helper gives: the satellites' x_cm / y_cm are
  // satellites_about_cm projected on the orbital plane's axes, bit for bit, and the symmetry
  // column is symmetry_error_rad of the same state.
  sys.outputs(0.0, x, y);
  EXPECT_EQ(y[signal_index(sys, "formation.symmetry_error")], sys.symmetry_error_rad(x));
  const auto rho = sys.satellites_about_cm(x);
  ASSERT_EQ(rho.size(), 3u);
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const std::string sa = "sat" + std::to_string(k + 1);
    EXPECT_EQ(y[signal_index(sys, sa + ".x_cm")], rho[k].dot(sys.plane_x_I())) << sa;
    EXPECT_EQ(y[signal_index(sys, sa + ".y_cm")], rho[k].dot(sys.plane_y_I())) << sa;
  }
}

TEST(PlanarThrustAngleTrig, ThePairIsUsedOnlyForItsOwnAngle) {
  models::TetherPlanarModel model;  // paper Table 1: N = 3, J = 320, r = 2, m = 20
  models::TetherPlanarState x;
  x.q = Eigen::Vector3d(150.0, 0.4, 0.1);
  x.q_dot = Eigen::Vector3d(0.8, 0.05, 0.02);
  models::TetherPlanarInputs plain;
  plain.thrust_N = 1.5;
  plain.thrust_angle_rad = 0.3;
  plain.tension_N = 2.0;
  plain.hub_torque_Nm = 0.7;

  // Its own pair: the same bits as computing cos and sin (free and locked reel).
  models::TetherPlanarInputs cached = plain;
  cached.thrust_trig = models::thrust_angle_trig(0.3);
  EXPECT_EQ(cached.thrust_trig.cos_phi, std::cos(0.3));
  EXPECT_EQ(cached.thrust_trig.sin_phi, std::sin(0.3));
  const Eigen::Vector3d a0 = models::accelerations(model, x, plain), a1 = models::accelerations(model, x, cached);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a0[i], a1[i]) << i;
  const auto l0 = models::locked_reel_accelerations(model, x, plain);
  const auto l1 = models::locked_reel_accelerations(model, x, cached);
  EXPECT_EQ(l0.theta_ddot, l1.theta_ddot);
  EXPECT_EQ(l0.theta_t_ddot, l1.theta_t_ddot);
  EXPECT_EQ(l0.tension_N, l1.tension_N);

  // A stale pair (another angle's) is ignored.
  models::TetherPlanarInputs stale = plain;
  stale.thrust_trig = models::thrust_angle_trig(0.2);
  const Eigen::Vector3d a2 = models::accelerations(model, x, stale);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a0[i], a2[i]) << i;

  // A pair for this angle is taken as given: with (cos, sin) = (0, 1), Q = (N (0 - F_c),
  // N F r sin(phi - delta) + M_theta, N F l) (the model's eq. (8) with cos phi = 0, sin phi = 1).
  models::TetherPlanarInputs forced = plain;
  forced.thrust_trig = {0.3, 0.0, 1.0};
  const Eigen::Vector3d Q = models::generalized_forces(model, x.q, forced);
  EXPECT_EQ(Q[0], -3.0 * 2.0);
  EXPECT_NEAR(Q[1], 3.0 * 1.5 * 2.0 * std::sin(0.3 - (0.4 - 0.1)) + 0.7, 1e-15);
  EXPECT_NEAR(Q[2], 3.0 * 1.5 * 150.0, 1e-12);
}
