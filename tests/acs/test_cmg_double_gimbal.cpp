// The double-gimbal CMG in the spacecraft assembly (issue 15, G29; models/actuators/cmg.hpp DgcmgParams,
// digest book_ch5 A13; sim/spacecraft/spacecraft_cmgs.cpp): a cmg with an `inner_gimbal` has the outer
// angle beta and the inner angle gamma as states, both rates latched commands, and G g(beta, gamma) in
// the body's momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/models/actuators/cmg.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Vec3;
using testing::load;
using testing::RowKeeper;
using testing::spacecraft_head;

const std::string kTight = "{method: dop853, rtol: 1e-13, atol: 1e-15}";

// Outer axis z, inner axis y at beta = 0, rotor x: g = Rz(beta) Ry(gamma) x = (cos b cos c, sin b cos c, -sin c)
// (the rotation by hand; Ry(gamma) x = (cos gamma, 0, -sin gamma)).
Vec3 closed_form_g(double b, double c) { return {std::cos(b) * std::cos(c), std::sin(b) * std::cos(c), -std::sin(c)}; }

// On a body so heavy (J = 1e12 kg m^2) that it does not turn, constant commands 0.1 rad/s (outer) and
// 0.5 rad/s (inner, clipped to the 12 deg/s limit) from t = 0: beta = 0.1 t, gamma = gamma0 + 0.20944 t, and
// the recorded momentum is G g(beta, gamma) of the closed form; torque.cmgs_B = -G dg/dt of the closed form.
TEST(DoubleGimbalAssembly, AnglesFollowTheHeldRatesAndTheMomentumIsTheClosedForm) {
  const double G = 20.0, gamma0 = 0.3, lam_o = 0.1, lam_i = 12.0 * 3.14159265358979323846 / 180.0;
  auto r = load(spacecraft_head(kTight, 10, 0.5, "[1e12, 1e12, 1e12]") +
                "actuators:\n  - {type: cmg, name: d, momentum: 20 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: po.value, "
                "inner_gimbal: {axis: [0, 1, 0], initial_angle: 0.3 rad, command: pi.value}}\n"
                "flight_software:\n  - {type: command_profile, name: po, unit: rad/s, initial: 0.1}\n"
                "  - {type: command_profile, name: pi, unit: rad/s, initial: 0.5}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto inner = keep.series("d.inner_angle"), inner_rate = keep.series("d.inner_rate");
  const auto tx = keep.series("torque.cmgs_B.x"), ty = keep.series("torque.cmgs_B.y"), tz = keep.series("torque.cmgs_B.z");
  double dev_angle = 0, dev_h = 0, dev_m = 0;
  for (std::size_t k = 0; k < keep.t().size(); ++k) {
    const double t = keep.t()[k], b = lam_o * t, c = gamma0 + lam_i * t;
    const auto& x = keep.x()[k];
    dev_angle = std::max({dev_angle, std::abs(r.system->cmg_angle_rad(x, 0) - b), std::abs(r.system->cmg_inner_angle_rad(x, 0) - c),
                          std::abs(inner[k] - c)});
    dev_h = std::max(dev_h, (r.system->cmg_momentum_B(x) - G * closed_form_g(b, c)).norm());
    if (t > 0) {  // from the first tick the rates are latched
      EXPECT_NEAR(inner_rate[k], lam_i, 1e-15);
      const Vec3 gd(-std::sin(b) * std::cos(c) * lam_o - std::cos(b) * std::sin(c) * lam_i,
                    std::cos(b) * std::cos(c) * lam_o - std::sin(b) * std::sin(c) * lam_i, -std::cos(c) * lam_i);
      dev_m = std::max(dev_m, (Vec3(tx[k], ty[k], tz[k]) + G * gd).norm());
    }
  }
  EXPECT_LT(dev_angle, 1e-12);
  EXPECT_LT(dev_h, 1e-11 * G);
  EXPECT_LT(dev_m, 1e-11 * G);
  std::printf("double gimbal: angles %.2e rad, momentum %.2e N m s, torque %.2e N m\n", dev_angle, dev_h, dev_m);
}

// One double-gimbal CMG (G = 30 N m s, outer axis (1, 1, 1)/sqrt3) beside a single-gimbal one, each gimbal
// on its own staircase of rate commands, on a turning body with no external torque: body + CMG momentum
// C_IB (J w + G g_dg + G g_sg) is conserved to 1e-12 relative (issue 15's requirement), and the energy
// T - W stays constant (the motors' work, cmgs.work, d/dt = w'.h_cmg, holds for any h_cmg(t)).
TEST(DoubleGimbalAssembly, BodyAndCmgMomentumIsConserved) {
  auto r = load(spacecraft_head(kTight, 40, 0.25, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]", "[0.02, -0.01, 0.03]") +
                "actuators:\n"
                "  - {type: cmg, name: d, momentum: 30 N m s, gimbal_axis: [1, 1, 1], spin_ref: [1, -1, 0], command: p0.value, "
                "inner_gimbal: {axis: [1, 1, -2], initial_angle: -20 deg, command: p1.value}}\n"
                "  - {type: cmg, name: s, momentum: 10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: p2.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: p0, unit: rad/s, initial: 0.1, step_time: 0, step_times: [10, 25], step_values: [0.15, -0.05]}\n"
                "  - {type: command_profile, name: p1, unit: rad/s, initial: -0.05, step_time: 0, step_times: [12, 30], step_values: [0.18, -0.1]}\n"
                "  - {type: command_profile, name: p2, unit: rad/s, initial: 0.2, step_time: 0, step_times: [20, 35], step_values: [0.0, -0.2]}\n");
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto& xs = keep.x();
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  double dH = 0, gamma_span = 0;
  for (const auto& x : xs) {
    dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
    gamma_span = std::max(gamma_span, std::abs(r.system->cmg_inner_angle_rad(x, 0) - r.system->cmg_inner_angle_rad(xs.front(), 0)));
  }
  EXPECT_GT(gamma_span, 1.0);  // the inner gimbal really turned (rad)
  EXPECT_GT(H0.norm(), 10.0);
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  // T - W with T = 0.5 w.J w + w.h_cmg (the rotors' constant spin energy left out) and W = cmgs.work
  auto TW = [&](const sim::Vector& x) { return r.system->rotational_kinetic_energy(x) - r.system->cmg_work_J(x); };
  const double E0 = TW(xs.front());
  double dE = 0, dT = 0;
  for (const auto& x : xs) {
    dE = std::max(dE, std::abs(TW(x) - E0));
    dT = std::max(dT, std::abs(r.system->rotational_kinetic_energy(x) - r.system->rotational_kinetic_energy(xs.front())));
  }
  EXPECT_GT(dT, 0.1);  // the motors did work (J)
  EXPECT_LT(dE, 1e-10 * dT) << E0;
  std::printf("double gimbal conservation: |H| %.4f N m s, dH/H %.2e, gamma span %.3f rad, T change %.4f J, T - W change %.2e J\n", H0.norm(),
              dH / H0.norm(), gamma_span, dT, dE);
}

// The loader and the assembly name what is wrong with a double gimbal.
TEST(DoubleGimbalAssembly, BadInnerGimbalKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.1}", 1, 0.5, "[300, 400, 500]");
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what); };
  const std::string& a = testing::kCmgA;
  fails_with(a + ", inner_gimbal: {axis: [1, 1, 0]}}\n", "perpendicular to gimbal_axis and spin_ref");
  fails_with(a + ", gimbal_inertia: 0.1, drive: {model: book}, inner_gimbal: {axis: [0, 1, 0]}}\n",  // (rate_loop is allowed since the DGCMG drives, review)
             "the book gives no double-gimbal drive data");
  fails_with(testing::two_cmgs_and_pd(", inner_gimbal: {axis: [0, 1, 0]}", "[0, 0, 1]") +
                 "  - {type: cmg_steering, name: s, cmgs: [a, b], law: pair, torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "has a double gimbal");
}

}  // namespace
}  // namespace kosmodyn
