#pragma once
// Reaction-jet relay control on the phase plane, analytically (book ch. 3, §3.1-§3.4; digest
// reference/book_ch3_4.md §1.2-§1.5, A1, V1, V3, features F2, F5, F6; book ch. 1 §1.10, digest
// reference/book_ch1.md §2.6 [E10.1]-[E10.3], T6). The oracle the tests, the docs and
// `kosmodyn phase-plane` use for what a relay-driven jet simulation must show.
//
// Single axis, J phi'' = M (3.1); x = phi, y = phi' on the plane, eps = M/J (3.2; digest §7 item 1:
// the book's "eps/J" is eps = M/J). The relay input sigma = k1 phi + k2 phi' = k1 (phi + tau phi'),
// tau = k2/k1 (3.4); torque opposite in sign to sigma; sigma2 = switch-on, sigma1 = switch-off
// threshold (0 < sigma1 <= sigma2), angles phi_i = sigma_i / k1.
//
// Fuel (book (3.5)-(3.7), digest §7 item 3: the OCR's "P dt = dm g L", "w = g L", "U_m = J/gL" read
// P dt = dm g q, w = g q, U_m = J/(g q L)). Specific impulse both ways (book_ch1 [E10.2], [E10.3]):
// q in seconds (weight based, q = w/g) or w in m/s (q = w numerically). The functions below take the
// exhaust velocity w [m/s]; isp conversions take g explicitly, kBookGravity = 9.8 (the book's
// examples) or kStandardGravity = 9.80665 (the SI definition of the second-based Isp) -- the caller
// chooses and says which.
//
// Symbols (digest §0 and §7 item 4): Delta phi' (rate_step) is the rate change of one minimum
// pulse, always the rate (the book writes "Delta phi" without a prime). phi0 = sigma/k1.
//
// SI units; every function checks its arguments and throws std::invalid_argument naming the
// argument and the expected range (argument_checks.hpp).
#include <optional>
#include <string>

#include "kosmodyn/models/actuators/thruster.hpp"

namespace kosmodyn::control {

// ---- fuel ---------------------------------------------------------------------------------------

/// The book's g (Examples 3.1, 3.2: "g = 9.8 m/s^2") and the standard g0 = 9.80665 (CGPM 1901), the
/// one a catalogue Isp in seconds is defined with: the thruster model's constants
/// (models/actuators/thruster.hpp), so the prediction and the simulation share them.
using models::actuators::kBookGravity_m_s2;
using models::actuators::kStandardGravity_m_s2;

/// w = g q: exhaust velocity [m/s] from a specific impulse q [s] (book_ch1 [E10.2] q = w/g).
double exhaust_velocity_from_isp(double isp_s, double gravity_m_s2);
/// q = w/g [s].
double isp_from_exhaust_velocity(double exhaust_velocity_m_s, double gravity_m_s2);
/// m_c = P / w = P/(g q) [kg/s] (book_ch1 [E10.1] P = m_c w; book §3.5).
double mass_flow_kg_s(double thrust_N, double exhaust_velocity_m_s);
/// U_m = J / (w L) = J/(g q L) [kg s] (book §3.3 after (3.7), corrected; §3.5).
double fuel_coefficient_kgs(double inertia_kgm2, double exhaust_velocity_m_s, double arm_m);
/// Delta m = U_m |Delta phi'| [kg]: the propellant of a pulse that changes the rate by rate_step.
double fuel_for_rate_change_kg(double fuel_coefficient_kgs, double rate_step_rad_s);
/// Delta phi' = P L Delta t / J (3.5) [rad/s]: the rate change of one pulse of on_time_s.
double pulse_rate_step_rad_s(double thrust_N, double arm_m, double on_time_s, double inertia_kgm2);
/// P Delta t [N s]: the impulse bit of one thruster (book_ch1 [E10.6]).
double impulse_bit_Ns(double thrust_N, double on_time_s);
/// P L Delta t = J Delta phi' [N m s]: the angular impulse of one pulse (3.5).
double angular_impulse_bit_Nms(double thrust_N, double arm_m, double on_time_s);

// ---- phase-plane geometry (book §3.1 (3.1)-(3.3), digest §1.2, F2) -------------------------------

/// A coast line (eps = 0): phi' = const; the time to go from phi_from to phi_to at that rate
/// (>= 0; throws if the rate does not carry phi_from to phi_to).
double coast_time_s(double rate_rad_s, double phi_from_rad, double phi_to_rad);

/// The parabola 1/2 y^2 = eps x + C (3.3) of a constant acceleration eps != 0.
struct ParabolicArc {
  double accel_rad_s2 = 0.0;  ///< eps = M/J (signed, != 0)
  double C_rad2_s2 = 0.0;     ///< C = 1/2 y^2 - eps x
};
/// The arc through (phi, phi').
ParabolicArc arc_through(double accel_rad_s2, double phi_rad, double rate_rad_s);
/// The vertex angle x_v = -C/eps, where the arc meets the phi axis at a right angle.
double arc_vertex_rad(const ParabolicArc& arc);
/// y at x on the branch of sign branch (+1 upper, -1 lower): y = branch sqrt(2 (eps x + C));
/// throws if x lies beyond the vertex (no real y).
double arc_rate_at(const ParabolicArc& arc, double phi_rad, int branch);
/// The time along an arc of acceleration eps from rate y0 to rate y1: (y1 - y0)/eps; throws if < 0.
double arc_time_between_rates_s(double accel_rad_s2, double rate_from_rad_s, double rate_to_rad_s);
/// The first time t >= 0 at which phi + y t + 1/2 eps t^2 reaches phi_to (eps may be 0: a coast);
/// throws if it never does.
double arc_time_to_angle_s(double accel_rad_s2, double phi_rad, double rate_rad_s, double phi_to_rad);

/// The relay's input and thresholds (3.4), A1.
struct RelayGains {
  double k1 = 1.0;            ///< angle gain (> 0)
  double k2 = 0.0;            ///< rate gain (>= 0); tau = k2/k1 [s]
  double sigma_on = 0.0;      ///< sigma2, switch-on threshold (> 0)
  double sigma_off = 0.0;     ///< sigma1, switch-off threshold, 0 < sigma1 <= sigma2
};
/// tau = k2/k1 [s].
double relay_tau_s(const RelayGains& g);

/// One of the four switching lines phi + tau phi' = side phi_i (3.4, digest §1.3):
/// phi' = (1/tau)(-phi + side phi_i); tau = 0: the vertical line phi = side phi_i.
struct SwitchingLine {
  int side = +1;              ///< +1 right (torque < 0), -1 left (torque > 0)
  bool switch_on = true;      ///< true: phi_i = phi2 = sigma2/k1; false: phi_1 = sigma1/k1
  double phi_axis_rad = 0.0;  ///< side * phi_i: where the line crosses phi' = 0
  double tau_s = 0.0;         ///< tau = k2/k1; the slope d phi'/d phi = -1/tau
  bool vertical() const { return tau_s == 0.0; }
};
struct SwitchingLines {
  SwitchingLine right_on, left_on, right_off, left_off;
};
SwitchingLines switching_lines(const RelayGains& g);
/// phi on the line at rate phi': side phi_i - tau phi'.
double line_phi_at_rate(const SwitchingLine& line, double rate_rad_s);
/// phi' on the line at phi: (side phi_i - phi)/tau; throws for a vertical line.
double line_rate_at_phi(const SwitchingLine& line, double phi_rad);
/// The slope d phi'/d phi = -1/tau; throws for a vertical line.
double line_slope(const SwitchingLine& line);

/// Damping condition (digest §1.3 item 5): a pulse lowers |phi'| when
/// (phi_on - phi_off) sign(M) > 0 (switch-on farther from the parabola's vertex than switch-off).
bool pulse_damps(double phi_on_rad, double phi_off_rad, int torque_sign);
/// Sliding condition (digest §1.3 item 6, derived): the parabola of acceleration eps is steeper than
/// the switching lines, |eps/phi'| > 1/tau, i.e. |phi'| < eps tau; the relay then chatters between
/// the on and off lines (a staircase) instead of crossing. Equivalently the torque drives sigma
/// back: sigma' = k1 (phi' + tau phi'') has the torque's sign.
bool sliding(double rate_rad_s, double accel_rad_s2, double tau_s);

// ---- two-sided single-pulse limit cycle (book §3.3, digest §1.4, V1, V3) ------------------------

/// The impulsive cycle: pulses change the rate instantly by Delta phi' at +-phi0; the coast rates
/// |phi'_1| + |phi'_2| = Delta phi'.
struct TwoSidedCycle {
  double phi0_rad = 0.0;
  double rate_step_rad_s = 0.0;  ///< Delta phi'
  double rate1_rad_s = 0.0;      ///< |phi'_1|, the coast rate from +phi0 to -phi0
  double rate2_rad_s = 0.0;      ///< |phi'_2| = Delta phi' - |phi'_1|
  double T1_s = 0.0;             ///< 2 phi0/|phi'_1|
  double T2_s = 0.0;             ///< 2 phi0/|phi'_2|
  double period_s = 0.0;         ///< T = 2 phi0 Delta phi' / |phi'_1 phi'_2|
  double fuel_per_cycle_kg = 0.0;     ///< 2 U_m Delta phi' (two pulses)
  double mean_fuel_rate_kg_s = 0.0;   ///< U_m |phi'_1 phi'_2| / phi0
  double max_mean_fuel_rate_kg_s = 0.0;  ///< (3.8): 1/4 U_m Delta phi'^2 / phi0, the symmetric cycle's
};
/// rate1_rad_s in (0, Delta phi').
TwoSidedCycle two_sided_cycle(double phi0_rad, double rate_step_rad_s, double rate1_rad_s, double fuel_coefficient_kgs);
/// The symmetric cycle |phi'_1| = |phi'_2| = Delta phi'/2: T = 8 phi0/Delta phi', the largest mean fuel (3.8).
TwoSidedCycle symmetric_two_sided_cycle(double phi0_rad, double rate_step_rad_s, double fuel_coefficient_kgs);
/// (3.8) m_max = 1/4 U_m Delta phi'^2 / phi0 [kg/s].
double max_mean_fuel_rate_kg_s(double phi0_rad, double rate_step_rad_s, double fuel_coefficient_kgs);

/// The same cycle with finite pulses (docs/phase_plane.md "The finite-pulse cycle", derived there):
/// the relay of A1 (thresholds sigma2 = on, sigma1 = off, tilted lines tau = k2/k1), a minimum
/// command length Delta t at a constant acceleration eps = M/J, an opening delay h0 and a closing
/// delay h1 (a pure delay h on both edges when h1 is not given; book_ch1 [E10.5] tau0, tau1), and no
/// disturbance. The torque acts for p = Delta t + h1 - h0, so Delta phi' = eps p. Along the pulse the
/// point follows the parabola, not a jump. With coast rates a (leftward) and b = Delta phi' - a
/// (rightward) the cycle closes exactly with
///   T = 2 phi_eff Delta phi' / (a b),   phi_eff = phi2 - 1/2 Delta phi' (tau - h0 - p/2),
/// which is the book's T with phi0 replaced by phi_eff; symmetric (a = b = Delta phi'/2):
///   T = 8 phi2/Delta phi' - 4 tau + 4 h0 + 2 p       (= ... + 4 h + 2 Delta t for h0 = h1 = h).
/// Exists only when each pulse is one minimum pulse: at the off command (Delta t after the on
/// command) sigma is already inside -sigma1 (resp. sigma1), and from then until the next on-line
/// sigma stays strictly between -sigma2 and sigma2. Otherwise exists = false and why_not says why.
struct FinitePulseRelay {
  RelayGains gains;
  double accel_rad_s2 = 0.0;  ///< eps = M/J of one pulse (> 0)
  double min_on_s = 0.0;      ///< Delta t (> 0): the relay's (or valve's) minimum command length
  double delay_s = 0.0;       ///< h0 (>= 0): command -> torque on; also the closing delay unless closing_delay_s
  std::optional<double> closing_delay_s;  ///< h1 (>= 0): command off -> torque off; Delta t + h1 - h0 > 0
};
/// p = Delta t + h1 - h0, the torque's duration in one minimum pulse; throws unless > 0.
double finite_pulse_torque_time_s(const FinitePulseRelay& relay);
struct FinitePulseCycle {
  bool exists = false;
  std::string why_not;              ///< empty when exists
  double rate_step_rad_s = 0.0;     ///< Delta phi' = eps p
  double rate_left_rad_s = 0.0;     ///< a: |phi'| while coasting leftward (toward the left line)
  double rate_right_rad_s = 0.0;    ///< b = Delta phi' - a
  double effective_half_width_rad = 0.0;  ///< phi_eff
  double period_s = 0.0;            ///< T
  double coast_right_s = 0.0;       ///< pulse end at the left to the right on-line
  double coast_left_s = 0.0;        ///< pulse end at the right to the left on-line
  double phi_on_right_rad = 0.0;    ///< where the right on-line is met: phi2 - tau b
  double phi_on_left_rad = 0.0;     ///< -phi2 + tau a
  double phi_max_rad = 0.0;         ///< the right pulse's vertex: phi_on_right + b h0 + b^2/(2 eps)
  double phi_min_rad = 0.0;         ///< -(phi2 - tau a) - a h0 - a^2/(2 eps)
  double fuel_per_cycle_kg = 0.0;   ///< 2 U_m Delta phi' (exact: two pulses of p)
  double mean_fuel_rate_kg_s = 0.0; ///< fuel_per_cycle / T
  double impulsive_period_s = 0.0;  ///< the book's 2 phi2 Delta phi'/(a b), for comparison
};
/// rate_left_rad_s = a in (0, Delta phi').
FinitePulseCycle two_sided_cycle_finite_pulse(const FinitePulseRelay& relay, double rate_left_rad_s,
                                              double fuel_coefficient_kgs);
/// a = b = Delta phi'/2.
FinitePulseCycle symmetric_two_sided_cycle_finite_pulse(const FinitePulseRelay& relay, double fuel_coefficient_kgs);

// ---- one-sided limit cycle under a constant disturbance (book §3.4, digest §1.5, V3) ------------

/// Onset threshold: one-sided oscillations when |M_B| > 1/4 J Delta phi'^2 / phi0 (digest §1.5:
/// the coast from Delta phi' under eps_B, Delta phi'^2/(2 eps_B), is shorter than 2 phi0).
double one_sided_onset_torque_Nm(double inertia_kgm2, double rate_step_rad_s, double phi0_rad);

struct OneSidedCycle {
  bool exists = false;
  std::string why_not;               ///< empty when exists (else: below the onset threshold)
  int line_side = 0;                 ///< +1 right line (M_B > 0, torque < 0), -1 left line
  double disturbance_accel_rad_s2 = 0.0;  ///< eps_B = |M_B|/J
  double onset_torque_Nm = 0.0;      ///< 1/4 J Delta phi'^2 / phi0
  double rate_A_rad_s = 0.0;         ///< phi'_A, 0 < phi'_A < Delta phi'
  double rate_B_rad_s = 0.0;         ///< phi'_B = Delta phi' - phi'_A (digest §7 item 5, the corrected sign)
  double T1_s = 0.0;                 ///< 2 phi'_A / eps_B
  double T2_s = 0.0;                 ///< 2 phi'_B / eps_B
  double period_s = 0.0;             ///< T = 2 Delta phi'/eps_B, whatever phi'_A and phi0
  double excursion_rad = 0.0;        ///< the farthest swing from the line, max(phi'_A, phi'_B)^2/(2 eps_B) < 2 phi0
  double fuel_per_cycle_kg = 0.0;    ///< 2 U_m Delta phi'
  double mean_fuel_rate_kg_s = 0.0;  ///< U_m eps_B = |M_B|/(w L): the mean thrust balances the disturbance
  double duty = 0.0;                 ///< |M_B|/M: the fraction of time a thruster is on
};
/// control_torque_Nm M = P L (> 0), disturbance_torque_Nm M_B (signed, != 0).
OneSidedCycle one_sided_cycle(double inertia_kgm2, double control_torque_Nm, double disturbance_torque_Nm,
                              double rate_step_rad_s, double phi0_rad, double rate_A_rad_s, double fuel_coefficient_kgs);

/// The one-sided cycle with finite pulses (docs/phase_plane.md "The finite-pulse one-sided cycle",
/// derived there): the relay of FinitePulseRelay under a constant disturbance acceleration eps_B
/// (signed: > 0 fires the right line). With a torque of p = Delta t + h1 - h0 the rate changes by
/// Delta_B = (eps - |eps_B|) p, and the cycle with one pulse per elementary cycle is
///   switch-on rate r = Delta_B/2 - |eps_B| h0 (toward the line),  pulse end rate -Delta_B/2,
///   elementary period eps p/|eps_B| (the book's T = 2 Delta phi'/eps_B holds two of them),
/// whatever tau; the tilt only places it, at phi_on = side (phi2 - tau r). Its return map has the
/// multiplier mu = (|eps_B| (tau - h0 - p) - Delta_B/2) / (r + |eps_B| tau): with |mu| < 1
/// (tau large enough) a relay settles on it, with |mu| > 1 (tau = 0: the book's neutral
/// involution, slightly broken; tau < p/2 for h0 = 0) it does not. exists = false (why_not)
/// where a pulse is not one minimum pulse or the coast reaches the opposite on-line. That is this
/// cycle's existence, which reaches below the book's onset threshold: the threshold is for leaving
/// a two-sided cycle whose rate may be up to Delta phi', this cycle's coast rate is about Delta phi'/2.
struct FinitePulseOneSidedCycle {
  bool exists = false;
  std::string why_not;
  int line_side = 0;                 ///< +1 right line (eps_B > 0), -1 left
  double rate_change_rad_s = 0.0;    ///< Delta_B = (eps - |eps_B|) p
  double switch_on_rate_rad_s = 0.0; ///< r = Delta_B/2 - |eps_B| h0, toward the line
  double phi_on_rad = 0.0;           ///< side (phi2 - tau r)
  double phi_outer_rad = 0.0;        ///< the pulse's vertex, beyond the line
  double phi_inner_rad = 0.0;        ///< the coast's vertex, toward the centre: side (phi_s - Delta_B^2/(8 eps_B))
  double elementary_period_s = 0.0;  ///< eps p/|eps_B| (one pulse)
  double period_s = 0.0;             ///< twice that: the book's T = 2 Delta phi'/eps_B (two elementary cycles)
  double multiplier = 0.0;           ///< mu of the return map at the cycle
  bool attracting = false;           ///< |mu| < 1
  double mean_fuel_rate_kg_s = 0.0;  ///< U_m |eps_B| (the rate balance eps t_on = eps_B T)
  double duty = 0.0;                 ///< |eps_B|/eps
};
FinitePulseOneSidedCycle one_sided_cycle_finite_pulse(const FinitePulseRelay& relay, double disturbance_accel_rad_s2,
                                                      double fuel_coefficient_kgs);

}  // namespace kosmodyn::control
