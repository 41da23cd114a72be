// The minimum-norm wheel distribution the assembly loads (scenario `wheel_distribution`) is the
// digest's corrected form m = A^T (A A^T)^-1 M, not the book's printed (A^T A)^-1 A^T M (book
// (4.8); digest reference/book_ch3_4.md §2.8, A4 item 3, V6, §7 item 13). Checked on the shipped
// ADCS day, whose four wheels are the book's pyramid.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/scenario/spacecraft_scenario.hpp"

namespace {

TEST(MinimumNormDistribution, AdcsDayPyramidUsesTheCorrectedFormV6) {
  const auto setup = kosmodyn::scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml");
  ASSERT_EQ(setup.model.distributions.size(), 1u);
  const Eigen::MatrixXd& P = setup.model.distributions[0].pinv;  // n x 3
  ASSERT_EQ(P.rows(), 4);
  ASSERT_EQ(P.cols(), 3);
  // digest A4 item 3 (and (4.10)): P = (sqrt3/4) [[1,1,1],[1,-1,1],[1,-1,-1],[1,1,-1]], rows = wheels.
  Eigen::Matrix<double, 4, 3> book;
  book << 1, 1, 1, 1, -1, 1, 1, -1, -1, 1, 1, -1;
  book *= std::sqrt(3.0) / 4.0;
  const double err = (P - book).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 1e-15);
  // V6: M = (1, 0, 0) gives 0.4330 on every wheel; M = (0, 1, 0) gives 0.4330 (1, -1, -1, 1);
  // sum m_i^2 = (3/4) |M|^2.
  const Eigen::Vector4d mx = P * Eigen::Vector3d::UnitX(), my = P * Eigen::Vector3d::UnitY();
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(mx[i], 0.4330, 5e-5);
  EXPECT_NEAR(my[0], 0.4330, 5e-5);
  EXPECT_NEAR(my[1], -0.4330, 5e-5);
  EXPECT_NEAR(my[2], -0.4330, 5e-5);
  EXPECT_NEAR(my[3], 0.4330, 5e-5);
  EXPECT_NEAR(mx.squaredNorm(), 0.75, 1e-15);
  // The book's printed form needs (A^T A)^-1, but A^T A is 4 x 4 of rank 3 (digest §7 item 13):
  // it has no inverse. A A^T = (4/3) I is the 3 x 3 matrix the text calls non-singular.
  const Eigen::Matrix3Xd A = kosmodyn::control::named_axis_set("pyramid4");
  const Eigen::MatrixXd AtA = A.transpose() * A;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(AtA);
  EXPECT_LT(svd.singularValues()[3], 1e-15 * svd.singularValues()[0]);
  EXPECT_LT((A * A.transpose() - 4.0 / 3.0 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  std::printf("[measured] adcs_day distribution: |P - (sqrt3/4) book| = %.1e; sigma_min(A^T A) = %.1e\n", err,
              svd.singularValues()[3]);
}

}  // namespace
