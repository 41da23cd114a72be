#pragma once
// Rotations for kosmodyn: one documented convention, used everywhere.
//
// Convention (docs/conventions.md):
//  * Quaternions are Hamilton (i*j = k), stored SCALAR FIRST: q = (q0, q1, q2, q3) = (w, x, y, z).
//  * q_BI is the attitude of frame B relative to frame I. Its direction-cosine matrix C_BI
//    takes I components to B components: v_B = C_BI * v_I (a passive, "frame" matrix, the
//    book's matrix A of §2.2.1, rows = body axes in I components).
//  * C_BI(q) = (q0^2 - |qv|^2) I + 2 qv qv^T - 2 q0 [qv x].
//  * Composition: q_CI = q_BI (x) q_CB  <->  C_CI = C_CB * C_BI.
//  * Kinematics: dq_BI/dt = 0.5 * q_BI (x) (0, w_BI_B);  dC_BI/dt = -[w_BI_B x] C_BI.
//    The paper's Euler-Poisson form eq. (18), de/dt = w x e for each body axis e in inertial
//    components, is the transpose of the DCM form and is the same equation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace kosmodyn::math {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Vector4d;  // scalar first: (w, x, y, z)

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
Mat3 skew(const Vec3& a);
/// Inverse of skew for a (near-)skew matrix: the axial vector of 0.5 (M - M^T).
Vec3 unskew(const Mat3& m);

/// Angle wrapping.
double wrap_pi(double angle_rad);      ///< to (-pi, pi]
double wrap_two_pi(double angle_rad);  ///< to [0, 2 pi)

// ---- quaternions (scalar first, Hamilton) ---------------------------------------------------
Quat quat_identity();
Quat quat_multiply(const Quat& a, const Quat& b);  ///< Hamilton product a (x) b
Quat quat_conjugate(const Quat& q);
Quat quat_normalized(const Quat& q);
/// q with non-negative scalar part (q and -q are the same attitude).
Quat quat_canonical(const Quat& q);
/// Rotation of frame B relative to I by angle about a unit axis (axis in I = B components).
Quat quat_from_axis_angle(const Vec3& axis_unit, double angle_rad);
/// Rotation vector (axis * angle) of q, angle in [0, pi].
Vec3 rotation_vector_from_quat(const Quat& q);
/// dq/dt = 0.5 q (x) (0, w_B).
inline Quat quat_derivative(const Quat& q, const Vec3& w_B) {
  Quat r;
  r[0] = -0.5 * (q[1] * w_B[0] + q[2] * w_B[1] + q[3] * w_B[2]);
  r[1] = 0.5 * (q[0] * w_B[0] + q[2] * w_B[2] - q[3] * w_B[1]);
  r[2] = 0.5 * (q[0] * w_B[1] + q[3] * w_B[0] - q[1] * w_B[2]);
  r[3] = 0.5 * (q[0] * w_B[2] + q[1] * w_B[1] - q[2] * w_B[0]);
  return r;
}
/// Shortest angle between two attitudes [rad].
double quat_angle_between(const Quat& a, const Quat& b);

// ---- direction-cosine matrices ----------------------------------------------------------------
/// Written out per element (inline): it sits in every attitude right-hand side, where the
/// expression form with a skew matrix cost about 20 ns.
inline Mat3 dcm_from_quat(const Quat& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const double s00 = q0 * q0, s11 = q1 * q1, s22 = q2 * q2, s33 = q3 * q3;
  const double q01 = q0 * q1, q02 = q0 * q2, q03 = q0 * q3, q12 = q1 * q2, q13 = q1 * q3, q23 = q2 * q3;
  // element by element: Eigen's comma initializer kept the function out of line
  Mat3 C;
  C(0, 0) = s00 + s11 - s22 - s33;
  C(0, 1) = 2.0 * (q12 + q03);
  C(0, 2) = 2.0 * (q13 - q02);
  C(1, 0) = 2.0 * (q12 - q03);
  C(1, 1) = s00 - s11 + s22 - s33;
  C(1, 2) = 2.0 * (q23 + q01);
  C(2, 0) = 2.0 * (q13 + q02);
  C(2, 1) = 2.0 * (q23 - q01);
  C(2, 2) = s00 - s11 - s22 + s33;
  return C;
}
/// Shepperd's method: numerically stable for every attitude; result has q0 >= 0.
Quat quat_from_dcm(const Mat3& C_BI);
/// dC/dt = -[w x] C.
Mat3 dcm_derivative(const Mat3& C_BI, const Vec3& w_BI_B);
/// Largest entry of |C^T C - I|: the orthonormality defect.
double dcm_orthonormality_error(const Mat3& C);

/// Re-orthonormalisation by the minimal correction (paper §5 cites Shilov, ref. [27], for a
/// correction "minimising the corrective additions"). The nearest rotation in the Frobenius
/// norm is the orthogonal polar factor of C; we reach it by the Newton-Schulz / Bjorck-Bowie
/// iteration C <- C (3 I - C^T C) / 2, which converges quadratically when |C^T C - I| < 1
/// (always the case for drift from integration). Returns the number of iterations used.
struct OrthonormalizeResult {
  Mat3 C;
  int iterations = 0;
  double final_error = 0.0;
};
OrthonormalizeResult orthonormalize(const Mat3& C, double tol = 1e-15, int max_iterations = 20);

// ---- elementary passive rotations and angle sequences (book §2.2.1) -------------------------
/// Passive (frame) rotation about body axis 1, 2 or 3 by angle: the book's A_phi (axis 1),
/// A_psi (axis 2), A_theta (axis 3) with the corrected first row of A_phi (digest book_ch2 §5.6).
Mat3 passive_rotation(int axis, double angle_rad);

/// A Tait-Bryan sequence of three distinct body axes (1-based), applied in order:
/// frame 0 -> (axis a0, angle 0) -> (axis a1, angle 1) -> (axis a2, angle 2) -> body.
/// C = R(a2, angle2) R(a1, angle1) R(a0, angle0).
struct AxisSequence {
  std::array<int, 3> axes;
};
inline constexpr AxisSequence kSeq123{{1, 2, 3}};
inline constexpr AxisSequence kSeq321{{3, 2, 1}};
inline constexpr AxisSequence kSeq313{{3, 1, 3}};

Mat3 dcm_from_angles(const AxisSequence& seq, const Vec3& angles_rad);
/// Inverse of dcm_from_angles for Tait-Bryan (three distinct axes) and proper Euler
/// (first == last) sequences. The middle angle is in [-pi/2, pi/2] (Tait-Bryan) or [0, pi]
/// (proper Euler). At the singular middle angle the first angle is set to zero.
Vec3 angles_from_dcm(const AxisSequence& seq, const Mat3& C);
/// Body rate from angle rates: w_B = sum over rotations of the angle rate about its axis,
/// carried to the body frame. Exact, with no small-angle approximation.
Vec3 body_rate_from_angle_rates(const AxisSequence& seq, const Vec3& angles_rad, const Vec3& angle_rates);
/// Angle rates from body rate (book eq. (2.7) generalised). Throws std::domain_error at the
/// singular configuration (|det| < 1e-12).
Vec3 angle_rates_from_body_rate(const AxisSequence& seq, const Vec3& angles_rad, const Vec3& w_B);

// The book's two named angle sets. Both are the 1-2-3 sequence; only the names differ.
//  * book §2.2 ("Krylov angles"): phi (roll) about x, psi (yaw) about y1, theta (pitch) about z2:
//    A = A_theta A_psi A_phi.
//  * book Ex. 2.8 ("Meteor-M"):  phi (roll) about x, theta (pitch) about y1, psi (yaw) about z2:
//    A = A_psi A_theta A_phi.
struct KrylovAngles {  // book §2.2
  double roll_phi = 0, yaw_psi = 0, pitch_theta = 0;
};
struct MeteorAngles {  // book Ex. 2.8
  double roll_phi = 0, pitch_theta = 0, yaw_psi = 0;
};
Mat3 dcm_from_krylov(const KrylovAngles& a);
KrylovAngles krylov_from_dcm(const Mat3& A);
Mat3 dcm_from_meteor(const MeteorAngles& a);
MeteorAngles meteor_from_dcm(const Mat3& A);

/// Book eq. (2.6)/(2.14) in its exact form (digest book_ch2 §2.2.2): body rate from the
/// Krylov angle rates relative to an orbital frame that rotates at omega0 about -z0.
Vec3 body_rate_from_krylov_rates_orbital(const KrylovAngles& a, const Vec3& rates_phi_psi_theta, double omega0);

}  // namespace kosmodyn::math
