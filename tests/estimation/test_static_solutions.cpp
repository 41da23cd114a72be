// TRIAD, Davenport's q-method, QUEST and the q-method covariance (issue 13, attitude determination).
#include <gtest/gtest.h>

#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "estimation_helpers.hpp"
#include "kosmodyn/control/attitude_determination.hpp"

namespace {

using namespace kosmodyn;
using control::davenport_q;
using control::quest;
using control::triad;
using math::Mat3;
using math::Quat;
using math::Vec3;
using test_estimation::noisy_direction;
using test_estimation::Normals;

TEST(Triad, RecoversNoiselessAttitudeAndMatchesTheFirstPairExactly) {
  Normals n(11, 0);
  double worst = 0.0, worst_first = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Mat3 C = math::dcm_from_quat(n.attitude());
    const Vec3 r1 = n.unit3(), r2 = n.unit3();
    worst = std::max(worst, (triad(C * r1, C * r2, r1, r2) - C).cwiseAbs().maxCoeff());
    // noisy second direction: the first pair stays exact, the result a rotation
    const Vec3 b2 = noisy_direction(C * r2, 0.05, n);
    const Mat3 Ct = triad(C * r1, b2, r1, r2);
    worst_first = std::max(worst_first, (Ct * r1 - C * r1).norm());
    EXPECT_LT(math::dcm_orthonormality_error(Ct), 1e-14);
    EXPECT_NEAR(Ct.determinant(), 1.0, 1e-14);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_first, 1e-14);
  std::printf("[ triad ] worst |C - C_true| %.2e, first pair %.2e\n", worst, worst_first);
}

TEST(Triad, RejectsParallelDirections) {
  const Vec3 x = Vec3::UnitX();
  EXPECT_THROW(triad(x, 2.0 * x, Vec3::UnitY(), Vec3::UnitZ()), std::domain_error);
  EXPECT_THROW(triad(x, Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()), std::domain_error);
  EXPECT_THROW(triad(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitX()), std::domain_error);
}

TEST(KMatrix, GainIsTheQuadraticFormOfK) {
  // tr(C(q) B^T) = q^T K q for any q (the definition of Davenport's K), checked on random data.
  Normals n(12, 0);
  for (int k = 0; k < 50; ++k) {
    std::array<Vec3, 3> b{n.unit3(), n.unit3(), n.unit3()}, r{n.unit3(), n.unit3(), n.unit3()};
    const std::array<double, 3> w{0.3, 1.7, 0.9};
    Mat3 B = Mat3::Zero();
    for (int i = 0; i < 3; ++i) B += w[i] * b[i] * r[i].transpose();
    const Quat q = n.attitude();
    const Eigen::Matrix4d K = control::davenport_k_matrix(w, b, r);
    EXPECT_NEAR(q.dot(K * q), (math::dcm_from_quat(q) * B.transpose()).trace(), 1e-14);
    EXPECT_EQ((K - K.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Wahba, QMethodAndQuestRecoverNoiselessAttitudes) {
  Normals n(13, 0);
  std::vector<Quat> attitudes;
  for (int k = 0; k < 300; ++k) attitudes.push_back(n.attitude());
  // rotations of 180 deg and near it (QUEST's sequential rotations), and the identity
  attitudes.push_back(Quat(0.0, 1.0, 0.0, 0.0));
  attitudes.push_back(Quat(0.0, 0.0, 0.6, 0.8));
  attitudes.push_back(math::quat_normalized(Quat(1e-9, 0.3, -0.4, 0.5)));
  attitudes.push_back(math::quat_normalized(Quat(0.2, 0.3, -0.4, 0.5)));
  attitudes.push_back(math::quat_identity());
  double worst_q = 0.0, worst_quest = 0.0;
  for (const Quat& q : attitudes) {
    const Mat3 C = math::dcm_from_quat(q);
    std::array<Vec3, 4> r{n.unit3(), n.unit3(), n.unit3(), n.unit3()}, b;
    for (int i = 0; i < 4; ++i) b[i] = C * r[i];
    const std::array<double, 4> w{1.0, 0.5, 2.0, 0.1};
    const auto sq = davenport_q(w, b, r);
    const auto sQ = quest(w, b, r);
    worst_q = std::max(worst_q, math::quat_angle_between(sq.q_BI, q));
    worst_quest = std::max(worst_quest, math::quat_angle_between(sQ.q_BI, q));
    EXPECT_NEAR(sq.lambda_max, 3.6, 1e-12);  // noiseless: lambda_max = sum w_i
    EXPECT_LT(sq.loss, 1e-24);
    EXPECT_GE(sq.q_BI[0], 0.0);
  }
  EXPECT_LT(worst_q, 1e-12);
  EXPECT_LT(worst_quest, 1e-12);
  std::printf("[ noiseless ] worst angle q-method %.2e rad, QUEST %.2e rad\n", worst_q, worst_quest);
}

TEST(Wahba, QuestEqualsQMethodOnNoisyDataAndIsOptimal) {
  Normals n(14, 0);
  double worst = 0.0, worst_loss_identity = 0.0;
  int max_iterations = 0;
  for (int k = 0; k < 400; ++k) {
    // every fourth case near 180 deg, to exercise the sequential rotations on noisy data
    const Quat q = k % 4 == 0 ? math::quat_normalized(Quat(0.05 * n(), n(), n(), n())) : n.attitude();
    const Mat3 C = math::dcm_from_quat(q);
    const int m = 2 + k % 4;
    std::vector<Vec3> r, b;
    std::vector<double> w;
    for (int i = 0; i < m; ++i) {
      const double sigma = 1e-3 * (1.0 + i);
      r.push_back(n.unit3());
      b.push_back(noisy_direction(C * r.back(), sigma, n));
      w.push_back(1.0 / (sigma * sigma));
    }
    const auto sq = davenport_q(w, b, r);
    const auto sQ = quest(w, b, r);
    worst = std::max(worst, math::quat_angle_between(sq.q_BI, sQ.q_BI));
    max_iterations = std::max(max_iterations, sQ.iterations);
    // Shuster: the loss at the optimum is lambda_0 - lambda_max (lambda_0 = sum w_i)
    double lambda0 = 0.0;
    for (double wi : w) lambda0 += wi;
    worst_loss_identity = std::max(worst_loss_identity, std::abs(sq.loss - (lambda0 - sq.lambda_max)) / lambda0);
    EXPECT_NEAR(sQ.lambda_max, sq.lambda_max, 1e-12 * lambda0);
    // optimality: any small rotation of the solution raises the loss
    for (int j = 0; j < 6; ++j) {
      Vec3 d = Vec3::Zero();
      d[j % 3] = j < 3 ? 1e-5 : -1e-5;
      const Mat3 Cp = math::dcm_from_quat(math::quat_multiply(sq.q_BI, control::quat_from_rotation_vector(d)));
      EXPECT_GT(control::wahba_loss(Cp, w, b, r), sq.loss);
    }
    // and TRIAD is never better
    EXPECT_GE(control::wahba_loss(triad(b[0], b[1], r[0], r[1]), w, b, r), sq.loss * (1.0 - 1e-12));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_loss_identity, 1e-12);
  EXPECT_LT(max_iterations, 10);
  std::printf("[ noisy ] worst angle q-method vs QUEST %.2e rad, loss identity %.2e, Newton iterations <= %d\n", worst, worst_loss_identity,
              max_iterations);
}

TEST(Wahba, RejectsBadInput) {
  const std::array<Vec3, 2> b{Vec3::UnitX(), Vec3::UnitY()}, r{Vec3::UnitX(), Vec3::UnitY()};
  const std::array<double, 1> w1{1.0};
  const std::array<double, 2> w0{1.0, 0.0};
  EXPECT_THROW(davenport_q(w1, b, r), std::invalid_argument);
  EXPECT_THROW(quest(w0, b, r), std::invalid_argument);
  const std::array<Vec3, 2> par{Vec3::UnitX(), -Vec3::UnitX()};
  const std::array<double, 2> w{1.0, 1.0};
  EXPECT_THROW(control::wahba_covariance_B(w, par), std::domain_error);
}

TEST(Wahba, QMethodCovarianceMatchesMonteCarlo) {
  // 2000 noisy q-method solutions for a fixed geometry of three directions with unequal sigmas.
  // The whitened errors u = L^-1 dtheta (P = L L^T, Shuster's P) must have unit covariance:
  // each diagonal element of the sample covariance has std sqrt(2/N) = 0.032, each off-diagonal
  // sqrt(1/N) = 0.022; tolerance 4 of those. The total NEES sum over the runs is chi-square with
  // 3N dof; two-sided 99.9% bounds.
  const int N = 2000;
  Normals n(15, 0);
  const Quat q = n.attitude();
  const Mat3 C = math::dcm_from_quat(q);
  const std::array<double, 3> sig{1e-3, 2e-3, 5e-4};
  const std::array<Vec3, 3> r{Vec3(1, 0, 0), Vec3(0.6, 0.8, 0), Vec3(0.3, 0.2, 0.9).normalized()};
  std::array<Vec3, 3> b_true;
  std::array<double, 3> w;
  for (int i = 0; i < 3; ++i) {
    b_true[i] = C * r[i];
    w[i] = 1.0 / (sig[i] * sig[i]);
  }
  const Mat3 P = control::wahba_covariance_B(w, b_true);
  const Mat3 L = P.llt().matrixL();
  Mat3 cov_u = Mat3::Zero();
  double nees_sum = 0.0;
  for (int k = 0; k < N; ++k) {
    std::array<Vec3, 3> b;
    for (int i = 0; i < 3; ++i) b[i] = noisy_direction(b_true[i], sig[i], n);
    const auto s = davenport_q(w, b, r);
    const Vec3 e = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(q), s.q_BI));
    const Vec3 u = L.triangularView<Eigen::Lower>().solve(e);
    cov_u += u * u.transpose() / N;
    nees_sum += u.squaredNorm();
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(cov_u(i, j), i == j ? 1.0 : 0.0, i == j ? 4.0 * std::sqrt(2.0 / N) : 4.0 * std::sqrt(1.0 / N)) << i << j;
  const boost::math::chi_squared chi(3.0 * N);
  EXPECT_GT(nees_sum, boost::math::quantile(chi, 0.0005));
  EXPECT_LT(nees_sum, boost::math::quantile(chi, 0.9995));
  std::printf("[ q-method covariance ] whitened covariance diag %.3f %.3f %.3f, max off-diag %.3f; mean NEES %.4f (99.9%% bounds %.4f..%.4f)\n",
              cov_u(0, 0), cov_u(1, 1), cov_u(2, 2), std::max({std::abs(cov_u(0, 1)), std::abs(cov_u(0, 2)), std::abs(cov_u(1, 2))}), nees_sum / N,
              boost::math::quantile(chi, 0.0005) / N, boost::math::quantile(chi, 0.9995) / N);
  // the covariance also scales: sigma_unit^2 with weights 1 gives the same as w = 1/sigma^2 for equal sigmas
  const std::array<double, 3> ones{1.0, 1.0, 1.0}, eq{1e6, 1e6, 1e6};
  EXPECT_LT((control::wahba_covariance_B(ones, b_true, 1e-3) - control::wahba_covariance_B(eq, b_true)).norm(), 1e-18);
}

}  // namespace
