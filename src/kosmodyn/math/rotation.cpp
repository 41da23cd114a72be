#include "kosmodyn/math/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kosmodyn::math {

Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Vec3 unskew(const Mat3& m) {
  return Vec3(0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1)));
}

double wrap_pi(double a) {
  double w = std::remainder(a, kTwoPi);  // in [-pi, pi]
  if (w <= -kPi) w += kTwoPi;
  return w;
}

double wrap_two_pi(double a) {
  double w = std::fmod(a, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  if (w >= kTwoPi) w -= kTwoPi;
  return w;
}

Quat quat_identity() { return Quat(1.0, 0.0, 0.0, 0.0); }

Quat quat_multiply(const Quat& a, const Quat& b) {
  const double a0 = a[0], b0 = b[0];
  const Vec3 av = a.tail<3>(), bv = b.tail<3>();
  Quat r;
  r[0] = a0 * b0 - av.dot(bv);
  r.tail<3>() = a0 * bv + b0 * av + av.cross(bv);
  return r;
}

Quat quat_conjugate(const Quat& q) { return Quat(q[0], -q[1], -q[2], -q[3]); }

Quat quat_normalized(const Quat& q) {
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw std::domain_error("quaternion of zero or non-finite norm");
  return q / n;
}

Quat quat_canonical(const Quat& q) { return q[0] < 0.0 ? Quat(-q) : q; }

Quat quat_from_axis_angle(const Vec3& axis, double angle) {
  const double n = axis.norm();
  if (!(n > 0.0)) throw std::domain_error("rotation axis of zero length");
  Quat q;
  q[0] = std::cos(0.5 * angle);
  q.tail<3>() = std::sin(0.5 * angle) * axis / n;
  return q;
}

Vec3 rotation_vector_from_quat(const Quat& q_in) {
  const Quat q = quat_canonical(quat_normalized(q_in));
  const double s = q.tail<3>().norm();
  if (s < 1e-300) return Vec3::Zero();
  const double angle = 2.0 * std::atan2(s, q[0]);
  return q.tail<3>() * (angle / s);
}


double quat_angle_between(const Quat& a, const Quat& b) {
  const double d = std::abs(quat_normalized(a).dot(quat_normalized(b)));
  // 2 acos(|d|) loses precision near 0; use the atan2 form with the vector part of a* (x) b.
  const Quat e = quat_multiply(quat_conjugate(quat_normalized(a)), quat_normalized(b));
  return 2.0 * std::atan2(e.tail<3>().norm(), std::min(1.0, d));
}


Quat quat_from_dcm(const Mat3& C) {
  // Shepperd (1978): pick the largest of 4 q_i^2 to divide by. With C = C_BI (passive),
  // C(1,2) - C(2,1) = 4 q0 q1, etc. (signs follow from C = ... - 2 q0 [v x]).
  const double tr = C.trace();
  const double d[4] = {tr, C(0, 0), C(1, 1), C(2, 2)};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (d[i] > d[k]) k = i;
  Quat q;
  if (k == 0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4 q0
    q[0] = 0.25 * s;
    q[1] = (C(1, 2) - C(2, 1)) / s;
    q[2] = (C(2, 0) - C(0, 2)) / s;
    q[3] = (C(0, 1) - C(1, 0)) / s;
  } else if (k == 1) {
    const double s = 2.0 * std::sqrt(1.0 + 2.0 * C(0, 0) - tr);  // 4 q1
    q[0] = (C(1, 2) - C(2, 1)) / s;
    q[1] = 0.25 * s;
    q[2] = (C(0, 1) + C(1, 0)) / s;
    q[3] = (C(0, 2) + C(2, 0)) / s;
  } else if (k == 2) {
    const double s = 2.0 * std::sqrt(1.0 + 2.0 * C(1, 1) - tr);  // 4 q2
    q[0] = (C(2, 0) - C(0, 2)) / s;
    q[1] = (C(0, 1) + C(1, 0)) / s;
    q[2] = 0.25 * s;
    q[3] = (C(1, 2) + C(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + 2.0 * C(2, 2) - tr);  // 4 q3
    q[0] = (C(0, 1) - C(1, 0)) / s;
    q[1] = (C(0, 2) + C(2, 0)) / s;
    q[2] = (C(1, 2) + C(2, 1)) / s;
    q[3] = 0.25 * s;
  }
  return quat_canonical(q / q.norm());
}

Mat3 dcm_derivative(const Mat3& C, const Vec3& w_B) { return -skew(w_B) * C; }

double dcm_orthonormality_error(const Mat3& C) {
  return (C.transpose() * C - Mat3::Identity()).cwiseAbs().maxCoeff();
}

OrthonormalizeResult orthonormalize(const Mat3& C_in, double tol, int max_iterations) {
  OrthonormalizeResult r{C_in, 0, dcm_orthonormality_error(C_in)};
  if (r.final_error >= 1.0) throw std::domain_error("orthonormalize: matrix too far from a rotation (|C^T C - I| >= 1)");
  while (r.final_error > tol && r.iterations < max_iterations) {
    r.C = 0.5 * r.C * (3.0 * Mat3::Identity() - r.C.transpose() * r.C);
    ++r.iterations;
    r.final_error = dcm_orthonormality_error(r.C);
  }
  return r;
}

Mat3 passive_rotation(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  switch (axis) {
    case 1: m << 1, 0, 0, 0, c, s, 0, -s, c; break;   // book A_phi (first row corrected)
    case 2: m << c, 0, -s, 0, 1, 0, s, 0, c; break;   // book A_psi
    case 3: m << c, s, 0, -s, c, 0, 0, 0, 1; break;   // book A_theta
    default: throw std::invalid_argument("passive_rotation: axis must be 1, 2 or 3, got " + std::to_string(axis));
  }
  return m;
}

namespace {
void check_sequence(const AxisSequence& seq) {
  for (int a : seq.axes)
    if (a < 1 || a > 3) throw std::invalid_argument("axis sequence entries must be 1, 2 or 3");
  if (seq.axes[0] == seq.axes[1] || seq.axes[1] == seq.axes[2])
    throw std::invalid_argument("axis sequence: consecutive axes must differ");
}
Vec3 unit(int axis) { return Vec3::Unit(axis - 1); }
// Matrix whose columns carry each angle rate to the body frame: w_B = K(angles) * rates.
Mat3 rate_matrix(const AxisSequence& seq, const Vec3& ang) {
  const Mat3 R1 = passive_rotation(seq.axes[1], ang[1]);
  const Mat3 R2 = passive_rotation(seq.axes[2], ang[2]);
  Mat3 K;
  K.col(0) = R2 * R1 * unit(seq.axes[0]);
  K.col(1) = R2 * unit(seq.axes[1]);
  K.col(2) = unit(seq.axes[2]);
  return K;
}
}  // namespace

Mat3 dcm_from_angles(const AxisSequence& seq, const Vec3& ang) {
  check_sequence(seq);
  return passive_rotation(seq.axes[2], ang[2]) * passive_rotation(seq.axes[1], ang[1]) *
         passive_rotation(seq.axes[0], ang[0]);
}

Vec3 angles_from_dcm(const AxisSequence& seq, const Mat3& C) {
  check_sequence(seq);
  const int i = seq.axes[0] - 1, j = seq.axes[1] - 1, k = seq.axes[2] - 1;
  Vec3 out;
  if (i != k) {
    // Tait-Bryan. Let sign = +1 for a cyclic (i, j, k) (1-2-3, 2-3-1, 3-1-2), -1 otherwise.
    // For the passive C = R_k(c) R_j(b) R_i(a): C(k, i) = sign * sin(b),
    // C(k, j) = -sign cos(b) sin(a), C(k, k) = cos(b) cos(a), C(j, i) = -sign cos(b) sin(c),
    // C(i, i) = cos(b) cos(c). (Checked symbolically for 1-2-3 against book_ch2 §6.2.)
    const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    // atan2 of sin(b) against cos(b) = hypot(C(k,j), C(k,k)) keeps full precision near
    // b = +-pi/2, where asin loses half the digits.
    const double sb = sign * C(k, i);
    const double cb = std::hypot(C(k, j), C(k, k));
    out[1] = std::atan2(sb, cb);
    if (cb > 1e-12) {
      out[0] = std::atan2(-sign * C(k, j), C(k, k));
      out[2] = std::atan2(-sign * C(j, i), C(i, i));
    } else {
      // Gimbal lock: only a combination of the first and third angles is defined.
      out[0] = 0.0;
      out[2] = std::atan2(sign * C(i, j), C(j, j));
    }
  } else {
    // Proper Euler i-j-i; let m be the third axis. C = R_i(c) R_j(b) R_i(a).
    const int m = 3 - i - j;
    const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const double cb = C(i, i);
    const double sb = std::hypot(C(i, j), C(i, m));
    out[1] = std::atan2(sb, cb);
    if (sb > 1e-12) {
      out[0] = std::atan2(C(i, j), -sign * C(i, m));
      out[2] = std::atan2(C(j, i), sign * C(m, i));
    } else {
      out[0] = 0.0;
      out[2] = std::atan2(sign * C(j, m), C(j, j));
    }
  }
  return out;
}

Vec3 body_rate_from_angle_rates(const AxisSequence& seq, const Vec3& ang, const Vec3& rates) {
  check_sequence(seq);
  return rate_matrix(seq, ang) * rates;
}

Vec3 angle_rates_from_body_rate(const AxisSequence& seq, const Vec3& ang, const Vec3& w_B) {
  check_sequence(seq);
  const Mat3 K = rate_matrix(seq, ang);
  const double det = K.determinant();
  if (std::abs(det) < 1e-12)
    throw std::domain_error("angle_rates_from_body_rate: singular angle set (gimbal lock), det = " +
                            std::to_string(det));
  return K.inverse() * w_B;
}

Mat3 dcm_from_krylov(const KrylovAngles& a) {
  return dcm_from_angles(kSeq123, Vec3(a.roll_phi, a.yaw_psi, a.pitch_theta));
}
KrylovAngles krylov_from_dcm(const Mat3& A) {
  const Vec3 v = angles_from_dcm(kSeq123, A);
  return {v[0], v[1], v[2]};
}
Mat3 dcm_from_meteor(const MeteorAngles& a) {
  return dcm_from_angles(kSeq123, Vec3(a.roll_phi, a.pitch_theta, a.yaw_psi));
}
MeteorAngles meteor_from_dcm(const Mat3& A) {
  const Vec3 v = angles_from_dcm(kSeq123, A);
  return {v[0], v[1], v[2]};
}

Vec3 body_rate_from_krylov_rates_orbital(const KrylovAngles& a, const Vec3& rates, double omega0) {
  const Vec3 ang(a.roll_phi, a.yaw_psi, a.pitch_theta);
  // book §2.2.2, algorithm A4: w = K * rates + A * (0, 0, -omega0).
  return body_rate_from_angle_rates(kSeq123, ang, rates) + dcm_from_angles(kSeq123, ang) * Vec3(0, 0, -omega0);
}

}  // namespace kosmodyn::math
