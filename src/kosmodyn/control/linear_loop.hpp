#pragma once
// Analysis of the textbook's single-axis wheel control loops (book §4.4-§4.5, digest
// reference/book_ch3_4.md §2.4-§2.7, §3 A1-A3, §4 V4-V5, §7 items 6-12).
//
// Pure functions of plain structs: nothing here keeps state, allocates in a hot path or reads a
// global. Every function checks its arguments and throws std::invalid_argument naming the
// argument and what was expected. SI units: angles in rad, rates in rad/s, torques in N m,
// inertias in kg m^2, times in s, power in W, energy in J.
//
// Symbols follow the book (digest §0): I = spacecraft inertia about the channel axis, k_M =
// slope of the wheel's static characteristic (torque per unit of the command u), k1, k2 = PD
// gains of the command u = -k1 (phi - phi_n) - k2 phi', nu = natural frequency, xi = damping
// ratio, tau = the wheel's first-order lag (Example 4.2, not k2/k1), I_M = wheel rotor inertia.
// The command u is in "command units"; k1 is then in units per rad, k2 in units per rad/s, and
// k1 k_M in N m/rad, k2 k_M in N m s/rad.
#include <array>
#include <complex>
#include <vector>

namespace kosmodyn::control {

// ---------------------------------------------------------------------------------------------
// Linear PD wheel loop, book §4.5.1 (digest §2.5, A2)
// ---------------------------------------------------------------------------------------------

/// PD gains of the wheel command u = -k1 (phi - phi_n) - k2 phi' (book §4.5.1).
struct PdGains {
  double k1_per_rad = 0.0;    ///< angle gain k1 [command units / rad]
  double k2_s_per_rad = 0.0;  ///< rate gain k2 [command units / (rad/s)]
};

/// What a pair of PD gains gives the ideal loop I phi'' + k2 k_M phi' + k1 k_M phi = k1 k_M phi_n + M_B.
struct PdLoopCharacteristics {
  double natural_frequency_rad_s = 0.0;     ///< nu = sqrt(k1 k_M / I)           (book §4.5.1)
  double damping = 0.0;                     ///< xi = k2 k_M / (2 I nu)          (book §4.5.1)
  double static_error_rad_per_Nm = 0.0;     ///< phi_st / M_B = 1 / (k1 k_M)     (book §4.5.1)
};

/// Gains from the specification (book §4.5.1, digest A2): k1 = I nu^2 / k_M, k2 = 2 xi I nu / k_M,
/// the inverse of nu^2 = k1 k_M / I and xi = k2 k_M / (2 I nu). Requires I, k_M, nu, xi > 0
/// (xi > 0 because the ideal loop needs k2 > 0 to be asymptotically stable, book §4.5.1).
PdGains pd_gains_from_spec(double inertia_kgm2, double k_M_Nm_per_unit, double natural_frequency_rad_s,
                           double damping);

/// nu, xi and the static error per unit disturbance torque 1/(k1 k_M) of the ideal PD loop
/// (book §4.5.1). Requires I, k_M, k1, k2 > 0.
PdLoopCharacteristics pd_characteristics(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad,
                                         double k2_s_per_rad);

/// Static angle error under a constant torque M_B acting on the spacecraft: phi_st = M_B/(k1 k_M)
/// = M_B/(I nu^2) (book §4.5.1). Example 4.1 (book §4.5.2): the wheel's dry friction acts like
/// an external torque, so the same function with M_T in place of M_B gives the friction error
/// M_T/(k1 k_M) (sign as the friction torque's reaction on the spacecraft). M_B may have either
/// sign; k1, k_M > 0.
double pd_static_error_rad(double disturbance_torque_Nm, double k1_per_rad, double k_M_Nm_per_unit);

// ---------------------------------------------------------------------------------------------
// Second-order step response W(s) = nu^2 / (s^2 + 2 xi nu s + nu^2), from rest (book §4.5.1)
// ---------------------------------------------------------------------------------------------

/// Unit-step response phi(t)/phi_n of W(s) from phi(0) = phi'(0) = 0, closed form, for every
/// damping regime (nu > 0, xi >= 0, t >= 0):
///   xi < 1 : 1 - e^{-lambda t} (cos w t + (lambda/w) sin w t), lambda = xi nu, w = nu sqrt(1-xi^2)
///            (book §4.5.1, the C1 = -phi_n, C2 = -lambda phi_n / w solution);
///   xi = 1 : 1 - e^{-nu t} (1 + nu t);
///   xi > 1 : 1 - e^{-lambda t} (cosh m t + (lambda/m) sinh m t), m = nu sqrt(xi^2 - 1),
///            evaluated through e^{s1 t} and expm1 so that it neither overflows for large t nor
///            cancels for xi -> 1+ (s1 = -nu/(xi + sqrt(xi^2-1)) is the slow root).
/// The book's classification "xi < 1 overshoot, xi < sqrt2/2 oscillatory" is loose (digest §7
/// item 10): every xi < 1 is underdamped, with an overshoot; the formulas above are the standard ones.
double second_order_step(double natural_frequency_rad_s, double damping, double t_s);

/// d/dt of second_order_step [1/s]: nu^2 e^{-lambda t} sin(w t)/w (xi < 1), nu^2 t e^{-nu t}
/// (xi = 1), nu^2 (e^{s1 t} - e^{s2 t})/(s1 - s2) (xi > 1).
double second_order_step_rate(double natural_frequency_rad_s, double damping, double t_s);

/// Overshoot fraction of the unit step, exp(-pi xi / sqrt(1 - xi^2)) for xi < 1, 0 for xi >= 1.
/// At xi = sqrt2/2 it is exp(-pi) = 4.32 % (digest §2.5 [derived]; the book says "at most 5 %").
double second_order_overshoot(double damping);

/// Time of the first (largest) peak, pi / (nu sqrt(1 - xi^2)) for xi < 1. For xi >= 1 the
/// response rises monotonically towards 1 without reaching it, and +infinity is returned.
double second_order_peak_time_s(double natural_frequency_rad_s, double damping);

/// The book's transient time t_n (book §4.5.1): the first time the response reaches the set
/// point, phi(t_n) = phi_n, i.e. (pi - arccos xi) / (nu sqrt(1 - xi^2)); at xi = sqrt2/2 it is
/// t_n = 3 pi / (2 sqrt2 nu) = 33.32 s for nu = 0.1 (digest V4). Requires xi < 1 (for xi >= 1
/// the set point is never reached). NOTE: this is not the entry into the 5 % tube, which happens
/// earlier (phi = 0.95); it is the 0-100 % rise time. For xi = sqrt2/2 the response stays within
/// exp(-pi) = 4.32 % < 5 % after t_n, so t_n is an upper bound of the 5 % settling time.
double second_order_book_transient_time_s(double natural_frequency_rad_s, double damping);

/// Settling time in the band sense: the last time the unit-step response leaves the band
/// |phi - 1| <= band (0 < band < 1; the book's 5 % tube is band = 0.05, book §4.5.1).
/// Computed on the closed form with bisection on a bracket known to contain exactly one
/// crossing, so the result is exact to a few ulp of t:
///   xi < 1 : the error e = phi - 1 has its extrema at t_k = k pi / w with |e(t_k)| = M_p^k
///            (M_p = overshoot); K = the largest k with M_p^k > band; e is monotone on
///            [t_K, t_{K+1}] and crosses the band edge there exactly once.
///   xi >= 1: phi rises monotonically; the crossing of 1 - band is bracketed by doubling.
/// At xi = sqrt2/2 the peak (4.32 %) is inside the 5 % band, so the settling time is the first
/// entry into the band, phi = 0.95: 29.30 s at nu = 0.1, earlier than the book's t_n = 33.32 s
/// (second_order_book_transient_time_s). Requires nu > 0, xi > 0 (xi = 0 never settles).
double second_order_settling_time_s(double natural_frequency_rad_s, double damping, double band = 0.05);

/// 10-90 % rise time of the unit-step response: first time phi = 0.9 minus first time phi = 0.1,
/// both solved by bisection on the closed form (phi increases monotonically up to the first peak).
double second_order_rise_time_10_90_s(double natural_frequency_rad_s, double damping);

/// Step-response metrics. Times are from the first sample (the step instant).
struct StepMetrics {
  double overshoot_fraction = 0.0;  ///< max(0, (peak - final)/(final - initial))
  double peak_time_s = 0.0;         ///< time of the largest (normalised) value
  double settling_time_s = 0.0;     ///< last exit from |y - final| <= band |final - initial|
  double rise_time_10_90_s = 0.0;   ///< first reach of 90 % minus first reach of 10 % of the step
};

/// The closed-form metrics of W(s) above (band = settling band, 0.05 in the book). For xi >= 1
/// peak_time_s is +infinity and overshoot 0.
StepMetrics second_order_step_metrics(double natural_frequency_rad_s, double damping, double band = 0.05);

/// Metrics measured from a sampled step response (t[i], y[i]) from y[0] towards final_value. The
/// step size is final_value - y[0] (the book's phi_n when it starts at rest from 0); the response
/// is normalised by it, so a step down is measured the same way. Overshoot and peak time are
/// those of the largest sample (no interpolation: the sampled peak underestimates the true one by
/// O(dt^2)). The settling time is the last exit from the band, linearly interpolated between the
/// last sample outside and the next one; +infinity if the last sample is still outside (the
/// record is too short). The 10 % and 90 % crossings are linearly interpolated; +infinity if
/// the record never reaches 90 %. Throws std::invalid_argument if the sizes differ, there are
/// fewer than 2 samples, t is not strictly increasing, any value is not finite, final_value ==
/// y[0], or band is not in (0, 1).
StepMetrics measure_step_response(const std::vector<double>& t_s, const std::vector<double>& y,
                                  double final_value, double band = 0.05);

// ---------------------------------------------------------------------------------------------
// Cubic characteristic polynomials: Hurwitz test and roots (book §4.5.2 Example 4.2, §4.5.3)
// ---------------------------------------------------------------------------------------------

/// a0 s^3 + a1 s^2 + a2 s + a3 (the book's numbering, Example 4.2).
struct CubicPolynomial {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
};

/// Hurwitz criterion for a real cubic (book §4.5.2, Example 4.2): all roots have negative real
/// parts iff all coefficients have the sign of a0 and a1 a2 > a0 a3 (after making a0 > 0).
/// Requires finite coefficients and a0 != 0.
bool hurwitz_stable_cubic(double a0, double a1, double a2, double a3);
bool hurwitz_stable_cubic(const CubicPolynomial& p);

/// The three roots of a0 s^3 + a1 s^2 + a2 s + a3 (a0 != 0): eigenvalues of the companion matrix
/// (Eigen::EigenSolver, real Schur form), not the Cardano closed form, which cancels badly near
/// multiple roots. The polynomial is first scaled s = rho z, rho = max_i |a_i/a0|^{1/i}, and the
/// companion matrix balanced (LAPACK dgebal's powers-of-2 similarity, as MATLAB's roots() does;
/// Eigen does not balance); each root then gets up to two Newton steps on the original polynomial,
/// kept only if they lower |p|. Measured backward error (|p(s)| / sum |a_i| |s|^i) <= 3e-16 on
/// 20 000 random cubics with roots up to 1e8 apart. Sorted by real part, then imaginary part.
/// A multiple root is ill-conditioned whatever the method: a double root is found only to about
/// sqrt(eps) ~ 1e-8 of its size, a triple root to about eps^{1/3} ~ 6e-6 (V5's triple root at
/// -0.1: 9e-8 measured).
std::array<std::complex<double>, 3> cubic_roots(double a0, double a1, double a2, double a3);
std::array<std::complex<double>, 3> cubic_roots(const CubicPolynomial& p);

/// Characteristic polynomial of the PD loop with a first-order wheel lag M = k_M u/(tau s + 1)
/// (book §4.5.2, Example 4.2): I tau s^3 + I s^2 + k2 k_M s + k1 k_M. Requires I, k_M > 0,
/// tau >= 0, k1, k2 finite.
CubicPolynomial pd_with_lag_characteristic(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad,
                                           double k2_s_per_rad, double wheel_lag_s);

/// Example 4.2 (book §4.5.2): the PD loop with wheel lag tau is stable iff k1 > 0, k2 > 0 and
/// k2 > tau k1 (the Hurwitz condition a1 a2 > a0 a3, with I cancelled). tau = 0 gives the ideal
/// loop, stable in the whole first quadrant. Gains of any sign are accepted (the answer is then
/// false), I, k_M > 0 and tau >= 0 are required.
bool pd_with_lag_stable(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad, double k2_s_per_rad,
                        double wheel_lag_s);

// ---------------------------------------------------------------------------------------------
// Tachometric feedback, book §4.5.3 (digest §2.7, A3, V5; corrected forms, digest §7 items 11-12)
// ---------------------------------------------------------------------------------------------

/// Parameters of the law M = -k (phi + (1/T) int phi dt - R Omega), Omega = wheel speed.
struct TachoGains {
  double k_Nm_per_rad = 0.0;  ///< k
  double T_s = 0.0;           ///< integrator time constant T
  double R_s = 0.0;           ///< tachometer weight R (rad per rad/s of wheel speed)
};

/// Triple-root tuning (book §4.5.3): matching s^3 + (kR/I_M) s^2 + (k/I) s + k/(I T) to (s + v)^3
/// gives k = 3 v^2 I, T = 3/v, R = I_M/(I v). The book prints the last coefficient as kI/T; only
/// k/(I T) is consistent with its own result T = 3/v (digest §7 item 12). Requires I, I_M, v > 0.
TachoGains tacho_gains_triple_root(double inertia_kgm2, double wheel_inertia_kgm2, double root_rad_s);

/// Static angle error under a constant disturbance (book §4.5.3): phi_st = T R M_B / I_M, the
/// s -> 0 limit of W_B(s) = (I_M s + kR)/Delta(s). Not zero despite the integrator, because the
/// wheel speed ramps (Omega' = M_B/I_M) and R Omega must be balanced by phi/T. M_B of either sign.
double tacho_static_error_rad(double T_s, double R_s, double disturbance_torque_Nm, double wheel_inertia_kgm2);

/// Characteristic polynomial Delta(s) = I I_M s^3 + I k R s^2 + k I_M s + k I_M / T (book
/// §4.5.3, determinant of the Laplace-form system, corrected: the book prints the s^3
/// coefficient as I_M and drops phi(s) from the second equation, digest §7 items 11-12).
CubicPolynomial tacho_characteristic(double inertia_kgm2, double wheel_inertia_kgm2, const TachoGains& g);

/// Accuracy constraint (book §4.5.3): phi_st <= phi_adm needs R T < I_M phi_adm / |M_B|; this
/// returns that upper bound of R T [s^2]. Requires I_M, phi_adm > 0 and M_B != 0.
double tacho_accuracy_max_RT_s2(double wheel_inertia_kgm2, double admissible_error_rad,
                                double disturbance_torque_Nm);

/// Stability constraint (book §4.5.3, Hurwitz a1 a2 > a0 a3 on Delta(s); I cancels): R T > I_M/k;
/// this returns that lower bound of R T [s^2]. Requires I_M, k > 0.
double tacho_stability_min_RT_s2(double wheel_inertia_kgm2, double k_Nm_per_rad);

/// true iff R T < I_M phi_adm / |M_B| (strict, as the book writes it).
bool tacho_meets_accuracy(const TachoGains& g, double wheel_inertia_kgm2, double admissible_error_rad,
                          double disturbance_torque_Nm);
/// true iff k, T, R > 0 and R T > I_M / k (all coefficients of Delta(s) are then positive).
bool tacho_stable(const TachoGains& g, double wheel_inertia_kgm2);

// ---------------------------------------------------------------------------------------------
// Relay wheel (three levels -M, 0, +M), book §4.4 (digest §2.4); phase-plane results of §3.3-3.4
// ---------------------------------------------------------------------------------------------

/// Energy consumption coefficient U_E = J N / M [J s] (book §4.4): the energy of one pulse is
/// Delta E = N Delta t (4.3) with J Delta phi' = M Delta t, so Delta E = U_E Delta phi'.
/// J = spacecraft inertia, N = wheel power while on [W], M = wheel torque. All > 0.
double relay_wheel_energy_coefficient_J_s(double inertia_kgm2, double wheel_power_W, double wheel_torque_Nm);

/// Energy of one two-sided cycle, two pulses: Delta E_sum = 2 U_E Delta phi' [J] (book §4.4).
double relay_wheel_two_sided_cycle_energy_J(double U_E_J_s, double pulse_rate_change_rad_s);

/// Period of the two-sided single-pulse cycle T = 2 phi0 Delta phi' / |phi1' phi2'| (book §4.4,
/// §3.3), with Delta phi' = |phi1'| + |phi2'| (the pulse reverses phi1' into phi2', §3.3), so it
/// is computed from the two coast rates and cannot be inconsistent. phi0 = dead-zone half width.
double relay_wheel_two_sided_period_s(double phi0_rad, double coast_rate_1_rad_s, double coast_rate_2_rad_s);

/// Mean power of the two-sided cycle E_avg = U_E |phi1' phi2'| / phi0 [W] (book §4.4).
double relay_wheel_two_sided_mean_power_W(double U_E_J_s, double phi0_rad, double coast_rate_1_rad_s,
                                          double coast_rate_2_rad_s);

/// Its maximum, the symmetric cycle |phi1'| = |phi2'| = Delta phi'/2: U_E Delta phi'^2 / (4 phi0) [W]
/// (book §4.4; the book's "probable" 2/3 of it is quoted from [85] without derivation and is not
/// modelled here, digest §7 item 29).
double relay_wheel_two_sided_max_mean_power_W(double U_E_J_s, double phi0_rad, double pulse_rate_change_rad_s);

/// Rotor-stator drag (or disturbance) torque above which the cycle becomes one-sided:
/// J Delta phi'^2 / (4 phi0) [N m] (book §4.4, §3.4).
double relay_wheel_one_sided_threshold_Nm(double inertia_kgm2, double pulse_rate_change_rad_s, double phi0_rad);

/// true iff |M_c| > J Delta phi'^2 / (4 phi0) (book §4.4).
bool relay_wheel_is_one_sided(double drag_torque_Nm, double inertia_kgm2, double pulse_rate_change_rad_s,
                              double phi0_rad);

/// Mean power of the one-sided cycle E_avg = U_E eps_c, eps_c = |M_c| / J [W] (book §4.4):
/// independent of phi0 and of the initial state.
double relay_wheel_one_sided_mean_power_W(double U_E_J_s, double drag_torque_Nm, double inertia_kgm2);

/// Duty cycle of the one-sided cycle tau = t_on / T = eps_B / eps = M_B / M (book §4.4; tau here is
/// the duty, digest §0). Requires 0 < |M_B| <= M.
double relay_wheel_one_sided_duty(double disturbance_torque_Nm, double wheel_torque_Nm);

}  // namespace kosmodyn::control
