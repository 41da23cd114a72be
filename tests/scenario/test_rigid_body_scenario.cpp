// Scenario kind rigid_body: YAML keys -> the assembly preset and initial state,
// its error lines, and its summary results. Expected values are written out by hand (the
// passive single-axis rotation, the unit conversions), not taken from the code under test.
#include <gtest/gtest.h>

#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/runner.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"

namespace ks = kosmodyn::scenario;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

const std::string kHead =
    "name: rb\n"
    "kind: rigid_body\n"
    "integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}\n"
    "run: {t_final: 10 s, output_interval: 1 s}\n";

ks::LoadedScenario load(const std::string& body) { return ks::load_scenario_text(kHead + body, "rb.yaml", ks::builtin_registry()); }

std::string error_of(const std::string& body) {
  try {
    load(body);
  } catch (const ks::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

// The kind is a preset of the spacecraft assembly (shown equal to the retired hand-written
// RigidBodySystem at commit 898a482); these views read its attitude and body rate.
struct RigidView {
  const kosmodyn::sim::spacecraft::SpacecraftSystem& sys;
  const kosmodyn::sim::spacecraft::SpacecraftModel& model() const { return sys.model(); }
  kosmodyn::math::Quat q_BI(const kosmodyn::sim::Vector& x) const {
    return kosmodyn::models::quat_from_attitude_state(sys.model().base.attitude, sys.body_blocks().attitude.of(x));
  }
  Eigen::Vector3d w_B(const kosmodyn::sim::Vector& x) const { return sys.body_rate_B(x); }
  bool has_invariants() const { return sys.has_invariants(); }
};
RigidView rigid(const ks::LoadedScenario& s) {
  return {dynamic_cast<const kosmodyn::sim::spacecraft::SpacecraftSystem&>(s.job->system())};
}

}  // namespace

TEST(RigidBodyScenario, PrincipalMomentsRateAndQuaternion) {
  const auto s = load(
      "body: {principal_moments: [100 kg m^2, 150, 200 kg m^2]}\n"
      "initial_attitude: {quaternion: [0, 1, 0, 0]}\n"
      "initial_rate: [1 deg/s, 2 rpm, -0.5]\n");
  const auto sys = rigid(s);
  EXPECT_EQ(sys.model().base.rigid.J_B, Eigen::Vector3d(100, 150, 200).asDiagonal().toDenseMatrix());
  const auto x0 = s.job->initial_state();
  ASSERT_EQ(x0.size(), 7);
  EXPECT_EQ(sys.q_BI(x0), kosmodyn::math::Quat(0, 1, 0, 0));
  EXPECT_NEAR(sys.w_B(x0)[0], kPi / 180.0, 1e-18);
  EXPECT_NEAR(sys.w_B(x0)[1], 2.0 * 2.0 * kPi / 60.0, 1e-16);
  EXPECT_EQ(sys.w_B(x0)[2], -0.5);
  EXPECT_TRUE(sys.has_invariants());
}

TEST(RigidBodyScenario, AnglesGiveThePassiveRotation) {
  // A 3-2-1 sequence with only the first angle: a passive rotation by 30 deg about z, whose
  // quaternion is (cos 15 deg, 0, 0, sin 15 deg) (docs/conventions.md).
  const auto s = load(
      "body: {principal_moments: [1, 2, 2.5]}\n"
      "initial_attitude: {angles: [30 deg, 0, 0], sequence: 3-2-1}\n");
  const auto q = rigid(s).q_BI(s.job->initial_state());
  EXPECT_NEAR(q[0], std::cos(kPi / 12.0), 1e-15);
  EXPECT_NEAR(q[1], 0.0, 1e-15);
  EXPECT_NEAR(q[2], 0.0, 1e-15);
  EXPECT_NEAR(q[3], std::sin(kPi / 12.0), 1e-15);
  // 1-2-3 with only the second angle: about y by -20 deg.
  const auto s2 = load(
      "body: {principal_moments: [1, 2, 2.5]}\n"
      "initial_attitude: {angles: [0, -20 deg, 0], sequence: 1-2-3}\n");
  const auto q2 = rigid(s2).q_BI(s2.job->initial_state());
  EXPECT_NEAR(q2[0], std::cos(kPi / 18.0), 1e-15);
  EXPECT_NEAR(q2[2], -std::sin(kPi / 18.0), 1e-15);
}

TEST(RigidBodyScenario, FullTensorRotorsTorqueAndDcm) {
  const auto s = load(
      "body:\n"
      "  name: sat\n"
      "  inertia: {value: [[120, -5, 2], [-5, 180, -3], [2, -3, 210]], unit: kg m^2}\n"
      "  attitude_state: dcm\n"
      "torque: {body: [0.1 N m, 0, 0], inertial: [0, 0, 20 mN m]}\n"
      "rotors:\n"
      "  - {name: w1, axis: [0, 2, 0], axial_inertia: 0.05, speed: 3000 rpm, motor_torque: 1 mN m}\n"
      "rotor_drive: motor_torque\n"
      "renormalize_period: 10 s\n");
  const auto sys = rigid(s);
  const auto& c = sys.model();
  EXPECT_EQ(c.body_name, "sat");
  EXPECT_EQ(c.base.rigid.J_B(0, 1), -5.0);
  EXPECT_EQ(c.base.rigid.J_B(2, 2), 210.0);
  EXPECT_EQ(c.base.attitude, kosmodyn::models::AttitudeRepresentation::Dcm);
  ASSERT_EQ(c.constant_torques.size(), 1u);
  EXPECT_EQ(c.constant_torques[0].torque_B, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(c.constant_torques[0].torque_I, Eigen::Vector3d(0, 0, 0.02));
  ASSERT_EQ(c.wheels.size(), 1u);
  EXPECT_EQ(c.wheels[0].params.axis_B, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(c.wheels[0].params.inertia_kgm2, 0.05);
  EXPECT_FALSE(c.wheels[0].held_speed);  // motor_torque drive
  // the wheel's command is the torque on the body: the opposite of the 1 mN m motor torque on the rotor
  ASSERT_TRUE(c.wheels[0].fixed_command.has_value());
  EXPECT_EQ(*c.wheels[0].fixed_command, -1e-3);
  EXPECT_TRUE(c.renormalize_at_tick);
  EXPECT_EQ(c.base_period_s, 10.0);
  const auto x0 = s.job->initial_state();
  ASSERT_EQ(x0.size(), 9 + 3 + 1);
  EXPECT_NEAR(x0[12], 100.0 * kPi, 1e-12);
  EXPECT_FALSE(sys.has_invariants());
}

TEST(RigidBodyScenario, Errors) {
  EXPECT_EQ(error_of("initial_rate: [0, 0, 0]\n"), "rb.yaml:1: body: expected exactly one of principal_moments and inertia, got neither");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 3], inertia: [[1, 0, 0], [0, 2, 0], [0, 0, 3]]}\n"),
            "rb.yaml:5: body: expected exactly one of principal_moments and inertia, got both");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 3 kg m]}\n"),
            "rb.yaml:5: body.principal_moments[2]: expected a moment of inertia (kg m^2), got \"3 kg m\" (a quantity in m kg)");
  // rotors heavier than the body that counts them: refused at the rotors, in this kind's words
  const std::string heavy = error_of("body: {principal_moments: [1, 2, 3]}\nrotors: [{name: w, axis: [0, 0, 1], axial_inertia: 5}]\n");
  EXPECT_NE(heavy.find("rb.yaml:6: rotors: expected rotors whose axial inertia the body's inertia includes"), std::string::npos) << heavy;
  const std::string tri = error_of("body:\n  principal_moments: [1, 1, 3]\n");
  EXPECT_EQ(tri.rfind("rb.yaml:6: body.principal_moments: expected a physically realisable, positive-definite inertia tensor, got ", 0), 0u) << tri;
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ninitial_attitude: {quaternion: [1, 0, 0]}\n"),
            "rb.yaml:6: initial_attitude.quaternion: expected a list of 4 numbers [q0, q1, q2, q3], got a list of 3 elements");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ninitial_attitude: {quaternion: [1, 0, 0, 0.1]}\n"),
            "rb.yaml:6: initial_attitude.quaternion: expected a unit quaternion (norm 1 within 1e-6), got norm 1.004987562112089");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ninitial_attitude: {quaternion: [1, 0, 0, 0], angles: [0, 0, 0]}\n"),
            "rb.yaml:6: initial_attitude: expected at most one of quaternion and angles, got both");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ninitial_attitude: {sequence: 3-1-3}\n"),
            "rb.yaml:6: initial_attitude.sequence: expected angles given with the sequence, got no angles");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ninitial_attitude: {angles: [0, 0, 0], sequence: 3-2-l}\n"),
            "rb.yaml:6: initial_attitude.sequence: expected one of 1-2-3, 1-3-2, 2-1-3, 2-3-1, 3-1-2, 3-2-1, 1-2-1, 1-3-1, 2-1-2, "
            "2-3-2, 3-1-3, 3-2-3 (did you mean '3-2-1'?), got \"3-2-l\"");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\nrotors:\n  - {name: body, axis: [0, 1, 0], axial_inertia: 1}\n"),
            "rb.yaml:7: rotors[0].name: expected a name not used by the body or another rotor, got \"body\"");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\nrotors:\n  - {name: w, axis: [0, 0, 0], axial_inertia: 1}\n"),
            "rb.yaml:7: rotors[0].axis: expected a non-zero axis, got [0, 0, 0]");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\nrotors:\n  - {name: w, axis: [0, 0, 1], axial_inertia: 1, motor_torque: 1}\n"),
            "rb.yaml:7: rotors[0].motor_torque: expected no motor_torque with rotor_drive: constant_speed, got a torque");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\nrotors:\n  - {name: w, axis: [0, 0, 1]}\n"),
            "rb.yaml:7: rotors[0].axial_inertia: expected a moment of inertia (kg m^2), got nothing (key missing)");
  EXPECT_EQ(error_of("body: {principal_moments: [1, 2, 2.5]}\ntorque: {body: [0, 0, 1 N]}\n"),
            "rb.yaml:6: torque.body[2]: expected a torque (N m, mN m), got \"1 N\" (a force)");
}

TEST(RigidBodyScenario, ResultsVerdictAndWarning) {
  const fs::path dir = fs::temp_directory_path() / ("kosmodyn_test_rigid_body_scenario_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Tight tolerances: the torque-free invariants hold to ~1e-12 (dop853, rtol 1e-12).
  auto good = load("body: {principal_moments: [100, 150, 200]}\ninitial_rate: [0.01, 0.2, 0.01]\n");
  const auto r1 = ks::run_scenario(good, {(dir / "a").string(), false});
  ASSERT_TRUE(r1.ok) << r1.failure;
  EXPECT_EQ(r1.summary["results"]["invariants_verdict"], "conserved");
  EXPECT_LT(r1.summary["results"]["energy_relative_drift"].get<double>(), 1e-10);
  EXPECT_TRUE(r1.summary["warnings"].empty());
  EXPECT_EQ(r1.summary["results"]["final_q_BI"].size(), 4u);

  // RK4 with h = 1 s at |w| h = 0.2: the energy error is ~1e-6 over 10 s, above the 1e-8 default.
  auto loose = ks::load_scenario_text(
      "name: rb\nkind: rigid_body\nintegrator: {method: rk4, fixed_step: 1 s}\nrun: {t_final: 10 s, output_interval: 1 s}\n"
      "body: {principal_moments: [100, 150, 200]}\ninitial_rate: [0.01, 0.2, 0.01]\nenergy_warning: 1e-14\n",
      "rb.yaml", ks::builtin_registry());
  const auto r2 = ks::run_scenario(loose, {(dir / "b").string(), false});
  ASSERT_TRUE(r2.ok) << r2.failure;
  EXPECT_EQ(r2.summary["results"]["invariants_verdict"], "drifted");
  ASSERT_EQ(r2.summary["warnings"].size(), 1u);
  EXPECT_NE(r2.summary["warnings"][0].get<std::string>().find("exceeds energy_warning = 1e-14"), std::string::npos);
  fs::remove_all(dir);
}
