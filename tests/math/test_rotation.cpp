// Math layer: conventions, round trips and kinematics.
// Round-trip tolerance 1e-14 is the foundation issue's requirement (issue 2 §2).
#include <gtest/gtest.h>

#include <random>

#include "kosmodyn/math/rotation.hpp"

using namespace kosmodyn::math;

namespace {
Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}
}  // namespace

TEST(Rotation, QuaternionDcmMatchesEigenConvention) {
  // Our q_BI is Hamilton scalar-first; C_BI is the transpose of Eigen's active rotation
  // matrix of the same quaternion (Eigen stores x,y,z,w and is also Hamilton).
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Quat q = random_quat(rng);
    const Eigen::Quaterniond e(q[0], q[1], q[2], q[3]);
    EXPECT_LT((dcm_from_quat(q) - e.toRotationMatrix().transpose()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Rotation, PassiveRotationAboutZTakesInertialXToBody) {
  // A frame rotated by +90 deg about z: the inertial x axis has body components (0, -1, 0).
  const Quat q = quat_from_axis_angle(Vec3::UnitZ(), kPi / 2);
  const Vec3 x_B = dcm_from_quat(q) * Vec3::UnitX();
  EXPECT_NEAR(x_B.x(), 0.0, 1e-15);
  EXPECT_NEAR(x_B.y(), -1.0, 1e-15);
  EXPECT_LT((dcm_from_quat(q) - passive_rotation(3, kPi / 2)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Rotation, CompositionOrder) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 100; ++i) {
    const Quat q_BI = random_quat(rng), q_CB = random_quat(rng);
    const Quat q_CI = quat_multiply(q_BI, q_CB);
    EXPECT_LT((dcm_from_quat(q_CI) - dcm_from_quat(q_CB) * dcm_from_quat(q_BI)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Rotation, QuatDcmRoundTripManyAttitudes) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 10000; ++i) {
    const Quat q = quat_canonical(random_quat(rng));
    const Quat back = quat_from_dcm(dcm_from_quat(q));
    EXPECT_LT((back - q).cwiseAbs().maxCoeff(), 1e-14) << "attitude " << i;
  }
  // Near the 180 deg rotations, where naive trace-based extraction fails.
  for (int axis = 0; axis < 3; ++axis) {
    const Quat q = quat_from_axis_angle(Vec3::Unit(axis) + 1e-9 * Vec3::Ones(), kPi);
    const Quat back = quat_from_dcm(dcm_from_quat(q));
    EXPECT_LT(std::min((back - q).cwiseAbs().maxCoeff(), (back + q).cwiseAbs().maxCoeff()), 1e-14);
  }
}

TEST(Rotation, AngleSequencesRoundTrip) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-kPi, kPi), mid(-kPi / 2 + 1e-3, kPi / 2 - 1e-3), pe(1e-3, kPi - 1e-3);
  const AxisSequence all[] = {{{1, 2, 3}}, {{1, 3, 2}}, {{2, 1, 3}}, {{2, 3, 1}}, {{3, 1, 2}}, {{3, 2, 1}},
                              {{1, 2, 1}}, {{1, 3, 1}}, {{2, 1, 2}}, {{2, 3, 2}}, {{3, 1, 3}}, {{3, 2, 3}}};
  for (const auto& seq : all) {
    const bool proper = seq.axes[0] == seq.axes[2];
    for (int i = 0; i < 2000; ++i) {
      const Vec3 a(u(rng), proper ? pe(rng) : mid(rng), u(rng));
      const Mat3 C = dcm_from_angles(seq, a);
      const Vec3 b = angles_from_dcm(seq, C);
      EXPECT_LT((dcm_from_angles(seq, b) - C).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((b - a).cwiseAbs().maxCoeff(), 1e-11)
          << "sequence " << seq.axes[0] << seq.axes[1] << seq.axes[2];
    }
  }
}

TEST(Rotation, KrylovClosedFormMatchesBook) {
  // book §2.2.1: A = A_theta A_psi A_phi, closed form (digest book_ch2 §2.2.1, sympy-checked).
  const double phi = 0.3, psi = -0.4, th = 1.1;
  const Mat3 A = dcm_from_krylov({phi, psi, th});
  using std::cos, std::sin;
  Mat3 book;
  book << cos(psi) * cos(th), sin(phi) * sin(psi) * cos(th) + cos(phi) * sin(th),
      -cos(phi) * sin(psi) * cos(th) + sin(phi) * sin(th), -cos(psi) * sin(th),
      -sin(phi) * sin(psi) * sin(th) + cos(phi) * cos(th), cos(phi) * sin(psi) * sin(th) + sin(phi) * cos(th),
      sin(psi), -sin(phi) * cos(psi), cos(phi) * cos(psi);
  EXPECT_LT((A - book).cwiseAbs().maxCoeff(), 1e-15);
  const KrylovAngles k = krylov_from_dcm(A);
  EXPECT_NEAR(k.roll_phi, phi, 1e-14);
  EXPECT_NEAR(k.yaw_psi, psi, 1e-14);
  EXPECT_NEAR(k.pitch_theta, th, 1e-14);
  // Ex. 2.8 naming: the same matrix pattern with pitch second.
  const MeteorAngles m = meteor_from_dcm(dcm_from_meteor({phi, psi, th}));
  EXPECT_NEAR(m.pitch_theta, psi, 1e-14);
}

TEST(Rotation, KrylovInverseKinematicsBookEq27) {
  // book eq. (2.7), omega0 = 0.
  const double phi = 0.2, psi = 0.5, th = -0.7;
  const Vec3 w(0.01, -0.02, 0.03);
  const Vec3 r = angle_rates_from_body_rate(kSeq123, Vec3(phi, psi, th), w);
  using std::cos, std::sin, std::tan;
  EXPECT_NEAR(r[0], (w.x() * cos(th) - w.y() * sin(th)) / cos(psi), 1e-16);
  EXPECT_NEAR(r[1], w.x() * sin(th) + w.y() * cos(th), 1e-16);
  EXPECT_NEAR(r[2], (-w.x() * cos(th) + w.y() * sin(th)) * tan(psi) + w.z(), 1e-16);
  EXPECT_THROW(angle_rates_from_body_rate(kSeq123, Vec3(0.1, kPi / 2, 0.2), w), std::domain_error);
}

TEST(Rotation, KrylovOrbitalRateExactForm) {
  // Exact form of book (2.6): the omega0 terms are -omega0 times the third column of A.
  const KrylovAngles a{0.1, 0.2, 0.3};
  const double w0 = 1.1e-3;
  const Vec3 w = body_rate_from_krylov_rates_orbital(a, Vec3::Zero(), w0);
  const Mat3 A = dcm_from_krylov(a);
  EXPECT_LT((w + w0 * A.col(2)).norm(), 1e-18);
  using std::cos, std::sin;
  EXPECT_NEAR(w.x(), w0 * (cos(a.roll_phi) * sin(a.yaw_psi) * cos(a.pitch_theta) - sin(a.roll_phi) * sin(a.pitch_theta)), 1e-18);
}

TEST(Rotation, OrthonormalizeConvergesToNearestRotation) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (int i = 0; i < 200; ++i) {
    const Mat3 R = dcm_from_quat(random_quat(rng));
    Mat3 E;
    for (int k = 0; k < 9; ++k) E(k / 3, k % 3) = n(rng);
    const Mat3 C = R + E;
    const auto res = orthonormalize(C);
    EXPECT_LT(res.final_error, 1e-15);
    EXPECT_LE(res.iterations, 6);
    // Nearest rotation in the Frobenius norm = orthogonal polar factor U V^T of the SVD.
    Eigen::JacobiSVD<Mat3> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Mat3 polar = svd.matrixU() * svd.matrixV().transpose();
    EXPECT_LT((res.C - polar).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(res.C.determinant(), 1.0, 1e-14);
  }
  EXPECT_THROW(orthonormalize(2.0 * Mat3::Identity()), std::domain_error);
}

TEST(Rotation, WrapAngles) {
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_two_pi(-0.5), kTwoPi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_two_pi(7 * kPi), kPi, 1e-14);
}

TEST(Rotation, SkewAndRotationVector) {
  const Vec3 a(1, -2, 3), b(0.5, 0.25, -4);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((unskew(skew(a)) - a).norm(), 1e-15);
  const Vec3 rv(0.3, -0.2, 0.9);
  const Quat q = quat_from_axis_angle(rv.normalized(), rv.norm());
  EXPECT_LT((rotation_vector_from_quat(q) - rv).norm(), 1e-15);
  EXPECT_NEAR(quat_angle_between(quat_identity(), q), rv.norm(), 1e-15);
}
