// Sun coordinator (issue 13, S9; book §1.6 L644-665): the servo loop's steady lag against its
// closed form w / K with the whole-step bound, the raster's capture time against the scan
// geometry, the 2'' LSB, the loss in eclipse and the re-acquisition at the shadow's exit at the
// times the orbit geometry predicts, the gimbal stop, the argument checks.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "kosmodyn/models/sensors/sun_coordinator.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

namespace {
constexpr double kDeg = kPi / 180.0;
constexpr double kArcmin = kDeg / 60.0;
constexpr double kArcsec = kDeg / 3600.0;
const Vec3 kFarEarth_B(0.0, 0.0, -7.0e6);  // the Earth 7000 km along -z: never between the head and a Sun near +z

/// Independent of the model: active rotations about x and y.
Vec3 rot_x(double a, const Vec3& v) { return {v.x(), std::cos(a) * v.y() - std::sin(a) * v.z(), std::sin(a) * v.y() + std::cos(a) * v.z()}; }
Vec3 rot_y(double a, const Vec3& v) { return {std::cos(a) * v.x() + std::sin(a) * v.z(), v.y(), -std::sin(a) * v.x() + std::cos(a) * v.z()}; }
double sep_angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

SunCoordinatorParams quiet_preset(double T = 0.05) {
  SunCoordinatorParams p = sun_coordinator_preset("sc", Mat3::Identity(), T);
  validate(p);
  return p;
}
}  // namespace

TEST(SunCoordinator, PresetHasTheBookLsbAndAStableNoOvershootLoop) {
  const SunCoordinatorParams p = quiet_preset();
  EXPECT_NEAR(p.chain.lsb[0], 2.0 * kArcsec, 1e-18);  // book L663: reductosyn LSB 2''
  EXPECT_NEAR(p.chain.lsb[1], 2.0 * kArcsec, 1e-18);
  EXPECT_NEAR(p.outer.step_rad, 4.0 * kArcsec, 1e-15);  // 1.8 deg / 1620
  EXPECT_LE(p.loop_gain_1_s * p.chain.period_s, 1.0);
  // the steady lag at the limit rate K * 1' is 1': the preset's K covers LEO's orbital rate 1.1e-3 rad/s
  EXPECT_GE(p.loop_gain_1_s * kArcmin, 1.1e-3);
}

// The loop e_(k+1) = (1 - K T) e_k + w T (rate held over the sample) settles at e = w / K; whole
// steps add < 2 steps (DERIVED in sun_coordinator.hpp). Checked per axis (outer: the Sun turning
// about x_G; inner: about y_G) at the GEO orbital rate (Elektro, book L646), at LEO's (500 km) and
// at 0.85 K * 1' (lag 51'' + 2 steps, inside the 1' track threshold), with the measured direction's error against
// the book's 1' (L665).
TEST(SunCoordinator, TrackingLagUnderABodyRateIsRateOverLoopGainWithinTwoSteps) {
  const SunCoordinatorParams p = quiet_preset();
  const double T = p.chain.period_s, K = p.loop_gain_1_s, step = p.outer.step_rad;
  for (const double w : {7.292e-5, 1.1068e-3, 0.85 * K * kArcmin}) {
    for (int axis = 0; axis < 2; ++axis) {
      SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
      double worst_lag_dev = 0.0, worst_out = 0.0, mean = 0.0;
      int n_track = 0, n = 0;
      for (int k = 0; k <= 1200; ++k) {
        const double t = k * T, a = w * t;
        const Vec3 sun = axis == 0 ? rot_x(a, Vec3::UnitZ()) : rot_y(a, Vec3::UnitZ());
        const SunCoordinatorOutput o = sample_sun_coordinator(p, s, t, sun, kFarEarth_B);
        const Vec3 los = rot_x(o.outer_rad, rot_y(o.inner_rad, Vec3::UnitZ()));
        if (t < 10.0 / K) continue;  // (1 - K T)^k: 1.7e-5 of the start-up after 10 time constants
        ASSERT_EQ(o.mode, SunCoordinatorMode::Track) << "t = " << t;
        ASSERT_TRUE(o.angles.valid);
        const double lag = sep_angle(los, sun);
        worst_lag_dev = std::max(worst_lag_dev, std::abs(lag - w / K));
        worst_out = std::max(worst_out, sep_angle(o.sun_B, sun));
        mean += lag;
        ++n;
        ++n_track;
      }
      ASSERT_GT(n_track, 1000);
      EXPECT_LT(worst_lag_dev, 2.0 * step) << "w = " << w << " axis " << axis;
      // the output: the lag plus the 2'' LSB (half an LSB per angle, both angles)
      EXPECT_LE(worst_out, w / K + 2.0 * step + std::sqrt(2.0) * kArcsec + 1e-12);
      EXPECT_LT(worst_out, 1.0 * kArcmin) << "w = " << w;
      RecordProperty("w" + std::to_string(w) + "_axis" + std::to_string(axis) + "_lag_dev_arcsec_out_arcsec",
                     std::to_string(worst_lag_dev / kArcsec) + " " + std::to_string(worst_out / kArcsec));
    }
  }
}

// The fine head's white noise sigma through the loop: e_(k+1) = (1 - K T) e_k - K T n_k gives the
// gimbal's error the stationary variance sigma^2 (K T)^2 / (1 - (1 - K T)^2) = sigma^2 K T / (2 - K T)
// (DERIVED), i.e. 0.378 sigma at K T = 0.25; the whole steps (4'' against 40'') add about 1 %.
// 20000 samples with a correlation time of 1/(K T) = 4 samples: ~1.4 % statistical error on the std.
TEST(SunCoordinator, HeadNoiseThroughTheLoopMatchesTheSampledLoopVariance) {
  SunCoordinatorParams p = quiet_preset();
  p.head_noise_rad = 40.0 * kArcsec;
  p.track_threshold_rad = 3.0 * kArcmin;
  validate(p);
  const double KT = p.loop_gain_1_s * p.chain.period_s, expected = p.head_noise_rad * std::sqrt(KT / (2.0 - KT));
  const Vec3 sun = rot_x(0.2 * kDeg, rot_y(-0.3 * kDeg, Vec3::UnitZ()));
  for (const std::uint32_t sensor : {0u, 7u}) {
    SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(2026, 0, sensor));
    double sum2_o = 0, sum2_i = 0, sum_o = 0, sum_i = 0;
    int n = 0;
    for (int k = 0; k < 21000; ++k) {
      const SunCoordinatorOutput o = sample_sun_coordinator(p, s, k * p.chain.period_s, sun, kFarEarth_B);
      if (k < 1000) continue;
      ASSERT_TRUE(o.sun_in_head);
      const double eo = o.outer_rad - 0.2 * kDeg, ei = o.inner_rad + 0.3 * kDeg;
      sum_o += eo, sum_i += ei, sum2_o += eo * eo, sum2_i += ei * ei;
      ++n;
    }
    const double sd_o = std::sqrt(sum2_o / n - std::pow(sum_o / n, 2)), sd_i = std::sqrt(sum2_i / n - std::pow(sum_i / n, 2));
    EXPECT_NEAR(sd_o / expected, 1.0, 0.06) << "sensor " << sensor;
    EXPECT_NEAR(sd_i / expected, 1.0, 0.06) << "sensor " << sensor;
    EXPECT_LT(std::abs(sum_o / n), 0.1 * expected);  // no bias from the noise
    RecordProperty("noise_sd_ratio_sensor" + std::to_string(sensor), std::to_string(sd_o / expected) + " " + std::to_string(sd_i / expected));
  }
}

// Capture time from the raster's geometry: the outer axis sweeps at f_max step = 1000 x 4'' =
// 1.11 deg/s (50 steps a sample at 20 Hz). The Sun on the starting lane (inner 0) at outer 40.01 deg
// enters the head's +-2 deg field when outer >= 38.01 deg: the first sample k with 50 k steps >=
// 38.01 deg / 4'' = 34209 steps, k = 685. On the next lane (inner 3.6 deg = 3240 steps) at
// outer -30.01 deg: 81000 steps to the +90 deg stop (1620 samples), 3240 steps of lane change at 50
// a sample (65 samples), then back down to -28.01 deg = -25209 steps (106209 steps: 2125 samples).
TEST(SunCoordinator, RasterCaptureTimeMatchesTheScanGeometry) {
  const SunCoordinatorParams p = quiet_preset();
  const double T = p.chain.period_s;
  auto first_capture = [&](const Vec3& sun) {
    SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
    for (int k = 0; k < 20000; ++k) {
      const SunCoordinatorOutput o = sample_sun_coordinator(p, s, k * T, sun, Vec3(-7.0e6, 0, 0));
      if (o.mode != SunCoordinatorMode::Search) {
        EXPECT_EQ(o.mode, SunCoordinatorMode::Capture);
        EXPECT_TRUE(o.sun_in_head);
        return k;
      }
    }
    return -1;
  };
  // lane 0: exact (one segment, no turnaround)
  EXPECT_EQ(first_capture(rot_x(40.01 * kDeg, Vec3::UnitZ())), 685);
  // lane 1: each segment in whole samples; the turnarounds may cost one sample each
  const int predicted = 1620 + 65 + 2125;
  const int got = first_capture(rot_x(-30.01 * kDeg, rot_y(3.6 * kDeg, Vec3::UnitZ())));
  RecordProperty("lane1_samples", got);
  EXPECT_GE(got, predicted - 1);
  EXPECT_LE(got, predicted + 2);
}

// The coarse channel's slew (the book's two-stage scheme, L640): both axes at f_max step
// (50 steps a sample) to the Sun's angles rounded to 1 deg; the capture is at the first sample whose
// gimbal position (outer min(50 k, 45000) steps, inner max(-50 k, -18000)) puts the Sun in the head's
// +-2 deg square, computed here by independent rotations.
TEST(SunCoordinator, CoarseChannelSlewCapturesWhereTheSlewGeometryPutsTheSunInTheHead) {
  SunCoordinatorParams p = quiet_preset();
  p.coarse_half_fov_rad = kPi;
  validate(p);
  const double step = p.outer.step_rad, h = p.head_half_fov_rad;
  const Vec3 sun = rot_x(50.0 * kDeg, rot_y(-20.0 * kDeg, Vec3::UnitZ()));
  int predicted = -1;
  for (int k = 0; k < 2000 && predicted < 0; ++k) {
    const double o = std::min(50 * k, 45000) * step, i = std::max(-50 * k, -18000) * step;
    const Vec3 s_H = rot_y(-i, rot_x(-o, sun));  // (R_x(o) R_y(i))^T sun
    if (s_H.z() > 0 && std::abs(std::atan2(s_H.x(), s_H.z())) <= h && std::abs(std::atan2(s_H.y(), s_H.z())) <= h) predicted = k;
  }
  ASSERT_GT(predicted, 360);  // the inner has arrived: the entry is on the outer's approach
  SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
  int got = -1;
  for (int k = 0; k < 2000 && got < 0; ++k)
    if (sample_sun_coordinator(p, s, k * p.chain.period_s, sun, Vec3(-7.0e6, 0, 0)).mode == SunCoordinatorMode::Capture) got = k;
  EXPECT_EQ(got, predicted);
  // the slew is the far shorter search: the raster needs many lanes for this Sun
  EXPECT_LT(predicted, 900);
}

// The output angles are whole multiples of 2'' (book L663) and within half an LSB of the true angles.
TEST(SunCoordinator, OutputAnglesAreQuantisedAtTwoArcSeconds) {
  const SunCoordinatorParams p = quiet_preset();
  SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec3 sun = rot_x(0.3 * kDeg + 1e-4 * k * 0.05, rot_y(-0.7 * kDeg, Vec3::UnitZ()));
    const SunCoordinatorOutput o = sample_sun_coordinator(p, s, k * 0.05, sun, kFarEarth_B);
    if (!o.angles.valid) continue;
    for (int a = 0; a < 2; ++a) {
      const double v = o.angles.value[a], q = v / (2.0 * kArcsec);
      EXPECT_NEAR(q, std::round(q), 1e-6);
      EXPECT_LE(std::abs(v - (a == 0 ? o.outer_rad : o.inner_rad)), 1.0 * kArcsec + 1e-15);
    }
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// Eclipse (a point Sun, ray-sphere occultation): a circular orbit r = 7000 km in the X-Y plane,
// the Sun along +X, the body inertially fixed: the Sun is hidden for |sin u| < R/r with cos u < 0,
// u = n t, i.e. from u_in = pi - asin(R/r) to u_out = pi + asin(R/r). The coordinator (line of sight
// on +X_B at zero angles) loses the Sun at the first sample at or after t_in and, holding its gimbal
// through the shadow, captures it again at the first sample at or after t_out, then tracks after
// track_samples samples.
TEST(SunCoordinator, LosesTheSunInEclipseAndReacquiresAtTheShadowExit) {
  Mat3 C_GB;
  C_GB << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // x_G = y_B, y_G = z_B, z_G = x_B
  SunCoordinatorParams p = sun_coordinator_preset("sc", C_GB, 0.5);
  p.hold_s = 4000.0;  // longer than the shadow: no search
  validate(p);
  const double T = p.chain.period_s, R = p.earth_radius_m, r = 7000.0e3, mu = 3.986004418e14, n = std::sqrt(mu / (r * r * r));
  const double t_in = (kPi - std::asin(R / r)) / n, t_out = (kPi + std::asin(R / r)) / n;
  const Vec3 sun_I = Vec3::UnitX();
  SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
  double last_valid_before = -1, first_loss = -1, first_capture_after = -1, first_track_after = -1;
  for (int k = 0;; ++k) {
    const double t = 0.5 * kPi / n + k * T;  // from u = 90 deg
    if (t > t_out + 100.0) break;
    const Vec3 r_I(r * std::cos(n * t), r * std::sin(n * t), 0.0);
    const SunCoordinatorOutput o = sample_sun_coordinator(p, s, t, sun_I, -r_I);
    if (first_loss < 0 && o.angles.valid) last_valid_before = t;
    if (first_loss < 0 && last_valid_before > 0 && !o.angles.valid) {
      first_loss = t;
      EXPECT_EQ(o.mode, SunCoordinatorMode::Hold);
      EXPECT_TRUE(o.angles.flags & kFlagSunOcculted);
    }
    if (first_loss > 0 && first_capture_after < 0 && o.mode == SunCoordinatorMode::Capture) first_capture_after = t;
    if (first_capture_after > 0 && first_track_after < 0 && o.mode == SunCoordinatorMode::Track) first_track_after = t;
  }
  RecordProperty("loss_capture_track_minus_predicted_s", std::to_string(first_loss - t_in) + " " + std::to_string(first_capture_after - t_out) + " " +
                                                           std::to_string(first_track_after - first_capture_after));
  EXPECT_LT(last_valid_before, t_in);
  EXPECT_GE(first_loss, t_in);
  EXPECT_LT(first_loss, t_in + T);
  EXPECT_GE(first_capture_after, t_out);
  EXPECT_LT(first_capture_after, t_out + T);
  EXPECT_NEAR(first_track_after, first_capture_after + (p.track_samples - 1) * T, 1e-6);
}

// A gimbal at its stop cannot follow: the output is invalid from the first sample at the stop.
TEST(SunCoordinator, GimbalStopMakesTheOutputInvalidThenTheSunIsLost) {
  SunCoordinatorParams p = quiet_preset();
  p.outer.min_rad = -1.0 * kDeg;
  p.outer.max_rad = 1.0 * kDeg;
  validate(p);
  SunCoordinatorState s = make_sun_coordinator_state(p, sensor_noise_stream(1, 0, 0));
  const double w = 1e-3, T = p.chain.period_s;
  double t_stop = -1, t_invalid_after_track = -1, t_hold = -1;
  bool tracked = false;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * T;
    const SunCoordinatorOutput o = sample_sun_coordinator(p, s, t, rot_x(w * t, Vec3::UnitZ()), kFarEarth_B);
    if (o.angles.valid) tracked = true;
    if (t_stop < 0 && o.at_limit) t_stop = t;
    if (tracked && t_invalid_after_track < 0 && !o.angles.valid) {
      t_invalid_after_track = t;
      EXPECT_TRUE(o.angles.flags & kFlagGimbalLimit);
    }
    if (t_hold < 0 && o.mode == SunCoordinatorMode::Hold) t_hold = t;
  }
  ASSERT_GT(t_stop, 0.0);
  RecordProperty("stop_hold_s", std::to_string(t_stop) + " " + std::to_string(t_hold));
  EXPECT_DOUBLE_EQ(t_invalid_after_track, t_stop);
  // the stop at 1 deg = 900 steps is reached at w t = 1 deg + lag w/K (within 2 steps, one sample)
  EXPECT_NEAR(t_stop, (1.0 * kDeg + w / p.loop_gain_1_s) / w, 2.0 * p.outer.step_rad / w + T);
  // then the Sun leaves the +-2 deg head: at w t = 1 deg + 2 deg (beta = -(w t - 1 deg))
  EXPECT_NEAR(t_hold, 3.0 * kDeg / w, T + 1e-9);
}

TEST(SunCoordinator, BadParametersAreNamed) {
  auto message = [](const SunCoordinatorParams& p) {
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SunCoordinatorParams p = quiet_preset(0.1);
  p.loop_gain_1_s = 25.0;  // K T = 2.5
  EXPECT_NE(message(p).find("sun coordinator 'sc': loop_gain must be"), std::string::npos) << message(p);
  p = quiet_preset();
  p.inner.max_rad = 95.0 * kDeg;
  EXPECT_NE(message(p).find("inner.range"), std::string::npos) << message(p);
  p = quiet_preset();
  p.scan_lane_rad = 5.0 * kDeg;  // head +-2 deg: a 5 deg lane leaves gaps
  EXPECT_NE(message(p).find("scan_lane"), std::string::npos) << message(p);
  p = quiet_preset();
  p.outer.step_rad = 0.0;
  EXPECT_NE(message(p).find("outer.step"), std::string::npos) << message(p);
}
