// The MEKF module with vector measurements and no star tracker (issue 13): gyro + two-axis Sun
// sensor + magnetometer, each direction against an onboard reference model (the almanac's Sun, the
// environment's field) at the wired orbit position. Checked: the start from TRIAD, the convergence
// of the gyro-bias estimate to the gyro's configured bias, the attitude error inside the filter's
// own 3 sigma, the covariance against the actual errors over a Monte Carlo of sensor seeds (NEES
// inside the chi-square bounds, as MekfInTheLoop), and the wiring errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kosmodyn/control/attitude_determination.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::RowKeeper;
constexpr double kPi = 3.14159265358979323846;
const double kBias = 0.3 * kPi / 180.0 / 3600.0;  // the gyro's 0.3 deg/h (book §1.8 L935) = 1.4544e-6 rad/s

std::string text() { return testing::scenario_text("sun_magnetometer_gyro_estimator.yaml"); }

std::string with(std::string t, const std::string& from, const std::string& to) {
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

math::Quat true_q(const testing::LoadedRun& r, const sim::Vector& x) {
  return x.segment<4>(static_cast<Eigen::Index>(r.system->layout().block("sc.q_BI").offset)).normalized();
}

TEST(MekfVectors, ConvergesWithoutAStarTrackerAndStaysInsideItsThreeSigma) {
  // One orbit of the shipped scenario. The filter starts at t = 0 from TRIAD on the Sun (1 arcmin)
  // and the field direction (50 nT / ~2e-5 T = 2.5e-3 rad per axis): the start error is of that
  // order, far inside the initial 1 deg. Over the orbit the field direction turns, so all of the
  // bias is observable: at the end the estimate is within 3 of its sigma of 0.3 deg/h on every axis.
  auto r = load(text());
  RowKeeper rows(*r.system);
  const sim::RunResult res = testing::run(r, {&rows});
  ASSERT_TRUE(r.system->mekf_started(0));
  const control::MekfState& s = r.system->mekf_state(0);
  for (int i = 0; i < 3; ++i) {
    const double sigma = std::sqrt(s.P(3 + i, 3 + i));
    EXPECT_LT(sigma, 5e-8) << i;                            // converged: 5e-8 is 3 % of the bias
    EXPECT_NEAR(s.bias_B[i], kBias, 3.0 * sigma + 2e-9) << i;  // + a fifth of the gyro's LSB (9.7e-9 rad/s)
  }
  const Eigen::Vector3d e_end = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(s.q_BI), true_q(r, res.x_end)));
  EXPECT_LT(e_end.norm(), 5e-4);
  // the recorded error against the filter's 3 sigma after the first 300 s (the start transient):
  // a consistent filter has 0.27 % of independent samples outside; the rows (10 s apart) are
  // correlated over the filter's time constant, so the bound is 2 % per axis, and none beyond 5 sigma
  const char* ax[] = {"x", "y", "z"};
  const std::vector<double> t = rows.t();
  ASSERT_GT(t.size(), 500u);
  EXPECT_LT(std::abs(rows.series("mekf.attitude_error_B.x")[0]), 0.5 * kPi / 180.0);  // the TRIAD start
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> e = rows.series(std::string("mekf.attitude_error_B.") + ax[i]);
    const std::vector<double> b = rows.series(std::string("mekf.three_sigma_B.") + ax[i]);
    int outside = 0, n = 0;
    double worst = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < 300.0) continue;
      ++n;
      if (std::abs(e[k]) > b[k]) ++outside;
      worst = std::max(worst, 3.0 * std::abs(e[k]) / b[k]);
    }
    EXPECT_LT(outside, 0.02 * n) << ax[i];
    EXPECT_LT(worst, 5.0) << ax[i];
    std::printf("[measured] axis %s: %d of %d rows outside 3 sigma, worst %.2f sigma; bias error %.2e rad/s (sigma %.2e)\n", ax[i],
                outside, n, worst, s.bias_B[i] - kBias, std::sqrt(s.P(3 + i, 3 + i)));
  }
}

TEST(MekfVectors, CovarianceIsConsistentOverAMonteCarloOfSensorSeeds) {
  // 30 runs of 1200 s that differ only in the sensors' seed; at the end the attitude and bias NEES
  // are chi-square with 3 degrees of freedom for a consistent filter: the mean of 30 lies in
  // [chi2_90(0.005), chi2_90(0.995)] / 30 = [59.2, 128.3] / 30 = [1.97, 4.28] with 99 % probability.
  // The gyro's quantisation is off (an unmodelled second bias, as in MekfInTheLoop).
  double attitude = 0.0, bias = 0.0;
  const int n = 30;
  for (int seed = 1; seed <= n; ++seed) {
    std::string t = with(text(), "run: {t_final: 5700 s, output_interval: 10 s}", "run: {t_final: 1200 s, output_interval: 100 s}");
    t = with(t, "seed: 2026", "seed: " + std::to_string(seed));
    t = with(t, "lsb: 2e-3 deg/h, ", "");
    auto r = load(t);
    const sim::RunResult res = testing::run(r);
    const control::MekfState& s = r.system->mekf_state(0);
    ASSERT_NEAR(s.t_s, res.t_end_s, 1e-9);
    attitude += control::mekf_attitude_nees(s, true_q(r, res.x_end));
    bias += control::mekf_bias_nees(s, Eigen::Vector3d::Constant(kBias));
  }
  attitude /= n;
  bias /= n;
  std::printf("[measured] gyro + Sun + magnetometer, mean NEES over %d seeds: attitude %.3f, bias %.3f (3 expected)\n", n, attitude, bias);
  EXPECT_GT(attitude, 1.97);
  EXPECT_LT(attitude, 4.28);
  EXPECT_GT(bias, 1.97);
  EXPECT_LT(bias, 4.28);
}

TEST(MekfVectors, NisOfTheVectorUpdatesIsChiSquareWithTwoDegrees) {
  // Each update's NIS y^T S^-1 y is chi-square with 2 degrees of freedom (a unit vector's residual
  // has no component along it) when the onboard reference models and R are right: mean 2, variance
  // 4. Over the ~900 updates of each sensor after the first 300 s of a 1200 s run the mean of
  // independent ones has a sigma of 2/sqrt(900) = 0.067: the bound [1.75, 2.25] is ~3.7 of it. A
  // wrong reference (a Sun or field model not the truth's) or a wrong R moves it far out.
  // (Rows every tick: a row holds the bus of the tick before it, and the sensors sample every 10th.)
  auto r = load(with(text(), "run: {t_final: 5700 s, output_interval: 10 s}", "run: {t_final: 1200 s, output_interval: 0.1 s}"));
  RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  for (const char* name : {"mekf.nis_sun", "mekf.nis_field"}) {
    const std::vector<double> nis = rows.series(name);
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < nis.size(); ++k)
      if (rows.t()[k] > 300 && nis[k] > 0) sum += nis[k], ++n;
    ASSERT_GT(n, 800) << name;
    std::printf("[measured] %s: mean %.3f over %d updates (2 expected)\n", name, sum / n, n);
    EXPECT_GT(sum / n, 1.75) << name;
    EXPECT_LT(sum / n, 2.25) << name;
  }
}

TEST(MekfVectors, WiringErrorsNameTheKey) {
  auto fails_with = [](const std::string& t, const std::string& what) { testing::expect_load_fails(t, what); };
  fails_with(with(text(), "sun_sensor: sun, magnetometer: mag", "sun_sensor: sun"), "star_tracker");      // TRIAD needs both
  fails_with(with(text(), "sun_sensor: sun, magnetometer: mag", "sun_sensor: sux, magnetometer: mag"), "sun_sensor");
  fails_with(with(text(), "sun_sensor: sun, magnetometer: mag", "sun_sensor: sun, magnetometer: gyro"), "magnetometer");
  fails_with(with(text(), "position: truth.r_I, initial", "initial"), "position");
}

}  // namespace
}  // namespace kosmodyn
