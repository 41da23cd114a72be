// Sample statistics of each dispersion distribution against its closed form (scenario/
// dispersion.hpp). N = 40000 draws from one counter-based stream; every tolerance is 4 standard
// errors of the estimate (a false alarm about once in 16000 runs of the test, and the stream is
// fixed, so the test is deterministic):
//   mean:   4 sigma / sqrt(N)
//   sigma:  4 sigma sqrt((kurtosis - 1) / (4 N))   (delta method for sqrt of the sample variance)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/scenario/dispersion.hpp"

namespace kosmodyn::scenario {
namespace {

constexpr int kN = 40000;
constexpr double kPi = 3.14159265358979323846;

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(x.size() - 1));
  return s;
}

std::vector<double> sample(const DispersionSpec& d, std::uint64_t stream) {
  sim::CounterRng rng(12345, stream);
  std::vector<double> x;
  for (int i = 0; i < kN; ++i) x.push_back(draw(d, rng)[0]);
  return x;
}

DispersionSpec spec(const std::string& dist, double mean, double sigma, double lo, double hi) {
  DispersionSpec d;
  d.distribution = dist;
  d.width = 1;
  d.mean = {mean};
  d.sigma = {sigma};
  d.low = {lo};
  d.high = {hi};
  return d;
}

double se_mean(double sigma) { return sigma / std::sqrt(static_cast<double>(kN)); }
double se_sd(double sigma, double kurtosis) { return sigma * std::sqrt((kurtosis - 1.0) / (4.0 * kN)); }

TEST(DispersionDistributions, NormalMeanAndSigma) {
  const Stats s = stats(sample(spec("normal", 2.0, 0.5, 0, 0), 1));
  EXPECT_NEAR(s.mean, 2.0, 4 * se_mean(0.5));
  EXPECT_NEAR(s.sd, 0.5, 4 * se_sd(0.5, 3.0));
}

TEST(DispersionDistributions, UniformMeanAndSigma) {
  // U(1, 3): mean 2, sigma (3 - 1) / sqrt(12), kurtosis 9/5
  const double sigma = 2.0 / std::sqrt(12.0);
  const auto x = sample(spec("uniform", 0, 0, 1.0, 3.0), 2);
  const Stats s = stats(x);
  EXPECT_NEAR(s.mean, 2.0, 4 * se_mean(sigma));
  EXPECT_NEAR(s.sd, sigma, 4 * se_sd(sigma, 1.8));
  for (double v : x) ASSERT_TRUE(v > 1.0 && v < 3.0);
}

TEST(DispersionDistributions, TruncatedNormalMeanAndSigma) {
  // N(0, 1) truncated to [-0.5, 2]: with a = -0.5, b = 2, Z = Phi(b) - Phi(a),
  //   mean = (phi(a) - phi(b)) / Z,  var = 1 + (a phi(a) - b phi(b)) / Z - mean^2
  // (Johnson, Kotz & Balakrishnan, Continuous Univariate Distributions 1, §10.1).
  const double a = -0.5, b = 2.0;
  auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * kPi); };
  auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  const double Z = Phi(b) - Phi(a);
  const double mean = (phi(a) - phi(b)) / Z;
  const double sd = std::sqrt(1.0 + (a * phi(a) - b * phi(b)) / Z - mean * mean);
  const auto x = sample(spec("truncated_normal", 0.0, 1.0, a, b), 3);
  const Stats s = stats(x);
  EXPECT_NEAR(mean, 0.44576, 1e-4);  // by hand: (0.352065 - 0.053991) / (0.977250 - 0.308538)
  EXPECT_NEAR(s.mean, mean, 4 * se_mean(sd));
  EXPECT_NEAR(s.sd, sd, 4 * se_sd(sd, 2.4));  // a truncated normal is platykurtic: 2.4 > its kurtosis
  for (double v : x) ASSERT_TRUE(v >= a && v <= b);
}

TEST(DispersionDistributions, ModesAddScaleSet) {
  DispersionSpec d = spec("normal", 0, 1, 0, 0);
  d.mode = "add";
  EXPECT_DOUBLE_EQ(apply_mode(d, 10.0, 0.5), 10.5);
  d.mode = "scale";
  EXPECT_DOUBLE_EQ(apply_mode(d, 10.0, 1.1), 11.0);
  d.mode = "set";
  EXPECT_DOUBLE_EQ(apply_mode(d, 10.0, 3.0), 3.0);
}

// The rotation angle of a Haar-uniform rotation has the density (1 - cos a)/pi on [0, pi]
// (the class function of SO(3): volume of the conjugacy class of angle a ~ sin^2(a/2)). Hence
//   E[a]     = (1/pi) int_0^pi a (1 - cos a) da = (1/pi)(pi^2/2 + 2) = pi/2 + 2/pi = 2.20741
//   E[a^2]   = (1/pi)(pi^3/3 + 2 pi) = pi^2/3 + 2, so sd(a) = sqrt(pi^2/12 - 4/pi^2) = 0.64594
//   E[cos a] = (1/pi) int_0^pi cos a (1 - cos a) da = -1/2; E[cos^2 a] = (1/pi) int_0^pi cos^2 a
//            (1 - cos a) da = 1/2, so sd(cos a) = sqrt(1/2 - 1/4) = 1/2
//   P(a < pi/2) = (1/pi)(pi/2 - 1) = 0.18169
// and the quaternion is uniform on S^3: E[q_i] = 0, E[q_i^2] = 1/4.
TEST(DispersionDistributions, UniformRotationFollowsTheHaarMeasure) {
  sim::CounterRng rng(777, 0);
  std::vector<double> angle, cosine, q1, q2sq;
  int below = 0;
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector4d q = draw_uniform_quaternion(rng);
    ASSERT_NEAR(q.norm(), 1.0, 1e-14);
    const double a = 2.0 * std::atan2(q.tail<3>().norm(), std::abs(q[0]));
    angle.push_back(a);
    cosine.push_back(std::cos(a));
    q1.push_back(q[1]);
    q2sq.push_back(q[2] * q[2]);
    if (a < kPi / 2) ++below;
  }
  const double mean_a = kPi / 2 + 2 / kPi, sd_a = std::sqrt(kPi * kPi / 12 - 4 / (kPi * kPi));
  EXPECT_NEAR(mean_a, 2.20741, 1e-5);
  EXPECT_NEAR(stats(angle).mean, mean_a, 4 * se_mean(sd_a));
  EXPECT_NEAR(stats(angle).sd, sd_a, 0.01);  // 4 SE with the angle's kurtosis (< 3)
  EXPECT_NEAR(stats(cosine).mean, -0.5, 4 * se_mean(0.5));
  const double p = (kPi / 2 - 1) / kPi;
  EXPECT_NEAR(static_cast<double>(below) / kN, p, 4 * std::sqrt(p * (1 - p) / kN));
  EXPECT_NEAR(stats(q1).mean, 0.0, 4 * se_mean(0.5));            // sd(q_i) = 1/2
  // on S^3 (n = 4): E[q_i^4] = 3 / (n (n + 2)) = 1/8, so sd(q_i^2) = sqrt(1/8 - 1/16) = 1/4
  EXPECT_NEAR(stats(q2sq).mean, 0.25, 4 * se_mean(0.25));
}

TEST(DispersionDistributions, SmallRotationHasTheGivenSigmaPerAxis) {
  sim::CounterRng rng(778, 0);
  const std::vector<double> sigma = {0.01, 0.02, 0.03};
  std::vector<std::vector<double>> c(3);
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector3d v = draw_rotation_vector(sigma, rng);
    // through the quaternion and back: the rotation vector is what the campaign composes
    const Eigen::Vector3d r = rotation_vector_from_quaternion(quaternion_from_rotation_vector(v));
    ASSERT_NEAR((r - v).norm(), 0.0, 1e-15);
    for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)].push_back(v[k]);
  }
  for (int k = 0; k < 3; ++k) {
    const Stats s = stats(c[static_cast<std::size_t>(k)]);
    EXPECT_NEAR(s.mean, 0.0, 4 * se_mean(sigma[static_cast<std::size_t>(k)]));
    EXPECT_NEAR(s.sd, sigma[static_cast<std::size_t>(k)], 4 * se_sd(sigma[static_cast<std::size_t>(k)], 3.0));
  }
}

TEST(DispersionDistributions, QuaternionAlgebraClosedForms) {
  // two quarter turns about z make a half turn: q = (0, 0, 0, 1); about x then z (Hamilton)
  const Eigen::Vector4d qz = quaternion_from_rotation_vector({0, 0, kPi / 2});
  EXPECT_NEAR(qz[0], std::sqrt(0.5), 1e-15);
  const Eigen::Vector4d h = quaternion_product(qz, qz);
  EXPECT_NEAR(std::abs(h[3]), 1.0, 1e-15);
  const Eigen::Vector4d i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  EXPECT_NEAR((quaternion_product(i, j) - k).norm(), 0.0, 1e-15);  // i j = k
  EXPECT_NEAR((quaternion_product(j, i) + k).norm(), 0.0, 1e-15);  // j i = -k
  EXPECT_NEAR(rotation_vector_from_quaternion(h).norm(), kPi, 1e-12);
}

}  // namespace
}  // namespace kosmodyn::scenario
