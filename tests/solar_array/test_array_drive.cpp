// The solar-array drive (models/actuators/solar_array_drive.hpp) on a free bus, integrated here by
// an independent fixed-step RK4 over (bus angle psi, bus rate w, theta, theta_dot, phi, phi_dot,
// Omega_f), with the bus equation J_bus w_dot = a . reaction. The bus turns about the hinge axis
// only and the array's centre of mass is on the hinge line through the bus centre of mass (a
// two-wing array), so the system is exactly planar and the closed forms below hold.
//
// Sources: book §7.4 [7.4-a..g] (digest reference/book_ch6_8.md §1.12, §5 item 17), §7.6 (§1.15,
// §2.13, §3.2 rows 7-7, 7-18..7-23). Tolerances: 1e-12 relative to the internal momentum scale for
// conservation (RK4 keeps a linear invariant to rounding), closed forms 1e-12..1e-14.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>

#include "kosmodyn/models/actuators/solar_array_drive.hpp"

namespace {

using namespace kosmodyn::models::actuators;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

constexpr double kJarray = 500.0;  // about the hinge line [kg m^2]
constexpr double kJbus = 3000.0;   // bus alone about the same axis [kg m^2]

SolarArrayDriveParams book_like_drive() {
  SolarArrayDriveParams p;
  p.array.hinge_axis_B = Vec3::UnitY();
  p.array.hinge_point_B = Vec3(0.0, 1.2, 0.0);  // on the axis through the bus centre of mass
  p.array.mass_kg = 80.0;
  p.array.cm_offset_A = Vec3::Zero();           // two symmetric wings
  p.array.inertia_cm_A = Eigen::Vector3d(520.0, kJarray, 30.0).asDiagonal();
  p.gear.ratio = 14400.0;                       // §3.2 row 7-21
  p.gear.output_reverses = true;                // odd number of external meshes (§7.4)
  p.gear.stiffness_Nm_rad = 3400.0;             // row 7-23 ([4])
  p.gear.damping_Nms_rad = 130.0;               // ~5 % of critical on the array side (our choice)
  p.gear.backlash_rad = deg(4.5 / 60.0);        // row 7-23: lost motion 4.5'
  p.rotor_inertia_kgm2 = 2e-3;
  return p;
}

using X = std::array<double, 7>;  // psi, w, theta, theta_dot, phi, phi_dot, Omega_f

SolarArrayDriveState drive_state(const X& x) { return {x[2], x[3], x[4], x[5], x[6]}; }

struct Torques {
  double motor = 0.0, flywheel = 0.0;
};

X rhs(const SolarArrayDriveParams& p, const X& x, const Torques& tq) {
  const Vec3 a = p.array.hinge_axis_B;
  SolarArrayDriveInputs u;
  u.motor_torque_Nm = tq.motor;
  u.flywheel_torque_Nm = tq.flywheel;
  u.w_B = x[1] * a;
  // the reaction depends on the state only, so the bus acceleration comes first
  const double w_dot = a.dot(solar_array_drive_derivative(p, drive_state(x), u).reaction_torque_B) / kJbus;
  u.w_dot_B = w_dot * a;
  const SolarArrayDriveDerivative d = solar_array_drive_derivative(p, drive_state(x), u);
  return {x[1], w_dot, d.d_state.theta_rad, d.d_state.theta_dot_rad_s, d.d_state.motor_angle_rad, d.d_state.motor_rate_rad_s,
          d.d_state.flywheel_rate_rad_s};
}

X rk4(const SolarArrayDriveParams& p, const X& x, double h, const Torques& tq) {
  auto add = [](const X& a, const X& b, double s) {
    X r;
    for (size_t k = 0; k < a.size(); ++k) r[k] = a[k] + s * b[k];
    return r;
  };
  const X k1 = rhs(p, x, tq), k2 = rhs(p, add(x, k1, h / 2), tq), k3 = rhs(p, add(x, k2, h / 2), tq), k4 = rhs(p, add(x, k3, h), tq);
  X r;
  for (size_t k = 0; k < x.size(); ++k) r[k] = x[k] + h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
  return r;
}

// Absolute angular momentum about the axis: J_bus w + J_a (w + theta_dot) + J_m (w + phi_dot) + J_f (w + Omega_f).
double momentum(const SolarArrayDriveParams& p, const X& x) {
  const double Jm = p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2, Jf = p.flywheel_inertia_kgm2;
  return kJbus * x[1] + kJarray * (x[1] + x[3]) + Jm * (x[1] + x[5]) + Jf * (x[1] + x[6]);
}
double total_inertia(const SolarArrayDriveParams& p) {
  return kJbus + kJarray + p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2 + p.flywheel_inertia_kgm2;
}

// The motor's speed loop follows 0.8 deg/s of the output (Mir slew, row 7-18) after a smooth ramp,
// then stops: rotor speed command N theta_dot_ref.
double rate_ref(double t) {
  const double w = deg(0.8);
  if (t < 10.0) return w * 0.5 * (1.0 - std::cos(kPi * t / 10.0));
  if (t < 40.0) return w;
  if (t < 50.0) return w * 0.5 * (1.0 + std::cos(kPi * (t - 40.0) / 10.0));
  return 0.0;
}

struct DriveRun {
  double max_H_error = 0.0, H_scale = 0.0, max_closed_form_error = 0.0, max_bus_angle = 0.0;
  X final{};
};

DriveRun simulate(const SolarArrayDriveParams& p, double t_end, double h, const std::function<double(const X&)>& closed_form,
             const std::function<double(const X&)>& flywheel_law = nullptr) {
  DriveRun r;
  X x{};
  const double H0 = momentum(p, x);
  const double N = p.gear.signed_ratio();
  const double Jm = p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2;
  for (double t = 0.0; t < t_end - 1e-12; t += h) {
    Torques tq;
    tq.motor = 20.0 * Jm * (N * rate_ref(t) - x[5]);  // speed loop, 20 /s bandwidth, held over the step
    if (flywheel_law) tq.flywheel = flywheel_law(x);
    x = rk4(p, x, h, tq);
    r.H_scale = std::max(r.H_scale, std::abs(kJarray * x[3]));
    r.max_H_error = std::max(r.max_H_error, std::abs(momentum(p, x) - H0));
    if (closed_form) r.max_closed_form_error = std::max(r.max_closed_form_error, std::abs(closed_form(x)));
    r.max_bus_angle = std::max(r.max_bus_angle, std::abs(x[0]));
  }
  r.final = x;
  return r;
}

TEST(SolarArrayDrive, ShaftFlywheelCancelsTheArrayMomentumAndLeavesTheBusAtRest) {
  // book [7.4-d..g]: a flywheel on the motor shaft with J_rotor + J_flywheel = J_a / i holds the bus
  // (|I_M| = I_SB / i, digest §5 item 17). Integrating J_tot w + J_a theta_dot + J_m phi_dot = 0 from
  // rest with J_m = J_a/i and N = -i gives J_tot psi = J_a (phi/N - theta) = J_a x windup [derived]:
  // the bus moves only by the gear's elastic windup, not by the array's turn.
  SolarArrayDriveParams p = book_like_drive();
  p.shaft_flywheel_inertia_kgm2 = shaft_flywheel_for_compensation(kJarray, p.gear.ratio, p.rotor_inertia_kgm2);
  EXPECT_NEAR(p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2, kJarray / 14400.0, 1e-18);
  const double Jt = total_inertia(p);
  const DriveRun r = simulate(p, 80.0, 2e-3, [&](const X& x) { return Jt * x[0] - kJarray * gear_windup_rad(p.gear, drive_state(x)); });
  EXPECT_NEAR(r.final[2], deg(0.8) * 40.0, deg(0.05));  // the array turned ~32 deg
  EXPECT_LT(r.max_H_error, 1e-12 * r.H_scale);
  EXPECT_LT(r.max_closed_form_error, 1e-12 * kJarray * r.final[2]);
  // the bus stays within the windup share J_a |w|/J_tot, with |w| <= b/2 + peak gear torque / k
  EXPECT_LT(r.max_bus_angle, kJarray / Jt * (p.gear.backlash_rad / 2.0 + 1e-3));
  EXPECT_LT(r.max_bus_angle, 5e-3 * kJarray / Jt * r.final[2]);  // vs. the uncompensated J_a theta / J_tot
  std::printf("[ measured ] shaft flywheel: |dH|/H_scale %.2e, closed form %.2e, max bus angle %.3e rad (uncompensated %.3e), theta %.4f rad\n",
              r.max_H_error / r.H_scale, r.max_closed_form_error / (kJarray * r.final[2]), r.max_bus_angle, kJarray / Jt * r.final[2],
              r.final[2]);
}

TEST(SolarArrayDrive, WithoutFlywheelTheBusCounterRotatesByMinusJarrayOverJtotal) {
  // book [7.4-a], [7.4-b]: no flywheel, no external torque. From rest, J_tot psi + J_a theta + J_m phi = 0
  // exactly [derived]; with the rotor's share J_m phi left out this is the book's
  // psi = -(J_a/J_tot) theta (J_tot = bus + array + rotor about the axis), off by at most J_m |N| / J_a.
  const SolarArrayDriveParams p = book_like_drive();
  const double Jt = total_inertia(p), Jm = p.rotor_inertia_kgm2;
  const DriveRun r = simulate(p, 80.0, 2e-3, [&](const X& x) { return Jt * x[0] + kJarray * x[2] + Jm * x[4]; });
  EXPECT_LT(r.max_H_error, 1e-12 * r.H_scale);
  EXPECT_LT(r.max_closed_form_error, 1e-12 * kJarray * r.final[2]);
  const double book = -kJarray / Jt * r.final[2];
  const double rotor_share = Jm * p.gear.ratio / kJarray;  // 0.0576 here
  // rotor counted with phi = N theta (the windup w left in the gear adds J_m N w / J_tot, < 2e-4 of it)
  EXPECT_NEAR(r.final[0], book * (1.0 - rotor_share), 2e-4 * std::abs(book));
  EXPECT_GT(std::abs(r.final[0]), 0.9 * std::abs(book));
  std::printf("[ measured ] no flywheel: |dH|/H_scale %.2e, closed form %.2e, psi %.6e rad, book -J_a/J_tot theta %.6e, x(1 - share) %.6e\n",
              r.max_H_error / r.H_scale, r.max_closed_form_error / (kJarray * r.final[2]), r.final[0], book, book * (1.0 - rotor_share));
  // the rate form of [7.4-b] at the end of the slew, with a direct-drive (no rotor) closed form
  EXPECT_NEAR(free_bus_rate(kJbus, kJarray, 1e-3), -kJarray * 1e-3 / (kJbus + kJarray), 1e-18);
}

TEST(SolarArrayDrive, OnePercentMistunedFlywheelLeavesOnePercentOfTheReaction) {
  // §3.2 row 7-7: the flywheel is tuned to 1 % with adjusting rings. With J_m = 1.01 J_a/i, at rest
  // (phi = N theta after the windup settles): J_tot psi = -J_a theta + 1.01 J_a theta = 0.01 J_a theta [derived]
  SolarArrayDriveParams p = book_like_drive();
  p.shaft_flywheel_inertia_kgm2 = 1.01 * kJarray / p.gear.ratio - p.rotor_inertia_kgm2;
  const double Jt = total_inertia(p), Jm = p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2;
  const DriveRun r = simulate(p, 120.0, 2e-3, [&](const X& x) { return Jt * x[0] + kJarray * x[2] + Jm * x[4]; });
  EXPECT_LT(r.max_closed_form_error, 1e-12 * kJarray * r.final[2]);
  const double w_end = gear_windup_rad(p.gear, drive_state(r.final));
  EXPECT_NEAR(r.final[0], (0.01 * kJarray * r.final[2] + kJarray * 1.01 * w_end) / Jt, 1e-12 * kJarray * r.final[2] / Jt);
  EXPECT_NEAR(r.final[0] / (-kJarray / Jt * r.final[2]), -0.01, 0.002);  // 1 % of the uncompensated, opposite sign
  std::printf("[ measured ] 1%% mistuned: psi / uncompensated %.5f\n", r.final[0] / (-kJarray / Jt * r.final[2]));
}

TEST(SolarArrayDrive, SeparateFlywheelUnderSpeedControlConservesMomentumAndHoldsTheBus) {
  // the Meteor compensator (§7.4): a separate flywheel whose speed is regulated so that the array's,
  // rotor's and flywheel's momenta sum to ~0: Omega_cmd = -(J_a theta_dot + J_m phi_dot)/J_f
  SolarArrayDriveParams p = book_like_drive();
  p.flywheel_inertia_kgm2 = 0.05;
  const double Jm = p.rotor_inertia_kgm2, Jf = p.flywheel_inertia_kgm2;
  const DriveRun off = simulate(p, 80.0, 2e-3, nullptr);
  const DriveRun on = simulate(p, 80.0, 2e-3, nullptr, [&](const X& x) {
    return 50.0 * Jf * (-(kJarray * x[3] + Jm * x[5]) / Jf - x[6]);
  });
  EXPECT_LT(on.max_H_error, 1e-12 * on.H_scale);
  EXPECT_LT(off.max_H_error, 1e-12 * off.H_scale);
  EXPECT_LT(on.max_bus_angle, 0.03 * off.max_bus_angle);
  std::printf("[ measured ] separate flywheel: |dH|/H_scale %.2e, max bus angle %.3e vs %.3e rad without\n", on.max_H_error / on.H_scale,
              on.max_bus_angle, off.max_bus_angle);
}

TEST(SolarArrayDrive, ReactionIsMinusTheSumOfTheInternalTorquesAndGyroscopicTermMatchesEuler) {
  // a . (dH_A/dt) = Q_a about the hinge point (the hinge's own acceleration left out, as documented):
  // check the array equation against a central difference of H_A = J_h(theta) w_A, with a turning bus
  SolarArrayDriveParams p = book_like_drive();
  p.array.cm_offset_A = Vec3(0.7, 0.0, 0.2);
  p.array.inertia_cm_A << 300.0, 12.0, -5.0, 12.0, 420.0, 7.0, -5.0, 7.0, 140.0;
  SolarArrayDriveState s{0.4, 0.02, 14400.0 * -0.4 - 50.0, 3.0, 0.0};
  SolarArrayDriveInputs u;
  u.motor_torque_Nm = 0.01;
  u.w_B = Vec3(0.01, -0.02, 0.015);
  u.w_dot_B = Vec3(1e-3, 2e-3, -1.5e-3);
  const SolarArrayDriveDerivative d = solar_array_drive_derivative(p, s, u);
  const Vec3 a = p.array.hinge_axis_B;
  auto H_A = [&](double t) {  // in bus axes, along theta(t), w_B(t) of constant accelerations
    const double th = s.theta_rad + s.theta_dot_rad_s * t + 0.5 * d.d_state.theta_dot_rad_s * t * t;
    const Vec3 w = u.w_B + u.w_dot_B * t;
    return Vec3(array_inertia_about_hinge_B(p.array, th) * (w + (s.theta_dot_rad_s + d.d_state.theta_dot_rad_s * t) * a));
  };
  const double h = 1e-4;
  const Vec3 dH_B = (H_A(h) - H_A(-h)) / (2.0 * h);
  const Vec3 dH_I = dH_B + u.w_B.cross(H_A(0.0));  // transport theorem (the bus frame turns at w_B)
  const double Q_a = d.gear_torque_Nm - p.hinge_viscous_Nms_rad * s.theta_dot_rad_s + d.stop_torque_Nm;
  EXPECT_NEAR(a.dot(dH_I), Q_a, 1e-8 * std::abs(Q_a));
  // the bus reaction along a is -(Q_a + Q_m): massless gear wheels
  const double Q_m = u.motor_torque_Nm - d.gear_torque_Nm / p.gear.signed_ratio();
  EXPECT_NEAR(a.dot(d.reaction_torque_B), -(Q_a + Q_m), 1e-15 * std::abs(Q_a));
  EXPECT_NEAR((d.reaction_torque_B - a.dot(d.reaction_torque_B) * a).norm(), 0.0, 1e-18);
}

TEST(SolarArrayDrive, GearSignBacklashAndStiffness) {
  const SolarArrayDriveParams p = book_like_drive();
  EXPECT_DOUBLE_EQ(p.gear.signed_ratio(), -14400.0);  // §7.4: omega_SB = -omega_dv / i
  GearParams wave = p.gear;
  wave.output_reverses = false;  // a wave gear turns the output with the generator (§7.6)
  EXPECT_DOUBLE_EQ(wave.signed_ratio(), 14400.0);
  const double b = p.gear.backlash_rad, k = p.gear.stiffness_Nm_rad;
  SolarArrayDriveState s;
  s.motor_angle_rad = -14400.0 * 0.4 * b;  // windup 0.4 b: inside the free play
  EXPECT_DOUBLE_EQ(gear_torque_Nm(p.gear, s), 0.0);
  s.motor_angle_rad = -14400.0 * (0.5 * b + 1e-4);  // 1e-4 rad beyond the play
  EXPECT_NEAR(gear_torque_Nm(p.gear, s), k * 1e-4, 1e-9 * k * 1e-4);
  s.motor_angle_rad = 14400.0 * (0.5 * b + 2e-4);
  EXPECT_NEAR(gear_torque_Nm(p.gear, s), -k * 2e-4, 1e-9 * k * 2e-4);
  s.motor_rate_rad_s = -14400.0 * 1e-3;  // windup rate +1e-3 adds c w_dot
  EXPECT_NEAR(gear_torque_Nm(p.gear, s), -k * 2e-4 + p.gear.damping_Nms_rad * 1e-3, 1e-9);
  // lost motion 4.5' (row 7-23) = 1.309e-3 rad
  EXPECT_NEAR(b, 4.5 / 60.0 * kPi / 180.0, 1e-18);
}

TEST(SolarArrayDrive, CableDrumStopsAndItsLimitSwitchReverses) {
  CableDrum d;
  d.enabled = true;
  d.min_angle_rad = deg(-170.0);
  d.max_angle_rad = deg(170.0);
  d.stop_stiffness_Nm_rad = 1e5;
  EXPECT_NEAR(cable_drum_margin_rad(d, deg(160.0)), deg(10.0), 1e-15);
  EXPECT_NEAR(cable_drum_margin_rad(d, deg(-165.0)), deg(5.0), 1e-15);
  EXPECT_EQ(cable_drum_limit_switch(d, deg(160.0), +1), +1);
  EXPECT_EQ(cable_drum_limit_switch(d, deg(170.0), +1), -1);  // §7.6: reversed at the limit
  EXPECT_EQ(cable_drum_limit_switch(d, deg(170.0), -1), -1);  // moving away: kept
  EXPECT_EQ(cable_drum_limit_switch(d, deg(-171.0), -1), +1);
  EXPECT_DOUBLE_EQ(cable_drum_stop_torque_Nm(d, deg(100.0), 0.0), 0.0);
  EXPECT_NEAR(cable_drum_stop_torque_Nm(d, deg(170.0) + 1e-3, 0.0), -100.0, 1e-9);
  EXPECT_NEAR(cable_drum_stop_torque_Nm(d, deg(-170.0) - 1e-3, 0.0), 100.0, 1e-9);
  CableDrum rings;  // slip rings: no limit
  EXPECT_EQ(cable_drum_limit_switch(rings, 100.0, +1), +1);
  EXPECT_TRUE(std::isinf(cable_drum_margin_rad(rings, 100.0)));
  // the stop in the right-hand side acts on the array
  SolarArrayDriveParams p = book_like_drive();
  p.drum = d;
  SolarArrayDriveState s;
  s.theta_rad = deg(170.0) + 1e-3;
  s.motor_angle_rad = -14400.0 * s.theta_rad;  // no windup beyond the play... windup 0
  const SolarArrayDriveDerivative dd = solar_array_drive_derivative(p, s, {});
  EXPECT_NEAR(dd.stop_torque_Nm, -100.0, 1e-9);
  EXPECT_NEAR(dd.d_state.theta_dot_rad_s, -100.0 / kJarray, 1e-12);
}

TEST(SolarArrayDrive, CompositeInertiaMovesWithTheArrayAngleAsPointMassesSay) {
  // independent check: the array as 4 point masses (their own inertia about their centre is the
  // inertia_cm_A we feed), the bus as 6 point masses; sum m (|r|^2 1 - r r^T) about the system centre
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::array<Vec3, 4> ra;
  for (auto& r : ra) r = Vec3(2.0 * U(g), 0.3 * U(g), 0.5 * U(g));
  const double mq = 20.0;
  Vec3 ca = Vec3::Zero();
  for (const auto& r : ra) ca += r / 4.0;
  Mat3 Jc = Mat3::Zero();
  for (const auto& r : ra) Jc += mq * ((r - ca).squaredNorm() * Mat3::Identity() - (r - ca) * (r - ca).transpose());
  std::array<Vec3, 6> rb;
  for (auto& r : rb) r = Vec3(U(g), U(g), U(g));
  const double mb = 100.0;
  Vec3 cb = Vec3::Zero();
  for (const auto& r : rb) cb += r / 6.0;
  Mat3 Ib = Mat3::Zero();
  for (const auto& r : rb) Ib += mb * ((r - cb).squaredNorm() * Mat3::Identity() - (r - cb) * (r - cb).transpose());
  ArrayBody a;
  a.hinge_axis_B = Vec3(0.2, 1.0, -0.1).normalized();
  a.hinge_point_B = Vec3(0.5, 1.5, 0.1);  // relative to the bus centre of mass
  a.mass_kg = 4.0 * mq;
  a.cm_offset_A = ca;  // point masses given relative to the hinge point in array axes
  a.inertia_cm_A = Jc;
  for (double th : {0.0, 0.5, 2.0, -1.3}) {
    const Mat3 C = array_rotation_BA(a, th);
    Vec3 csys = Vec3::Zero();
    std::vector<std::pair<double, Vec3>> pts;
    for (const auto& r : rb) pts.push_back({mb, r - cb});
    for (const auto& r : ra) pts.push_back({mq, Vec3(a.hinge_point_B + C * r)});
    double M = 0.0;
    for (const auto& [m, r] : pts) csys += m * r, M += m;
    csys /= M;
    Mat3 I = Mat3::Zero();
    for (const auto& [m, r] : pts) I += m * ((r - csys).squaredNorm() * Mat3::Identity() - (r - csys) * (r - csys).transpose());
    EXPECT_LT((composite_inertia_B(Ib, 6.0 * mb, a, th) - I).norm(), 1e-12 * I.norm()) << th;
  }
  // the inertia about the hinge line does not change with the angle; the composite one does
  EXPECT_GT((composite_inertia_B(Ib, 6.0 * mb, a, 0.0) - composite_inertia_B(Ib, 6.0 * mb, a, 1.0)).norm(), 1.0);
  const Vec3 ax = a.hinge_axis_B;
  EXPECT_NEAR(ax.dot(array_inertia_about_hinge_B(a, 1.0) * ax), array_inertia_about_hinge_axis(a), 1e-12 * array_inertia_about_hinge_axis(a));
}

// ---- gear kinematics and the §3.2 hardware numbers -------------------------------------------------

TEST(SolarArrayGear, WaveGearRatioFromTheDiameters) {
  // (7.4), [7.6-a..c] with the corrected phi2 (digest §5 item 18): h* = (d1 - d2)/2,
  // phi2 = 2 pi (d1 - d2)/d1 per generator turn, i = 2 pi / phi2 = d1/(2h*) = d1/(d1 - d2)
  const WaveGear w = wave_gear(0.104, 0.103);
  EXPECT_NEAR(w.max_radial_displacement_m, 0.0005, 1e-16);
  EXPECT_NEAR(w.arc_difference_m, 2.0 * kPi * w.max_radial_displacement_m, 1e-16);
  EXPECT_NEAR(w.output_angle_per_turn_rad, 2.0 * kPi * 0.001 / 0.104, 1e-15);
  EXPECT_NEAR(w.ratio, 104.0, 1e-10);  // the wave stage of [4], row 7-23
  EXPECT_NEAR(2.0 * kPi / w.output_angle_per_turn_rad, w.ratio, 1e-10);
  // the digest's point: the printed phi2 = 2 pi h*/d1 would give twice the ratio
  EXPECT_NEAR(2.0 * kPi / (2.0 * kPi * w.max_radial_displacement_m / 0.104), 2.0 * w.ratio, 1e-9);
  // row 7-22: "up to 300", e.g. d1 = 150 mm, d2 = 149.5 mm
  EXPECT_NEAR(wave_gear(0.150, 0.1495).ratio, 300.0, 1e-9);
  // toothed version: tooth numbers replace diameters; a rigid wheel of 202 teeth, flexible of 200: 101
  EXPECT_DOUBLE_EQ(wave_gear_ratio_teeth(202, 200), 101.0);
  EXPECT_DOUBLE_EQ(wave_gear_ratio_teeth(104, 103), 104.0);
}

TEST(SolarArrayGear, BookDriveNumbers) {
  // row 7-19, 7-21: 1200-2400 rpm through i = 14400 gives 0.5-1.0 deg/s; the Mir 0.8 deg/s (row 7-18)
  // is 1920 rpm (digest §3.2)
  EXPECT_NEAR(gear_output_rate_rad_s(1200.0, 14400.0), deg(0.5), 1e-15);
  EXPECT_NEAR(gear_output_rate_rad_s(2400.0, 14400.0), deg(1.0), 1e-15);
  EXPECT_NEAR(gear_output_rate_rad_s(1920.0, 14400.0), deg(0.8), 1e-15);
  // row 7-23: total 61409 with a wave stage of 104 (digest: the cylindrical part 590.47 is not an
  // integer): a motor at 1920 rpm through 61409 turns the output 0.8 x 14400/61409 = 0.1876 deg/s
  EXPECT_NEAR(gear_output_rate_rad_s(1920.0, 61409.0), deg(0.8 * 14400.0 / 61409.0), 1e-15);
  // [7.4-g]: the minimum flywheel J_a / i
  EXPECT_NEAR(compensating_flywheel_inertia(kJarray, 14400.0), kJarray / 14400.0, 1e-18);
  // row 7-6 from the drive side: 0.06 deg/s at the output is 144 rpm at the motor through 14400
  EXPECT_NEAR(gear_output_rate_rad_s(144.0, 14400.0), deg(0.06), 1e-15);
}

TEST(SolarArrayDrive, BadInputsAreRefused) {
  SolarArrayDriveParams p = book_like_drive();
  EXPECT_NO_THROW(validate(p));
  auto bad = [&](auto mutate) {
    SolarArrayDriveParams q = book_like_drive();
    mutate(q);
    EXPECT_THROW(validate(q), std::invalid_argument);
    EXPECT_THROW(solar_array_drive_derivative(q, {}, {}), std::invalid_argument);
  };
  bad([](SolarArrayDriveParams& q) { q.gear.ratio = 0.5; });
  bad([](SolarArrayDriveParams& q) { q.gear.stiffness_Nm_rad = 0.0; });
  bad([](SolarArrayDriveParams& q) { q.gear.backlash_rad = -1e-3; });
  bad([](SolarArrayDriveParams& q) { q.rotor_inertia_kgm2 = 0.0; });
  bad([](SolarArrayDriveParams& q) { q.array.mass_kg = -1.0; });
  bad([](SolarArrayDriveParams& q) { q.array.hinge_axis_B = Vec3(0.0, 2.0, 0.0); });
  bad([](SolarArrayDriveParams& q) { q.array.inertia_cm_A(0, 1) = 5.0; });  // not symmetric
  bad([](SolarArrayDriveParams& q) { q.array.inertia_cm_A(2, 2) = -1.0; });
  bad([](SolarArrayDriveParams& q) { q.shaft_flywheel_inertia_kgm2 = std::nan(""); });
  bad([](SolarArrayDriveParams& q) {
    q.drum.enabled = true;
    q.drum.min_angle_rad = 1.0;
    q.drum.max_angle_rad = 0.5;
  });
  SolarArrayDriveState s;
  s.theta_rad = std::nan("");
  EXPECT_THROW(solar_array_drive_derivative(p, s, {}), std::invalid_argument);
  SolarArrayDriveInputs u;
  u.flywheel_torque_Nm = 1.0;  // no separate flywheel
  EXPECT_THROW(solar_array_drive_derivative(p, {}, u), std::invalid_argument);
  u = {};
  u.w_B = Vec3(0.0, std::nan(""), 0.0);
  EXPECT_THROW(solar_array_drive_derivative(p, {}, u), std::invalid_argument);
  EXPECT_THROW(wave_gear(0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(wave_gear(-0.1, 0.05), std::invalid_argument);
  EXPECT_THROW(wave_gear_ratio_teeth(100, 100), std::invalid_argument);
  EXPECT_THROW(shaft_flywheel_for_compensation(kJarray, 14400.0, 1.0), std::invalid_argument);  // rotor too big
  EXPECT_THROW(compensating_flywheel_inertia(kJarray, 0.0), std::invalid_argument);
  EXPECT_THROW(free_bus_rate(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(cable_drum_limit_switch(CableDrum{}, 0.0, 2), std::invalid_argument);
  try {
    wave_gear(0.1, 0.2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d2_m"), std::string::npos) << e.what();
  }
}

}  // namespace
