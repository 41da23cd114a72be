#pragma once
// Attitude determination (issue 13, "Attitude determination"; digest book_ch1 S17): flight-software
// algorithms as pure functions on plain fixed-size data (design.md, control/). The flight-software
// module of the spacecraft assembly keeps a MekfState in its discrete state and calls these at its
// ticks; nothing here allocates (tests/estimation checks it with an allocation counter).
//
// Conventions (docs/conventions.md): Hamilton quaternions, scalar first, q_BI takes inertial to body
// components, C_BI = math::dcm_from_quat(q_BI), measured directions b_B = C_BI r_I.
//
// * Static solutions from vector measurements (Wahba's problem, loss L(C) = 1/2 sum w_i |b_i - C r_i|^2):
//   TRIAD (Black 1964; Shuster & Oh 1981), Davenport's q-method (the eigenvector of the largest
//   eigenvalue of the 4x4 K matrix), QUEST (Shuster & Oh, J. Guidance Control 4 (1981) 70-77: Newton
//   on the characteristic equation of K, then the optimal quaternion by the adjugate, with sequential
//   rotations of the reference frame near 180 deg), and the covariance of the optimal attitude error
//   (Shuster's P = (sum w_i (I - b_i b_i^T))^-1 when w_i = 1/sigma_i^2).
// * Gyro propagation (S17: "integrate the kinematic equations with the gyro rates in the on-board
//   computer", book §1.4 L386): the exact discrete step q_(k+1) = q_k (x) exp(w dt / 2) for a rate held
//   over dt, and a two-sample step for a rate linear over dt (with the coning term). The book gives no
//   correction scheme of its own (digest book_ch1 §3.5, book_ch3_4 §2.1: strapdown units "corrected by
//   star trackers", no equations); the correction implemented here is the MEKF below.
// * The multiplicative extended Kalman filter (Lefferts, Markley & Shuster, J. Guidance 5 (1982)
//   417-429; Markley & Crassidis, Fundamentals of Spacecraft Attitude Determination and Control,
//   Springer 2014, ch. 6): the true attitude is q_BI = q_hat (x) dq(dtheta), dtheta a small rotation
//   vector in body axes; state x = (dtheta_B, dbias_B), bias = gyro bias in body axes. Gyro model
//   w_meas = w + bias + eta_v, bias' = eta_u (angle random walk sigma_v [rad/sqrt(s)], rate random walk
//   sigma_u [rad/s/sqrt(s)]). Error dynamics dtheta' = -[w_hat x] dtheta - dbias - eta_v, dbias' = eta_u.
//   Propagation with the exact transition and the exact discrete process noise for a rate held over dt
//   (closed forms derived in docs/estimation.md; with w_hat = 0 they reduce to the Farrenkopf form);
//   updates with unit-vector measurements and with a star-tracker quaternion; Joseph-form covariance
//   update; the error is reset into the quaternion after every update.
#include <Eigen/Core>
#include <span>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Quat;
using math::Vec3;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

// ---- static solutions from vector measurements ---------------------------------------------------

/// TRIAD: C_BI from two non-parallel direction pairs (b_i measured in body axes, r_i the same
/// directions in inertial axes). The first pair is matched exactly (C_BI r1 = b1 after normalising),
/// the second only in the plane of the two. Throws std::domain_error for (near-)parallel pairs
/// (|b1 x b2| or |r1 x r2| < 1e-12 after normalising) or zero vectors.
Mat3 triad(const Vec3& b1_B, const Vec3& b2_B, const Vec3& r1_I, const Vec3& r2_I);

struct WahbaSolution {
  Quat q_BI = math::quat_identity();  ///< the optimal attitude (q0 >= 0)
  double lambda_max = 0.0;            ///< the largest eigenvalue of K (= the maximal gain)
  double loss = 0.0;                  ///< Wahba's loss at the solution, 1/2 sum w_i |b_i - C r_i|^2
  int iterations = 0;                 ///< Newton iterations (QUEST), 0 for the q-method
};

/// Davenport's K matrix in the scalar-first ordering, from B = sum w_i b_i r_i^T (with the inputs
/// normalised to unit length): K = [[sigma, z^T], [z, S - sigma I]], sigma = tr B, S = B + B^T,
/// z = sum w_i b_i x r_i. The gain tr(C_BI(q) B^T) = q^T K q.
Eigen::Matrix4d davenport_k_matrix(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I);

/// The q-method: the eigenvector of K's largest eigenvalue (Eigen::SelfAdjointEigenSolver, fixed 4x4).
/// At least two non-parallel directions (else the attitude is not unique and the result arbitrary).
/// Throws std::invalid_argument when the spans' sizes differ, are < 1, or a weight is not > 0.
WahbaSolution davenport_q(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I);

/// QUEST: Newton's method on K's characteristic polynomial from lambda = sum w_i (until the step is
/// below tol * lambda, at most max_iterations), then the optimal quaternion from the adjugate of
/// (lambda I - K). That vector's norm is |p'(lambda) q0|; when it says |q0| < 0.5 (a rotation beyond
/// 120 deg, where the form loses accuracy and vanishes at 180 deg), the reference frame is rotated by
/// 180 deg about the inertial axis that makes it largest (Shuster's sequential rotations) and the
/// result rotated back.
WahbaSolution quest(std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I,
                    double tol = 1e-15, int max_iterations = 50);

/// Wahba's loss 1/2 sum w_i |b_i - C_BI r_i|^2 (inputs normalised).
double wahba_loss(const Mat3& C_BI, std::span<const double> weights, std::span<const Vec3> b_B, std::span<const Vec3> r_I);

/// Covariance [rad^2] of the optimal attitude's error rotation vector (body axes) for measurements
/// b_i with isotropic noise of variance sigma_unit^2 / w_i perpendicular to b_i (Shuster's QUEST
/// measurement model): P = sigma_unit^2 (sum w_i (I - b_i b_i^T))^-1. With w_i = 1/sigma_i^2 use
/// sigma_unit = 1. Throws std::domain_error when the information matrix is singular (one direction).
Mat3 wahba_covariance_B(std::span<const double> weights, std::span<const Vec3> b_B, double sigma_unit_rad = 1.0);

// ---- gyro propagation (S17) ----------------------------------------------------------------------

/// exp of a rotation vector phi (body axes): (cos(|phi|/2), sin(|phi|/2) phi/|phi|), with the series
/// of sin(x)/x at small |phi| (no division by zero). The inverse of math::rotation_vector_from_quat.
Quat quat_from_rotation_vector(const Vec3& phi);

/// The exact solution of q' = 1/2 q (x) (0, w_B) for w_B constant over dt:
/// q(t + dt) = q (x) exp(w_B dt) (w_B dt taken as a rotation vector), renormalised.
Quat propagate_quat_constant_rate(const Quat& q_BI, const Vec3& w_B, double dt_s);

/// A rate going linearly from w0_B to w1_B over dt (first-order hold between two gyro samples): the
/// rotation vector phi = (w0 + w1) dt / 2 + (w0 dt) x (w1 dt) / 12 (the third-order solution of
/// Bortz's equation, the "two-sample" coning correction), then q (x) exp(phi).
Quat propagate_quat_linear_rate(const Quat& q_BI, const Vec3& w0_B, const Vec3& w1_B, double dt_s);

// ---- multiplicative extended Kalman filter ------------------------------------------------------

/// The gyro noise the filter assumes (body axes, the same on every axis).
struct GyroNoiseModel {
  double arw_rad_sqrt_s = 0.0;      ///< sigma_v: angle random walk [rad/sqrt(s)]
  double rrw_rad_s_sqrt_s = 0.0;    ///< sigma_u: rate random walk [rad/s/sqrt(s)]
};

/// Everything the filter remembers: fixed size, plain data.
struct MekfState {
  double t_s = 0.0;                   ///< time of the estimate
  Quat q_BI = math::quat_identity();  ///< the attitude estimate q_hat
  Vec3 bias_B = Vec3::Zero();         ///< the gyro-bias estimate [rad/s]
  Mat6 P = Mat6::Identity();          ///< covariance of (dtheta_B [rad], dbias_B [rad/s])
};

/// Initial state: P = diag(sigma_attitude^2 I, sigma_bias^2 I).
MekfState mekf_initialize(const Quat& q_BI, const Vec3& bias_B, double sigma_attitude_rad, double sigma_bias_rad_s,
                          double t_s = 0.0);

/// The error-state transition Phi and discrete process noise Q over dt for an estimated rate w_hat_B
/// held constant (phi = w_hat dt, theta = |phi|, X = [phi x]):
///   Phi11 = I - (sin th/th) X + ((1 - cos th)/th^2) X^2           (= C(phi), the rotation over dt)
///   Phi12 = -dt (I - ((1 - cos th)/th^2) X + ((th - sin th)/th^3) X^2),   Phi21 = 0,  Phi22 = I
///   Q11 = sigma_v^2 dt I + sigma_u^2 dt^3 (I/3 + ((th^3/3 - 2 th + 2 sin th)/th^5) X^2)
///   Q12 = -sigma_u^2 dt^2 (I/2 - ((th - sin th)/th^3) X + ((th^2/2 - 1 + cos th)/th^4) X^2)
///   Q22 = sigma_u^2 dt I
/// (the integral of Phi(s) G Qc G^T Phi(s)^T over [0, dt], exact; series below th = 0.1).
struct MekfTransition {
  Mat6 Phi;
  Mat6 Q;
};
MekfTransition mekf_transition(const GyroNoiseModel& noise, const Vec3& w_hat_B, double dt_s);

/// Propagates over dt with the gyro's measured rate w_meas_B held over the interval:
/// w_hat = w_meas - bias, q <- q (x) exp(w_hat dt), P <- Phi P Phi^T + Q, t += dt. Throws
/// std::invalid_argument for dt < 0 or non-finite input.
void mekf_propagate(const GyroNoiseModel& noise, MekfState& s, const Vec3& w_meas_B, double dt_s);

/// The rate estimate w_meas - bias [rad/s].
inline Vec3 mekf_rate_estimate_B(const MekfState& s, const Vec3& w_meas_B) { return w_meas_B - s.bias_B; }

/// What one measurement update saw (for gating and for the NIS check).
struct MekfInnovation {
  Vec3 residual = Vec3::Zero();  ///< measured minus predicted
  Mat3 S = Mat3::Zero();         ///< its covariance H P H^T + R
  double nis = 0.0;              ///< residual^T S^-1 residual (chi-square, 2 dof for a unit vector, 3 for a quaternion)
};

/// The general update with a residual y = H x + v, v ~ N(0, R): K = P H^T S^-1, x = K y,
/// P <- (I - K H) P (I - K H)^T + K R K^T (Joseph form), then the reset q <- q (x) exp(dtheta),
/// bias <- bias + dbias. S must be positive definite (throws std::domain_error otherwise).
MekfInnovation mekf_update(MekfState& s, const Vec3& residual, const Mat36& H, const Mat3& R);

/// A unit-vector measurement: b_meas_B = C_BI r_I with noise of std sigma [rad] perpendicular to it
/// (sun sensor, magnetometer direction, star direction). Predicted b = C_hat r, H = [[b x], 0],
/// R = sigma^2 I (the component along b is not observed: H has no component there).
MekfInnovation mekf_update_vector(MekfState& s, const Vec3& b_meas_B, const Vec3& r_I, double sigma_rad);

/// A star-tracker attitude q_meas_BI whose error is a rotation vector e in camera axes, e ~ N(0,
/// diag(sigma_S^2)) (models/sensors/star_tracker.hpp: C_meas = C_SB^T C(e) C_SB C_BI), camera C_SB.
/// Residual = the rotation vector of q_hat^* (x) q_meas, H = [I, 0], R = C_SB^T diag(sigma_S^2) C_SB.
MekfInnovation mekf_update_star_tracker(MekfState& s, const Quat& q_meas_BI, const Mat3& C_SB, const Vec3& sigma_S_rad);

/// Normalised estimation error squared of the attitude part: dtheta^T P11^-1 dtheta with dtheta the
/// rotation vector of q_hat^* (x) q_true (body axes); and of the bias part.
double mekf_attitude_nees(const MekfState& s, const Quat& q_true_BI);
double mekf_bias_nees(const MekfState& s, const Vec3& bias_true_B);

}  // namespace kosmodyn::control
