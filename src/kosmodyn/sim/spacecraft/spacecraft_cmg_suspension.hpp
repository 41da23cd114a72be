#pragma once
// The CMG rotor on a compliant suspension in the spacecraft assembly (issue 15, G17 and G18; digest
// reference/book_ch5.md §1.5, §1.6, V3): pure functions over a CmgComponent and its tilt state, called
// from the assembly's right-hand side (spacecraft_cmgs.cpp). Nothing here keeps state.
//
// Frames. The gimbal triad at angle beta: g (nominal rotor direction, cmg_spin_direction_B), h (gimbal
// axis), s = g x h (the sensitivity axis, = the torque direction m of cmg_torque_direction_B; the book's
// Ox1, Oy1 = g, Oz1 = h). The rotor tilts relative to the gimbal by the small angles alpha1 (about h) and
// alpha2 (about s) (book §5.4.2), so its spin axis is
//     g_t = g - alpha1 s + alpha2 h      (rotation alpha1 about h: h x g = -s; alpha2 about s: s x g = h)
// and its momentum, taken with the assembly's convention that the rotor's transverse inertia I3 about the
// body's own rotation is part of the body's J (spacecraft_cmgs.cpp), is
//     h_r = G g_t + I3 (alpha1' h + alpha2' s).
//
// Rotor equations. The rotor's absolute momentum changes by the suspension's torque only. The gimbal frame
// turns at Omega_g = w + beta' h, so d/dt|inertial (G g_t) = G (-alpha1' s + alpha2' h) + Omega_g x G g_t;
// projected on h and s (to first order in the tilt):
//     I3 alpha1'' + G alpha2' + G (w.s + alpha1 w.g)           = tau_h
//     I3 alpha2'' - G alpha1' - G (w.h + beta' - alpha2 w.g)   = tau_s
// which on a fixed base are book §5.4.2's I3 alpha1'' + G alpha2' = -C1 alpha1, I3 alpha2'' - G alpha1' =
// -C1 alpha2. The fixed-base part comes from the library (models/actuators/cmg.hpp):
//  * elastic: tau = -C1 alpha - D alpha'; rotor_suspension_derivative (Fig. 5.18, rho1 = (C1/I3)^(1/2),
//    nu = G/I3) plus the base-motion terms -nu (w.s + alpha1 w.g), +nu (w.h + beta' - alpha2 w.g) and the
//    damper -(D/I3) alpha';
//  * em_bearing (I3 -> 0, the precession-only model (5.2) as corrected in digest §6 item 6, g = C/G):
//    em_bearing_rates with the absolute precession rate w.h + beta' - alpha2 w.g as its beta', the latched
//    command lambda as its feedforward G lambda, and w.s + alpha1 w.g as its sensitivity-axis base rate.
//
// Reaction. The suspension's torque on the rotor is -tau on the gimbal; its gimbal-axis part is the load
// on a dynamic gimbal drive (C1 alpha1 + D alpha1', or C W alpha1 = the book's rho1^2 W alpha1 per unit
// I_g), in place of the rigid rotor's h.(-w x G g) (which it equals in a steady state). The body takes
// -dh_r/dt - w x h_r (spacecraft_system.cpp body_acceleration_B) with the body-axes derivative
//     dh_r/dt = G (-(beta' + alpha1') s - alpha1 beta' g + alpha2' h) + I3 (alpha1'' h + alpha2'' s + alpha2' beta' g)
// (dg/dt = -beta' s, ds/dt = beta' g in body axes), so C_IB (J w + h) is an invariant whatever the rotor does.
#include <Eigen/Core>

#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"

namespace kosmodyn::sim::spacecraft {

/// The tilt state of a suspended rotor, in the library's own layout: elastic (alpha1, alpha1', alpha2,
/// alpha2') as rotor_suspension_derivative; em_bearing (alpha1, alpha2, i1, i2) as em_bearing_rates
/// (i_k = integral of alpha_k, used by a PID regulator).
inline constexpr int kCmgTiltStates = 4;

/// Throws std::invalid_argument naming the cmg when a suspension's parameters are not usable: elastic needs
/// I3 > 0, C1 > 0, D >= 0; em_bearing C > 0, T >= 0, T0 >= 0 (all finite); either needs a constant-speed
/// single-gimbal CMG (no variable-speed rotor, no inner gimbal). A rigid rotor passes.
void validate_cmg_suspension(const CmgComponent& c);

/// The tilt state at t = 0 (the scenario's initial tilt and tilt rate; the integrals start at 0).
Eigen::Vector4d cmg_suspension_initial_state(const CmgComponent& c);

/// (alpha1, alpha2) from the tilt state [rad].
Eigen::Vector2d cmg_suspension_tilt(const CmgComponent& c, const Eigen::Vector4d& tilt);

/// h_r = G g_t + I3 (alpha1' h + alpha2' s) [N m s, body axes].
Vec3 cmg_suspended_momentum_B(const CmgComponent& c, double beta_rad, const Eigen::Vector4d& tilt);

struct CmgSuspensionRates {
  Eigen::Vector4d tilt_dot = Eigen::Vector4d::Zero();  ///< the tilt state's derivative
  Vec3 h_B = Vec3::Zero();      ///< h_r
  Vec3 h_dot_B = Vec3::Zero();  ///< dh_r/dt in body axes
  double gimbal_load_Nm = 0.0;  ///< the rotor's torque on the gimbal about h
};
/// The suspended rotor's rates at gimbal angle beta, gimbal rate beta' (relative to the body), latched
/// rate command lambda (the bearing's feedforward) and body rate w_B.
CmgSuspensionRates cmg_suspension_rates(const CmgComponent& c, double beta_rad, double beta_rate_rad_s, double rate_cmd_rad_s,
                                        const Eigen::Vector4d& tilt, const Vec3& w_B);

}  // namespace kosmodyn::sim::spacecraft
