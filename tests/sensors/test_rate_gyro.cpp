// Rate gyros: the book's frame dynamics (§1.8, digest T4, T5) against the closed forms, a
// simulated frequency response against W(j nu), the digital rate sensor's figures (§1.8 L935,
// digest §7.2), and the Allan deviation of angle and rate random walk.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/models/sensors/rate_gyro.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

namespace {

constexpr double kDeg = kPi / 180.0;

// A frame of nu = 20 rad/s, xi = 0.707 (book L903), G = 0.01 N m s, J = 1e-4 kg m^2 (not from the
// book, which gives no frame numbers).
GyroFrameParams test_frame(bool cos_beta = false) {
  GyroFrameParams f = frame_for_bandwidth(20.0, 0.707, 1e-4, 0.01);
  f.cos_beta = cos_beta;
  return f;
}

/// Non-overlapping Allan variance of a rate record at cluster size m.
double allan_variance(const std::vector<double>& y, int m) {
  const int K = static_cast<int>(y.size()) / m;
  std::vector<double> avg(static_cast<std::size_t>(K), 0.0);
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < m; ++i) avg[static_cast<std::size_t>(k)] += y[static_cast<std::size_t>(k * m + i)];
    avg[static_cast<std::size_t>(k)] /= m;
  }
  double s = 0.0;
  for (int k = 0; k + 1 < K; ++k) s += std::pow(avg[static_cast<std::size_t>(k + 1)] - avg[static_cast<std::size_t>(k)], 2);
  return 0.5 * s / (K - 1);
}

}  // namespace

TEST(GyroFrame, NaturalFrequencyDampingGainAndThresholdAreTheBooksDefinitionsT4) {
  const GyroFrameParams f = test_frame();
  EXPECT_NEAR(frame_natural_frequency(f), 20.0, 1e-12);  // nu = sqrt(c/J)
  EXPECT_NEAR(frame_damping_ratio(f), 0.707, 1e-12);     // xi = h / (2 sqrt(J c))
  EXPECT_NEAR(frame_gain_s(f), 0.01 / (1e-4 * 400.0), 1e-12);  // k = G/c, c = J nu^2
  // h = 2 xi sqrt(J c) (the corrected book L905): with J = 1e-4, c = 0.04: h = 2 0.707 0.002.
  EXPECT_NEAR(f.damping_Nms_rad, 2.0 * 0.707 * 0.002, 1e-15);
  GyroFrameParams g = f;
  g.dry_friction_Nm = 2e-6;
  EXPECT_NEAR(frame_threshold_rate(g), 2e-4, 1e-18);  // psi'_min = M_T / G ([E8.8])
}

TEST(GyroFrame, FrequencyResponseAtTheNaturalFrequencyT4) {
  // Digest T4: |W(j nu)| = 1/(2 xi) = 0.70721 at xi = 0.707, phase -pi/2; the high-frequency
  // asymptote falls at 40 dB/decade (digest §5 item 4); the phase tends to -pi (atan2, item 3).
  const GyroFrameParams f = test_frame();
  EXPECT_NEAR(frame_magnitude(f, 20.0), 1.0 / (2.0 * 0.707), 1e-12);
  EXPECT_NEAR(frame_magnitude(f, 20.0), 0.70721, 5e-6);
  EXPECT_NEAR(frame_phase_rad(f, 20.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(frame_magnitude(f, 1e-6), 1.0, 1e-12);
  const double slope = 20.0 * std::log10(frame_magnitude(f, 2e5) / frame_magnitude(f, 2e4));
  EXPECT_NEAR(slope, -40.0, 1e-3);
  EXPECT_LT(frame_phase_rad(f, 2e5), -kPi + 1e-3);  // -pi + 2 xi nu / omega
  EXPECT_LT(frame_phase_rad(f, 21.0), -kPi / 2.0);  // continuous through nu (no principal-arctan jump)
}

TEST(GyroFrame, SimulatedSinusoidalRateGivesTheClosedFormAmplitudeAndPhase) {
  // The frame equations integrated by propagate_frame() under psi' = sin(nu t) (sampled every
  // 1 ms, first-order hold): after the transient (10 s = 140 time constants 1/(xi nu)), the
  // readout's first harmonic over 20 periods has amplitude 1/(2 xi) and phase -pi/2. Independent
  // of frame_frequency_response(): the tolerance 1e-4 covers the hold's interpolation error
  // (nu h)^2 / 8 = 5e-5 relative.
  const GyroFrameParams f = test_frame();
  GyroFrameState x;
  x.stuck = false;
  const double nu = 20.0, h = 1e-3;
  double a = 0.0, b = 0.0;
  const int start = 10000, periods = 20;
  const int n = start + static_cast<int>(std::lround(periods * 2.0 * kPi / nu / h));
  const double T_total = (n - start) * h;
  for (int k = 0; k < n; ++k) {
    const double t0 = k * h, t1 = (k + 1) * h;
    propagate_frame(f, x, std::sin(nu * t0), std::sin(nu * t1), h);
    if (k + 1 > start) {
      const double u = frame_readout(f, x);
      a += u * std::sin(nu * t1) * h;
      b += u * std::cos(nu * t1) * h;
    }
  }
  a *= 2.0 / T_total;
  b *= 2.0 / T_total;
  const double amplitude = std::hypot(a, b), phase = std::atan2(b, a);
  EXPECT_NEAR(amplitude, 1.0 / (2.0 * 0.707), 1e-4);
  EXPECT_NEAR(phase, -kPi / 2.0, 1e-4);
  std::printf("[measured] simulated |W(j nu)| = %.6f (%.6f), phase %.6f rad (%.6f)\n", amplitude, 1.0 / 1.414, phase, -kPi / 2);
}

TEST(GyroFrame, SteadyStateIsGOverCTimesTheRateLinearAndWithCosBeta) {
  // Book (1.5): beta = (G/c) psi'. With cos(beta) (1.3), c beta = G psi' cos(beta), solved here by
  // bisection (independent of the model's Newton iteration).
  const GyroFrameParams lin = test_frame(false);
  GyroFrameState x;
  x.stuck = false;
  const double rate = 0.01;
  propagate_frame(lin, x, rate, rate, 5.0);
  EXPECT_NEAR(x.beta_rad, 0.01 / 0.04 * rate, 1e-12);
  EXPECT_NEAR(frame_readout(lin, x), rate, 1e-12);  // calibrated readout k1 (c/G) beta
  const GyroFrameParams nl = test_frame(true);
  const double big = 2.0;  // G psi'/c = 0.5 rad: cos(beta) matters
  GyroFrameState y;
  y.stuck = false;
  propagate_frame(nl, y, big, big, 5.0);
  double lo = 0.0, hi = 0.5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.04 * mid - 0.01 * big * std::cos(mid) < 0.0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(y.beta_rad, 0.5 * (lo + hi), 1e-10);
  EXPECT_LT(y.beta_rad, 0.49);  // visibly below the linear 0.5 rad
  std::printf("[measured] nonlinear steady state beta = %.12f rad, bisection %.12f\n", y.beta_rad, 0.5 * (lo + hi));
}

TEST(GyroFrame, NoFrameMotionBelowTheDryFrictionThresholdT5) {
  // Digest T5: no frame motion while G psi' <= M_T (beta = 0). Just above, the frame breaks away
  // and comes to rest inside the dead band |G psi' cos(beta) - c beta| <= M_T.
  GyroFrameParams f = test_frame(true);
  f.dry_friction_Nm = 1e-5;  // psi'_min = 1e-3 rad/s
  GyroFrameState x;
  propagate_frame(f, x, 0.999e-3, 0.999e-3, 10.0);
  EXPECT_EQ(x.beta_rad, 0.0);
  EXPECT_TRUE(x.stuck);
  GyroFrameState y;
  propagate_frame(f, y, 1.5e-3, 1.5e-3, 10.0);
  EXPECT_GT(y.beta_rad, 0.0);
  EXPECT_TRUE(y.stuck);
  EXPECT_LE(std::abs(0.01 * 1.5e-3 * std::cos(y.beta_rad) - 0.04 * y.beta_rad), 1e-5 * (1 + 1e-12));
  // The assembly's guards: a stuck frame's margin is negative below the threshold.
  EXPECT_LT(frame_breakaway_margin(f, 0.0, 0.999e-3), 0.0);
  EXPECT_GT(frame_breakaway_margin(f, 0.0, 1.001e-3), 0.0);
  const FrameDerivative d = frame_derivative(f, x, 0.5e-3);
  EXPECT_EQ(d.beta_dot, 0.0);
  EXPECT_EQ(d.beta_ddot, 0.0);
}

TEST(RateGyro, IdealGyroMeasuresTheBodyRateInItsAxesPlusBias) {
  RateGyroParams p;
  p.name = "g";
  p.chain.C_SB = kosmodyn::math::passive_rotation(2, 0.4);
  p.chain.bias = Vec3(1e-5, -2e-5, 3e-5);
  validate(p);
  RateGyroState s = make_rate_gyro_state(p, sensor_noise_stream(1, 0, 0));
  const Vec3 w(0.01, -0.02, 0.03);
  const ChainOutput o = sample_rate_gyro(p, s, 0.0, w);
  EXPECT_TRUE(o.valid);
  EXPECT_LT((o.value.head<3>() - (p.chain.C_SB * w + p.chain.bias)).norm(), 1e-17);
}

TEST(RateGyro, FrameDynamicsFollowAStepInRateWithTheSecondOrderResponse) {
  // Sign convention: beta > 0 for a positive rate about the input axis, the calibrated readout
  // equals the rate in steady state. A step of the rate to w after t = 0, sampled every 10 ms,
  // against the linear frame's step response S(t) = 1 - e^(-xi nu t)(cos(wd t) + xi/sqrt(1-xi^2)
  // sin(wd t)), wd = nu sqrt(1 - xi^2) (W(s) of book [E8.7]).
  RateGyroParams p;
  p.name = "dus";
  p.chain.axes = 1;
  p.chain.period_s = 0.01;
  p.frame_dynamics = true;
  p.frame = test_frame(false);
  validate(p);
  RateGyroState s = make_rate_gyro_state(p, sensor_noise_stream(1, 0, 0));
  sample_rate_gyro(p, s, 0.0, Vec3::Zero());  // switched on at rest
  const double w = 0.02, nu = 20.0, xi = 0.707, wd = nu * std::sqrt(1 - xi * xi), T0 = 0.01;
  auto step = [&](double tt) {
    return tt <= 0 ? 0.0 : 1.0 - std::exp(-xi * nu * tt) * (std::cos(wd * tt) + xi / std::sqrt(1 - xi * xi) * std::sin(wd * tt));
  };
  // The hold ramps the rate from 0 to w over the first period T0, so the exact response is the
  // step response averaged over the ramp, (1/T0) int_0^T0 S(t - s) ds (Simpson, 400 intervals).
  auto ramp_step = [&](double t) {
    const int m = 400;
    double acc = 0.0;
    for (int i = 0; i <= m; ++i) acc += (i == 0 || i == m ? 1.0 : (i % 2 ? 4.0 : 2.0)) * step(t - T0 * i / m);
    return acc / (3.0 * m);
  };
  double max_err = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    const ChainOutput o = sample_rate_gyro(p, s, t, Vec3(w, 0, 0));
    max_err = std::max(max_err, std::abs(o.value[0] - w * ramp_step(t)));
  }
  // RK4 substeps of 0.05/nu: local error ~ (0.05)^5, far below the tolerance.
  EXPECT_LT(max_err, 1e-6 * w);
  EXPECT_NEAR(frame_readout(p.frame, s.frames[0]), w, 1e-6 * w);
  EXPECT_GT(s.frames[0].beta_rad, 0.0);
  std::printf("[measured] step response max deviation %.2e of the rate\n", max_err / w);
}

TEST(RateGyro, DigitalRateSensorPresetHasTheBooksFigures) {
  // Book §1.8 L935 in SI (digest §7.2): bias 0.3 deg/h = 1.454e-6 rad/s, noise 0.1 deg/h =
  // 4.848e-7 rad/s, LSB 2e-3 deg/h = 9.696e-9 rad/s; range 0.5 deg/s (2 deg/s extended).
  const RateGyroParams p = digital_rate_sensor_preset("dus", Mat3::Identity(), 0.1, false);
  validate(p);
  EXPECT_NEAR(p.chain.bias[0], 1.454e-6, 0.001e-6);
  EXPECT_NEAR(p.chain.white_sigma[1], 4.848e-7, 0.001e-7);
  EXPECT_NEAR(p.chain.lsb[0], 9.696e-9, 0.001e-9);
  EXPECT_NEAR(p.chain.range[0], 0.5 * kDeg, 1e-15);
  EXPECT_NEAR(digital_rate_sensor_preset("x", Mat3::Identity(), 0.1, true).chain.range[0], 2.0 * kDeg, 1e-15);
  EXPECT_NEAR(frame_natural_frequency(p.frame), 2 * kPi * 5.0, 1e-9);  // book L911: bandwidth 5 Hz
  RateGyroState s = make_rate_gyro_state(p, sensor_noise_stream(1, 0, 0));
  const ChainOutput o = sample_rate_gyro(p, s, 0.0, Vec3(0.6 * kDeg, -3.0 * kDeg, 0.0));
  EXPECT_EQ(o.value[0], 0.5 * kDeg);
  EXPECT_EQ(o.value[1], -0.5 * kDeg);
  EXPECT_TRUE(o.flags & kFlagRangeClipped);
  const ChainOutput q = sample_rate_gyro(p, s, 0.1, Vec3(1e-3, 2e-4, 0.0));
  const double steps = q.value[0] / p.chain.lsb[0];
  EXPECT_NEAR(steps, std::round(steps), 1e-6);  // on the LSB grid
  EXPECT_NEAR(q.value[0], 1e-3 + p.chain.bias[0], 6 * p.chain.white_sigma[0] + p.chain.lsb[0]);
}

TEST(RateGyro, RedundantSetMeasuresEveryBodyAxisTwice) {
  const auto set = digital_rate_sensor_redundant_set(0.1, false);
  Vec3 coverage = Vec3::Zero();
  for (const RateGyroParams& p : set) {
    validate(p);
    for (int row = 0; row < p.chain.axes; ++row) coverage += p.chain.C_SB.row(row).transpose().cwiseAbs();
  }
  EXPECT_EQ(coverage, Vec3(2, 2, 2));
}

TEST(RateGyro, AllanDeviationOfAngleRandomWalkAndRateRandomWalk) {
  // ARW N: white rate noise sigma = N/sqrt(T) gives sigma_A(tau) = N / sqrt(tau) exactly for
  // cluster averages (IEEE Std 952-1997, Annex C). RRW K: for the discrete random walk of the
  // chain (increments K sqrt(T)) the Allan variance at m samples is exactly
  // K^2 T (2 m^2 + 1) / (6 m) -> K^2 tau / 3 (derived in docs/sensors.md). The estimate from one
  // record is averaged over R independent gyros; tolerance 4 standard errors of that average.
  const double T = 0.1, N = 1e-4, K = 2e-6;
  RateGyroParams arw;
  arw.name = "arw";
  arw.chain.axes = 1;
  arw.chain.period_s = T;
  arw.chain.white_sigma[0] = white_sigma_from_arw(N, T);
  RateGyroParams rrw = arw;
  rrw.chain.white_sigma[0] = 0.0;
  rrw.chain.rw_density[0] = K;
  const int R = 200, n = 4000;
  for (int which = 0; which < 2; ++which) {
    const RateGyroParams& p = which == 0 ? arw : rrw;
    for (int m : {1, 10, 100}) {
      std::vector<double> est;
      for (int r = 0; r < R; ++r) {
        RateGyroState s = make_rate_gyro_state(p, sensor_noise_stream(77, static_cast<std::uint32_t>(which), static_cast<std::uint32_t>(r)));
        std::vector<double> y;
        for (int k = 0; k < n; ++k) y.push_back(sample_rate_gyro(p, s, k * T, Vec3::Zero()).value[0]);
        est.push_back(allan_variance(y, m));
      }
      double mean = 0.0, var = 0.0;
      for (double e : est) mean += e;
      mean /= R;
      for (double e : est) var += (e - mean) * (e - mean);
      const double se = std::sqrt(var / (R - 1) / R);
      const double tau = m * T;
      const double expected = which == 0 ? N * N / tau : K * K * T * (2.0 * m * m + 1) / (6.0 * m);
      EXPECT_NEAR(mean, expected, 4.0 * se) << (which == 0 ? "ARW" : "RRW") << " m = " << m;
      std::printf("[measured] %s sigma_A(%.1f s) = %.4e, closed form %.4e (4 SE: %.1f %%)\n", which == 0 ? "ARW" : "RRW", tau,
                  std::sqrt(mean), std::sqrt(expected), 200.0 * se / expected);
    }
  }
}

TEST(RateGyro, ValidateRefusesAFrameWithoutStiffness) {
  RateGyroParams p;
  p.name = "g7";
  p.frame_dynamics = true;
  p.frame = test_frame();
  p.frame.stiffness_Nm_rad = 0.0;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate gyro 'g7': frame.stiffness"), std::string::npos) << e.what();
  }
  p.frame = test_frame();
  p.frame.momentum_Nms = -1.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
}
