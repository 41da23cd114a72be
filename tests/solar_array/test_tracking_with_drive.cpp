// The commanded start-stop logic (control/) driving the array drive model (models/) on a free bus:
// the two pieces put together the way an assembly would (the logic sampled at 10 Hz with a
// zero-order hold, the motor in a speed loop, the bus and the drive integrated together by a
// fixed-step RK4 written here). The bus turns about the hinge axis only, the array's centre of
// mass is on the hinge line (planar, as in test_array_drive.cpp).
//
// What is checked: momentum conservation (1e-12 relative), the switching of the logic at +-alpha_max
// measured from the ARRAY's real angle, the efficiency against sin a / a, and the book's remark
// (§7.5) that the stationary intervals carry no array disturbance: with no external torque the bus
// rate is -(J_a theta_dot + J_m phi_dot)/J_tot, so it dies with the drive's motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "kosmodyn/control/solar_array_pointing.hpp"
#include "kosmodyn/models/actuators/solar_array_drive.hpp"

namespace {

namespace act = kosmodyn::models::actuators;
namespace ctl = kosmodyn::control;
using kosmodyn::math::Vec3;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }
constexpr double kJbus = 3000.0;

using X = std::array<double, 6>;  // psi, w, theta, theta_dot, phi, phi_dot

X rhs(const act::SolarArrayDriveParams& p, const X& x, double motor_torque) {
  const Vec3 a = p.array.hinge_axis_B;
  act::SolarArrayDriveInputs u;
  u.motor_torque_Nm = motor_torque;
  u.w_B = x[1] * a;
  const act::SolarArrayDriveState s{x[2], x[3], x[4], x[5], 0.0};
  const double w_dot = a.dot(act::solar_array_drive_derivative(p, s, u).reaction_torque_B) / kJbus;
  u.w_dot_B = w_dot * a;
  const auto d = act::solar_array_drive_derivative(p, s, u);
  return {x[1], w_dot, d.d_state.theta_rad, d.d_state.theta_dot_rad_s, d.d_state.motor_angle_rad, d.d_state.motor_rate_rad_s};
}

struct TrackingRun {
  std::vector<double> start_alpha, stop_alpha;
  double max_dH = 0.0, H_scale = 0.0, peak_w_moving = 0.0, peak_w_quiet = 0.0, E_first_cycle = 0.0;
  bool any_back = false;
};

TrackingRun track(double backlash_rad, const ctl::CommandedStartStop& logic, double ws, double slew, double T_ctl) {
  act::SolarArrayDriveParams p;
  p.array.hinge_axis_B = Vec3::UnitY();
  p.array.mass_kg = 80.0;
  p.array.inertia_cm_A = Eigen::Vector3d(520.0, 500.0, 30.0).asDiagonal();
  p.gear.ratio = 14400.0;             // row 7-21
  p.gear.stiffness_Nm_rad = 3400.0;   // row 7-23
  p.gear.damping_Nms_rad = 780.0;     // ~30 % of critical on the array side (our choice)
  p.gear.backlash_rad = backlash_rad;
  p.rotor_inertia_kgm2 = 2e-3;
  const double Ja = 500.0, Jm = p.rotor_inertia_kgm2, N = p.gear.signed_ratio();
  const double h = 2e-3, t_end = 300.0;
  const int per_ctl = static_cast<int>(std::lround(T_ctl / h));

  TrackingRun r;
  X x{};
  ctl::StartStopState st;
  std::vector<double> start_t, stop_t;
  double sum_cos = 0.0, sum_t = 0.0;
  const auto H = [&](const X& y) { return kJbus * y[1] + Ja * (y[1] + y[3]) + Jm * (y[1] + y[5]); };
  const double H0 = H(x);
  for (long k = 0; k * h < t_end; ++k) {
    const double t = k * h;
    const double alpha = ws * t - x[2];  // from the array's real angle
    if (k % per_ctl == 0) {
      const ctl::StartStopState next = ctl::step_commanded_start_stop(logic, st, alpha);
      if (st.command == ctl::DriveCommand::Stop && next.command == ctl::DriveCommand::Forward) {
        r.start_alpha.push_back(alpha), start_t.push_back(t);
        if (start_t.size() == 2) r.E_first_cycle = sum_cos / sum_t;  // (7.2) over the first whole cycle
      }
      if (st.command == ctl::DriveCommand::Forward && next.command == ctl::DriveCommand::Stop)
        r.stop_alpha.push_back(alpha), stop_t.push_back(t);
      r.any_back = r.any_back || next.command == ctl::DriveCommand::Back;
      st = next;
    }
    if (start_t.size() == 1) sum_cos += std::cos(alpha) * h, sum_t += h;
    const double rate_cmd = st.command == ctl::DriveCommand::Forward ? slew : 0.0;
    const double Tm = 20.0 * Jm * (N * rate_cmd - x[5]);  // motor speed loop, held over the step
    const X k1 = rhs(p, x, Tm);
    X y;
    for (int j = 0; j < 6; ++j) y[j] = x[j] + 0.5 * h * k1[j];
    const X k2 = rhs(p, y, Tm);
    for (int j = 0; j < 6; ++j) y[j] = x[j] + 0.5 * h * k2[j];
    const X k3 = rhs(p, y, Tm);
    for (int j = 0; j < 6; ++j) y[j] = x[j] + h * k3[j];
    const X k4 = rhs(p, y, Tm);
    for (int j = 0; j < 6; ++j) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    r.H_scale = std::max(r.H_scale, std::abs(Ja * x[3]));
    r.max_dH = std::max(r.max_dH, std::abs(H(x) - H0));
    const bool quiet = st.command == ctl::DriveCommand::Stop && !stop_t.empty() && t > stop_t.back() + 15.0;
    double& peak = quiet ? r.peak_w_quiet : r.peak_w_moving;
    peak = std::max(peak, std::abs(x[1]));
  }
  return r;
}

TEST(SolarArrayTrackingWithDrive, CommandedStartStopOnTheDriveModelSwitchesAtTheThresholdsAndQuietsTheBusWhenStopped) {
  const double ws = deg(0.06), slew = deg(0.8), T_ctl = 0.1;  // LEO Sun rate (row 7-6), Mir slew (row 7-18)
  const ctl::CommandedStartStop logic{deg(2.0), deg(4.0)};
  const double Jt = kJbus + 500.0 + 2e-3;
  for (double b : {0.0, deg(4.5 / 60.0)}) {  // no backlash; the lost motion 4.5' of row 7-23
    const TrackingRun r = track(b, logic, ws, slew, T_ctl);
    ASSERT_GE(r.start_alpha.size(), 3u);
    EXPECT_FALSE(r.any_back);
    EXPECT_LT(r.max_dH, 1e-12 * r.H_scale);
    for (double a : r.start_alpha) EXPECT_NEAR(a, logic.alpha_max_rad, ws * T_ctl + 1e-12);
    for (double a : r.stop_alpha) EXPECT_NEAR(a, -logic.alpha_max_rad, (slew - ws) * T_ctl + 1e-12);
    // (7.2) over a whole cycle: sin a / a for the linear sweeps; the drive's lag and coast add an
    // overshoot of about slew x (control period + the drive's settling) ~ 0.1 deg, which moves E by
    // less than a x 0.1 deg ~ 6e-5
    EXPECT_NEAR(r.E_first_cycle, ctl::start_stop_efficiency(logic.alpha_max_rad), 1e-4);
    // the bus turns during the slews (book [7.4-b]: about J_a theta_dot / J_tot) ...
    EXPECT_GT(r.peak_w_moving, 0.5 * 500.0 / Jt * slew);
    // ... and is quiet while the arrays stand (§7.5), 15 s after the stop. With backlash the array keeps
    // rattling inside the play (nothing damps it there), which leaves a small residual: the book's
    // "no disturbance" holds for a drive without lost motion, to within 1 % with it.
    EXPECT_LT(r.peak_w_quiet, (b == 0.0 ? 1e-4 : 1e-2) * r.peak_w_moving);
    std::printf("[ measured ] backlash %.1f': %zu starts, |dH|/H %.2e, E %.6f (sin a/a %.6f), bus peak moving %.3e, quiet %.3e rad/s\n",
                b * 180.0 / kPi * 60.0, r.start_alpha.size(), r.max_dH / r.H_scale, r.E_first_cycle,
                ctl::start_stop_efficiency(logic.alpha_max_rad), r.peak_w_moving, r.peak_w_quiet);
  }
}

}  // namespace
