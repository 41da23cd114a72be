#pragma once
// Drives and failures of the double-gimbal CMG in the spacecraft assembly (review; docs/cmg.md, "Drives and
// failures of the double-gimbal CMG"). Pure functions over a CmgComponent with an inner gimbal, called from
// the assembly (spacecraft_cmgs.cpp, spacecraft_dgcmg_drive.cpp). Nothing here keeps state.
//
// Frames: B the body; O the outer gimbal, turned from B about a_o (fixed in B) by beta; I the inner gimbal,
// turned from O about a_i (fixed in O; in B, a_i = R(a_o, beta) a_i0) by gamma; R the rotor, spinning about g
// (fixed in I; g = R(a_o, beta) R(a_i0, gamma) g_ref) at a constant speed relative to I, G = I_s Omega. So
//   w_O = w + beta' a_o,   w_I = w_O + gamma' a_i,   w_R = w_I + Omega g.
//
// Which inertias enter. The unit's momentum is J_O w_O + (J_I + J_R) w_I + G g. As the single-gimbal model
// does (spacecraft_cmgs.cpp), the parts (J_O + J_I + J_R) w are taken into the body's J, constant. What is
// left is the gimbals' momentum relative to the body, with two scalar inertias:
//   I_o = the moment of inertia about a_o of everything the outer gimbal turns: the outer frame, the inner
//         frame and the rotor (the cmg's gimbal_inertia); I_i = the moment of inertia about a_i of the inner
//         frame with the rotor (the inner gimbal's gimbal_inertia). Then
//   h = G g + I_o beta' a_o + I_i gamma' a_i.
// I_i gamma' a_i is exact when a_i is a principal axis of the inner frame (the rotor's a_i is one: a_i is
// perpendicular to g, J_R a_i = I_t a_i). I_o beta' a_o takes a_o as a principal axis of the carried assembly
// with a constant moment: it leaves out the rotor's (I_s - I_t)(a_o.g) beta' g, a_o.g = -+sin gamma, which is
// zero at gamma = 0 and small where the lock guard keeps gamma; it is a model of this library, not the book's.
// Its body-axes derivative (d a_o/dt = 0, d a_i/dt = beta' a_o x a_i, dg/dt = beta' a_o x g + gamma' a_i x g):
//   dh/dt = G (beta' a_o x g + gamma' a_i x g) + I_o beta'' a_o + I_i (gamma'' a_i + gamma' beta' a_o x a_i),
// and the body gets -dh/dt - w x h (spacecraft_system.cpp body_acceleration_B): the drives' torques act
// between the body and the gimbals, so C_IB (J w + h) stays an invariant whatever beta'' and gamma'' are.
//
// Drives: each gimbal either ideal (it follows its latched rate exactly; its inertia must be 0) or a rate
// loop of time constant T, beta'' = (lambda_o - beta')/T_o, gamma'' = (lambda_i - gamma')/T_i: a loop that
// cancels its load (the gyroscopic torque on the gimbal and the base's motion), as the single gimbal's
// rate_loop. The book's drive (§5.4.4) is not offered: the book gives no double-gimbal drive data.
// Failures: Stop per gimbal (the gimbal locks; its relative momentum goes to the body).
#include <Eigen/Core>

#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"

namespace kosmodyn::sim::spacecraft {

/// The library's DGCMG parameters (models/actuators/cmg.hpp) of a cmg with an inner gimbal: G, the rate
/// limit, the outer axis a_o (the cmg's gimbal_axis), a_i0 and g_ref. One definition for the ideal path
/// (spacecraft_cmgs.cpp) and the driven one (spacecraft_dgcmg_drive.cpp).
models::actuators::DgcmgParams dgcmg_params(const CmgComponent& c);

/// The gimbal rates and accelerations of one DGCMG [rad/s, rad/s^2].
struct DgcmgGimbalMotion {
  double outer_rate = 0.0, inner_rate = 0.0, outer_accel = 0.0, inner_accel = 0.0;
};
/// h = G g + I_o beta' a_o + I_i gamma' a_i and its body-axes derivative dh/dt (the formulas above).
void dgcmg_momentum_with_gimbals(const CmgComponent& c, double beta_rad, double gamma_rad, const DgcmgGimbalMotion& m, Vec3& h_B,
                                 Vec3& h_dot_B);
/// The rate loop's acceleration (lambda - rate)/T [rad/s^2].
inline double dgcmg_rate_loop_accel(double command_rad_s, double rate_rad_s, double T_s) { return (command_rad_s - rate_rad_s) / T_s; }
/// The model's checks of a DGCMG's drives and failures (throws std::invalid_argument naming the cmg).
void validate_dgcmg_drives(const CmgComponent& c);
/// Whether either gimbal of the DGCMG has a drive model (a rate state).
inline bool dgcmg_driven(const CmgComponent& c) { return c.drive != CmgDriveModel::Ideal || c.inner.drive != CmgDriveModel::Ideal; }

}  // namespace kosmodyn::sim::spacecraft
