#pragma once
// Slews by reaction jets about one axis, and the whole jet-loop prediction `kosmodyn phase-plane`
// prints (book §3.5; digest reference/book_ch3_4.md §1.6, A6, V2, V3, features F7, F8).
//
// Rest-to-rest (book §3.5, Figs. 3.15, 3.16): spin-up for t1 at the full jet torque M = P L to the
// coast rate omega_n, coast, brake for t1; t1 = J omega_n / M. Fuel: both thrusting segments burn
// m_c t1 each, m = 2 U_m omega_n (book §3.5), and with phi_n = omega_n (t_n - t1)
//   m = 2 U_m phi_n / (t_n (1 - t1/t_n)).
// Minimum fuel for a duration (t1 -> 0, M -> inf): m_min = 2 U_m phi_n / t_n. Minimum time (bang-bang,
// t1 = t_n/2): t_min = 2 sqrt(J phi_n / M) (the book prints I for J, digest §7 item 7), and then
// m = 4 U_m phi_n / t_n = 2 m_min.
//
// Non-rest starts (F8; the book gives no formula, digest §1.6 derives the standard one): the
// time-optimal switching curve of J phi'' = +-M is (phi - phi_n) = -phi'|phi'|/(2 eps), eps = M/J.
//
// SI units; signed angles (the first torque has the sign of the slew); std::invalid_argument for
// bad arguments (argument_checks.hpp).
#include <array>
#include <optional>
#include <string>

#include "kosmodyn/control/phase_plane.hpp"

namespace kosmodyn::control {

/// One axis of jets: inertia J, torque M = P L of the firing pair, fuel coefficient U_m = J/(w L).
struct JetAxis {
  double inertia_kgm2 = 0.0;
  double torque_Nm = 0.0;
  double fuel_coefficient_kgs = 0.0;
};

// ---- rest-to-rest slews (book §3.5, A6) ---------------------------------------------------------

/// t_min = 2 sqrt(J |phi_n| / M) (book §3.5, with J for the book's I).
double jet_slew_min_time_s(double inertia_kgm2, double torque_Nm, double angle_rad);
/// m = 2 U_m omega_n (book §3.5): spin-up and braking each cost U_m omega_n.
double jet_slew_fuel_kg(double fuel_coefficient_kgs, double coast_rate_rad_s);
/// m = 2 U_m phi_n / (t_n (1 - t1/t_n)) (book §3.5), 0 < t1 <= t_n/2.
double jet_slew_fuel_for_duration_kg(double fuel_coefficient_kgs, double angle_rad, double duration_s, double accel_time_s);
/// m_min = 2 U_m phi_n / t_n: the limit t1 -> 0 (infinite torque).
double jet_slew_min_fuel_kg(double fuel_coefficient_kgs, double angle_rad, double duration_s);

struct JetSlewPlan {
  double angle_rad = 0.0;          ///< phi_n, signed
  int torque_sign = 0;             ///< sign of the spin-up torque (= sign phi_n)
  double accel_rad_s2 = 0.0;       ///< eps = M/J
  double accel_time_s = 0.0;       ///< t1 = J omega_n / M (= braking time)
  double coast_time_s = 0.0;       ///< t_n - 2 t1
  double duration_s = 0.0;         ///< t_n
  double coast_rate_rad_s = 0.0;   ///< omega_n (magnitude): the peak rate
  bool time_optimal = false;       ///< t1 = t_n/2 (no coast)
  /// The jets' switching times from the start: spin-up on at 0, off at t1, brake on at t_n - t1,
  /// off at t_n (the two middle ones coincide for the time-optimal slew).
  std::array<double, 4> switch_times_s{};
  double fuel_kg = 0.0;            ///< 2 U_m omega_n
  double min_fuel_kg = 0.0;        ///< 2 U_m phi_n / t_n for the same t_n (t1 -> 0)
  double min_time_s = 0.0;         ///< t_min for the same angle and torque
};
/// The slew by angle_rad at the coast rate omega_n; needs omega_n <= sqrt(M |phi_n| / J) (at the
/// bound: the time-optimal slew).
JetSlewPlan jet_slew_for_coast_rate(const JetAxis& axis, double angle_rad, double coast_rate_rad_s);
/// The slew by angle_rad in duration_s >= t_min: omega_n is the smaller root of
/// (J/M) omega^2 - t_n omega + phi_n = 0 (phi_n = omega_n (t_n - t1), t1 = J omega_n/M).
JetSlewPlan jet_slew_for_duration(const JetAxis& axis, double angle_rad, double duration_s);
/// The bang-bang slew: t_n = t_min, t1 = t_n/2.
JetSlewPlan jet_slew_time_optimal(const JetAxis& axis, double angle_rad);

struct JetSlewSample {
  double angle_rad = 0.0;  ///< phi(t) from 0
  double rate_rad_s = 0.0;
  int torque_sign = 0;     ///< -1, 0, +1
};
/// The planned motion at time t (t <= 0: rest at 0; t >= t_n: rest at phi_n).
JetSlewSample jet_slew_sample(const JetSlewPlan& plan, double t_s);

// ---- F8: the time-optimal switching-curve law for starts not at rest ------------------------------

struct SwitchingCurveLaw {
  double accel_rad_s2 = 0.0;          ///< eps = M/J (> 0)
  double target_rad = 0.0;            ///< phi_n
  double angle_deadband_rad = 0.0;    ///< |phi - phi_n| within this ...
  double rate_deadband_rad_s = 0.0;   ///< ... and |phi'| within this: no torque (>= 0 each)
};
/// s = (phi - phi_n) + phi'|phi'|/(2 eps): zero on the switching curve, > 0 beyond it (brake with -M).
double switching_curve_value(const SwitchingCurveLaw& law, double phi_rad, double rate_rad_s);
/// The torque sign of the time-optimal law: 0 inside the dead band; -sign(s) off the curve; on it
/// (s = 0), -sign(phi'): braking along the curve into the target.
int switching_curve_torque_sign(const SwitchingCurveLaw& law, double phi_rad, double rate_rad_s);
/// The time to reach (phi_n, 0) under the law without dead band, from (phi, phi'): with x = phi - phi_n,
/// s > 0: T = (phi' + 2 sqrt(eps x + phi'^2/2))/eps; s < 0: T = (-phi' + 2 sqrt(-eps x + phi'^2/2))/eps;
/// s = 0: |phi'|/eps.
double switching_curve_time_to_target_s(const SwitchingCurveLaw& law, double phi_rad, double rate_rad_s);
/// The time of the one switching (the curve is met) from (phi, phi'); 0 when already on the curve.
double switching_curve_switch_time_s(const SwitchingCurveLaw& law, double phi_rad, double rate_rad_s);

// ---- the jet loop prediction (what `kosmodyn phase-plane` prints) ---------------------------------

/// The inputs `kosmodyn phase-plane` takes from options (or, later, from a scenario's relay and
/// thrusters). The impulsive cycles use phi0 = sigma2/k1 (the switch-on angle, where the pulses fire).
struct JetLoopRequest {
  double inertia_kgm2 = 0.0;
  double thrust_N = 0.0;             ///< P of one thruster (a pure-couple pair: each)
  double arm_m = 0.0;                ///< L: M = P L (for a pair, the distance between its thrusters)
  double exhaust_velocity_m_s = 0.0; ///< w = g q
  double gravity_m_s2 = kStandardGravity_m_s2;  ///< g of the Isp in seconds (for the report only)
  double min_on_s = 0.0;             ///< Delta t, the minimum command length
  RelayGains gains;
  double delay_s = 0.0;              ///< h0: command on -> torque (and off -> no torque unless closing_delay_s)
  std::optional<double> closing_delay_s;  ///< h1: command off -> no torque
  std::optional<double> cycle_rate_rad_s;       ///< |phi'_1| of a non-symmetric two-sided cycle
  std::optional<double> disturbance_torque_Nm;  ///< M_B (signed)
  std::optional<double> one_sided_rate_A_rad_s; ///< phi'_A (default Delta phi'/2)
  std::optional<double> slew_angle_rad;
  std::optional<double> slew_time_s;            ///< at most one of slew_time_s, slew_coast_rate_rad_s
  std::optional<double> slew_coast_rate_rad_s;
};
struct JetLoopPrediction {
  JetLoopRequest request;
  double torque_Nm = 0.0, accel_rad_s2 = 0.0;           ///< M = P L, eps = M/J
  double isp_s = 0.0;                                   ///< w/g
  double mass_flow_kg_s = 0.0, fuel_coefficient_kgs = 0.0;  ///< m_c, U_m
  double pulse_torque_time_s = 0.0;                     ///< p = Delta t + h1 - h0
  double rate_step_rad_s = 0.0;                         ///< Delta phi' = M p / J
  double fuel_per_pulse_kg = 0.0, impulse_bit_Ns = 0.0, angular_impulse_bit_Nms = 0.0;
  double tau_s = 0.0, phi_on_rad = 0.0, phi_off_rad = 0.0;  ///< tau, phi2, phi1
  double sliding_rate_rad_s = 0.0;                      ///< eps tau: sliding below this |phi'|
  SwitchingLines lines;
  TwoSidedCycle two_sided;                              ///< impulsive, symmetric
  FinitePulseCycle two_sided_finite;                    ///< finite pulse, symmetric
  std::optional<TwoSidedCycle> two_sided_given;         ///< impulsive at cycle_rate_rad_s
  std::optional<FinitePulseCycle> two_sided_finite_given;
  double onset_torque_Nm = 0.0;
  std::optional<OneSidedCycle> one_sided;               ///< with a disturbance (impulsive, book §3.4)
  std::optional<FinitePulseOneSidedCycle> one_sided_finite;  ///< with a disturbance, finite pulse
  std::optional<JetSlewPlan> slew_time_optimal;         ///< with a slew angle
  std::optional<JetSlewPlan> slew_requested;            ///< with a slew time or coast rate
};
JetLoopPrediction predict_jet_loop(const JetLoopRequest& request);
/// A text report with units (the CLI's output).
std::string jet_loop_report(const JetLoopPrediction& p);

}  // namespace kosmodyn::control
