// The multiplicative extended Kalman filter with gyro-bias estimation: its transition and process
// noise against Van Loan's matrix exponential, the covariance growth without measurements against the
// closed form, Monte Carlo consistency (NEES in chi-square bounds) with the project's gyro and star
// tracker models and with unit-vector measurements, and no allocation per step.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "estimation_helpers.hpp"
#include "kosmodyn/control/attitude_determination.hpp"
#include "kosmodyn/models/sensors/rate_gyro.hpp"
#include "kosmodyn/models/sensors/star_tracker.hpp"

namespace {

using namespace kosmodyn;
using control::GyroNoiseModel;
using control::Mat6;
using control::MekfState;
using math::Mat3;
using math::Quat;
using math::Vec3;
namespace sn = models::sensors;

constexpr double kDeg = math::kPi / 180.0;
constexpr double kArcsec = kDeg / 3600.0;

TEST(Mekf, TransitionAndProcessNoiseEqualVanLoansExponential) {
  // Continuous error model x' = F x + G n: F = [[-[w x], -I], [0, 0]], G = diag(-I, I),
  // E[n n^T] = diag(sv^2 I, su^2 I) delta. Van Loan (IEEE TAC 23 (1978) 395): exp([[-F, G Qc G^T],
  // [0, F^T]] dt) = [[., Phi^-1 Q], [0, Phi^T]].
  const GyroNoiseModel noise{3e-6, 2e-8};
  test_estimation::Normals n(31, 0);
  for (double th : {0.0, 1e-6, 0.03, 0.09, 0.11, 0.5, 2.0}) {
    const double dt = 5.0;  // long enough for the su^2 dt^3 and rotation terms to matter
    const Vec3 w = n.unit3() * (th / dt);
    Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
    Mat6 F = Mat6::Zero();
    F.topLeftCorner<3, 3>() = -math::skew(w);
    F.topRightCorner<3, 3>() = -Mat3::Identity();
    Mat6 GQG = Mat6::Zero();
    GQG.topLeftCorner<3, 3>() = noise.arw_rad_sqrt_s * noise.arw_rad_sqrt_s * Mat3::Identity();
    GQG.bottomRightCorner<3, 3>() = noise.rrw_rad_s_sqrt_s * noise.rrw_rad_s_sqrt_s * Mat3::Identity();
    A.topLeftCorner<6, 6>() = -F * dt;
    A.topRightCorner<6, 6>() = GQG * dt;
    A.bottomRightCorner<6, 6>() = F.transpose() * dt;
    const Eigen::Matrix<double, 12, 12> E = A.exp();
    const Mat6 Phi = E.bottomRightCorner<6, 6>().transpose();
    const Mat6 Q = Phi * E.topRightCorner<6, 6>();
    const auto t = control::mekf_transition(noise, w, dt);
    EXPECT_LT((t.Phi - Phi).cwiseAbs().maxCoeff(), 1e-13) << th;
    // Q blocks have very different sizes: compare each relative to its own scale
    const double s11 = Q.topLeftCorner<3, 3>().norm(), s12 = Q.topRightCorner<3, 3>().norm(), s22 = Q.bottomRightCorner<3, 3>().norm();
    EXPECT_LT((t.Q.topLeftCorner<3, 3>() - Q.topLeftCorner<3, 3>()).norm(), 1e-11 * s11) << th;
    EXPECT_LT((t.Q.topRightCorner<3, 3>() - Q.topRightCorner<3, 3>()).norm(), 1e-11 * s12) << th;
    EXPECT_LT((t.Q.bottomLeftCorner<3, 3>() - Q.bottomLeftCorner<3, 3>()).norm(), 1e-11 * s12) << th;
    EXPECT_LT((t.Q.bottomRightCorner<3, 3>() - Q.bottomRightCorner<3, 3>()).norm(), 1e-11 * s22) << th;
    std::printf("[ van loan ] theta %.2g: |dPhi| %.1e, rel dQ11 %.1e, dQ12 %.1e, dQ22 %.1e\n", th, (t.Phi - Phi).cwiseAbs().maxCoeff(),
                (t.Q.topLeftCorner<3, 3>() - Q.topLeftCorner<3, 3>()).norm() / s11, (t.Q.topRightCorner<3, 3>() - Q.topRightCorner<3, 3>()).norm() / s12,
                (t.Q.bottomRightCorner<3, 3>() - Q.bottomRightCorner<3, 3>()).norm() / s22);
  }
}

TEST(Mekf, CovarianceWithoutMeasurementsGrowsAsTheClosedForm) {
  // At zero rate the error model is a double integrator per axis: with P0 = diag(pa I, pb I),
  //   P11(t) = pa + pb t^2 + sv^2 t + su^2 t^3 / 3,  P12(t) = -(pb t + su^2 t^2 / 2),  P22(t) = pb + su^2 t.
  const GyroNoiseModel noise{1e-5, 1e-8};
  const double sa = 1e-3, sb = 1e-5;
  MekfState s = control::mekf_initialize(math::quat_identity(), Vec3::Zero(), sa, sb);
  for (int i = 0; i < 3000; ++i) control::mekf_propagate(noise, s, Vec3::Zero(), 1.0);
  const double t = 3000.0, sv2 = 1e-10, su2 = 1e-16, pa = sa * sa, pb = sb * sb;
  const double p11 = pa + pb * t * t + sv2 * t + su2 * t * t * t / 3.0, p12 = -(pb * t + 0.5 * su2 * t * t), p22 = pb + su2 * t;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.P(i, i), p11, 1e-12 * p11);
    EXPECT_NEAR(s.P(i, i + 3), p12, 1e-12 * std::abs(p12));
    EXPECT_NEAR(s.P(i + 3, i + 3), p22, 1e-12 * p22);
    if (i == 0)
      std::printf("[ growth ] rel. errors P11 %.1e, P12 %.1e, P22 %.1e\n", std::abs(s.P(0, 0) / p11 - 1), std::abs(s.P(0, 3) / p12 - 1),
                  std::abs(s.P(3, 3) / p22 - 1));
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_EQ(s.P(i, j), 0.0);
      }
    }
  }
  EXPECT_NEAR(s.t_s, t, 1e-9);
  // With a rate the discrete Q is exact too: 100 steps of 0.5 s equal one step of 50 s.
  const Vec3 w(0.01, -0.02, 0.015);
  MekfState a = control::mekf_initialize(math::quat_identity(), Vec3(1e-4, 0, 0), sa, sb), b = a;
  for (int i = 0; i < 100; ++i) control::mekf_propagate(noise, a, w, 0.5);
  control::mekf_propagate(noise, b, w, 50.0);
  EXPECT_LT((a.P - b.P).cwiseAbs().maxCoeff(), 1e-12 * b.P.cwiseAbs().maxCoeff());
  EXPECT_LT(math::quat_angle_between(a.q_BI, b.q_BI), 1e-13);
}

// ---- Monte Carlo consistency ----------------------------------------------------------------------

struct Scenario {
  double gyro_period = 0.1, update_period = 1.0, duration = 3000.0;
  double arw = 3e-6;            ///< sigma_v [rad/sqrt(s)]
  double rrw = 3e-9;            ///< sigma_u [rad/s/sqrt(s)]
  double bias_sigma = 1.0 * sn::kDegPerHour * 10.0;  ///< turn-on bias, 10 deg/h per axis
  double attitude_sigma = 1e-3; ///< initial attitude error per axis [rad]
  bool star_tracker = true;     ///< else two unit vectors
  double vector_sigma = 1e-4;
  int epoch_every_s = 100;  ///< beyond the estimation error's correlation time (see expect_consistent)
  double filter_noise_scale = 1.0;  ///< the filter's sigma_v, sigma_u and sensor sigmas over the true ones
};

struct CampaignResult {
  std::vector<double> nees_att, nees_bias;  ///< per epoch, summed over runs
  int runs = 0;
  int bias_within_3sigma = 0, bias_axes = 0;  ///< at the end, per axis over all runs
  double bias_sigma_ratio = 0;                ///< final reported bias sigma / initial (run 0)
  double bias_error_run0 = 0, bias_sigma_run0 = 0;
  double nis_sum = 0;
  long nis_count = 0;
  int nis_dof = 3;
};

CampaignResult run_campaign(const Scenario& sc, int runs, std::uint64_t seed) {
  const Vec3 w_true = Vec3(0.1, -0.05, 0.2) * kDeg;  // below the tracker's rate limit (0.5 deg/s)
  const GyroNoiseModel noise{sc.arw * sc.filter_noise_scale, sc.rrw * sc.filter_noise_scale};
  sn::RateGyroParams gyro;
  gyro.name = "g";
  gyro.chain.axes = 3;
  gyro.chain.period_s = sc.gyro_period;
  gyro.chain.white_sigma = Vec3::Constant(sn::white_sigma_from_arw(sc.arw, sc.gyro_period));
  gyro.chain.rw_density = Vec3::Constant(sc.rrw);
  gyro.chain.gm_sigma = Vec3::Constant(sc.bias_sigma);  // tau = inf: a turn-on bias drawn per run
  sn::validate(gyro);
  // a camera whose boresight is not a body axis, so that the body-axis R is not diagonal
  const Mat3 C_SB = math::dcm_from_quat(math::quat_from_axis_angle(Vec3(1, 2, 0.5).normalized(), 0.7));
  sn::StarTrackerParams st = sn::star_tracker_preset("st", C_SB, sc.update_period, 5.0 * kArcsec);
  sn::validate(st);
  const Vec3 st_sigma = st.chain.white_sigma * sc.filter_noise_scale;
  const Vec3 r1_I = Vec3(1, 0, 0), r2_I = Vec3(0.2, 0.9, 0.4).normalized();
  const int steps = static_cast<int>(std::lround(sc.duration / sc.gyro_period));
  const int per_update = static_cast<int>(std::lround(sc.update_period / sc.gyro_period));
  const int per_epoch = static_cast<int>(std::lround(sc.epoch_every_s / sc.gyro_period));
  CampaignResult res;
  res.runs = runs;
  res.nis_dof = sc.star_tracker ? 3 : 2;
  res.nees_att.assign(static_cast<std::size_t>(steps / per_epoch), 0.0);
  res.nees_bias = res.nees_att;
  for (int run = 0; run < runs; ++run) {
    test_estimation::Normals n(seed, static_cast<std::uint32_t>(run));
    const Quat q0 = n.attitude();
    auto truth = [&](double t) { return math::quat_multiply(q0, math::quat_from_axis_angle(w_true.normalized(), w_true.norm() * t)); };
    sn::RateGyroState gs = sn::make_rate_gyro_state(gyro, sn::sensor_noise_stream(seed, static_cast<std::uint32_t>(run), 1));
    sn::StarTrackerState ss = sn::make_star_tracker_state(sn::sensor_noise_stream(seed, static_cast<std::uint32_t>(run), 2));
    // initial estimate: q_hat = q_true (x) dq(-dtheta0), dtheta0 ~ N(0, sigma^2 I); bias estimate 0
    const Vec3 dtheta0 = sc.attitude_sigma * n.vec3();
    MekfState s = control::mekf_initialize(math::quat_multiply(q0, control::quat_from_rotation_vector(-dtheta0)), Vec3::Zero(),
                                           sc.attitude_sigma, sc.bias_sigma);
    const double sigma_b_initial = std::sqrt(s.P(3, 3));
    Vec3 bias_true = Vec3::Zero();
    for (int k = 0; k < steps; ++k) {
      const double t = k * sc.gyro_period;
      const sn::ChainOutput g = sn::sample_rate_gyro(gyro, gs, t, w_true);
      bias_true = gs.chain.gm_bias + gs.chain.rw_bias;  // the gyro's bias at this sample
      control::mekf_propagate(noise, s, g.value.head<3>(), sc.gyro_period);
      const double t1 = (k + 1) * sc.gyro_period;
      const Quat qt = truth(t1);
      if ((k + 1) % per_update == 0) {
        if (sc.star_tracker) {
          const Vec3 bore_B = C_SB.row(2).transpose();
          const sn::ChainOutput m = sn::sample_star_tracker(st, ss, t1, qt, w_true, -bore_B, -bore_B * 1e9, Vec3::Zero());
          EXPECT_TRUE(m.valid);
          const auto inn = control::mekf_update_star_tracker(s, Quat(m.value[0], m.value[1], m.value[2], m.value[3]), C_SB, st_sigma);
          res.nis_sum += inn.nis;
        } else {
          const Mat3 C = math::dcm_from_quat(qt);
          for (const Vec3& r : {r1_I, r2_I}) {
            const auto inn = control::mekf_update_vector(s, test_estimation::noisy_direction(C * r, sc.vector_sigma, n), r,
                                                      sc.vector_sigma * sc.filter_noise_scale);
            res.nis_sum += inn.nis;
          }
        }
        ++res.nis_count;
      }
      if ((k + 1) % per_epoch == 0) {
        const auto e = static_cast<std::size_t>((k + 1) / per_epoch - 1);
        res.nees_att[e] += control::mekf_attitude_nees(s, qt);
        res.nees_bias[e] += control::mekf_bias_nees(s, bias_true);
      }
    }
    for (int i = 0; i < 3; ++i) {
      const double sig = std::sqrt(s.P(3 + i, 3 + i));
      res.bias_within_3sigma += std::abs(s.bias_B[i] - bias_true[i]) < 3.0 * sig;
      ++res.bias_axes;
    }
    if (run == 0) {
      res.bias_sigma_ratio = std::sqrt(s.P.bottomRightCorner<3, 3>().diagonal().maxCoeff()) / sigma_b_initial;
      res.bias_error_run0 = (s.bias_B - bias_true).cwiseAbs().maxCoeff();
      res.bias_sigma_run0 = std::sqrt(s.P.bottomRightCorner<3, 3>().diagonal().minCoeff());
    }
  }
  if (!sc.star_tracker) res.nis_count *= 2;
  return res;
}

/// Share of epochs whose run-averaged NEES lies within the two-sided 95% chi-square bounds of
/// 3 dof averaged over `runs` runs: [chi2_inv(0.025, 3 runs), chi2_inv(0.975, 3 runs)] / runs.
double share_within_bounds(const std::vector<double>& nees_sum, int runs, double& lo, double& hi, double& mean) {
  const boost::math::chi_squared chi(3.0 * runs);
  lo = boost::math::quantile(chi, 0.025) / runs;
  hi = boost::math::quantile(chi, 0.975) / runs;
  int inside = 0;
  mean = 0.0;
  for (double v : nees_sum) {
    const double avg = v / runs;
    inside += avg >= lo && avg <= hi;
    mean += avg / static_cast<double>(nees_sum.size());
  }
  return static_cast<double>(inside) / static_cast<double>(nees_sum.size());
}

// The two-sided 95% bounds hold at each epoch with probability 0.95 for a consistent filter. Epochs
// are 100 s apart, longer than the correlation time of the attitude error (sqrt(r/q) for a
// measurement density r = sigma^2 T and the ARW density q = sigma_v^2: 8 s cross-boresight, 80 s
// about the boresight, 33 s for the two 1e-4 rad vectors), so they are nearly independent: of 30
// epochs at least 80% must be inside (a consistent filter has more than 6 outside with probability
// ~ 0.003; a covariance off by a factor 1.5 puts nearly every epoch outside). The attitude NEES
// averaged over all epochs and runs, chi-square with 3 N M dof for independent epochs, must be within
// its 99% bounds.
void expect_consistent(const CampaignResult& r, const char* what) {
  double lo, hi, mean;
  const double share_att = share_within_bounds(r.nees_att, r.runs, lo, hi, mean);
  const auto M = static_cast<double>(r.nees_att.size());
  const boost::math::chi_squared chi_all(3.0 * r.runs * M);
  const double lo_all = boost::math::quantile(chi_all, 0.005) / (r.runs * M), hi_all = boost::math::quantile(chi_all, 0.995) / (r.runs * M);
  EXPECT_GE(share_att, 0.8) << what << ": attitude NEES bounds [" << lo << ", " << hi << "], mean " << mean;
  EXPECT_GT(mean, lo_all) << what;
  EXPECT_LT(mean, hi_all) << what;
  double blo, bhi, bmean;
  const double share_bias = share_within_bounds(r.nees_bias, r.runs, blo, bhi, bmean);
  EXPECT_GE(share_bias, 0.8) << what << ": bias NEES mean " << bmean;
  // the innovations: mean NIS = its dof
  const boost::math::chi_squared chi_nis(static_cast<double>(r.nis_dof) * static_cast<double>(r.nis_count));
  const double nis_mean = r.nis_sum / static_cast<double>(r.nis_count);
  EXPECT_GT(nis_mean, boost::math::quantile(chi_nis, 0.0005) / static_cast<double>(r.nis_count)) << what;
  EXPECT_LT(nis_mean, boost::math::quantile(chi_nis, 0.9995) / static_cast<double>(r.nis_count)) << what;
  std::printf("[ %s ] attitude NEES mean %.4f (per-epoch bounds %.3f..%.3f, %.0f%% of %d epochs inside; all-epoch bounds %.4f..%.4f); "
              "bias NEES mean %.4f (%.0f%% inside); NIS mean %.4f (dof %d)\n",
              what, mean, lo, hi, 100.0 * share_att, static_cast<int>(M), lo_all, hi_all, bmean, 100.0 * share_bias, nis_mean, r.nis_dof);
}

TEST(Mekf, StarTrackerAndGyroMonteCarloIsConsistentAndTheBiasConverges) {
  const Scenario sc;
  const CampaignResult r = run_campaign(sc, 50, 2026);
  expect_consistent(r, "star tracker + gyro, 50 runs");
  // the bias estimate converges: its reported sigma falls well below the turn-on sigma, and the
  // error is within 3 sigma on (nearly) every axis of every run (expected share 99.7%)
  EXPECT_LT(r.bias_sigma_ratio, 0.1);
  EXPECT_LT(r.bias_error_run0, 3.0 * r.bias_sigma_run0);
  EXPECT_GE(r.bias_within_3sigma, r.bias_axes - 3) << r.bias_within_3sigma << " of " << r.bias_axes;
  std::printf("[ bias ] final sigma / initial %.4f; run 0 error %.3e rad/s, sigma %.3e; %d of %d axes within 3 sigma\n", r.bias_sigma_ratio,
              r.bias_error_run0, r.bias_sigma_run0, r.bias_within_3sigma, r.bias_axes);
}

TEST(Mekf, UnitVectorMonteCarloIsConsistent) {
  Scenario sc;
  sc.star_tracker = false;
  const CampaignResult r = run_campaign(sc, 50, 77);
  expect_consistent(r, "two unit vectors + gyro, 50 runs");
  EXPECT_LT(r.bias_sigma_ratio, 0.5);
}

TEST(Mekf, AMistunedFilterFailsTheNeesCheck) {
  // The check can fail: the same campaign with a filter that believes every noise (gyro and star
  // tracker) 2x smaller than it is reports a covariance 4x too small, and its NEES leaves the bounds.
  Scenario sc;
  sc.duration = 600.0;
  sc.filter_noise_scale = 0.5;
  const CampaignResult r = run_campaign(sc, 50, 2026);
  double lo, hi, mean;
  const double share = share_within_bounds(r.nees_att, r.runs, lo, hi, mean);
  EXPECT_GT(mean, hi);
  EXPECT_LT(share, 0.2);
  std::printf("[ mistuned ] attitude NEES mean %.3f, bounds %.3f..%.3f, %.0f%% of epochs inside\n", mean, lo, hi, 100.0 * share);
}

TEST(Mekf, UpdateShrinksTheCovarianceAndPullsTowardTheMeasurement) {
  MekfState s = control::mekf_initialize(math::quat_identity(), Vec3::Zero(), 1e-2, 1e-5);
  const Quat q_meas = control::quat_from_rotation_vector(Vec3(3e-3, -2e-3, 1e-3));
  const Mat3 C_SB = Mat3::Identity();
  const Vec3 sig(1e-4, 1e-4, 1e-3);
  const auto inn = control::mekf_update_star_tracker(s, q_meas, C_SB, sig);
  // scalar Kalman gains per axis: k = p / (p + r), the estimate moves k of the residual
  for (int i = 0; i < 3; ++i) {
    const double p = 1e-4, rr = sig[i] * sig[i], k = p / (p + rr);
    EXPECT_NEAR(math::rotation_vector_from_quat(s.q_BI)[i], k * inn.residual[i], 1e-12);
    EXPECT_NEAR(s.P(i, i), p * rr / (p + rr), 1e-15);
  }
  EXPECT_THROW(control::mekf_propagate({1e-6, 1e-9}, s, Vec3::Zero(), -1.0), std::invalid_argument);
}

}  // namespace
