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

}  // namespace kosmodyn::models::actuators
