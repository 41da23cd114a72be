// The kind rigid_body is a preset of the spacecraft assembly (scenario/rigid_body_scenario.cpp).
// For every feature of the former hand-written RigidBodySystem (quaternion or DCM attitude,
// constant-speed or torque-driven rotors, body and inertial torques, periodic renormalisation)
// the preset gives the same trajectory and the same recorded signals.
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/sim/rigid_body_system.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn {
namespace {

struct Case {
  const char* name;
  sim::RigidBodySystemConfig config;
  std::vector<double> speeds;
  Eigen::Vector3d w0;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const models::InertiaTensor J = models::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11);
  {
    Case c{"torque-free, quaternion", {}, {}, {0.1, 0.3, -0.2}};
    c.config.J_B = J;
    out.push_back(c);
  }
  {
    Case c{"dcm, body and inertial torques", {}, {}, {0.05, -0.02, 0.1}};
    c.config.J_B = J;
    c.config.attitude = models::AttitudeRepresentation::Dcm;
    c.config.torque_B_Nm = {0.01, -0.02, 0.005};
    c.config.torque_I_Nm = {-0.003, 0.004, 0.01};
    out.push_back(c);
  }
  {
    Case c{"constant-speed rotors", {}, {300.0, -150.0, 80.0}, {0.02, 0.2, 0.01}};
    c.config.J_B = J;
    c.config.rotors = {{"w1", {1, 0, 0}, 0.05}, {"w2", {0, 1, 0}, 0.04}, {"w3", Eigen::Vector3d(1, 1, 1).normalized(), 0.03}};
    c.config.torque_I_Nm = {0.0, 0.01, 0.0};
    out.push_back(c);
  }
  {
    Case c{"torque-driven rotors, renormalised every 0.5 s", {}, {10.0, 0.0}, {0.1, -0.1, 0.05}};
    c.config.J_B = J;
    c.config.rotors = {{"m1", {0, 0, 1}, 0.05}, {"m2", {0, 1, 0}, 0.02}};
    c.config.rotor_drive = models::RotorDrive::MotorTorque;
    c.config.motor_torque_Nm = {0.02, -0.01};
    c.config.renormalize_period_s = 0.5;
    out.push_back(c);
  }
  return out;
}

TEST(RigidBodyPreset, MatchesTheFormerSystemInStateAndSignals) {
  sim::RunOptions opt;
  opt.t_final_s = 200.0;
  opt.output_interval_s = 1.0;
  opt.integrator.method = "dop853";
  opt.integrator.rtol = 1e-12;
  opt.integrator.atol = 1e-14;
  const math::Quat q0 = math::quat_from_axis_angle(Eigen::Vector3d(1, 2, 3).normalized(), 0.7);
  for (const Case& c : cases()) {
    sim::RigidBodySystem old_sys(c.config);
    sim::spacecraft::SpacecraftSystem preset(scenario::rigid_body_preset_model(c.config, c.speeds));
    const sim::Vector xa = old_sys.initial_state(q0, c.w0, c.speeds);
    const sim::Vector xb = preset.initial_state({}, q0, c.w0);
    ASSERT_EQ(xa.size(), xb.size()) << c.name;
    EXPECT_EQ((xa - xb).cwiseAbs().maxCoeff(), 0.0) << c.name;
    for (std::size_t i = 0; i < old_sys.state_size(); ++i) EXPECT_EQ(old_sys.state_name(i), preset.state_name(i)) << c.name;
    const sim::RunResult a = sim::simulate(old_sys, xa, opt, {});
    const sim::RunResult b = sim::simulate(preset, xb, opt, {});
    ASSERT_TRUE(a.ok && b.ok) << c.name << a.failure << b.failure;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < a.x_end.size(); ++i)
      worst = std::max(worst, std::abs(a.x_end[i] - b.x_end[i]) / std::max(1.0, std::abs(a.x_end[i])));
    EXPECT_LT(worst, 1e-12) << c.name;
    // the same signals, names, units and values at the end
    const auto sa = old_sys.signals(), sb = preset.signals();
    ASSERT_EQ(sa.size(), sb.size()) << c.name;
    sim::Vector ya(static_cast<Eigen::Index>(sa.size())), yb(static_cast<Eigen::Index>(sb.size()));
    old_sys.outputs(a.t_end_s, a.x_end, ya);
    preset.outputs(b.t_end_s, b.x_end, yb);
    for (std::size_t i = 0; i < sa.size(); ++i) {
      EXPECT_EQ(sa[i].name, sb[i].name) << c.name;
      EXPECT_EQ(sa[i].unit, sb[i].unit) << c.name;
      const auto ii = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(ya[ii], yb[ii], 1e-11 * std::max(1.0, std::abs(ya[ii]))) << c.name << " " << sa[i].name;
    }
    // invariants: the same verdict, and the same conserved energy where there is one
    EXPECT_EQ(old_sys.has_invariants(), preset.has_invariants()) << c.name;
    if (old_sys.has_invariants()) {
      EXPECT_NEAR(old_sys.energy(0.0, xa), preset.energy(0.0, xb), 1e-13 * std::abs(old_sys.energy(0.0, xa))) << c.name;
    }
    std::printf("[measured] rigid_body preset vs former system, %s: largest relative state difference %.2e\n", c.name, worst);
  }
}

TEST(RigidBodyPreset, TheKindRunsThroughTheAssembly) {
  const scenario::LoadedScenario ls = scenario::load_scenario_text(
      "name: t\nkind: rigid_body\nrun: {t_final: 1 s, output_interval: 0.1 s}\nbody: {principal_moments: [1, 2, 3]}\n"
      "rotors: [{name: w, axis: [0, 0, 1], axial_inertia: 0.01, speed: 10 rad/s}]\n",
      "t.yaml", scenario::builtin_registry());
  EXPECT_NE(dynamic_cast<const sim::spacecraft::SpacecraftSystem*>(&ls.job->system()), nullptr);
  EXPECT_EQ(ls.job->system().state_name(0), "body.q_BI[0]");
}

}  // namespace
}  // namespace kosmodyn
