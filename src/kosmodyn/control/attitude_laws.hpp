#pragma once
// Flight-software laws of the attitude loops, as pure functions: measurements in, commands out
// (design.md, control/). The spacecraft assembly (sim/spacecraft/) calls them at its ticks and
// keeps their memory in its discrete state.
#include <Eigen/Core>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

/// Attitude error of the body B relative to a commanded frame C, from their DCMs: the vector part
/// of q_BC taken with q0 >= 0, doubled (= the rotation vector to first order, exact sign
/// everywhere: it never flips at 180 deg because q0 >= 0 picks the short way).
Vec3 attitude_error_B(const Mat3& C_BI, const Mat3& C_CI);

/// Three-axis quaternion-error PD (beyond the book's single-axis loops of §4.5.1, which it reduces
/// to per axis for small errors):
///   M = -Kp e - Kd (w_B - w_C_B) + feed_forward_B
/// with e = attitude_error_B, w_C_B the commanded frame's rate in body axes. Gains per body axis.
Vec3 quaternion_pd_torque_B(const Vec3& kp, const Vec3& kd, const Vec3& error_B, const Vec3& rate_error_B,
                            const Vec3& feed_forward_B);

/// Minimum-norm distribution of a body torque over n wheels with unit axes (columns of A, 3 x n):
/// m = A^T (A A^T)^-1 M (book §4.6.1 (4.8), with the digest's correction §7 item 13); m_i is the
/// control torque of wheel i on the body. pinv = A^T (A A^T)^-1 is precomputed (n x 3).
/// When a wheel's |m_i| would exceed its limit, the whole vector is scaled down by the same
/// factor so the torque direction is kept. m must be preallocated (n); no allocation.
void distribute_minimum_norm(const Eigen::MatrixXd& pinv, const Vec3& M_B, const Eigen::VectorXd& limit_Nm,
                             Eigen::Ref<Eigen::VectorXd> m);

/// A3 of digest book_ch3_4 (§4.5.3): M = -k (phi + integral/T - R Omega), with the integral of phi
/// kept by the caller. Omega is the wheel speed whose momentum I_M Omega lies along +axis.
inline double tachometric_torque(double k, double T_s, double R_s, double phi, double phi_integral, double Omega) {
  return -k * (phi + phi_integral / T_s - R_s * Omega);
}

/// Rest-to-rest slew profile about a fixed axis (book §4.7, §3.5): trapezoidal rate with
/// acceleration eps up to the coast rate w_n, coast, and symmetric braking; it becomes the
/// bang-bang (triangle) profile when the angle is too small to reach w_n. Angle, rate and
/// acceleration at time tau since the start (0 before, the final angle after). Right-continuous:
/// at a corner (the start, the end of spin-up, the start of braking) it gives the segment that
/// begins there, the value a sampled module holds over the next period.
struct SlewProfile {
  double angle_rad = 0.0, max_rate_rad_s = 0.0, accel_rad_s2 = 0.0;
};
struct SlewSample {
  double angle = 0.0, rate = 0.0, accel = 0.0;
};
SlewSample slew_sample(const SlewProfile& p, double tau_s);
/// Duration of the slew [s].
double slew_duration_s(const SlewProfile& p);

}  // namespace kosmodyn::control
