#pragma once
// Control moment gyros ("gyrodynes", гиродины) as plain data and pure functions: the
// single-gimbal CMG (SGCMG, book §1.12 and §5.2; digest reference/book_ch1.md §2.8 A11, A14 and
// reference/book_ch5.md §1.2, G1) and the double-gimbal (three-degree-of-freedom) CMG of Skylab
// (book §1.12, digest A13 / G29). Nothing here keeps state: the gimbal angles belong to the
// spacecraft's state vector, and the assembly calls these functions from its right-hand side.
//
// Conventions (digest book_ch5 §0, the book's own):
//  * the rotor momentum of CMG i is G g_i with |g_i| = 1 and G constant;
//  * the gimbal angle beta is measured in the plane of motion of g from a reference rotor
//    direction g_ref (perpendicular to the gimbal axis h), positive about h (right-hand rule):
//        g(beta) = cos(beta) g_ref + sin(beta) (h x g_ref),   dg/dbeta = h x g;
//  * a gimbal rate lambda (vector lambda h) gives the torque ON THE BODY
//        M = -lambda x G - omega x G = G lambda m - omega x G g,   m = -h x g      (book §5.2, (5.30))
//    (m is the "torque direction per unit rate", the sensitivity axis with its sign);
//  * the gimbal drive's load is the gimbal-axis component of the gyroscopic term, h.(-omega x G)
//    (book §5.2; §5.8: M_Gz = -G omega sin beta1 for the pair).
// The body frame is B throughout; all vectors are body components. SI inside (N m s, rad, rad/s).
#include <Eigen/Core>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::actuators {

using math::Mat3;
using math::Vec3;

/// One single-gimbal CMG (digest G1, A11).
struct CmgParams {
  double momentum_Nms = 1000.0;              ///< G, rotor spin momentum (constant) [N m s]
  double gimbal_rate_limit_rad_s = 0.20943951023931956;  ///< lambda*, |beta'| <= lambda* (12 deg/s, book §1.12)
  Vec3 gimbal_axis_B = Vec3::UnitZ();        ///< h, unit
  Vec3 spin_ref_B = Vec3::UnitX();           ///< g_ref, unit, perpendicular to h: g at beta = 0
  double gimbal_inertia_kgm2 = 0.0;          ///< gimbal + rotor inertia about h (0: not modelled)
  double rotor_speed_rad_s = 0.0;            ///< Omega (0: not given); G = J_rotor Omega
  double rated_torque_Nm = 0.0;              ///< the catalogue torque (0: not given); cf. G lambda*
};

/// Throws std::invalid_argument when G or lambda* is not finite and > 0, an axis is not a finite
/// unit vector (to 1e-9), or g_ref is not perpendicular to h (to 1e-9).
void validate(const CmgParams& p);

/// g(beta), the unit rotor direction [body].
Vec3 cmg_spin_direction_B(const CmgParams& p, double beta_rad);
/// G g(beta) [N m s].
Vec3 cmg_momentum_B(const CmgParams& p, double beta_rad);
/// dg/dbeta = h x g (unit; the rotor's direction of motion per unit gimbal angle).
Vec3 cmg_spin_direction_derivative_B(const CmgParams& p, double beta_rad);
/// m = -h x g: the unit direction of the control torque on the body per unit positive rate.
Vec3 cmg_torque_direction_B(const CmgParams& p, double beta_rad);
/// The gimbal-rate command limited to [-lambda*, lambda*] (book §5.2: 0 <= M <= G lambda*).
double cmg_limit_gimbal_rate(const CmgParams& p, double rate_cmd_rad_s);
/// Torque on the body: -lambda h x G g - omega x G g (book §5.2) [N m]. The rate is used as given
/// (limit it first with cmg_limit_gimbal_rate where the drive limits it).
Vec3 cmg_body_torque_B(const CmgParams& p, double beta_rad, double gimbal_rate_rad_s, const Vec3& w_B);
/// The same with the gimbal frame's own momentum I_g beta' h (issue 15: "gimbal inertia where the
/// scenario gives it"; the rotor's transverse inertia is lumped into I_g):
///   M = -lambda x G - omega x G - I_g beta'' h - omega x (I_g beta' h)   [N m].
Vec3 cmg_body_torque_with_gimbal_inertia_B(const CmgParams& p, double beta_rad, double gimbal_rate_rad_s,
                                           double gimbal_accel_rad_s2, const Vec3& w_B);
/// The rotor speed loop (book §1.12 Fig. 1.58, §5.1; digest G28): Omega' = clamp(k (Omega_ref - Omega),
/// -M_max/J, M_max/J) with J = G_nominal/Omega_nominal; the spin-up from rest at the torque limit takes
/// J Omega_ref / M_max (the "long, energy-hungry" spin-up of §5.1).
double rotor_speed_loop_acceleration(double J_rotor_kgm2, double speed_rad_s, double speed_ref_rad_s, double gain_1_s,
                                     double max_motor_torque_Nm);
/// The gyroscopic load on the gimbal drive, h . (-omega x G g) [N m] (book §5.2, §5.8).
double cmg_gimbal_load_torque_Nm(const CmgParams& p, double beta_rad, const Vec3& w_B);
/// The ideal fixed-base torque magnitude at the rate limit, G lambda* [N m] (book §5.2: M_max).
double cmg_max_torque_Nm(const CmgParams& p);
/// Rotor axial inertia J = G / Omega [kg m^2]; throws when Omega is not given (0).
double cmg_rotor_inertia_kgm2(const CmgParams& p);

/// The book's gyrodyne (§1.12, digest book_ch1 A14 and book_ch5 §5): G = 1000 N m s, rotor at
/// 10 000 rpm, gimbal rate 12 deg/s, catalogue torque 200 N m (G lambda* = 209.4 N m: the book
/// rounds down), gimbal h = +z, g_ref = +x (override the axes for a cluster).
CmgParams gyrodyne_preset();

// ---------------------------------------------------------------------------------------------
// Double-gimbal CMG (digest G29 / A13; the book only mentions Skylab's three "three-degree" CMGs of
// 2500 N m s, §1.12). Outer gimbal axis a_o fixed in the body; inner gimbal axis a_i carried by the
// outer gimbal (a_i0 at outer angle 0, perpendicular to a_o); rotor direction at zero angles
// g_ref perpendicular to both. With outer angle alpha and inner angle gamma:
//   a_i = R(a_o, alpha) a_i0,   g = R(a_o, alpha) R(a_i0, gamma) g_ref,
//   dg/dt = alpha' a_o x g + gamma' a_i x g,
//   M = -G dg/dt - omega x G g   (the same law as one SGCMG per gimbal).
// The inner gimbal lock (a_o parallel to g, gamma = +-90 deg) is where the two rate columns
// a_o x g and a_i x g become dependent; dgcmg_lock_measure returns |(a_o x g) x (a_i x g)|.

struct DgcmgParams {
  double momentum_Nms = 2500.0;
  double gimbal_rate_limit_rad_s = 0.20943951023931956;  ///< per gimbal (Skylab's own value is not in the book)
  Vec3 outer_axis_B = Vec3::UnitZ();
  Vec3 inner_axis0_B = Vec3::UnitY();
  Vec3 spin_ref_B = Vec3::UnitX();
};
void validate(const DgcmgParams& p);
/// Inner gimbal axis at outer angle alpha [body].
Vec3 dgcmg_inner_axis_B(const DgcmgParams& p, double outer_rad);
/// Unit rotor direction g(alpha, gamma) [body].
Vec3 dgcmg_spin_direction_B(const DgcmgParams& p, double outer_rad, double inner_rad);
/// Torque on the body for gimbal rates (alpha', gamma') and body rate omega [N m].
Vec3 dgcmg_body_torque_B(const DgcmgParams& p, double outer_rad, double inner_rad, double outer_rate_rad_s,
                         double inner_rate_rad_s, const Vec3& w_B);
/// |(a_o x g) x (a_i x g)|: 1 with the gimbals orthogonal to the rotor, 0 at gimbal lock.
double dgcmg_lock_measure(const DgcmgParams& p, double outer_rad, double inner_rad);
/// Minimum-norm gimbal rates (alpha', gamma') that realise the body torque u_B (N m) at body rate
/// w_B, i.e. -G dg/dt = u_B + omega x G g projected on the plane perpendicular to g (a DGCMG can
/// not change |G|: the component of the command along g is unrealisable and is dropped).
Eigen::Vector2d dgcmg_steering_rates(const DgcmgParams& p, double outer_rad, double inner_rad, const Vec3& u_B,
                                     const Vec3& w_B);
/// Skylab's double-gimbal CMG: G = 2500 N m s (book §1.12); the axes are a default triad.
DgcmgParams skylab_dgcmg_preset();

// ---------------------------------------------------------------------------------------------
// The gyrodyne rotor in an elastic suspension (book §5.4.2, digest §1.5, G17): the dimensionless
// precession and nutation frequencies (5.1) with the corrected sign order (digest §6 item 4):
//   w1* = (n/2)[(1 + 4/n^2)^(1/2) - 1] (precession),  w2* = (n/2)[(1 + 4/n^2)^(1/2) + 1] (nutation),
// n = nu/rho1, nu = G/I3 (the book prints "Omega/I3", digest §6 item 3), rho1 = (C1/I3)^(1/2).
struct RotorSuspensionFrequencies {
  double precession;  ///< w1* = w1/rho1
  double nutation;    ///< w2* = w2/rho1
};
RotorSuspensionFrequencies rotor_suspension_frequencies(double n);

// ---------------------------------------------------------------------------------------------
// Higher-fidelity gyrodyne pieces (optional; book §5.4, digest §1.5–§1.7, G17–G19, G27). Each is a
// right-hand side for states the assembly owns; nothing here integrates.

/// Rotor in an elastic suspension, structural form (book §5.4.2, Fig. 5.18):
///   alpha1'' = -rho1^2 alpha1 - nu alpha2',   alpha2'' = -rho1^2 alpha2 + nu alpha1',
/// rho1 = (C1/I3)^(1/2), nu = G/I3. State (alpha1, alpha1', alpha2, alpha2'); returns its derivative.
Eigen::Vector4d rotor_suspension_derivative(const Eigen::Vector4d& state, double rho1_rad_s, double nu_rad_s);

/// Rotor on electromagnetic bearings, precession-only model (5.2) corrected (digest §6 item 6), with
/// a PD (W = 1 + T s) or PID (W = 1 + 1/(T0 s) + T s) bearing regulator and the G lambda feedforward:
///   alpha1' - g W alpha2 = -beta' + lambda,   alpha2' + g W alpha1 = 0,   g = C/G,
/// delivered torque about the sensitivity axis M2 = C W alpha2 + G lambda (= G (beta' + alpha1')).
/// State (alpha1, alpha2, i1, i2), i_k = integral of alpha_k (used only when T0 > 0).
struct EmBearingParams {
  double g_rad_s = 10.0;  ///< C/G, precession oscillation frequency (book §5.5.2: 10 1/s)
  double T_s = 0.0;       ///< derivative time constant of W
  double T0_s = 0.0;      ///< integral time constant (0: PD)
};
struct EmBearingRates {
  Eigen::Vector4d derivative;  ///< (alpha1', alpha2', i1', i2')
  double W_alpha1 = 0, W_alpha2 = 0;  ///< W(s) applied to alpha1, alpha2 (for M1 = C W alpha1, M2)
};
/// sensitivity_rate_rad_s (issue 15, a gimbal on a moving base): the gimbal frame's absolute rate about the
/// sensitivity axis, entering the second equation as alpha2' + g W alpha1 = -sensitivity_rate (0 on a fixed base,
/// as (5.2) is written); gimbal_rate_rad_s is then the absolute precession rate about the gimbal axis.
EmBearingRates em_bearing_rates(const EmBearingParams& p, const Eigen::Vector4d& state, double gimbal_rate_rad_s,
                                double rate_cmd_rad_s, double sensitivity_rate_rad_s = 0.0);

/// Gimbal (precession) drive (book §5.4.4, Figs. 5.23–5.24; digest §1.7, G19), all angles at the
/// gearbox output:
///   x1 = lambda - gamma',  T2 x2' + x2 = T3 x1' + x1 (lead/lag; state w = x2 - (T3/T2) x1, w' = (x1 - x2)/T2),
///   z = k |x2| x2 for |x2| <= x*, z* sign x2 beyond (z* = k x*^2; "[kx2] x2" in the OCR, §6 item 7),
///   gamma'' = z - d1 sign gamma' - h eps,   eps = 0 for |delta| <= chi, rho^2 (delta - chi sign delta) beyond,
///   delta = gamma - beta,   beta'' = eps + reaction - d2 sign beta'   (reaction = rho1^2 W alpha1).
/// Dry friction sticks: at zero speed it cancels the driving term up to d1 (d2).
struct GimbalDriveParams {
  double T2_s = 0.5;           ///< corrector denominator (book §5.5.2: 0.5 s)
  double T3_s = 0.5;           ///< corrector numerator (not given in the book; T3 = T2 makes it unity)
  double k = 1e6;              ///< quadratic-law gain (book: 10^6)
  double z_max = 5.0;          ///< z* [1/s^2] (book: 5)
  double d1 = 0.07;            ///< motor dry friction [1/s^2] (book: 0.07)
  double h = 0.045;            ///< dynamic-load coefficient (book: 0.045)
  double d2 = 0.4;             ///< gimbal-axis dry friction [1/s^2] (book: 0.4)
  double rho_rad_s = 100.0;    ///< gear frequency (book: 100 1/s)
  double backlash_rad = 0.0012;  ///< chi, half-width (book: 0.0012 rad)
};
/// The linear zone of the amplifier x* = (z*/k)^(1/2) (digest §1.7: 2.236e-3 for the book's values).
double drive_linear_zone(const GimbalDriveParams& p);
/// The quadratic acceleration law z(x2).
double drive_acceleration_law(const GimbalDriveParams& p, double x2);
/// The backlash spring eps(delta).
double drive_backlash_torque(const GimbalDriveParams& p, double delta_rad);
/// State (w, gamma, gamma', beta, beta'); returns its derivative for the rate command lambda and the
/// rotor reaction term rho1^2 W alpha1 (0 for a rigid rotor).
Eigen::Matrix<double, 5, 1> gimbal_drive_derivative(const GimbalDriveParams& p, const Eigen::Matrix<double, 5, 1>& state,
                                                    double rate_cmd_rad_s, double reaction = 0.0);

/// Power-off free-wheeling gimbal (book §5.2, digest G27): with no drive torque the gimbal obeys
///   I_g (beta'' + h . omega') = h . (-omega x G g) - brake,
/// brake = c beta' |beta'| above the activation rate (the centrifugal brake on the gearbox input shaft).
/// Returns beta''. Throws when gimbal_inertia_kgm2 is 0.
double cmg_freewheel_gimbal_acceleration(const CmgParams& p, double beta_rad, double beta_rate_rad_s, const Vec3& w_B,
                                         const Vec3& w_dot_B = Vec3::Zero(), double brake_coeff = 0.0,
                                         double brake_activation_rad_s = 0.0);

}  // namespace kosmodyn::models::actuators
