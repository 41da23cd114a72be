// Earth horizon sensors (book §1.5; digest [E5.1]-[E5.5], T1, T2, S2-S5): the Earth's angular
// radius, the book's four-chord example by both estimators, the exact chord geometry against a
// direct ray-sphere intersection, the estimator recovering a known roll and pitch, the static
// characteristic, Sun-glint masking, the noise, and the Nimbus and Meteor scanners.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <vector>

#include "kosmodyn/models/sensors/horizon_scanners.hpp"
#include "kosmodyn/models/sensors/horizon_sensor.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;
namespace km = kosmodyn::math;

namespace {

constexpr double kDeg = kPi / 180.0, kArcsec = kDeg / 3600.0, kArcmin = kDeg / 60.0;
constexpr double kR = 6371.0e3;

/// The scene of an Earth-pointing spacecraft: orbital frame (y0 radial outward, x0 along track,
/// z0 = x0 x y0, book G1) at position r on the inertial x axis, the body rolled, yawed and
/// pitched from it by the book's Krylov angles (math::dcm_from_krylov, book §2.2): returns the
/// vector to the Earth's centre in body axes.
struct Scene {
  Mat3 C_BI;
  Vec3 r_I;
  Vec3 earth_B() const { return C_BI * (-r_I); }
};
Scene scene(double altitude, double roll, double pitch, double yaw = 0.0) {
  Scene s;
  s.r_I = Vec3(kR + altitude, 0, 0);
  // Orbital frame axes in I components: y0 = +x_I (radial), x0 = +y_I (along track), z0 = x0 x y0.
  Mat3 C_OI;
  C_OI.row(0) = Vec3::UnitY().transpose();
  C_OI.row(1) = Vec3::UnitX().transpose();
  C_OI.row(2) = Vec3::UnitY().cross(Vec3::UnitX()).transpose();
  km::KrylovAngles a;
  a.roll_phi = roll;
  a.pitch_theta = pitch;
  a.yaw_psi = yaw;
  s.C_BI = km::dcm_from_krylov(a) * C_OI;
  return s;
}

/// Direct ray-sphere test: does the line of sight d (inertial) from the spacecraft at r_I meet
/// the sphere of radius R at the origin? (|r + t d|^2 = R^2 has a root t > 0.)
bool sees_earth(const Vec3& r_I, const Vec3& d_I, double R) {
  const double b = r_I.dot(d_I), c = r_I.squaredNorm() - R * R;
  return b * b - c >= 0.0 && -b - std::sqrt(std::max(0.0, b * b - c)) > 0.0;
}

ChordHorizonSensorParams leo6(double accuracy = 0.0) {
  // Book L467-469: six chords, design altitudes 450-1000 km; 2 deg margin (the book's 1-2 deg
  // linear zone, L578).
  ChordHorizonSensorParams p = chord_horizon_sensor_preset("ir6", 6, 450e3, 1000e3, 2 * kDeg, accuracy, 0.5);
  validate(p);
  return p;
}

}  // namespace

TEST(HorizonGeometry, EarthAngularRadiusT1) {
  // Book (1.1) and L400-402: 2 beta = 120 deg at 1000 km, 17 deg at 36 000 km (rounded by the
  // book: tolerance 0.5 deg, digest T1); with R = 6371 km: 119.61 and 17.30 deg (digest §5.25).
  const double b1 = 2 * earth_angular_radius(kR, 1000e3) / kDeg, b2 = 2 * earth_angular_radius(kR, 36000e3) / kDeg;
  EXPECT_NEAR(b1, 120.0, 0.5);
  EXPECT_NEAR(b2, 17.0, 0.5);
  EXPECT_NEAR(b1, 119.61, 0.005);
  EXPECT_NEAR(b2, 17.30, 0.005);
  EXPECT_NEAR(2 * earth_angular_radius(kR, 35786e3) / kDeg, 17.38, 0.005);  // true GEO altitude
  std::printf("[measured] 2 beta = %.3f deg (1000 km), %.3f deg (36 000 km)\n", b1, b2);
}

TEST(HorizonEstimator, BooksFourChordExampleByBothEstimatorsT2) {
  // Book §1.5 example (L552-564), digest T2: n = 4 at 0/90/180/270 deg, sum cos^2 = sum sin^2 = 2,
  // x = (c3 - c1)/2, y = (c4 - c2)/2, r = R - mean(c). The digest's instance: R = 70, r = 60,
  // x = 0.5, y = -0.3 (deg) give c = [9.5, 10.3, 10.5, 9.7].
  std::array<double, kMaxChords> psi{}, c{};
  std::array<bool, kMaxChords> use{};
  const double cv[4] = {9.5, 10.3, 10.5, 9.7};
  double s2c = 0.0, s2s = 0.0;
  for (int i = 0; i < 4; ++i) {
    psi[static_cast<std::size_t>(i)] = i * 90.0 * kDeg;
    c[static_cast<std::size_t>(i)] = cv[i];
    use[static_cast<std::size_t>(i)] = true;
    s2c += std::pow(std::cos(psi[static_cast<std::size_t>(i)]), 2);
    s2s += std::pow(std::sin(psi[static_cast<std::size_t>(i)]), 2);
  }
  EXPECT_NEAR(s2c, 2.0, 1e-15);
  EXPECT_NEAR(s2s, 2.0, 1e-15);
  EXPECT_TRUE(symmetric_pattern(psi, 4));
  const HorizonEstimate a = estimate_symmetric(psi, c, 4, 70.0), b = estimate_least_squares(psi, c, use, 4, 70.0);
  for (const HorizonEstimate& e : {a, b}) {
    ASSERT_TRUE(e.ok);
    EXPECT_NEAR(e.r_rad, 60.0, 1e-13);
    EXPECT_NEAR(e.x_rad, 0.5, 1e-13);
    EXPECT_NEAR(e.y_rad, -0.3, 1e-13);
  }
  EXPECT_NEAR(a.x_rad, 0.5 * (cv[2] - cv[0]), 1e-13);
  EXPECT_NEAR(a.y_rad, 0.5 * (cv[3] - cv[1]), 1e-13);
  EXPECT_TRUE(a.closed_form);
  // Three chords suffice (book L530); two do not.
  use[3] = false;
  const HorizonEstimate three = estimate_least_squares(psi, c, use, 4, 70.0);
  ASSERT_TRUE(three.ok);
  EXPECT_NEAR(three.x_rad, 0.5, 1e-13);
  EXPECT_NEAR(three.y_rad, -0.3, 1e-13);
  use[2] = false;
  EXPECT_FALSE(estimate_least_squares(psi, c, use, 4, 70.0).ok);
}

TEST(HorizonGeometry, ChordsMatchADirectRaySphereIntersection) {
  // For attitudes with roll, pitch and yaw up to 3 deg at 450, 700 and 1000 km, each chord's end
  // is found independently: along the chord's radial line (inertial directions from the attitude
  // and the mounting), bisection on the ray-sphere hit predicate from the start R inwards.
  const ChordHorizonSensorParams p = leo6();
  const double R = p.scan_radius_rad, inner = R - p.window_rad;
  int crossings = 0, starts_on_earth = 0, no_earth = 0;
  double worst = 0.0;
  for (double H : {450e3, 700e3, 1000e3})
    for (double roll : {-3.0, 0.0, 1.3, 2.9})
      for (double pitch : {-2.7, 0.0, 0.8, 3.0})
        for (double yaw : {0.0, 17.0}) {
          const Scene sc = scene(H, roll * kDeg, pitch * kDeg, yaw * kDeg);
          const Vec3 e = sc.earth_B();
          const Chords ch = chord_geometry(p, p.chain.C_SB * e.normalized(), std::asin(kR / e.norm()));
          const Mat3 C_IS = sc.C_BI.transpose() * p.chain.C_SB.transpose();
          for (int i = 0; i < p.chords; ++i) {
            const auto ui = static_cast<std::size_t>(i);
            const double psi = ch.azimuth_rad[ui];
            auto d_I = [&](double rho) -> Vec3 {
              return C_IS * Vec3(std::sin(rho) * std::cos(psi), std::sin(rho) * std::sin(psi), std::cos(rho));
            };
            const bool at_start = sees_earth(sc.r_I, d_I(R), kR), at_end = sees_earth(sc.r_I, d_I(inner), kR);
            if (at_start) {
              EXPECT_EQ(ch.reading[ui], ChordReading::StartsOnEarth);
              EXPECT_EQ(ch.length_rad[ui], 0.0);
              ++starts_on_earth;
            } else if (!at_end) {
              EXPECT_EQ(ch.reading[ui], ChordReading::NoEarth);
              EXPECT_EQ(ch.length_rad[ui], p.window_rad);
              ++no_earth;
            } else {
              double lo = inner, hi = R;  // sees at lo, not at hi
              for (int it = 0; it < 80; ++it) {
                const double mid = 0.5 * (lo + hi);
                (sees_earth(sc.r_I, d_I(mid), kR) ? lo : hi) = mid;
              }
              ASSERT_EQ(ch.reading[ui], ChordReading::Crossing);
              worst = std::max(worst, std::abs(ch.length_rad[ui] - (R - 0.5 * (lo + hi))));
              ++crossings;
            }
          }
        }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(crossings, 100);
  EXPECT_GT(starts_on_earth + no_earth, 10);  // the saturated readings were exercised too
  std::printf("[measured] chord lengths vs ray-sphere: max %.2e rad (%d crossings, %d start on Earth, %d no Earth)\n", worst,
              crossings, starts_on_earth, no_earth);
}

TEST(HorizonSensor, RecoversAKnownRollAndPitchToThirdOrder) {
  // No noise. The estimator's method error is third order in the tilt for a symmetric pattern
  // (the second-order term has no first harmonic). Requirement: below 2" for tilts up to 2 deg,
  // negligible against the book's 2.5-4' accuracy (L568) (n = 4 is the worst, about 1.5" at 2 deg
  // and 45 deg to its chords, by an independent script in docs/sensors.md); and the third order
  // seen directly: the error at 2 tau over the error at tau is 8 +- 1.5.
  for (int n : {4, 6, 8}) {
    ChordHorizonSensorParams p = chord_horizon_sensor_preset("ir", n, 450e3, 1000e3, 2.5 * kDeg, 0.0, 0.5);
    p.first_azimuth_rad = 10 * kDeg;  // a pattern not aligned with the body axes
    validate(p);
    HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(1, 0, 0));
    auto error = [&](double H, double roll, double pitch) {
      const Scene sc = scene(H, roll, pitch);
      const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, 0.0, sc.earth_B(), Vec3(0, 0, 1));
      EXPECT_TRUE(o.attitude.valid);
      EXPECT_TRUE(o.closed_form);
      return std::hypot(o.attitude.value[0] - roll, o.attitude.value[1] - pitch);
    };
    for (double H : {450e3, 700e3, 1000e3}) {
      for (double roll : {-2.0, -0.7, 0.0, 1.1, 2.0})
        for (double pitch : {-1.0, 0.0, 0.4, 1.0}) {
          const double tilt = std::hypot(roll, pitch) * kDeg;
          if (tilt > 2.0 * kDeg + 1e-12) continue;
          EXPECT_LT(error(H, roll * kDeg, pitch * kDeg), 2.0 * kArcsec) << n << " " << H << " " << roll << " " << pitch;
        }
      const double e1 = error(H, 0.6 * kDeg, 0.8 * kDeg), e2 = error(H, 1.2 * kDeg, 1.6 * kDeg);
      EXPECT_NEAR(e2 / e1, 8.0, 1.5) << n << " " << H;
      if (H == 700e3) std::printf("[measured] n = %d, 700 km: error %.4f\" at 1 deg tilt, %.4f\" at 2 deg (ratio %.2f)\n", n,
                                  e1 / kArcsec, e2 / kArcsec, e2 / e1);
    }
  }
}

TEST(HorizonSensor, EarthRadiusEstimateGivesTheAltitude) {
  // r = R - mean(c) estimates beta: at zero tilt exactly (all chords equal), so the altitude
  // R_E / sin(r) - R_E is recovered.
  const ChordHorizonSensorParams p = leo6();
  HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(1, 0, 0));
  for (double H : {500e3, 800e3}) {
    const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, 0.0, scene(H, 0, 0).earth_B(), Vec3(0, 0, 1));
    EXPECT_NEAR(o.r_estimate_rad, earth_angular_radius(kR, H), 1e-12);
    EXPECT_NEAR(kR / std::sin(o.r_estimate_rad) - kR, H, 1e-3);
  }
}

TEST(HorizonSensor, StaticCharacteristicLinearThenSaturatedThenLost) {
  // Book Fig. 1.23 (L576-578): linear zone, saturation, no signal far from the vertical. A pitch
  // sweep at 1000 km, where the horizon sits 2 deg (the margin) outside the window's inner end:
  // the output follows the pitch inside 2 deg (to 1"), then saturates below the truth as the far
  // chords run out of window; the sensor is valid exactly while some chord sees the Earth, checked
  // by sampling every chord segment with the ray-sphere test.
  const ChordHorizonSensorParams p = leo6();
  HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(1, 0, 0));
  int k = 0;
  bool saw_saturation = false, saw_loss = false;
  for (double pitch = 0.0; pitch < 180.0; pitch += 0.25) {
    const Scene sc = scene(1000e3, 0.0, pitch * kDeg);
    const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, 0.5 * k++, sc.earth_B(), Vec3(0, 0, 1));
    bool any = false;
    const Mat3 C_IS = sc.C_BI.transpose() * p.chain.C_SB.transpose();
    for (int i = 0; i < p.chords && !any; ++i) {
      const double psi = p.first_azimuth_rad + 2 * kPi * i / p.chords;
      for (int j = 0; j <= 400 && !any; ++j) {
        const double rho = p.scan_radius_rad - p.window_rad * j / 400.0;
        any = sees_earth(sc.r_I, C_IS * Vec3(std::sin(rho) * std::cos(psi), std::sin(rho) * std::sin(psi), std::cos(rho)), kR);
      }
    }
    EXPECT_EQ(o.attitude.valid, any) << pitch;
    EXPECT_EQ(o.earth_present, any) << pitch;
    if (!o.attitude.valid) {
      saw_loss = true;
      EXPECT_TRUE(o.attitude.flags & kFlagEarthAbsent);
      continue;
    }
    if (pitch <= 1.75) {
      EXPECT_NEAR(o.attitude.value[1], pitch * kDeg, 1.0 * kArcsec) << pitch;
    } else if (pitch >= 2.5) {
      EXPECT_LT(o.attitude.value[1], pitch * kDeg - 0.1 * kDeg) << pitch;
      saw_saturation = true;
    }
  }
  EXPECT_TRUE(saw_saturation);
  EXPECT_TRUE(saw_loss);
}

TEST(HorizonSensor, SunGlintMasksItsChordAndTheLeastSquaresStillRecoversTheAttitude) {
  // The Sun just above the horizon in chord 2's sector (azimuth psi_2 + 10 deg, R - 1 deg off the
  // boresight). Chord 2 is excluded, the Sun-present flag set, the estimate from the five others
  // is least squares. Its method error is then second order: bounded by the solution's
  // sensitivity ||(G^T G)^-1 G^T||_2 sqrt(m) times the largest neglected term tau^2 / (2 r) (r ~ beta).
  const ChordHorizonSensorParams p = leo6();
  HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(1, 0, 0));
  const double roll = 0.3 * kDeg, pitch = -0.4 * kDeg, H = 700e3;
  const Scene sc = scene(H, roll, pitch);
  const double psi2 = p.first_azimuth_rad + 2 * kPi * 2 / 6, rho = p.scan_radius_rad - 1 * kDeg;
  const Vec3 sun_S(std::sin(rho) * std::cos(psi2 + 10 * kDeg), std::sin(rho) * std::sin(psi2 + 10 * kDeg), std::cos(rho));
  const Vec3 sun_B = p.chain.C_SB.transpose() * sun_S;
  ASSERT_FALSE(sun_occulted_by_earth(sun_B, sc.earth_B(), kR));
  const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, 0.0, sc.earth_B(), sun_B);
  ASSERT_TRUE(o.attitude.valid);
  EXPECT_TRUE(o.sun_present);
  EXPECT_TRUE(o.attitude.flags & kFlagSunInField);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(o.chords.glint[static_cast<std::size_t>(i)], i == 2) << i;
  EXPECT_EQ(o.chords_used, 5);
  EXPECT_FALSE(o.closed_form);
  Eigen::Matrix<double, 5, 3> G;
  for (int i = 0, row = 0; i < 6; ++i)
    if (i != 2) {
      const double a = p.first_azimuth_rad + 2 * kPi * i / 6;
      G.row(row++) << 1.0, std::cos(a), std::sin(a);
    }
  const Eigen::Matrix<double, 3, 5> pinv = (G.transpose() * G).inverse() * G.transpose();
  const double sens = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 5>>(pinv).singularValues()[0];
  const double tau = std::hypot(roll, pitch), bound = sens * std::sqrt(5.0) * tau * tau / (2 * earth_angular_radius(kR, H));
  const double err = std::hypot(o.attitude.value[0] - roll, o.attitude.value[1] - pitch);
  EXPECT_LT(err, bound);
  EXPECT_LT(err, 0.1 * 2.5 * kArcmin);  // still well inside the book's accuracy
  std::printf("[measured] glint: 5 chords, error %.3f\" (bound %.3f\")\n", err / kArcsec, bound / kArcsec);
  // The same Sun hidden behind the Earth, or far from the sectors: no glint.
  const HorizonSensorOutput far = sample_chord_horizon_sensor(p, s, 0.5, sc.earth_B(), -sc.earth_B().normalized());
  EXPECT_FALSE(far.sun_present);
  EXPECT_EQ(far.chords_used, 6);
}

TEST(HorizonSensor, ChordNoiseGivesRollAndPitchNoiseOfTheClosedForm) {
  // With the closed form, x = -sum(c cos psi)/sum(cos^2): std sigma_c / sqrt(n/2). The preset
  // sizes sigma_c for 3' (within the book's 2.5-4', L568). N = 4000 scans; tolerance 4/sqrt(2N)
  // relative on each std.
  const ChordHorizonSensorParams p = leo6(3.0 * kArcmin);
  EXPECT_NEAR(p.chord_noise_rad, 3.0 * kArcmin * std::sqrt(3.0), 1e-15);
  HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(21, 0, 3));
  const Scene sc = scene(700e3, 0.2 * kDeg, -0.3 * kDeg);
  const int N = 4000;
  double m0 = 0, m1 = 0, q0 = 0, q1 = 0;
  for (int k = 0; k < N; ++k) {
    const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, 0.5 * k, sc.earth_B(), Vec3(0, 0, 1));
    ASSERT_TRUE(o.attitude.valid);
    const double a = o.attitude.value[0] - 0.2 * kDeg, b = o.attitude.value[1] + 0.3 * kDeg;
    m0 += a;
    m1 += b;
    q0 += a * a;
    q1 += b * b;
  }
  const double sd0 = std::sqrt(q0 / N - m0 * m0 / N / N), sd1 = std::sqrt(q1 / N - m1 * m1 / N / N);
  const double tol = 4.0 / std::sqrt(2.0 * N);
  EXPECT_NEAR(sd0 / (3 * kArcmin), 1.0, tol);
  EXPECT_NEAR(sd1 / (3 * kArcmin), 1.0, tol);
  EXPECT_NEAR(m0 / N, 0.0, 4 * 3 * kArcmin / std::sqrt(N));
  std::printf("[measured] chord sensor noise: roll %.3f', pitch %.3f' (3', tol %.1f %%)\n", sd0 / kArcmin, sd1 / kArcmin, 100 * tol);
}

TEST(HorizonSensor, ValidateRefusesBadChordSettings) {
  auto refuses = [](ChordHorizonSensorParams p, const std::string& field) {
    try {
      validate(p);
      ADD_FAILURE() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("horizon sensor 'ir6': " + field), std::string::npos) << e.what();
    }
  };
  ChordHorizonSensorParams p = leo6();
  p.chords = 2;
  refuses(p, "chords");
  p = leo6();
  p.window_rad = p.scan_radius_rad + 0.1;
  refuses(p, "window");
  p = leo6();
  p.min_chords = 2;
  refuses(p, "min_chords");
  p = leo6();
  p.scan_radius_rad = 95 * kDeg;
  refuses(p, "scan_radius");
}

TEST(NimbusHorizonSensor, PitchIsHalfTheScanRateTimesTheTimeDifference) {
  // Book [E5.1]: theta = v (tau2 - tau1) / 2. The crossing times checked against a direct
  // ray-sphere bisection over the scan angle; the pitch channel is exact for any roll, the roll
  // channel gives atan(tan(phi) / cos(theta)).
  NimbusHorizonSensorParams p;
  p.name = "nimbus";
  p.chain.axes = 2;
  p.scan_rate_rad_s = 2 * kPi / 2.0;  // one turn in 2 s
  validate(p);
  ScannerState s = make_scanner_state(sensor_noise_stream(1, 0, 0));
  for (double roll : {-4.0, 0.0, 2.5})
    for (double pitch : {-3.0, 0.0, 1.0, 5.0}) {
      const Scene sc = scene(1100e3, roll * kDeg, pitch * kDeg);  // Nimbus flew at about 1100 km
      const NimbusOutput o = sample_nimbus_horizon_sensor(p, s, 0.0, sc.earth_B());
      ASSERT_TRUE(o.attitude.valid);
      EXPECT_NEAR(o.attitude.value[1], pitch * kDeg, 1e-12);
      EXPECT_NEAR(o.attitude.value[0], std::atan(std::tan(roll * kDeg) / std::cos(pitch * kDeg)), 1e-12);
      // The pitch channel's entry: the first chi from +y (about +z) where the line of sight meets
      // the Earth, found by stepping and bisection on the ray-sphere predicate in inertial axes.
      auto entry = [&](bool pitch_channel) {
        auto d_I = [&](double chi) -> Vec3 {
          const Vec3 d_B = pitch_channel ? Vec3(-std::sin(chi), std::cos(chi), 0) : Vec3(0, std::cos(chi), std::sin(chi));
          return sc.C_BI.transpose() * d_B;
        };
        double chi = 0.0;
        while (!sees_earth(sc.r_I, d_I(chi + 1e-3), kR)) chi += 1e-3;
        double lo = chi, hi = chi + 1e-3;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          (sees_earth(sc.r_I, d_I(mid), kR) ? hi : lo) = mid;
        }
        return 0.5 * (lo + hi);
      };
      EXPECT_NEAR(o.pitch.tau1_s, entry(true) / p.scan_rate_rad_s, 1e-9);
      EXPECT_NEAR(o.roll.tau1_s, entry(false) / p.scan_rate_rad_s, 1e-9);
    }
  // Rolled 80 deg, the pitch scan plane misses the Earth (beta = 58 deg): lost.
  const NimbusOutput lost = sample_nimbus_horizon_sensor(p, s, 1.0, scene(1100e3, 80 * kDeg, 0).earth_B());
  EXPECT_FALSE(lost.attitude.valid);
  EXPECT_TRUE(lost.attitude.flags & kFlagPitchChannelLost);
}

TEST(ConicalHorizonSensor, AmplitudeIsTheTiltAndPhaseIsItsPlane) {
  // The Meteor scanner (L452-463) with the digest's derived model. Inside the linear zone
  // (tilt + |beta - beta0| < alpha) the demodulated tilt recovers roll and pitch to third order
  // (below 1" at 0.5 deg), the phase atan2(tilt_y, tilt_x) is the tilt's plane, and the mean gives
  // beta - beta0 (to second order in the tilt: tolerance tau^2).
  ConicalHorizonSensorParams p = conical_horizon_sensor_preset("meteor", 1000e3, 1.0);
  p.chain.white_sigma.setZero();
  validate(p);
  ScannerState s = make_scanner_state(sensor_noise_stream(1, 0, 0));
  for (double roll : {-0.5, 0.0, 0.3})
    for (double pitch : {-0.4, 0.0, 0.5}) {
      const Scene sc = scene(1000e3, roll * kDeg, pitch * kDeg);
      const ConicalOutput o = sample_conical_horizon_sensor(p, s, 0.0, sc.earth_B());
      ASSERT_TRUE(o.attitude.valid);
      EXPECT_FALSE(o.clipped);
      EXPECT_NEAR(o.attitude.value[0], roll * kDeg, 1 * kArcsec);
      EXPECT_NEAR(o.attitude.value[1], pitch * kDeg, 1 * kArcsec);
      const Vec3 n_S = p.chain.C_SB * sc.earth_B().normalized();
      if (roll != 0.0 || pitch != 0.0) {
        EXPECT_NEAR(km::wrap_pi(std::atan2(o.tilt_y_rad, o.tilt_x_rad) - std::atan2(n_S.y(), n_S.x())), 0.0, 1e-3);
      }
      EXPECT_NEAR(o.beta_offset_rad, 0.0, std::pow(std::hypot(roll, pitch) * kDeg, 2) + 1e-12);
    }
  // 800 km: beta = 62.68 deg, 2.88 deg above the cone (59.80 deg), beyond alpha = 1.5 deg: every
  // phase sees the Earth fully: clipped and invalid (all Earth, no space). 900 km (61.18 deg,
  // 1.38 deg above): valid, and the mean gives the offset exactly at zero tilt.
  EXPECT_FALSE(sample_conical_horizon_sensor(p, s, 1.0, scene(800e3, 0, 0).earth_B()).attitude.valid);
  const ConicalOutput at900 = sample_conical_horizon_sensor(p, s, 2.0, scene(900e3, 0, 0).earth_B());
  ASSERT_TRUE(at900.attitude.valid);
  EXPECT_NEAR(at900.beta_offset_rad, earth_angular_radius(kR, 900e3) - earth_angular_radius(kR, 1000e3), 1e-9);
  // A tilt beyond the IFOV: clipped (the saturation zone).
  EXPECT_TRUE(sample_conical_horizon_sensor(p, s, 3.0, scene(1000e3, 2.5 * kDeg, 0).earth_B()).clipped);
}
