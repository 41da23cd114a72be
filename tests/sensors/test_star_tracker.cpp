// Star tracker (book §1.7; digest S10): accuracy about the boresight vs across it, the rate limit,
// Sun/Earth/Moon exclusions located in time by geometry, and the fusion of two cameras.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/models/sensors/star_tracker.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Quat;
using kosmodyn::math::Vec3;
namespace km = kosmodyn::math;

namespace {
constexpr double kDeg = kPi / 180.0, kArcsec = kDeg / 3600.0;
const Vec3 kSunAway(-1, 0, 0), kEarthAway(0, -7e6, 0);  // neither near the +z boresight
Quat q4(const Vec4& v) { return Quat(v[0], v[1], v[2], v[3]); }
/// Error rotation vector of the measured attitude relative to the true one, in camera axes.
Vec3 error_S(const Quat& measured, const Quat& truth, const Mat3& C_SB) {
  const Mat3 C_err = C_SB * km::dcm_from_quat(measured) * km::dcm_from_quat(truth).transpose() * C_SB.transpose();
  return km::rotation_vector_from_quat(km::quat_from_dcm(C_err));
}
}  // namespace

TEST(StarTracker, NoiseFreeCameraReturnsTheTrueAttitude) {
  StarTrackerParams p = star_tracker_preset("st", km::passive_rotation(2, 0.5), 0.25, 0.0);
  validate(p);
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(1, 0, 0));
  const Quat q = km::quat_normalized(Quat(0.3, -0.5, 0.7, 0.1));
  const ChainOutput o = sample_star_tracker(p, s, 0.0, q, Vec3::Zero(), kSunAway, kEarthAway, Vec3::Zero());
  ASSERT_TRUE(o.valid);
  EXPECT_LT(km::quat_angle_between(q4(o.value), q), 1e-12);
}

TEST(StarTracker, RollAboutTheBoresightIsTenTimesWorse) {
  // Book L718: roll accuracy an order of magnitude lower. Preset sigma = 5": cross-axis error std
  // 5", roll 50"; N = 20000, tolerance 4 / sqrt(2N) relative on each std.
  const Mat3 C_SB = km::passive_rotation(1, 0.3) * km::passive_rotation(3, -1.1);
  const StarTrackerParams p = star_tracker_preset("st", C_SB, 0.25, 5 * kArcsec);
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(9, 0, 0));
  const Quat q = km::quat_normalized(Quat(0.9, 0.1, -0.2, 0.3));
  // Keep the Sun and the Earth away from this camera's boresight.
  const Vec3 b = C_SB.row(2).transpose();
  const Vec3 away = -b;
  const int N = 20000;
  Vec3 m = Vec3::Zero(), sq = Vec3::Zero();
  for (int k = 0; k < N; ++k) {
    const ChainOutput o = sample_star_tracker(p, s, 0.25 * k, q, Vec3::Zero(), away, 7e6 * away, Vec3::Zero());
    ASSERT_TRUE(o.valid);
    const Vec3 e = error_S(q4(o.value), q, C_SB);
    m += e;
    sq += e.cwiseProduct(e);
  }
  const Vec3 sd = (sq / N - (m / N).cwiseProduct(m / N)).cwiseSqrt();
  const double tol = 4.0 / std::sqrt(2.0 * N);
  EXPECT_NEAR(sd[0] / (5 * kArcsec), 1.0, tol);
  EXPECT_NEAR(sd[1] / (5 * kArcsec), 1.0, tol);
  EXPECT_NEAR(sd[2] / (50 * kArcsec), 1.0, tol);
  std::printf("[measured] star tracker error std %.3f\" %.3f\" (5), roll %.2f\" (50)\n", sd[0] / kArcsec, sd[1] / kArcsec,
              sd[2] / kArcsec);
}

TEST(StarTracker, InvalidAboveTheRateLimit) {
  const StarTrackerParams p = star_tracker_preset("st", Mat3::Identity(), 0.25, 0.0);  // 0.5 deg/s (book L729)
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(1, 0, 0));
  const Quat q = km::quat_identity();
  EXPECT_TRUE(sample_star_tracker(p, s, 0.0, q, Vec3(0.49 * kDeg, 0, 0), kSunAway, kEarthAway, Vec3::Zero()).valid);
  const ChainOutput o = sample_star_tracker(p, s, 0.25, q, Vec3(0, 0.3 * kDeg, 0.41 * kDeg), kSunAway, kEarthAway, Vec3::Zero());
  EXPECT_FALSE(o.valid);  // |w| = 0.508 deg/s
  EXPECT_TRUE(o.flags & kFlagRateTooHigh);
}

TEST(StarTracker, SunExclusionStartsAndEndsAtTheGeometricTimes) {
  // The spacecraft turns about body x at 0.4 deg/s (below the rate limit); the boresight (body z)
  // sweeps the inertial y-z plane, the Sun sits in that plane 60.02 deg from the initial boresight.
  // The angle to the Sun is |60.02 - 0.4 t| deg, inside the 30 deg exclusion for t in
  // (75.05 s, 225.05 s): at 0.1 s samples the first invalid sample is t = 75.1 s, the last 225.0 s.
  const StarTrackerParams p = star_tracker_preset("st", Mat3::Identity(), 0.1, 0.0);
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(1, 0, 0));
  const double w = 0.4 * kDeg, th = 60.02 * kDeg;
  const Vec3 sun_I(0, std::sin(th), std::cos(th));
  const Vec3 r_I(7.0e6, 0, 0);  // the Earth at -x: 90 deg from the boresight all along
  int first = -1, last = -1;
  for (int k = 0; k <= 3000; ++k) {
    const double t = 0.1 * k;
    // Rotation of the body about x by w t: boresight z_B -> (0, sin wt, cos wt) in I.
    const Quat q = km::quat_from_axis_angle(Vec3::UnitX(), -w * t);
    const Mat3 C_BI = km::dcm_from_quat(q);
    ASSERT_LT((C_BI.transpose() * Vec3::UnitZ() - Vec3(0, std::sin(w * t), std::cos(w * t))).norm(), 1e-12);
    const ChainOutput o = sample_star_tracker(p, s, t, q, Vec3(w, 0, 0), C_BI * sun_I, C_BI * (-r_I), Vec3::Zero());
    if (!o.valid) {
      EXPECT_TRUE(o.flags & kFlagSunExcluded) << t;
      if (first < 0) first = k;
      last = k;
    }
  }
  EXPECT_EQ(first, 751);
  EXPECT_EQ(last, 2250);
}

TEST(StarTracker, EarthLimbAndMoonExclusions) {
  const StarTrackerParams p = star_tracker_preset("st", Mat3::Identity(), 0.1, 0.0);
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(1, 0, 0));
  // The Earth at 7000 km has angular radius asin(6371/7000) = 65.52 deg; with the 20 deg limb
  // margin the boresight must stay 85.52 deg from the Earth's centre.
  const double limit = std::asin(6371.0 / 7000.0) + 20 * kDeg;
  auto earth_at = [](double angle) -> Vec3 { return 7e6 * Vec3(std::sin(angle), 0, std::cos(angle)); };
  const ChainOutput in = sample_star_tracker(p, s, 0.0, km::quat_identity(), Vec3::Zero(), kSunAway, earth_at(limit - 1e-6), Vec3::Zero());
  EXPECT_FALSE(in.valid);
  EXPECT_TRUE(in.flags & kFlagEarthExcluded);
  EXPECT_TRUE(sample_star_tracker(p, s, 0.1, km::quat_identity(), Vec3::Zero(), kSunAway, earth_at(limit + 1e-6), Vec3::Zero()).valid);
  const Vec3 moon(std::sin(9.9 * kDeg), 0, std::cos(9.9 * kDeg));
  const ChainOutput m = sample_star_tracker(p, s, 0.2, km::quat_identity(), Vec3::Zero(), kSunAway, kEarthAway, moon);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(m.flags & kFlagMoonExcluded);
  // The Sun behind the Earth does not blind the camera.
  const ChainOutput behind = sample_star_tracker(p, s, 0.3, km::quat_identity(), Vec3::Zero(), Vec3::UnitZ(), Vec3(0, 0, 4.2e7), Vec3::Zero());
  EXPECT_FALSE(behind.flags & kFlagSunExcluded);
}

TEST(StarTracker, TwoCamerasAtRightAnglesFuseToAnAccurateThreeAxisAttitude) {
  // Cameras along body z and body x, sigma 5", roll 50". One camera alone has its 50" roll error
  // about its boresight; the symmetric TRIAD of the two boresights is accurate about every axis:
  // its error std per axis stays below 2 sigma = 10" (a bound; for boresights at 90 deg the
  // first-order error about each body axis is 5"/sqrt(2) to 5").
  Mat3 C1 = Mat3::Identity(), C2;
  C2 << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // camera 2: boresight (row 2) = body x
  const StarTrackerParams p1 = star_tracker_preset("c1", C1, 0.25, 5 * kArcsec), p2 = star_tracker_preset("c2", C2, 0.25, 5 * kArcsec);
  StarTrackerState s1 = make_star_tracker_state(sensor_noise_stream(4, 0, 0)), s2 = make_star_tracker_state(sensor_noise_stream(4, 0, 1));
  const Quat q = km::quat_normalized(Quat(0.8, -0.1, 0.4, 0.2));
  const Mat3 C_BI = km::dcm_from_quat(q);
  const Vec3 sun_B = Vec3(-1, -1, -1).normalized(), earth_B = 7e6 * Vec3(0, -1, 0);
  const int N = 5000;
  Vec3 sq = Vec3::Zero(), sq1 = Vec3::Zero();
  for (int k = 0; k < N; ++k) {
    const ChainOutput a = sample_star_tracker(p1, s1, 0.25 * k, q, Vec3::Zero(), sun_B, earth_B, Vec3::Zero());
    const ChainOutput b = sample_star_tracker(p2, s2, 0.25 * k, q, Vec3::Zero(), sun_B, earth_B, Vec3::Zero());
    const FusedAttitude f = fuse_two_cameras(a, C1, b, C2);
    ASSERT_TRUE(f.valid);
    ASSERT_EQ(f.cameras, 2);
    const Vec3 e = error_S(f.q_BI, q, Mat3::Identity());
    sq += e.cwiseProduct(e);
    const Vec3 e1 = error_S(q4(a.value), q, Mat3::Identity());
    sq1 += e1.cwiseProduct(e1);
  }
  const Vec3 rms = (sq / N).cwiseSqrt(), rms1 = (sq1 / N).cwiseSqrt();
  for (int i = 0; i < 3; ++i) EXPECT_LT(rms[i], 10 * kArcsec) << i;
  EXPECT_GT(rms1[2], 40 * kArcsec);  // the single camera's roll about its boresight (body z)
  std::printf("[measured] fused rms error %.2f\" %.2f\" %.2f\"; camera 1 alone %.2f\" %.2f\" %.2f\"\n", rms[0] / kArcsec,
              rms[1] / kArcsec, rms[2] / kArcsec, rms1[0] / kArcsec, rms1[1] / kArcsec, rms1[2] / kArcsec);
  (void)C_BI;
  // One camera out: the other's attitude; both out: invalid.
  ChainOutput a = sample_star_tracker(p1, s1, 1e4, q, Vec3::Zero(), sun_B, earth_B, Vec3::Zero()), none;
  EXPECT_EQ(fuse_two_cameras(a, C1, none, C2).cameras, 1);
  EXPECT_FALSE(fuse_two_cameras(none, C1, none, C2).valid);
}

TEST(StarTracker, ValidateRefusesAWrongAxisCount) {
  StarTrackerParams p = star_tracker_preset("st9", Mat3::Identity(), 0.25, 1e-5);
  p.chain.axes = 2;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("star tracker 'st9': axes"), std::string::npos) << e.what();
  }
  p = star_tracker_preset("st9", Mat3::Identity(), 0.25, 1e-5);
  p.sun_exclusion_rad = -0.1;
  EXPECT_THROW(validate(p), std::invalid_argument);
}
