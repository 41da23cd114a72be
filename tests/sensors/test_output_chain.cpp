// The common output chain (issue 13 S1): its error processes against their closed forms with
// stated statistical tolerances (fixed seeds), its deterministic stages exactly, its faults, the
// per-sensor random streams, and validate().
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/models/sensors/output_chain.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

namespace {

OutputChainParams one_axis(double period = 0.1) {
  OutputChainParams p;
  p.axes = 1;
  p.period_s = period;
  return p;
}

struct Moments {
  double mean = 0.0, var = 0.0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= static_cast<double>(x.size() - 1);
  return m;
}

std::vector<double> run(const OutputChainParams& p, const NoiseStream& ns, int n, int axis = 0, double input = 0.0) {
  OutputChainState s = make_chain_state(ns);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out.push_back(sample(p, s, k * p.period_s, Vec3::Constant(input), true).value[axis]);
  return out;
}

}  // namespace

TEST(NoiseStream, NormalsHaveUnitVarianceAndAreIndependentOfEachOther) {
  // 2e5 draws: the mean's std is 1/sqrt(N); the variance's std is sqrt(2/N) (normal kurtosis).
  const NoiseStream ns = sensor_noise_stream(12345, 0, 7);
  const int N = 200000;
  std::vector<double> a, b;
  for (int k = 0; k < N; ++k) {
    a.push_back(standard_normal(ns, static_cast<std::uint64_t>(k), 0));
    b.push_back(standard_normal(ns, static_cast<std::uint64_t>(k), 1));
  }
  const Moments ma = moments(a), mb = moments(b);
  const double tol_mean = 4.0 / std::sqrt(N), tol_var = 4.0 * std::sqrt(2.0 / N);
  EXPECT_NEAR(ma.mean, 0.0, tol_mean);
  EXPECT_NEAR(mb.mean, 0.0, tol_mean);
  EXPECT_NEAR(ma.var, 1.0, tol_var);
  EXPECT_NEAR(mb.var, 1.0, tol_var);
  double cross = 0.0;
  for (int k = 0; k < N; ++k) cross += a[static_cast<std::size_t>(k)] * b[static_cast<std::size_t>(k)];
  EXPECT_NEAR(cross / N, 0.0, tol_mean);  // the two halves of a Box-Muller pair are uncorrelated
  std::printf("[measured] normals: mean %.2e var %.5f, pair correlation %.2e (tol %.1e)\n", ma.mean, ma.var, cross / N, tol_mean);
}

TEST(NoiseStream, StreamsDependOnSeedRunAndSensorOnly) {
  const NoiseStream a = sensor_noise_stream(1, 0, 0), b = sensor_noise_stream(1, 0, 1), c = sensor_noise_stream(1, 1, 0),
                    d = sensor_noise_stream(2, 0, 0), a2 = sensor_noise_stream(1, 0, 0);
  for (std::uint64_t k = 0; k < 10; ++k) {
    const double x = standard_normal(a, k, 3);
    EXPECT_EQ(x, standard_normal(a2, k, 3));
    EXPECT_NE(x, standard_normal(b, k, 3));
    EXPECT_NE(x, standard_normal(c, k, 3));
    EXPECT_NE(x, standard_normal(d, k, 3));
  }
  // A pure function of (stream, k, slot): asking again, or out of order, gives the same number.
  EXPECT_EQ(standard_normal(a, 1000000, 5), standard_normal(a2, 1000000, 5));
  const double u = uniform01(a, 3, 0);
  EXPECT_GT(u, 0.0);
  EXPECT_LT(u, 1.0);
  EXPECT_NE(u, standard_normal(a, 3, 0));
}

TEST(OutputChain, WhiteNoiseMeanAndVarianceMatchTheConfiguredValues) {
  OutputChainParams p = one_axis();
  p.bias[0] = 0.3;
  p.white_sigma[0] = 2.0;
  const int N = 200000;
  const Moments m = moments(run(p, sensor_noise_stream(99, 0, 0), N));
  EXPECT_NEAR(m.mean, 0.3, 4.0 * 2.0 / std::sqrt(N));
  EXPECT_NEAR(m.var, 4.0, 4.0 * 4.0 * std::sqrt(2.0 / N));
  std::printf("[measured] white: mean %.5f (0.3), var %.4f (4), tol %.4f\n", m.mean, m.var, 16.0 * std::sqrt(2.0 / N));
}

TEST(OutputChain, GaussMarkovIsStationaryWithAutocorrelationPhiToTheLag) {
  // phi = exp(-T/tau) = exp(-0.1). Across M independent sensors (streams), at samples k = 0 and
  // k = 200, the variance is sigma^2 (stationary from the first sample); along one long record the
  // lag-m autocorrelation is phi^m, with Bartlett's variance of the estimate for an AR(1) process
  //   Var r_m ~ (1/N) [ (1 + phi^2)(1 - phi^(2m)) / (1 - phi^2) - 2 m phi^(2m) ]
  // (Box & Jenkins, Time Series Analysis, eq. 2.1.15 specialised to AR(1)); tolerance 4 std.
  OutputChainParams p = one_axis(0.1);
  p.gm_sigma[0] = 1.5;
  p.gm_tau_s[0] = 1.0;
  const double phi = std::exp(-0.1);
  const int M = 20000;
  std::vector<double> at0, at200;
  for (int j = 0; j < M; ++j) {
    const auto x = run(p, sensor_noise_stream(5, 0, static_cast<std::uint32_t>(j)), 201);
    at0.push_back(x[0]);
    at200.push_back(x[200]);
  }
  const double tol_var = 4.0 * 2.25 * std::sqrt(2.0 / M);
  EXPECT_NEAR(moments(at0).var, 2.25, tol_var);
  EXPECT_NEAR(moments(at200).var, 2.25, tol_var);
  const int N = 400000;
  const auto x = run(p, sensor_noise_stream(6, 0, 0), N);
  const Moments m = moments(x);
  for (int lag : {1, 5, 10, 30}) {
    double c = 0.0;
    for (int k = 0; k + lag < N; ++k) c += (x[static_cast<std::size_t>(k)] - m.mean) * (x[static_cast<std::size_t>(k + lag)] - m.mean);
    const double r = c / (N - lag) / m.var;
    const double p2m = std::pow(phi, 2 * lag);
    const double var_r = ((1 + phi * phi) * (1 - p2m) / (1 - phi * phi) - 2 * lag * p2m) / N;
    EXPECT_NEAR(r, std::pow(phi, lag), 4.0 * std::sqrt(var_r)) << "lag " << lag;
    std::printf("[measured] Gauss-Markov r(%d) = %.4f, phi^k = %.4f, tol %.4f\n", lag, r, std::pow(phi, lag), 4.0 * std::sqrt(var_r));
  }
  std::printf("[measured] Gauss-Markov var at k=0 %.4f, k=200 %.4f (2.25, tol %.4f)\n", moments(at0).var, moments(at200).var, tol_var);
}

TEST(OutputChain, InfiniteCorrelationTimeIsAConstantBiasDrawnOncePerSensor) {
  OutputChainParams p = one_axis();
  p.gm_sigma[0] = 1.0;  // tau = inf by default
  const auto x = run(p, sensor_noise_stream(3, 0, 0), 50);
  for (double v : x) EXPECT_EQ(v, x[0]);
  const auto y = run(p, sensor_noise_stream(3, 0, 1), 50);
  EXPECT_NE(x[0], y[0]);
}

TEST(OutputChain, RandomWalkVarianceGrowsAsKSquaredTimesTime) {
  // Var w_k = K^2 k T, across M streams; tolerance 4 Var sqrt(2/M).
  OutputChainParams p = one_axis(0.5);
  p.rw_density[0] = 0.2;
  const int M = 20000;
  std::vector<double> a10, a100;
  for (int j = 0; j < M; ++j) {
    const auto x = run(p, sensor_noise_stream(8, 0, static_cast<std::uint32_t>(j)), 101);
    EXPECT_EQ(x[0], 0.0);
    a10.push_back(x[10]);
    a100.push_back(x[100]);
  }
  const double v10 = 0.04 * 10 * 0.5, v100 = 0.04 * 100 * 0.5;
  EXPECT_NEAR(moments(a10).var, v10, 4.0 * v10 * std::sqrt(2.0 / M));
  EXPECT_NEAR(moments(a100).var, v100, 4.0 * v100 * std::sqrt(2.0 / M));
  std::printf("[measured] random walk var k=10 %.5f (%.5f), k=100 %.4f (%.4f)\n", moments(a10).var, v10, moments(a100).var, v100);
}

TEST(OutputChain, SensorsGiveTheSameStreamWhateverTheOrderTheyAreSampledIn) {
  OutputChainParams p;
  p.white_sigma = Vec3(1.0, 2.0, 3.0);
  p.gm_sigma = Vec3::Constant(0.5);
  p.gm_tau_s = Vec3::Constant(3.0);
  p.rw_density = Vec3::Constant(0.1);
  const int n = 200;
  std::vector<Vec3> alone_a, alone_b, mixed_a, mixed_b;
  {
    OutputChainState a = make_chain_state(sensor_noise_stream(42, 3, 0));
    for (int k = 0; k < n; ++k) alone_a.push_back(sample(p, a, 0.1 * k, Vec3::Zero(), true).value.head<3>());
    OutputChainState b = make_chain_state(sensor_noise_stream(42, 3, 1));
    for (int k = 0; k < n; ++k) alone_b.push_back(sample(p, b, 0.1 * k, Vec3::Zero(), true).value.head<3>());
  }
  {
    // Interleaved, b first, with a third sensor drawing in between.
    OutputChainState a = make_chain_state(sensor_noise_stream(42, 3, 0)), b = make_chain_state(sensor_noise_stream(42, 3, 1)),
                     c = make_chain_state(sensor_noise_stream(42, 3, 2));
    for (int k = 0; k < n; ++k) {
      mixed_b.push_back(sample(p, b, 0.1 * k, Vec3::Zero(), true).value.head<3>());
      sample(p, c, 0.1 * k, Vec3::Zero(), true);
      mixed_a.push_back(sample(p, a, 0.1 * k, Vec3::Zero(), true).value.head<3>());
    }
  }
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(alone_a[static_cast<std::size_t>(k)], mixed_a[static_cast<std::size_t>(k)]);
    EXPECT_EQ(alone_b[static_cast<std::size_t>(k)], mixed_b[static_cast<std::size_t>(k)]);
  }
  EXPECT_NE(alone_a[5], alone_b[5]);
}

TEST(OutputChain, SwitchingOneTermOffLeavesTheOthersRealisationsUnchanged) {
  OutputChainParams both = one_axis();
  both.white_sigma[0] = 1.0;
  both.gm_sigma[0] = 0.7;
  both.gm_tau_s[0] = 2.0;
  OutputChainParams white = both, gm = both;
  white.gm_sigma[0] = 0.0;
  gm.white_sigma[0] = 0.0;
  const NoiseStream ns = sensor_noise_stream(11, 0, 4);
  const auto x = run(both, ns, 100), w = run(white, ns, 100), g = run(gm, ns, 100);
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], w[k] + g[k], 1e-15);
}

TEST(OutputChain, QuantisationRangeSaturationAndLossAreExact) {
  OutputChainParams p = one_axis();
  p.lsb[0] = 0.25;
  p.range[0] = 1.0;
  OutputChainState s = make_chain_state(sensor_noise_stream(1, 0, 0));
  auto y = [&](double u) { return sample(p, s, 0.0, Vec3(u, 0, 0), true); };
  EXPECT_EQ(y(0.1).value[0], 0.0);
  EXPECT_EQ(y(0.125).value[0], 0.25);    // half away from zero
  EXPECT_EQ(y(-0.125).value[0], -0.25);
  EXPECT_EQ(y(-0.374).value[0], -0.25);
  EXPECT_EQ(y(0.38).value[0], 0.5);
  const ChainOutput clipped = y(1.3);
  EXPECT_EQ(clipped.value[0], 1.0);
  EXPECT_TRUE(clipped.valid);
  EXPECT_TRUE(clipped.flags & kFlagRangeClipped);
  // The static characteristic of book Fig. 1.23: linear, saturated beyond the linear zone, lost
  // beyond the loss limit.
  OutputChainParams q = one_axis();
  q.linear_limit[0] = 2.0;
  q.loss_limit[0] = 5.0;
  OutputChainState t = make_chain_state(sensor_noise_stream(1, 0, 0));
  EXPECT_EQ(sample(q, t, 0, Vec3(1.5, 0, 0), true).value[0], 1.5);
  const ChainOutput sat = sample(q, t, 0, Vec3(-3.0, 0, 0), true);
  EXPECT_EQ(sat.value[0], -2.0);
  EXPECT_TRUE(sat.valid && (sat.flags & kFlagSaturated));
  const ChainOutput lost = sample(q, t, 0, Vec3(5.5, 0, 0), true);
  EXPECT_FALSE(lost.valid);
  EXPECT_TRUE(lost.flags & kFlagLost);
  EXPECT_EQ(lost.value[0], 0.0);
  const ChainOutput unavailable = sample(q, t, 0, Vec3(1.0, 0, 0), false);
  EXPECT_FALSE(unavailable.valid);
  EXPECT_TRUE(unavailable.flags & kFlagUnavailable);
}

TEST(OutputChain, ScaleFactorMisalignmentAndMountingAreTheMatrixProduct) {
  OutputChainParams p;
  p.C_SB = kosmodyn::math::passive_rotation(3, 0.3) * kosmodyn::math::passive_rotation(1, -0.2);
  p.scale_factor = Vec3(0.01, -0.02, 0.005);
  p.misalignment << 0, 1e-3, -2e-3, 3e-3, 0, 4e-4, -5e-4, 6e-3, 0;
  OutputChainState s = make_chain_state(sensor_noise_stream(1, 0, 0));
  const Vec3 x_B(0.3, -0.7, 1.1);
  const Vec3 u = sensor_from_body(p, x_B);
  const Vec3 expected = (Mat3::Identity() + p.scale_factor.asDiagonal().toDenseMatrix() + p.misalignment) * p.C_SB * x_B;
  const Vec3 got = sample(p, s, 0.0, u, true).value.head<3>();
  EXPECT_LT((got - expected).norm(), 1e-15);
}

TEST(OutputChain, DelayOutputsTheMeasurementOfDSamplesBefore) {
  OutputChainParams p = one_axis(0.2);
  p.delay_samples = 3;
  OutputChainState s = make_chain_state(sensor_noise_stream(1, 0, 0));
  for (int k = 0; k < 40; ++k) {
    const double t = 0.2 * k;
    const ChainOutput o = sample(p, s, t, Vec3(10.0 + k, 0, 0), true);
    if (k < 3) {
      EXPECT_FALSE(o.valid);
      EXPECT_TRUE(o.flags & kFlagNoSampleYet);
    } else {
      EXPECT_TRUE(o.valid);
      EXPECT_EQ(o.value[0], 10.0 + (k - 3));
      EXPECT_EQ(o.measured_at_s, 0.2 * (k - 3));
    }
  }
  p.delay_samples = kMaxDelaySamples;  // the longest delay, through the ring's wrap-around
  OutputChainState r = make_chain_state(sensor_noise_stream(1, 0, 0));
  for (int k = 0; k < 100; ++k) {
    const ChainOutput o = sample(p, r, 0.2 * k, Vec3(k, 0, 0), true);
    if (k >= kMaxDelaySamples) {
      EXPECT_EQ(o.value[0], k - kMaxDelaySamples);
    }
  }
}

TEST(OutputChain, FaultsActInTheirWindows) {
  OutputChainParams p;
  p.axes = 2;
  p.period_s = 1.0;
  p.fault_count = 4;
  p.faults[0] = {FaultKind::Stuck, 10.0, 5.0, Vec3::Zero()};
  p.faults[1] = {FaultKind::Off, 20.0, 3.0, Vec3::Zero()};
  p.faults[2] = {FaultKind::Spike, 30.5, 0.0, Vec3(100.0, -50.0, 0)};  // one sample: t = 31
  p.faults[3] = {FaultKind::BiasDrift, 40.0, kInf, Vec3(0.5, 0.0, 0)};
  validate(p, "test");
  OutputChainState s = make_chain_state(sensor_noise_stream(1, 0, 0));
  for (int k = 0; k < 60; ++k) {
    const double t = k;
    const Vec3 u(k, -2.0 * k, 0.0);
    const ChainOutput o = sample(p, s, t, u, true);
    if (k >= 10 && k < 15) {
      EXPECT_TRUE(o.valid) << k;  // a stuck sensor still says valid
      EXPECT_EQ(o.value[0], 10.0) << k;
      EXPECT_EQ(o.value[1], -20.0) << k;
      EXPECT_TRUE(o.flags & kFlagStuck);
    } else if (k >= 20 && k < 23) {
      EXPECT_FALSE(o.valid) << k;
      EXPECT_TRUE(o.flags & kFlagOff);
    } else if (k == 31) {
      EXPECT_EQ(o.value[0], 31.0 + 100.0);
      EXPECT_EQ(o.value[1], -62.0 - 50.0);
      EXPECT_TRUE(o.flags & kFlagSpike);
    } else if (k >= 40) {
      EXPECT_NEAR(o.value[0], k + 0.5 * (k - 40), 1e-12) << k;
      EXPECT_EQ(o.value[1], -2.0 * k);
    } else {
      EXPECT_TRUE(o.valid) << k;
      EXPECT_EQ(o.value[0], k) << k;
      EXPECT_EQ(o.flags, 0u) << k;
    }
  }
}

TEST(OutputChain, ValidateRefusesBadParametersNamingTheField) {
  auto refuses = [](const OutputChainParams& p, const std::string& field) {
    try {
      validate(p, "gyro 'g1'");
      ADD_FAILURE() << "accepted, expected a complaint about " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("gyro 'g1'"), std::string::npos) << e.what();
    }
  };
  const OutputChainParams good;
  EXPECT_NO_THROW(validate(good, "x"));
  OutputChainParams p = good;
  p.axes = 0;
  refuses(p, "axes");
  p = good;
  p.period_s = -0.1;
  refuses(p, "period");
  p = good;
  p.delay_samples = kMaxDelaySamples + 1;
  refuses(p, "delay");
  p = good;
  p.C_SB(0, 1) = 0.1;
  refuses(p, "mounting");
  p = good;
  p.C_SB = -Mat3::Identity();
  refuses(p, "mounting");
  p = good;
  p.misalignment(1, 1) = 0.01;
  refuses(p, "misalignment");
  p = good;
  p.white_sigma[1] = -1.0;
  refuses(p, "white_sigma[1]");
  p = good;
  p.gm_tau_s[2] = 0.0;
  refuses(p, "gm_tau[2]");
  p = good;
  p.rw_density[0] = std::nan("");
  refuses(p, "rw_density[0]");
  p = good;
  p.lsb[0] = -1e-3;
  refuses(p, "lsb[0]");
  p = good;
  p.range[1] = 0.0;
  refuses(p, "range[1]");
  p = good;
  p.scale_factor[0] = -1.0;
  refuses(p, "scale_factor[0]");
  p = good;
  p.fault_count = 1;
  p.faults[0].duration_s = -1.0;
  refuses(p, "faults[0] (off).duration");
  p.fault_count = kMaxFaults + 1;
  refuses(p, "faults");
}
