// CMG failure modes (issue 15, G27: a stopped gimbal, the power-off free wheel) and the gimbal's own
// dynamics (G19: gimbal inertia with a rate loop or the book's drive of §5.4.4) in the spacecraft
// assembly (sim/spacecraft/spacecraft_cmgs.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Mat3;
using math::Vec3;
using testing::load;
using testing::RowKeeper;
using testing::spacecraft_head;

constexpr double kPi = 3.14159265358979323846;
const std::string kTight = "{method: dop853, rtol: 1e-13, atol: 1e-15}";

// The 54.74 deg pyramid (testing::cmg_pyramid), each member with `extra[k]`.
std::string pyramid(double G, const std::string& cmd_prefix, const std::string& cmd_suffix, const std::string extra[4]) {
  return testing::cmg_pyramid(G, testing::indexed_command(cmd_prefix, cmd_suffix), [extra](int k) { return extra[k]; });
}

const std::string kPdAndSteering = testing::cmg_truth_and_pd(true);

// A CMG stopped from t = 0: the pseudo-inverse drops its column, gives it zero rate, and the other
// three realise the PD's torque exactly (-dh/dt = u to 1e-12, the same as four healthy CMGs do).
TEST(CmgFailure, SteeringDropsAStoppedCmgAndTheOthersRealiseTheTorque) {
  const std::string extra[4] = {", initial_angle: 20 deg", ", initial_angle: 20 deg", ", initial_angle: 20 deg",
                                ", initial_angle: 20 deg, failure: {mode: stop, time: 0 s}"};
  for (const std::string law : {"pseudo_inverse", "weighted"}) {
    auto r = load(spacecraft_head(kTight, 1, 0.5, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, -0.02, 0.015]") + "actuators:\n" +
                  pyramid(100.0, "s.rates[", "]", extra) + kPdAndSteering + "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3, c4], law: " +
                  law + (law == "weighted" ? ", weights: [1, 2, 1, 1]" : "") + ", torque: pd.torque_B, angles: truth.cmg_angles}\n");
    ASSERT_TRUE(r.system->cmg_failed(3));
    const testing::FirstTick tick(r);
    const Vec3 u = tick.get3("pd.torque_B"), realised = tick.get3("torque.cmgs_B");
    ASSERT_GT(u.norm(), 1.0);
    EXPECT_EQ(tick.get("s.rates[3]"), 0.0) << law;
    EXPECT_EQ(r.system->cmg_rate_rad_s(3), 0.0) << law;
    EXPECT_NE(r.system->cmg_rate_rad_s(0), 0.0) << law;
    EXPECT_LT((realised - u).norm() / u.norm(), 1e-12) << law;
  }
}

// A CMG of the pyramid stops at t = 20.3 s (between ticks: a located event) during a 7 deg PD manoeuvre
// from rest under the SR inverse: its gimbal angle is frozen from that instant, body + CMG momentum is conserved to
// 1e-12 relative through it (no external torque), and the three left reach the target (the law
// reconfigures; 3 CMGs still span 3-D away from their singular states).
TEST(CmgFailure, AStoppedGimbalFreezesMomentumIsConservedAndTheSlewGoesOn) {
  const std::string extra[4] = {", initial_angle: 20 deg", ", initial_angle: 20 deg", ", initial_angle: 20 deg",
                                ", initial_angle: 20 deg, failure: {mode: stop, time: 20.3 s}"};
  auto r = load(spacecraft_head(kTight, 400, 0.5, "[3000, 4000, 5000]") + "actuators:\n" +
                pyramid(100.0, "s.rates[", "]", extra) + kPdAndSteering +
                "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3, c4], law: sr_inverse, torque: pd.torque_B, angles: truth.cmg_angles}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0, beta_fail = 0, moved_before = 0, moved_after = 0;
  bool have_fail = false;
  const double b0 = 20 * kPi / 180;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    dH = std::max(dH, (r.system->attitude_momentum_I(xs[i]) - H0).norm());
    const double b = r.system->cmg_angle_rad(xs[i], 3);
    if (keep.t()[i] < 20.3 - 1e-12) {
      moved_before = std::max(moved_before, std::abs(b - b0));
    } else {
      if (!have_fail) beta_fail = b, have_fail = true;
      moved_after = std::max(moved_after, std::abs(b - beta_fail));
    }
  }
  ASSERT_TRUE(have_fail);
  EXPECT_NEAR(keep.t()[0], 0.0, 0.0);
  EXPECT_GT(moved_before, 1e-3);   // it was working before
  EXPECT_EQ(moved_after, 0.0);     // and is locked after
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  const auto ex = keep.series("pd.error_B.x"), ey = keep.series("pd.error_B.y"), ez = keep.series("pd.error_B.z");
  EXPECT_LT(Vec3(ex.back(), ey.back(), ez.back()).norm(), 1e-6);  // from 0.084 rad at the failure
  std::printf("stop: error at failure %.3e; ", Vec3(ex[41], ey[41], ez[41]).norm());
  std::printf("stop: moved before %.3e rad, dH/H %.2e, final error %.2e rad\n", moved_before, dH / H0.norm(), Vec3(ex.back(), ey.back(), ez.back()).norm());
}

// The power-off free wheel (G27): one CMG with a gimbal inertia, driven by its rate loop at 0.1 rad/s,
// loses power at t = 7.3 s on a body turning at w0; from then the gimbal obeys
// I_g (beta'' + h.w') = h.(-w x G g) - c beta'|beta'| (models/actuators/cmg.hpp
// cmg_freewheel_gimbal_acceleration, checked here at output rows against the assembly's own
// derivative), and body + CMG momentum C_IB (J w + G g + I_g beta' h) is conserved to 1e-12 relative
// through the rate-loop phase, the failure and the free wheel.
TEST(CmgFailure, FreeWheelingGimbalFollowsItsLoadAndConservesMomentum) {
  auto r = load(spacecraft_head(kTight, 30, 0.25, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]", "[0.05, -0.03, 0.04]") +
                "actuators:\n  - {type: cmg, name: c, momentum: 20 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], gimbal_inertia: 0.2, "
                "drive: {model: rate_loop, time_constant: 0.1 s}, failure: {mode: free_wheel, time: 7.3 s, brake: 0.05, brake_activation: 0.05 rad/s}, "
                "command: p.value}\n"
                "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  const models::actuators::CmgParams& p = r.system->model().cmgs[0].params;
  double dH = 0, max_rate_after = 0, checked = 0, max_dev = 0;
  sim::Vector xdot(xs.front().size());
  sim::spacecraft::SpacecraftEvaluation e;
  std::vector<sim::spacecraft::WheelEvaluation> we;
  const int rate_state = static_cast<int>(r.system->layout().find("c.beta_rate")->offset);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double t = keep.t()[i];
    dH = std::max(dH, (r.system->attitude_momentum_I(xs[i]) - H0).norm());
    if (t > 7.3 + 1e-9) {
      const double rate = r.system->cmg_gimbal_rate(xs[i], 0);
      max_rate_after = std::max(max_rate_after, std::abs(rate));
      r.system->derivatives(t, xs[i], xdot);
      r.system->evaluate(t, xs[i], e, we);
      const double expected = models::actuators::cmg_freewheel_gimbal_acceleration(p, r.system->cmg_angle_rad(xs[i], 0), rate, r.system->body_rate_B(xs[i]),
                                                                                  e.w_dot_B, 0.05, 0.05);
      max_dev = std::max(max_dev, std::abs(xdot[rate_state] - expected) / (1 + std::abs(expected)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
  EXPECT_LT(max_dev, 1e-12);
  EXPECT_GT(max_rate_after, 0.01);  // the gimbal goes on turning after the power is cut
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  std::printf("free wheel: max rate after %.3e, dev %.2e, dH/H %.2e\n", max_rate_after, max_dev, dH / H0.norm());
}


// Gimbal inertia (G19): four pyramid CMGs with I_g = 0.5 kg m^2 about their gimbal axes: two on the
// book's drive (one with the acceleration saturation and the backlash spring, one without the backlash),
// one on the rate loop, one ideal, each following its own staircase of rate commands on a turning body.
// Body + CMG momentum C_IB (J w + sum G g_i + sum I_g beta_i' h_i) is conserved to 1e-12 relative with no
// external torque. (Dry friction is off here: its switch at zero rate is a discontinuity an adaptive
// integrator cannot step across at rtol 1e-13; the next test runs it at a fixed step.)
TEST(CmgDrive, GimbalInertiaConservesBodyAndCmgMomentum) {
  const std::string extra[4] = {", gimbal_inertia: 0.5, drive: {model: book, motor_friction: 0, gimbal_friction: 0}",
                                ", gimbal_inertia: 0.5, drive: {model: book, motor_friction: 0, gimbal_friction: 0, backlash: 0}",
                                ", gimbal_inertia: 0.5, drive: {model: rate_loop, time_constant: 0.2 s}", ""};
  std::string text = spacecraft_head(kTight, 40, 0.25, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]", "[0.02, -0.01, 0.03]") + "actuators:\n" +
                     pyramid(5.0, "p", ".value", extra) + "flight_software:\n";
  const char* profiles[4] = {"initial: 0.1, step_time: 0, step_times: [10, 25], step_values: [0.15, 0.05]",
                             "initial: -0.05, step_time: 0, step_times: [12, 30], step_values: [0.18, -0.1]",
                             "initial: 0.2, step_time: 0, step_times: [20, 35], step_values: [0.0, -0.2]",
                             "initial: 0.0, step_time: 0, step_times: [5, 25], step_values: [0.12, -0.17]"};
  for (int k = 0; k < 4; ++k) text += "  - {type: command_profile, name: p" + std::to_string(k) + ", unit: rad/s, " + profiles[k] + "}\n";
  auto r = load(text);
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0, gimbal_part = 0;
  for (const auto& x : xs) {
    dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
    for (std::size_t k = 0; k < 3; ++k) gimbal_part = std::max(gimbal_part, 0.5 * std::abs(r.system->cmg_gimbal_rate(x, k)));
  }
  EXPECT_GT(gimbal_part, 0.05);  // the gimbals' own momentum is not negligible (N m s; G = 5)
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  std::printf("gimbal inertia: max I_g beta' %.3f N m s, dH/H %.2e\n", gimbal_part, dH / H0.norm());
}

// The book's drive (§5.4.4, §5.5.2 defaults: saturation z* = 5, dry friction, backlash 1.2 mrad, gear
// rho = 100 1/s) on a rate-command step of 0.1 rad/s, on a body so heavy (J = 1e12 kg m^2) that the
// gyroscopic load is nil: the assembly's gimbal angle and rate follow the library's
// gimbal_drive_derivative integrated here by RK4 at the same step (to 1e-8 rad). The loop does not settle
// to a constant (stick-slip in the backlash: the rate wanders +-20 % about the command); on average it
// follows the command: over 10-30 s the mean gimbal rate is lambda - x2 with x2 = ((d1 + h d2)/k)^(1/2) =
// 3e-4 rad/s, the linear zone of the quadratic law (closed form of the average steady state; 2 %).
TEST(CmgDrive, BookDriveStepResponseMatchesTheLibrary) {
  auto r = load(spacecraft_head("{method: rk4, fixed_step: 0.0005 s}", 30, 0.01, "[1e12, 1e12, 1e12]") +
                "actuators:\n  - {type: cmg, name: c, momentum: 10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], gimbal_inertia: 1, "
                "drive: {model: book}, command: p.value}\n"
                "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const models::actuators::GimbalDriveParams d;  // the book's (§5.5.2), as the scenario's defaults
  Eigen::Matrix<double, 5, 1> s = Eigen::Matrix<double, 5, 1>::Zero();
  const double h = 0.0005, lam = 0.1;
  double t = 0, max_dev = 0, max_rate_dev = 0;
  const int drive = static_cast<int>(r.system->layout().find("c.drive")->offset);
  auto f = [&](const Eigen::Matrix<double, 5, 1>& y) { return models::actuators::gimbal_drive_derivative(d, y, lam, 0.0); };
  for (std::size_t row = 0; row < keep.t().size(); ++row) {
    while (t < keep.t()[row] - 1e-9) {
      const auto k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2), k4 = f(s + h * k3);
      s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    max_dev = std::max(max_dev, std::abs(r.system->cmg_angle_rad(keep.x()[row], 0) - s[3]));
    max_rate_dev = std::max(max_rate_dev, std::abs(r.system->cmg_gimbal_rate(keep.x()[row], 0) - s[4]));
  }
  EXPECT_LT(max_dev, 1e-8);
  EXPECT_LT(max_rate_dev, 1e-7);
  std::size_t i10 = 0;
  while (keep.t()[i10] < 10.0 - 1e-9) ++i10;
  const double mean_rate = (r.system->cmg_angle_rad(keep.x().back(), 0) - r.system->cmg_angle_rad(keep.x()[i10], 0)) / (keep.t().back() - keep.t()[i10]);
  const double x2 = std::sqrt((d.d1 + d.h * d.d2) / d.k);
  EXPECT_NEAR(mean_rate, lam - x2, 0.02 * lam);
  (void)drive;
  std::printf("book drive: dev %.2e rad, %.2e rad/s; mean rate over 10-30 s %.6f (exp %.6f)\n", max_dev, max_rate_dev, mean_rate, lam - x2);
}

// The loader names what is wrong with a gimbal drive, a failure or the three-parallel law.
TEST(CmgLoading, BadDriveFailureAndThreeParallelKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.1}", 1, 0.5, "[300, 400, 500]");
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what, true); };
  const std::string& a = testing::kCmgA;
  fails_with(a + ", drive: {model: book}}\n", "a gimbal_inertia > 0 with drive model book");
  fails_with(a + ", gimbal_inertia: 0.1}\n", "a drive model (rate_loop or book) with a gimbal inertia");
  fails_with(a + ", failure: {mode: free_wheel, time: 1 s}}\n", "for mode: free_wheel");
  fails_with(a + ", failure: {mode: jammed}}\n", "mode");
  fails_with(a + ", gimbal_inertia: 0.1, drive: {model: rate_loop, time_constant: 0 s}}\n", "time_constant");
  fails_with(a + ", gimbal_inertia: 0.1, drive: {model: book, backlash: -1 deg}}\n", "backlash");
  const std::string two = testing::two_cmgs_and_pd("", "[0, 0, 1]");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: three_parallel, torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "three CMGs for law: three_parallel");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: parallel, numbering: anticlockwise, torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "numbering");
}

// A variable-speed CMG (G28): J_s = 0.1 kg m^2 spun up from rest toward 100 rad/s by its speed loop
// (gain 10 1/s, motor limit 0.2 N m) while its gimbal turns at 0.1 rad/s on a turning body. Closed form of
// the loop: Omega = (M/J_s) t = 2 t until k (Omega_ref - Omega) = M/J_s, i.e. Omega = 99.8 rad/s at
// t1 = 49.9 s (the spin-up time J_s Omega_ref / M = 50 s less the linear zone), then Omega_ref - 0.2
// exp(-k (t - t1)); body + CMG momentum C_IB (J w + J_s Omega g) is conserved to 1e-12 relative
// throughout (the loop's torque is internal).
TEST(CmgRotor, VariableSpeedSpinUpFollowsItsLoopAndConservesMomentum) {
  auto r = load(spacecraft_head(kTight, 60, 0.5, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]", "[0.02, -0.01, 0.03]") +
                "actuators:\n  - {type: cmg, name: c, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], "
                "rotor: {inertia: 0.1, initial_speed: 0, speed_reference: 100 rad/s, gain: 10, max_torque: 0.2 N m}, command: p.value}\n"
                "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const auto speed = keep.series("c.rotor_speed");
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0, dev = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double t = keep.t()[i], t1 = 49.9;
    const double expected = t <= t1 ? 2.0 * t : 100.0 - 0.2 * std::exp(-10.0 * (t - t1));
    dev = std::max(dev, std::abs(speed[i] - expected));
    dH = std::max(dH, (r.system->attitude_momentum_I(xs[i]) - H0).norm());
  }
  EXPECT_LT(dev, 1e-9);
  EXPECT_NEAR(r.system->cmg_momentum_B(xs.back()).norm(), 10.0, 1e-9);  // G = J_s Omega_ref at the end
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  std::printf("rotor: speed dev %.2e rad/s, |h| end %.9f, dH/H %.2e\n", dev, r.system->cmg_momentum_B(xs.back()).norm(), dH / H0.norm());
}

}  // namespace
}  // namespace kosmodyn
