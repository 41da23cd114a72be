#pragma once
// Rest-to-rest wheel slews about one axis (book §4.7, §4.8.1; digest reference/book_ch3_4.md
// §2.10, §2.11, A6, V8): the three profiles the book compares and what each asks of the wheel.
//
// All three are the trapezoidal rate profile of Fig. 4.28 (spin-up in t1 at constant
// acceleration eps to the coast rate omega_n, coast, braking in t1), planned from the slew angle
// phi_n and the slew time t_n; they differ only in t1:
//   trapezoid            t1 given, 0 < t1 <= t_n/2;
//   bang_bang            t1 = t_n/2: the time-optimal slew for a given torque (book §3.5, §4.7);
//   minimum_peak_power   t1 = t_n/3: N ~ 1/((t_n - t1)^2 t1) is least there (book §4.7).
// The profile itself is control::SlewProfile / slew_sample (attitude_laws.hpp), which the
// spacecraft's attitude_pd module tracks; this file plans it and gives the closed forms.
//
// Model (book §4.7): I omega' = M, M = -dH/dt, H = I_M Omega, omega(0) = Omega(0) = 0, so that
// I omega = -I_M Omega (4.11), with omega and Omega absolute rates. I is the body without the
// rotor's spin inertia (in kosmodyn's assembly, whose J counts each rotor as locked to the body,
// I = J_aa - I_M for a wheel on axis a; Omega absolute = Omega relative + omega).
//
// The book's figures (4.12), all magnitudes:
//   M   = I eps = I omega_n / t1                        peak torque on the body   [N m]
//   H   = I omega_n                                     peak wheel momentum      [N m s]
//   T_m = 1/2 I_M Omega_m^2 = 1/2 I^2 omega_n^2 / I_M    the book's "energy": the wheel's kinetic
//                                                       energy at the coast rate  [J]
//   N   = M Omega_m = I^2 omega_n^2 / (I_M t1)          the book's peak power: the peak of
//                                                       dT_m/dt, at the end of spin-up [W]
// and, exact for the same model, what the motor delivers (it works on the speed relative to the
// body, Omega - omega, so it also pays the body's kinetic energy T = 1/2 I omega_n^2):
//   W   = T + T_m = T_m (1 + I_M/I)                     motor work over the spin-up   [J]
//   P   = N (1 + I_M/I)                                 the motor's peak mechanical power [W]
// The book's energy ratio n = (T + T_m)/T = 1 + I/I_M and efficiency eta = 1/n (§4.7).
// Braking returns the same mechanical work to the motor; whether the bus gets it back depends on
// regeneration (book §4.7, end), which these figures leave out as the book does.
//
// SI units; every function checks its arguments and throws std::invalid_argument naming the
// argument and the expected range.
#include <optional>
#include <string>
#include <string_view>

#include "kosmodyn/control/attitude_laws.hpp"

namespace kosmodyn::control {

enum class SlewKind { Trapezoid, BangBang, MinimumPeakPower };

/// "trapezoid", "bang_bang", "minimum_peak_power" (the scenario and CLI spelling).
const char* slew_kind_name(SlewKind kind);
/// The inverse of slew_kind_name; nullopt for an unknown name.
std::optional<SlewKind> slew_kind_from_name(std::string_view name);

/// The spin-up time of a profile: t_n/2 (bang-bang), t_n/3 (minimum peak power, book §4.7), or
/// the given one (trapezoid: 0 < t1 <= t_n/2).
double slew_accel_time_s(SlewKind kind, double duration_s, double trapezoid_accel_time_s = 0.0);

/// A rest-to-rest slew by angle_rad (signed) in duration_s with spin-up time accel_time_s (digest
/// A6 step 1): omega_n = |phi_n|/(t_n - t1) (the trapezoid's area, book §4.7), eps = omega_n/t1.
struct SlewPlan {
  SlewKind kind = SlewKind::Trapezoid;
  double angle_rad = 0.0;          ///< phi_n, signed
  double duration_s = 0.0;         ///< t_n
  double accel_time_s = 0.0;       ///< t1
  double coast_rate_rad_s = 0.0;   ///< omega_n (magnitude)
  double accel_rad_s2 = 0.0;       ///< eps (magnitude)
  /// The profile for slew_sample and the attitude_pd module.
  SlewProfile profile() const { return {angle_rad, coast_rate_rad_s, accel_rad_s2}; }
};
/// angle != 0 and finite, duration > 0; accel_time used only for the trapezoid.
SlewPlan plan_slew(SlewKind kind, double angle_rad, double duration_s, double trapezoid_accel_time_s = 0.0);

/// What the slew asks of the wheel, by the closed forms above.
struct SlewWheelEnergy {
  double wheel_speed_rad_s = 0.0;   ///< Omega_m = I omega_n / I_M (absolute)
  double wheel_energy_J = 0.0;      ///< T_m (book)
  double peak_power_W = 0.0;        ///< N (book)
  double spin_up_work_J = 0.0;      ///< W = T + T_m (motor, exact)
  double peak_motor_power_W = 0.0;  ///< P = N (1 + I_M/I) (motor, exact)
  double energy_ratio = 0.0;        ///< n = 1 + I/I_M
  double efficiency = 0.0;          ///< eta = 1/n
};
struct SlewLoads {
  double peak_torque_Nm = 0.0;      ///< M = I eps
  double peak_momentum_Nms = 0.0;   ///< H = I omega_n
  double body_energy_J = 0.0;       ///< T = 1/2 I omega_n^2
  std::optional<SlewWheelEnergy> wheel;  ///< when the wheel's inertia is known
};
/// I > 0; I_M > 0 when given.
SlewLoads slew_loads(const SlewPlan& plan, double inertia_kgm2, std::optional<double> wheel_inertia_kgm2 = std::nullopt);

/// The book's coefficients (V8) for t1 = x t_n, 0 <= x <= 1/2:
///   M = c_M I phi_n/t_n^2,  c_M = 1/(x (1 - x));     H = c_H I phi_n/t_n,  c_H = 1/(1 - x);
///   T_m = c_T I^2 phi_n^2/(I_M t_n^2), c_T = 1/(2 (1 - x)^2);
///   N = c_N I^2 phi_n^2/(I_M t_n^3), c_N = 1/(x (1 - x)^2).
/// x = 1/2: 4, 2, 2, 8; x = 1/3: 4.5, 1.5, 9/8, 6.75; x = 0 (the minimum-energy limit):
/// +inf, 1, 1/2, +inf.
struct SlewCoefficients {
  double torque = 0.0, momentum = 0.0, energy = 0.0, power = 0.0;
};
SlewCoefficients slew_coefficients(double accel_fraction);

/// Minimum slew time for a given torque (bang-bang, book §3.5 and §4.7, with I for the book's
/// misprinted specific impulse, digest §7 item 7): t_min = 2 sqrt(I |phi_n| / M).
double minimum_slew_time_s(double inertia_kgm2, double angle_rad, double torque_Nm);
/// Minimum slew time with both a torque and a momentum limit (book §4.8.1: omega_n = H/I,
/// eps = M/I): the trapezoid at the limits, or the triangle when the rate limit is not reached.
double minimum_slew_time_s(double inertia_kgm2, double angle_rad, double torque_Nm, double momentum_Nms);

/// The slew at time tau since its start: the profile's angle, rate and acceleration, the torque
/// on the body M = I eps(t) and the wheel's absolute momentum H = -I omega (4.11). Signed.
struct SlewState {
  double angle_rad = 0.0, rate_rad_s = 0.0, accel_rad_s2 = 0.0;
  double torque_Nm = 0.0;
  double wheel_momentum_Nms = 0.0;
};
SlewState slew_state(const SlewPlan& plan, double inertia_kgm2, double tau_s);
/// dT_m/dt = Omega (-M) = I^2 eps omega / I_M: the rate of the wheel's kinetic energy, whose peak
/// is the book's N (> 0 spinning up, < 0 braking).
double slew_wheel_power_W(const SlewState& s, double inertia_kgm2, double wheel_inertia_kgm2);

}  // namespace kosmodyn::control
