// The attitude loop closed on the MEKF (issue 13): the filter as a flight-software module of the
// assembly, fed by the rate gyro and the star tracker with their error models; the PD reads its
// estimate. Checked: the bias estimate against the gyro's configured bias, the covariance against
// the actual errors over a Monte Carlo of sensor seeds (NEES inside the chi-square bounds), the
// pointing of the loop on the estimate, and the wiring errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/control/attitude_determination.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;

using testing::load;
using testing::RowKeeper;
constexpr double kPi = 3.14159265358979323846;

std::string scenario_text() {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/star_tracker_gyro_estimator.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

math::Quat true_q(const testing::LoadedRun& r, const sim::Vector& x) {
  return x.segment<4>(static_cast<Eigen::Index>(r.system->layout().block("sc.q_BI").offset)).normalized();
}

TEST(MekfInTheLoop, BiasConvergesToTheGyrosAndTheLoopPointsOnTheEstimate) {
  // The shipped scenario (one orbit): the book's digital rate sensor has a bias of 0.3 deg/h =
  // 1.4544e-6 rad/s on each axis (§1.8 L935). After the first 1000 s the filter's estimate is within
  // 3 of its own sigma of it (sigma ~ 1e-8 rad/s at the end: the bias is observable through the
  // 5" star tracker), and the pointing error of the loop stays that of the star-tracker-fed loop.
  auto r = load(scenario_text());
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  ASSERT_TRUE(r.system->mekf_started(0));
  const control::MekfState& s = r.system->mekf_state(0);
  const double b = 0.3 * kPi / 180.0 / 3600.0;
  for (int i = 0; i < 3; ++i) {
    const double sigma = std::sqrt(s.P(3 + i, 3 + i));
    EXPECT_LT(sigma, 5e-8) << i;
    EXPECT_NEAR(s.bias_B[i], b, 3.0 * sigma + 2e-9) << i;  // + the LSB 2e-3 deg/h = 9.7e-9 rad/s quantisation, a fifth of it
  }
  // the estimate against the truth at the end (carried to t_end)
  const math::Quat q_hat = control::propagate_quat_constant_rate(s.q_BI, Eigen::Vector3d::Zero(), 0.0);
  const Eigen::Vector3d e = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(q_hat), true_q(r, res.x_end)));
  EXPECT_LT(e.norm(), 1e-4);  // the estimate is a tick (0.1 s) old at most: w_orb dt = 1.1e-4 rad
  // pointing: the PD on the estimate holds the nadir attitude over the second half of the orbit
  const std::vector<double> ex = rows.series("pd.error_B.x"), ey = rows.series("pd.error_B.y"), ez = rows.series("pd.error_B.z");
  double worst = 0;
  for (std::size_t i = 0; i < rows.t().size(); ++i)
    if (rows.t()[i] > 2850.0) worst = std::max(worst, std::sqrt(ex[i] * ex[i] + ey[i] * ey[i] + ez[i] * ez[i]));
  EXPECT_LT(worst, 2e-4);
  std::printf("[measured] bias error %.2e %.2e %.2e rad/s; pointing over the second half %.2e rad\n", s.bias_B[0] - b, s.bias_B[1] - b,
              s.bias_B[2] - b, worst);
}

TEST(MekfInTheLoop, CovarianceIsConsistentOverAMonteCarloOfSensorSeeds) {
  // 30 runs of 1200 s that differ only in the sensors' seed. At the end of each the attitude NEES
  // e^T P11^-1 e (e the error rotation vector) is chi-square with 3 degrees of freedom if the filter
  // is consistent; the mean of 30 lies in [chi2_90(0.005), chi2_90(0.995)] / 30 = [59.2, 128.3] / 30
  // = [1.97, 4.28] with 99 % probability. The same for the bias NEES. The gyro's quantisation is
  // off here: with the rate nearly constant along the orbit normal its rounding error (up to
  // LSB/2 = 4.8e-9 rad/s) is nearly constant too, a second bias the filter does not model, larger
  // than the bias sigma after 1200 s.
  double attitude = 0.0, bias = 0.0;
  const int n = 30;
  const double b = 0.3 * kPi / 180.0 / 3600.0;
  for (int seed = 1; seed <= n; ++seed) {
    std::string text = with(scenario_text(), "run: {t_final: 5700 s, output_interval: 10 s}", "run: {t_final: 1200 s, output_interval: 100 s}");
    text = with(text, "seed: 2026", "seed: " + std::to_string(seed));
    text = with(text, "lsb: 2e-3 deg/h, ", "");
    auto r = load(text);
    const sim::RunResult res = run(r);
    const control::MekfState& s = r.system->mekf_state(0);
    ASSERT_NEAR(s.t_s, res.t_end_s, 1e-9);  // the last tick is at t_end: the estimate is of x_end
    attitude += control::mekf_attitude_nees(s, true_q(r, res.x_end));
    bias += control::mekf_bias_nees(s, Eigen::Vector3d::Constant(b));
  }
  attitude /= n;
  bias /= n;
  std::printf("[measured] mean NEES over %d seeds: attitude %.3f, bias %.3f (3 expected)\n", n, attitude, bias);
  EXPECT_GT(attitude, 1.97);
  EXPECT_LT(attitude, 4.28);
  EXPECT_GT(bias, 1.97);
  EXPECT_LT(bias, 4.28);
}

TEST(MekfInTheLoop, WiringErrorsNameTheKey) {
  auto fails_with = [](const std::string& text, const std::string& what) { testing::expect_load_fails(text, what); };
  fails_with(with(scenario_text(), "gyro: gyro, star_tracker: st", "gyro: gyr0, star_tracker: st"), "gyro");
  fails_with(with(scenario_text(), "gyro: gyro, star_tracker: st", "gyro: gyro, star_tracker: sx"), "star_tracker");
}

}  // namespace
}  // namespace kosmodyn
