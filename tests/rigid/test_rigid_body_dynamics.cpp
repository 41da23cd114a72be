// The rigid_body kind's preset of the spacecraft assembly (scenario::rigid_body_preset_model):
// state layout, signals, invariants flags, external torques, handling points. (These tests first
// ran on the hand-written RigidBodySystem, retired after commit 898a482.)
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <thread>

#include "kosmodyn/sim/audit.hpp"
#include "kosmodyn/sim/simulate.hpp"

#include "propagate.hpp"
#include "rigid_preset.hpp"

namespace km = kosmodyn::models;
namespace ks = kosmodyn::sim;
namespace mth = kosmodyn::math;
namespace kt = kosmodyn::test;
using km::Vec3;

namespace {
ks::RigidBodySystemConfig base_config() {
  ks::RigidBodySystemConfig c;
  c.name = "hub";
  c.J_B = km::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11);
  return c;
}
}  // namespace

TEST(RigidBodyPreset, StateLayoutAndSignals) {
  auto c = base_config();
  c.rotors = {{"wheel1", Vec3::UnitX(), 0.05}, {"wheel2", Vec3::UnitY(), 0.05}};
  kt::RigidPreset q_sys(c, {10.0, 20.0});
  EXPECT_EQ(q_sys.state_size(), 4u + 3u + 2u);
  EXPECT_EQ(q_sys.state_name(0), "hub.q_BI[0]");
  EXPECT_EQ(q_sys.state_name(6), "hub.w_B[2]");
  EXPECT_EQ(q_sys.state_name(8), "wheel2.Omega");
  c.attitude = km::AttitudeRepresentation::Dcm;
  kt::RigidPreset C_sys(c, {10.0, 20.0});
  EXPECT_EQ(C_sys.state_size(), 9u + 3u + 2u);
  EXPECT_EQ(C_sys.state_name(9), "hub.w_B[0]");

  const auto sig = q_sys.signals();
  ASSERT_EQ(sig.size(), 12u + 4u);
  EXPECT_EQ(sig[7].name, "hub.H_I[0]");
  EXPECT_EQ(sig[7].unit, "N m s");
  EXPECT_EQ(sig[14].name, "wheel2.Omega");
  const auto q0 = mth::quat_from_axis_angle(Vec3(0, 0, 1), 0.3);
  const auto x = q_sys.initial_state(q0, Vec3(0.1, 0.2, 0.3));
  ks::Vector y(static_cast<Eigen::Index>(sig.size()));
  q_sys.outputs(0.0, x, y);
  EXPECT_LT((y.head<4>() - q0).norm(), 1e-15);
  EXPECT_LT((y.segment<3>(7) - q_sys.angular_momentum_I(0.0, x)).norm(), 1e-15);
  EXPECT_NEAR(y[10], q_sys.system().rotational_kinetic_energy(x), 1e-15);  // the system's own view, as before
  EXPECT_EQ(y[12], 10.0);
  // H_I = C_IB (J w + h): independent evaluation.
  const Vec3 H_B = c.J_B.matrix() * Vec3(0.1, 0.2, 0.3) + 0.05 * Vec3(10.0, 20.0, 0.0);
  EXPECT_LT((q_sys.angular_momentum_I(0.0, x) - mth::dcm_from_quat(q0).transpose() * H_B).norm(), 1e-13);
}

TEST(RigidBodyPreset, InvariantFlags) {
  auto c = base_config();
  EXPECT_TRUE(kt::RigidPreset(c).has_invariants());
  c.torque_B_Nm = Vec3(0, 0, 1e-3);
  EXPECT_FALSE(kt::RigidPreset(c).has_invariants());
  c = base_config();
  c.rotors = {{"w", Vec3::UnitZ(), 0.1}};
  c.rotor_drive = km::RotorDrive::MotorTorque;
  c.motor_torque_Nm = {0.01};
  EXPECT_FALSE(kt::RigidPreset(c).has_invariants());
  c = base_config();
  c.rotors = {{"hub", Vec3::UnitZ(), 0.1}, {"hub2", Vec3::UnitX(), 0.1}};
  c.name = "hub2";  // rotor block "hub2.Omega" vs body blocks "hub2.q_BI"/"hub2.w_B": distinct, fine
  EXPECT_NO_THROW(kt::RigidPreset{c});
}

TEST(RigidBodyPreset, ConstantInertialTorqueGivesLinearMomentumGrowth) {
  // dH_I/dt = M_I (book eq. (2.9)): with a constant inertial torque, H_I(t) = H_I(0) + M_I t
  // exactly, whatever the tumbling. Exercises the M_B = C_BI M_I path and the attitude.
  for (auto rep : {km::AttitudeRepresentation::Quaternion, km::AttitudeRepresentation::Dcm}) {
    auto c = base_config();
    c.attitude = rep;
    c.torque_I_Nm = Vec3(0.02, -0.01, 0.015);
    c.rotors = {{"wheel", Vec3(1, 1, 1), 0.05}};
    kt::RigidPreset sys(c, {200.0});
    EXPECT_FALSE(sys.has_invariants());
    const auto x0 = sys.initial_state(mth::quat_from_axis_angle(Vec3(1, 2, 3), 1.0), Vec3(0.1, -0.15, 0.2));
    const Vec3 H0 = sys.angular_momentum_I(0.0, x0);
    const auto traj = kt::propagate(sys, x0, 300.0, 1.0);
    double worst = 0;
    for (const auto& s : traj) {
      const Vec3 expected = H0 + c.torque_I_Nm * s.t;
      worst = std::max(worst, (sys.angular_momentum_I(s.t, s.x) - expected).norm() / expected.norm());
    }
    std::printf("[measured] constant inertial torque (%s): max rel |H_I - (H_I0 + M_I t)| = %.2e over 300 s\n",
                km::to_string(rep).c_str(), worst);
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(RigidBodyPreset, BodyTorqueSpinUpAboutPrincipalAxis) {
  // Constant body torque along a principal axis, starting at rest: w = M / I t along that axis
  // (book §2.3.1, eps = M / I), and the attitude is a rotation by M t^2 / (2 I) about it.
  auto c = base_config();
  c.J_B = km::InertiaTensor::diagonal(120, 150, 180);
  c.torque_B_Nm = Vec3(0, 0.3, 0);
  kt::RigidPreset sys(c);
  const auto traj = kt::propagate(sys, sys.initial_state(mth::quat_identity(), Vec3::Zero()), 40.0, 1.0);
  const auto& end = traj.back();
  EXPECT_LT((sys.w_B(end.x) - Vec3(0, 0.3 / 150 * 40.0, 0)).norm(), 1e-14);
  const double angle = 0.3 * 40.0 * 40.0 / (2 * 150.0);
  EXPECT_LT(mth::quat_angle_between(sys.q_BI(end.x), mth::quat_from_axis_angle(Vec3::UnitY(), angle)), 1e-12);
}

TEST(RigidBodyPreset, NormalisationOnlyAtTheSampleClock) {
  auto c = base_config();
  c.attitude = km::AttitudeRepresentation::Dcm;
  c.renormalize_period_s = 10.0;
  kt::RigidPreset sys(c);
  ASSERT_EQ(sys.sample_clock_count(), 1u);
  EXPECT_EQ(sys.sample_clock(0).name, "fsw");  // the assembly's one flight-software clock
  EXPECT_EQ(sys.sample_clock(0).period_s, 10.0);
  auto x = sys.initial_state(mth::quat_from_axis_angle(Vec3(1, 0, 0), 0.5), Vec3(0.1, 0.2, 0.3));
  x[1] += 1e-7;  // a drifted DCM
  // The right-hand side does not repair it: the derivative is the plain Euler-Poisson one.
  ks::Vector xd(x.size());
  sys.derivatives(0.0, x, xd);
  EXPECT_GT(sys.attitude_defect(x), 5e-8);
  sys.on_sample(0, 1, 10.0, x);
  EXPECT_LT(sys.attitude_defect(x), 1e-15);
  EXPECT_EQ(kt::RigidPreset(base_config()).sample_clock_count(), 0u);
}

TEST(RigidBodyPreset, SampleClockRenormalisesDuringASimulation) {
  // DCM attitude at a loose tolerance so that the orthonormality drift is visible: with the
  // handling-point clock the defect is reset every period, without it the defect accumulates.
  auto c = base_config();
  c.attitude = km::AttitudeRepresentation::Dcm;
  kt::PropagateOptions loose;
  loose.method = "dopri5";
  loose.rtol = 1e-7;
  loose.atol = 1e-9;
  const auto q0 = mth::quat_from_axis_angle(Vec3(1, 2, 3), 0.7);
  const Vec3 w0(0.1, -0.2, 0.3);
  kt::RigidPreset free_drift(c);
  const auto a = kt::propagate(free_drift, free_drift.initial_state(q0, w0), 2000.0, 100.0, loose);
  c.renormalize_period_s = 20.0;
  kt::RigidPreset renorm(c);
  const auto b = kt::propagate(renorm, renorm.initial_state(q0, w0), 2000.0, 100.0, loose);
  const double d_free = free_drift.attitude_defect(a.back().x), d_renorm = renorm.attitude_defect(b.back().x);
  std::printf("[measured] DCM defect after 2000 s at rtol 1e-7: %.2e without, %.2e with renormalisation every 20 s\n", d_free,
              d_renorm);
  EXPECT_GT(d_free, 1e-12);  // the drift is there to be removed
  EXPECT_LT(d_renorm, 0.2 * d_free);
  // Renormalisation moves the attitude by the defect only: the two runs agree on H_I.
  EXPECT_LT((renorm.angular_momentum_I(0, b.back().x) - free_drift.angular_momentum_I(0, a.back().x)).norm() /
                free_drift.angular_momentum_I(0, a.back().x).norm(),
            1e-4);
}

TEST(RigidBodyPreset, WorksWithTheInvariantAuditAndThreads) {
  // The library's audit observer sees the system's invariants; two runs on two threads (each
  // with its own system object) reproduce a serial run bit for bit (design.md convention 11).
  auto c = base_config();
  c.rotors = {{"wheel", Vec3(0, 1, 1), 0.05}};
  const auto q0 = mth::quat_from_axis_angle(Vec3(1, 2, 3), 0.7);
  const Vec3 w0(0.1, -0.2, 0.3);
  ks::RunOptions run;
  run.t_final_s = 500.0;
  run.output_interval_s = 10.0;
  run.integrator.method = "dop853";
  run.integrator.rtol = 1e-11;
  run.integrator.atol = 1e-13;

  kt::RigidPreset serial(c, {150.0});
  ks::InvariantAudit audit(serial);
  const auto r0 = ks::simulate(serial, serial.initial_state(q0, w0), run, {&audit});
  ASSERT_TRUE(r0.ok) << r0.failure;
  ASSERT_TRUE(audit.report().available);
  std::printf("[measured] audit over 500 s: energy drift %.2e rel, H_I drift %.2e rel\n",
              audit.report().max_energy_drift_relative, audit.report().max_H_vector_drift_relative);
  EXPECT_LT(audit.report().max_energy_drift_relative, 1e-10);
  EXPECT_LT(audit.report().max_H_vector_drift_relative, 1e-10);

  ks::Vector x1, x2;
  auto job = [&](ks::Vector& out) {
    kt::RigidPreset sys(c, {150.0});
    const auto r = ks::simulate(sys, sys.initial_state(q0, w0), run, {});
    out = r.x_end;
  };
  std::thread t1(job, std::ref(x1)), t2(job, std::ref(x2));
  t1.join();
  t2.join();
  EXPECT_EQ(x1, r0.x_end);
  EXPECT_EQ(x2, r0.x_end);
}

TEST(RigidBodyPreset, ModelErrorsNameTheFault) {
  ks::RigidBodySystemConfig c;  // J_B defaults to the zero tensor: not a rigid body
  c.name = "sat2";
  try {
    kt::RigidPreset sys(c);
    FAIL() << "a zero inertia tensor was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("positive definite"), std::string::npos) << m;
  }
}
