#pragma once
// CMG slews, energy and sizing (book §5.3, §5.8, §5.9; digest reference/book_ch5.md §1.3, §1.14,
// §1.15, A10, G22–G25, V2, V9, V10). Single-axis slews about Ox under momentum conservation
// I phi' = -H_x; closed forms only (the tests integrate the gimbal programs independently).
#include <array>

namespace kosmodyn::control {

// ---- the pair (5.46), §5.8 -------------------------------------------------------------------
/// Symmetric pair (beta2 = -beta1), from beta1 = pi/2 (H = 0): body rate omega = -2 (G/I) cos beta1 (5.46).
double pair_body_rate(double G_Nms, double I_kgm2, double beta1_rad);
/// Gimbal angle for a programmed rate: beta_n = arccos(-I omega_n / (2G)); throws when |omega_n| > 2G/I.
double pair_gimbal_angle_for_rate(double G_Nms, double I_kgm2, double omega_n_rad_s);
struct PairSlewPlan {
  double t1_s = 0;            ///< spin-up (= braking) time
  double tn_s = 0;            ///< total slew time
  double coast_rate_rad_s = 0;  ///< omega_n (2G/I on the full-rate branch)
  double min_full_rate_angle_rad = 0;  ///< 4G/(I lambda*): below it there is no coast (derived branch)
  bool full_rate = true;
};
/// Bang–coast–bang gimbal profile (digest A10a): t1 = pi/(2 lambda*), t_n = I phi_n/(2G) + (pi - 2)/lambda*;
/// for phi_n < 4G/(I lambda*): cos(lambda* t1) = 1 - I lambda* phi_n/(4G), t_n = 2 t1.
PairSlewPlan pair_slew_plan(double G_Nms, double I_kgm2, double lambda_max_rad_s, double phi_n_rad);
/// The slew angle phi(t) of that plan (closed form of the book's phi(t) = 2G/(I lambda)(1 - cos lambda t) ...).
double pair_slew_angle(const PairSlewPlan& plan, double G_Nms, double I_kgm2, double lambda_max_rad_s, double t_s);
struct SlewEnergy {
  double kinetic_J = 0;   ///< T = (1/2) I omega_n^2 = 2 (G^2/I) cos^2 beta_n
  double drive_work_J = 0;  ///< |A| = 2 (G^2/I) cos^2 beta_n (the two drives against the gyroscopic load)
  double ratio = 0;       ///< n = (T + |A|)/T = 2
};
/// Energy accounting of the pair spin-up to beta_n (book §5.8, G23).
SlewEnergy pair_slew_energy(double G_Nms, double I_kgm2, double beta_n_rad);
/// The wheel's energy ratio n = 1 + I/I_M (book §5.8), for comparison.
double wheel_energy_ratio(double I_kgm2, double I_rotor_kgm2);

// ---- four CMGs (5.47)–(5.53), §5.9 ------------------------------------------------------------
/// Program 1 momentum H_x(t) (5.47) [N m s] (the book's "4g" is 4G).
double four_cmg_momentum_x(double G_Nms, double alpha_rad, double lambda_rad_s, double t_s);
/// Its rate (5.48) with the corrected "+" between the sines (digest §6 item 33) [N m].
double four_cmg_momentum_rate_x(double G_Nms, double alpha_rad, double lambda_rad_s, double t_s);
/// Program 2 spin-up rate phi'(t) (5.49)-(5.50), omega = G/I.
double four_cmg_spinup_rate(double omega_rad_s, double alpha_rad, double lambda_rad_s, double t_s);
/// Program 2 angle phi(t) (5.51) with the corrected first branch (digest §6 item 34).
double four_cmg_spinup_angle(double omega_rad_s, double alpha_rad, double lambda_rad_s, double t_s);
/// Angle turned during the whole spin-up, 2 omega (2 sin a + pi - 2a)/lambda.
double four_cmg_spinup_total_angle(double omega_rad_s, double alpha_rad, double lambda_rad_s);
/// Rest-to-rest slew angle in time T (5.52).
double four_cmg_slew_angle(double omega_rad_s, double alpha_rad, double lambda_rad_s, double T_s);
/// Required omega = G/I for a slew by phi_n in T (5.53) [rad/s]; G = I omega.
double four_cmg_required_omega(double phi_n_rad, double T_s, double lambda_rad_s, double alpha_rad);
/// The lower bound as lambda -> infinity: G >= (1/4) I phi_n / T [N m s].
double four_cmg_min_momentum(double I_kgm2, double phi_n_rad, double T_s);
/// Whether (G, lambda) is in the admissible region (G24): the slew by phi_n fits in T.
bool four_cmg_admissible(double G_Nms, double lambda_rad_s, double I_kgm2, double phi_n_rad, double T_s, double alpha_rad);

// ---- torque amplification (book §5.3, G25) -----------------------------------------------------
/// k_M(nu) = |I_d nu/G - G/(J nu)|^-1 (harmonic drive torque at nu; J the spacecraft inertia).
double torque_amplification(double G_Nms, double J_kgm2, double I_d_kgm2, double nu_rad_s);
struct AmplificationBand {
  double lower_rad_s = 0;     ///< (1/2)(G/I_d)[(1 + 4 I_d/J)^(1/2) - 1] (~ G/J)
  double upper_rad_s = 0;     ///< (1/2)(G/I_d)[(1 + 4 I_d/J)^(1/2) + 1] (~ G/I_d)
  double resonance_rad_s = 0;  ///< G/(J I_d)^(1/2), where k_M -> infinity
};
AmplificationBand torque_amplification_band(double G_Nms, double J_kgm2, double I_d_kgm2);

}  // namespace kosmodyn::control
