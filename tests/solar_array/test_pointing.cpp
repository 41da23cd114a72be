// Solar-array pointing geometry, power and efficiency (control/solar_array_pointing.hpp) against
// the book's ch. 7 (digest reference/book_ch6_8.md §1.10-§1.14, §3.2), closed forms derived by hand
// in the comments (marked [derived]) and a brute-force scan.
//
// Tolerances: 1e-14..1e-12 where two closed forms of the same quantity are compared; the printed
// digits (half a unit of the last digit) where the book prints a rounded number; the scan's step
// where a scan is compared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "kosmodyn/control/solar_array_pointing.hpp"
#include "kosmodyn/models/environment/eclipse.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"

namespace {

using namespace kosmodyn::control;
using V = Vec3;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

V random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  V v(n(g), n(g), n(g));
  return v.normalized();
}
SingleAxisMount random_mount(std::mt19937_64& g) {
  SingleAxisMount m;
  m.axis = random_unit(g);
  V t = random_unit(g);
  m.zero_normal = (t - t.dot(m.axis) * m.axis).normalized();
  return m;
}

// ---- Sun direction ---------------------------------------------------------------------------

TEST(SolarArrayPointing, SunDirectionIsTheBookConeModelInForbB) {
  // book (2.26), F_orb-B: s_x = sin i cos u, s_y = cos i (along the binormal Oy0), s_z = sin i sin u;
  // u = omega0 t from sunrise over the horizon plane Ox0y0 (s_z = 0 and rising at t = 0)
  const double i = deg(63.0), w0 = 2.0 * kPi / 5400.0;
  for (double t : {0.0, 300.0, 1350.0, 2700.0, 5000.0}) {
    const V s = sun_direction_orbital_b(i, w0, t);
    const double u = w0 * t;
    EXPECT_NEAR(s.x(), std::sin(i) * std::cos(u), 1e-15);
    EXPECT_NEAR(s.y(), std::cos(i), 1e-15);
    EXPECT_NEAR(s.z(), std::sin(i) * std::sin(u), 1e-15);
    EXPECT_NEAR(s.norm(), 1.0, 1e-15);
  }
  // at sunrise the Sun is on the horizon (z0 radial up), rising
  EXPECT_NEAR(sun_direction_orbital_b(i, w0, 0.0).z(), 0.0, 1e-15);
  EXPECT_GT(sun_direction_orbital_b(i, w0, 1.0).z(), 0.0);
  // s sweeps the cone of half-angle i about +y0, turning about -y0 (the frame turns about +y0)
  const V s0 = sun_direction_orbital_b(i, w0, 100.0), s1 = sun_direction_orbital_b(i, w0, 100.001);
  EXPECT_LT((s0.cross(s1)).y(), 0.0);
}

TEST(SolarArrayPointing, SunFromAnEphemerisDirectionIsExpressedInForbB) {
  // F_orb-B by hand (digest §0.2): z0 = r/|r| (radial up), y0 = (r x v)/|r x v| (binormal),
  // x0 = y0 x z0 (along the flight for a circular orbit)
  const V r(7000e3, 1200e3, -300e3), v(-1000.0, 7300.0, 1500.0);
  const V z0 = r.normalized(), y0 = r.cross(v).normalized(), x0 = y0.cross(z0);
  const V s_I = V(0.3, -0.8, 0.52) * 3.0;
  const V s = sun_direction_orbital_b(s_I, r, v);
  const V su = s_I.normalized();
  EXPECT_NEAR(s.x(), su.dot(x0), 1e-15);
  EXPECT_NEAR(s.y(), su.dot(y0), 1e-15);
  EXPECT_NEAR(s.z(), su.dot(z0), 1e-15);
  EXPECT_GT(x0.dot(v), 0.0);  // x0 along the flight
  // the cone angle i is the angle to the binormal: s_y = cos i
  EXPECT_THROW(sun_direction_orbital_b(V::Zero(), r, v), std::invalid_argument);
  EXPECT_THROW(sun_direction_orbital_b(s_I, r, r), std::invalid_argument);  // r parallel to v
}

TEST(SolarArrayPointing, IncidenceOfEq226IsTheAngleBetweenTheRollMountNormalAndTheSun) {
  // (2.26): n = (0, cos beta, sin beta) is the Meteor-M roll mount at drive angle beta, and
  // gamma = arccos(cos beta cos i + sin beta sin i sin u); the OCR's "n x s" is a dot product (§5.21)
  const SingleAxisMount m = mount_roll_meteor_m();
  for (double b : {-1.2, 0.0, 0.3, 1.0, 2.5})
    for (double i : {0.2, 0.9, 1.4})
      for (double u : {0.0, 0.7, 2.0, 4.0}) {
        const V n = array_normal(m, b);
        EXPECT_NEAR(n.x(), 0.0, 1e-16);
        EXPECT_NEAR(n.y(), std::cos(b), 1e-15);
        EXPECT_NEAR(n.z(), std::sin(b), 1e-15);
        const V s(std::sin(i) * std::cos(u), std::cos(i), std::sin(i) * std::sin(u));
        EXPECT_NEAR(incidence_angle_book_226(b, i, u), incidence_angle(n, s), 2e-8);  // acos near 0 loses ~1e-8
      }
}

// ---- single-axis geometry --------------------------------------------------------------------

TEST(SolarArrayPointing, DriveAngleGivesTheSmallestAngleToTheSunOfABruteForceScan) {
  std::mt19937_64 g(20261224);
  const int steps = 200000;
  const double h = 2.0 * kPi / steps;
  for (int trial = 0; trial < 40; ++trial) {
    const SingleAxisMount m = random_mount(g);
    const V s = random_unit(g) * (0.5 + trial);  // s need not be unit
    const SingleAxisPointing p = single_axis_pointing(m, s);
    double best = 10.0, best_theta = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double th = -kPi + k * h;
      const double d = incidence_angle(array_normal(m, th), s);
      if (d < best) best = d, best_theta = th;
    }
    const double at_star = incidence_angle(array_normal(m, p.drive_angle_rad), s);
    // the closed form is at least as good as every scanned angle and equal to the residual
    EXPECT_LE(at_star, best + 1e-12) << trial;
    EXPECT_NEAR(at_star, p.residual_angle_rad, 1e-12) << trial;
    // the scan's best angle is within one step of theta*
    EXPECT_LE(std::abs(wrap(best_theta - p.drive_angle_rad)), h) << trial;
    // residual: delta_min = asin|s.a|, cos delta_min = sqrt(1 - (s.a)^2) (digest §1.11)
    const double sa = s.normalized().dot(m.axis);
    EXPECT_NEAR(p.residual_angle_rad, std::asin(std::abs(sa)), 1e-12);
    EXPECT_NEAR(p.cos_incidence, std::sqrt(1.0 - sa * sa), 1e-14);
    EXPECT_NEAR(tracking_misalignment(m, p.drive_angle_rad, s), 0.0, 1e-15);
  }
}

TEST(SolarArrayPointing, MountingSchemesHaveTheDigestResiduals) {
  // digest §1.11 table (DERIVED there; re-derived here from s of (2.26)): yaw
  // sqrt(sin^2 i cos^2 u + cos^2 i), roll sqrt(cos^2 i + sin^2 i sin^2 u), pitch sin i with the drive
  // angle u itself (the Mir uniform rotation)
  for (double i : {deg(10.0), deg(45.0), deg(75.0), deg(90.0)})
    for (double u = 0.0; u < 2.0 * kPi; u += 0.37) {
      const V s(std::sin(i) * std::cos(u), std::cos(i), std::sin(i) * std::sin(u));
      const double si = std::sin(i), ci = std::cos(i), su = std::sin(u), cu = std::cos(u);
      const SingleAxisPointing yaw = single_axis_pointing(mount_yaw_meteor(), s);
      EXPECT_NEAR(yaw.cos_incidence, std::sqrt(si * si * cu * cu + ci * ci), 1e-14);
      EXPECT_NEAR(yaw.drive_angle_rad, std::atan2(ci, si * cu), 1e-14);
      const SingleAxisPointing roll = single_axis_pointing(mount_roll_meteor_m(), s);
      EXPECT_NEAR(roll.cos_incidence, std::sqrt(ci * ci + si * si * su * su), 1e-14);
      EXPECT_NEAR(roll.drive_angle_rad, std::atan2(si * su, ci), 1e-14);  // beta of (2.26)
      const SingleAxisPointing pitch = single_axis_pointing(mount_pitch_mir(), s);
      EXPECT_NEAR(pitch.cos_incidence, si, 1e-14);
      EXPECT_NEAR(wrap(pitch.drive_angle_rad - u), 0.0, 1e-14);
    }
}

TEST(SolarArrayPointing, SunAlongTheAxisIsFlaggedAndHasNinetyDegreesResidual) {
  const SingleAxisPointing p = single_axis_pointing(mount_pitch_mir(), V(0.0, 2.0, 0.0));
  EXPECT_TRUE(p.sun_along_axis);
  EXPECT_DOUBLE_EQ(p.drive_angle_rad, 0.0);
  EXPECT_NEAR(p.residual_angle_rad, kPi / 2.0, 1e-15);
  EXPECT_THROW(tracking_misalignment(mount_pitch_mir(), 0.0, V(0.0, 1.0, 0.0)), std::invalid_argument);
}

TEST(SolarArrayPointing, TwoAxisDrivePointsTheNormalExactlyAtTheSun) {
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 200; ++trial) {
    const SingleAxisMount m = random_mount(g);
    const V s = random_unit(g);
    const TwoAxisPointing a = two_axis_pointing(m, s);
    EXPECT_LT((two_axis_normal(m, a) - s).norm(), 1e-14) << trial;  // book (7.1): n = s
    EXPECT_LE(std::abs(a.side_angle_rad), kPi / 2.0);
  }
  // root along yaw (Fig. 7.4, 7.10): root = atan2(s_y, s_x), side = asin(s_z) (digest §1.11)
  const double i = deg(30.0);
  for (double u = 0.0; u < 2.0 * kPi; u += 0.5) {
    const V s(std::sin(i) * std::cos(u), std::cos(i), std::sin(i) * std::sin(u));
    const TwoAxisPointing a = two_axis_pointing(mount_yaw_meteor(), s);
    EXPECT_NEAR(a.root_angle_rad, std::atan2(std::cos(i), std::sin(i) * std::cos(u)), 1e-14);
    EXPECT_NEAR(a.side_angle_rad, std::asin(std::sin(i) * std::sin(u)), 1e-14);
  }
}

TEST(SolarArrayPointing, IdealDriveRateIsTheDerivativeOfTheDriveAngle) {
  const double i = deg(50.0), w0 = 2.0 * kPi / 6000.0;
  for (const SingleAxisMount& m : {mount_yaw_meteor(), mount_roll_meteor_m(), mount_pitch_mir()})
    for (double t : {100.0, 1000.0, 2222.0, 4000.0}) {
      const double u = w0 * t;
      const V s = sun_direction_orbital_b(i, w0, t);
      const V s_dot = w0 * V(-std::sin(i) * std::sin(u), 0.0, std::sin(i) * std::cos(u));
      const double h = 1e-2;
      const double fd = wrap(single_axis_pointing(m, sun_direction_orbital_b(i, w0, t + h)).drive_angle_rad -
                             single_axis_pointing(m, sun_direction_orbital_b(i, w0, t - h)).drive_angle_rad) / (2.0 * h);
      const double r = ideal_drive_rate(m, s, s_dot);
      EXPECT_NEAR(r, fd, 1e-9 * w0 + 1e-8 * std::abs(fd));  // central difference error (h w0)^2 ~ 1e-10
    }
  // Mir pitch mount: exactly the orbital rate (uniform rotation, §7.3)
  const V s = sun_direction_orbital_b(i, w0, 10.0);
  const V s_dot = w0 * V(-std::sin(i) * std::sin(w0 * 10.0), 0.0, std::sin(i) * std::cos(w0 * 10.0));
  EXPECT_NEAR(ideal_drive_rate(mount_pitch_mir(), s, s_dot), w0, 1e-18);
  EXPECT_DOUBLE_EQ(uniform_tracking_angle(0.1, w0, 100.0), 0.1 + w0 * 100.0);
}

TEST(SolarArrayPointing, MisalignmentSignAndProportionalLaw) {
  const SingleAxisMount m = mount_pitch_mir();
  const V s = sun_direction_orbital_b(deg(60.0), 1e-3, 0.0);  // u = 0: theta* = 0
  EXPECT_NEAR(tracking_misalignment(m, -0.1, s), 0.1, 1e-15);  // Sun ahead of the normal: alpha > 0
  EXPECT_NEAR(tracking_misalignment(m, 0.1, s), -0.1, 1e-15);
  EXPECT_NEAR(tracking_misalignment(m, kPi - 0.1, s), -(kPi - 0.1), 1e-14);  // wrapped into (-pi, pi]
  const ProportionalTrackingLaw law{0.5, 0.01};
  EXPECT_DOUBLE_EQ(tracking_rate_command(law, 0.004, 0.001), 0.003);
  EXPECT_DOUBLE_EQ(tracking_rate_command(law, 1.0, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(tracking_rate_command(law, -1.0, 0.0), -0.01);
}

// ---- power and efficiency (book §7.5, digest §3.2) -------------------------------------------------

TEST(SolarArrayPower, PowerLossForFiveToTenDegreesIsTheBooksPointFourToOnePointFivePercent) {
  // §3.2 row 7-9: "0,4 ÷ 1,5%" for delta = 5 ÷ 10 deg, (7.3)
  const double l5 = power_loss_fraction(deg(5.0)), l10 = power_loss_fraction(deg(10.0));
  EXPECT_NEAR(100.0 * l5, 0.4, 0.05);   // 0.3805 %
  EXPECT_NEAR(100.0 * l10, 1.5, 0.05);  // 1.519 %
  EXPECT_NEAR(l5, 1.0 - std::cos(deg(5.0)), 1e-16);
  // (7.3) small-angle form: delta^2/2 differs from 1 - cos delta by delta^4/24 [derived, Taylor]
  for (double d : {deg(1.0), deg(5.0), deg(10.0)})
    EXPECT_NEAR(power_loss_fraction_small_angle(d) - power_loss_fraction(d), std::pow(d, 4) / 24.0, std::pow(d, 6) / 720.0 * 1.01);
  EXPECT_NEAR(100.0 * power_loss_fraction_small_angle(deg(5.0)), 0.4, 0.05);
  EXPECT_NEAR(100.0 * power_loss_fraction_small_angle(deg(10.0)), 1.5, 0.05);
}

TEST(SolarArrayPower, ArrayPowerIsSpecificPowerTimesAreaTimesCosine) {
  // §3.2 row 7-10: 50-120 W/m^2 near the Earth; power proportional to the cosine (§5 item 23)
  EXPECT_NEAR(array_power_W(120.0, 10.0, 1.0, 0.0), 1200.0, 1e-12);
  EXPECT_NEAR(array_power_W(50.0, 10.0, 1.0, deg(60.0)), 250.0, 1e-12);
  EXPECT_NEAR(array_power_W(50.0, 10.0, 0.5, deg(60.0)), 125.0, 1e-12);
  EXPECT_DOUBLE_EQ(array_power_W(50.0, 10.0, 1.0, deg(120.0)), 0.0);  // back side: no power
}

TEST(SolarArrayPower, StartStopEfficiencyForSixAndTwelveDegrees) {
  // §3.2 rows 7-14, 7-15: the book prints E = 0.9981 (6 deg) and 0.9928 (12 deg); the formula
  // sin(a)/a gives 0.998173 and 0.992705 (digest §3.2, §5 item 19): test the formula exactly and the
  // printed digits within the digest's 2e-4
  EXPECT_NEAR(start_stop_efficiency(deg(6.0)), std::sin(deg(6.0)) / deg(6.0), 1e-16);
  EXPECT_NEAR(start_stop_efficiency(deg(6.0)), 0.998173, 5e-7);
  EXPECT_NEAR(start_stop_efficiency(deg(12.0)), 0.992705, 5e-7);
  EXPECT_NEAR(start_stop_efficiency(deg(6.0)), 0.9981, 2e-4);
  EXPECT_NEAR(start_stop_efficiency(deg(12.0)), 0.9928, 2e-4);
}

TEST(SolarArrayPower, PointingEfficiencyOfALinearSweepIsTheStartStopClosedForm) {
  // (7.2) with alpha swept linearly over [-a, a] (the start-stop cycle): (1/2a) int cos = sin a / a
  // [derived]; Simpson with 2000 panels: error ~ (2a)^4 / (180 * 2000^4) ~ 1e-16
  for (double a : {deg(6.0), deg(12.0), deg(45.0), 1.5}) {
    const double T = 2857.0;
    const double E = pointing_efficiency([&](double t) { return a * (1.0 - 2.0 * t / T); }, T, 2000);
    EXPECT_NEAR(E, start_stop_efficiency(a), 1e-13) << a;
  }
  // tracking with a constant error alpha0: E = cos alpha0
  EXPECT_NEAR(pointing_efficiency([](double) { return 0.3; }, 100.0, 2), std::cos(0.3), 1e-15);
}

TEST(SolarArrayPower, StartStopTimeSharesFromTheGeoData) {
  // §3.2 rows 7-12, 7-13: Sun at 0.0042 deg/s relative to a GEO spacecraft (360 deg per sidereal day
  // = 0.004178 deg/s), slew 0.6 deg/s. Kinematics [derived]: t_n = 2a/w_s, t_d = 2a/(w_a - w_s), so
  // t_d/t_n = w_s/(w_a - w_s) = 0.0042/0.5958 = 0.0070494, independent of alpha_max. The book's 0.011
  // (6 deg) and 0.0088 (12 deg) do not follow from its data (digest §5 item 19); they need an
  // unstated 11.3 s and 10.0 s per move.
  EXPECT_NEAR(kosmodyn::models::orbit::earth_modern().rotation_rate_rad_s * 180.0 / kPi, 0.0042, 5e-5);  // 0.004178 deg/s
  const double ws = deg(0.0042), wa = deg(0.6);
  for (double a : {deg(6.0), deg(12.0)}) {
    const StartStopDuty d = start_stop_duty(a, ws, wa);
    EXPECT_NEAR(d.ratio, 0.0042 / 0.5958, 1e-15);
    EXPECT_NEAR(d.stopped_s, 2.0 * a / ws, 1e-9);
    EXPECT_NEAR(d.period_s, d.moving_s + d.stopped_s, 1e-9);
  }
  const StartStopDuty d6 = start_stop_duty(deg(6.0), ws, wa), d12 = start_stop_duty(deg(12.0), ws, wa);
  EXPECT_NEAR(0.011 * d6.stopped_s - d6.moving_s, 11.29, 0.01);    // the overhead the book's 0.011 implies
  EXPECT_NEAR(0.0088 * d12.stopped_s - d12.moving_s, 10.00, 0.01);  // and its 0.0088
  EXPECT_NEAR(start_stop_duty(deg(6.0), ws, wa, 11.29).ratio, 0.011, 1e-5);
}

TEST(SolarArrayPower, LeoTrackingRateIsAboutTheBooksSixHundredthsDegreePerSecond) {
  // §3.2 row 7-6: "порядка 0,06 град/с"; omega0 = sqrt(mu / r^3) at 600 and 850 km (book constants):
  // 0.0622 and 0.0590 deg/s (digest §3.2)
  const auto e = kosmodyn::models::orbit::earth_book();
  for (double h_km : {600.0, 850.0}) {
    const double r = e.radius_m + h_km * 1e3;
    const double w_deg = std::sqrt(e.mu_m3_s2 / (r * r * r)) * 180.0 / kPi;
    EXPECT_NEAR(w_deg, 0.06, 0.005) << h_km;
  }
}

TEST(SolarArrayPower, MeanErrorsOfTheTwoHysteresisCharacteristics) {
  // book §7.5: small hysteresis (sigma1 + sigma2)/2, large (sigma2 - sigma1)/2
  EXPECT_DOUBLE_EQ(mean_error_small_hysteresis(deg(2.0), deg(4.0)), deg(3.0));
  EXPECT_DOUBLE_EQ(mean_error_large_hysteresis(deg(2.0), deg(4.0)), deg(1.0));
}

TEST(SolarArrayPower, SunlitArcMatchesTheBookShadowTimeAndAnInertialOrbit) {
  // the cone model's sunlit arc against (a) the book's shadow time (eclipse_duration_book, Ex. 2.9)
  // and (b) an orbit built in inertial axes with the cylindrical shadow of eclipse.hpp, sampled in
  // time: the sunlit share and the mean power factor of ideal single-axis tracking (7.2)
  namespace env = kosmodyn::models::environment;
  const auto e = kosmodyn::models::orbit::earth_book();
  const double R = e.radius_m, r = R + 800e3, T = 2.0 * kPi * std::sqrt(r * r * r / e.mu_m3_s2);
  for (double i : {deg(30.0), deg(60.0), deg(85.0), deg(120.0)}) {
    const SunlitArc arc = sunlit_arc_cone(i, R, r);
    ASSERT_TRUE(arc.has_shadow) << i;
    EXPECT_NEAR(arc.shadow_fraction, env::eclipse_duration_book(T, R, r, i) / T, 1e-13) << i;
    // the orbit: in the x-y plane, the Sun at angle i from the orbit normal +z
    const V s_I(std::sin(i), 0.0, std::cos(i));
    const int n = 200000;
    double lit = 0.0, yaw = 0.0, roll = 0.0, pitch = 0.0;
    for (int k = 0; k < n; ++k) {
      const double nu = 2.0 * kPi * (k + 0.5) / n;
      const V r_I = r * V(std::cos(nu), std::sin(nu), 0.0), v_I = V(-std::sin(nu), std::cos(nu), 0.0);
      if (env::illumination_cylindrical(r_I, 1.5e11 * s_I, R) < 0.5) continue;
      const V s = sun_direction_orbital_b(s_I, r_I, v_I);
      lit += 1.0;
      yaw += single_axis_pointing(mount_yaw_meteor(), s).cos_incidence;
      roll += single_axis_pointing(mount_roll_meteor_m(), s).cos_incidence;
      pitch += single_axis_pointing(mount_pitch_mir(), s).cos_incidence;
    }
    EXPECT_NEAR(1.0 - lit / n, arc.shadow_fraction, 2.0 / n) << i;
    std::printf("[ measured ] i = %.0f deg: shadow %.6f (book %.6f), yaw %.6f, roll %.6f, pitch %.6f\n", i * 180.0 / kPi, 1.0 - lit / n,
                arc.shadow_fraction, yaw / lit, roll / lit, pitch / lit);
    EXPECT_NEAR(yaw / lit, sunlit_power_factor(mount_yaw_meteor(), i, R, r, 2000), 1e-5) << i;
    EXPECT_NEAR(roll / lit, sunlit_power_factor(mount_roll_meteor_m(), i, R, r, 2000), 1e-5) << i;
    EXPECT_NEAR(pitch / lit, std::abs(std::sin(i)), 1e-10) << i;  // sum of 2e5 terms
    EXPECT_NEAR(sunlit_power_factor(mount_pitch_mir(), i, R, r, 2), std::sin(i), 1e-15) << i;
  }
  // no shadow for i < arccos(R/r) (book Ex. 2.9)
  const SunlitArc none = sunlit_arc_cone(0.99 * std::acos(R / r), R, r);
  EXPECT_FALSE(none.has_shadow);
  EXPECT_DOUBLE_EQ(none.shadow_fraction, 0.0);
  EXPECT_TRUE(sunlit_arc_cone(1.01 * std::acos(R / r), R, r).has_shadow);
  EXPECT_THROW(sunlit_arc_cone(0.5, R, 0.9 * R), std::invalid_argument);
  EXPECT_THROW(sunlit_arc_cone(-0.1, R, r), std::invalid_argument);
}

// ---- bad inputs -----------------------------------------------------------------------------

TEST(SolarArrayPointing, BadInputsAreRefused) {
  const double nan = std::nan("");
  SingleAxisMount bad = mount_yaw_meteor();
  bad.axis = V(0.0, 0.0, 2.0);
  EXPECT_THROW(single_axis_pointing(bad, V(1, 0, 0)), std::invalid_argument);
  bad = mount_yaw_meteor();
  bad.zero_normal = V(0.0, 0.6, 0.8);  // not perpendicular to z
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_THROW(single_axis_pointing(mount_yaw_meteor(), V::Zero()), std::invalid_argument);
  EXPECT_THROW(single_axis_pointing(mount_yaw_meteor(), V(nan, 0, 1)), std::invalid_argument);
  EXPECT_THROW(array_normal(mount_yaw_meteor(), nan), std::invalid_argument);
  EXPECT_THROW(sun_direction_orbital_b(nan, 1e-3, 0.0), std::invalid_argument);
  EXPECT_THROW(incidence_angle(V::Zero(), V(1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(start_stop_efficiency(0.0), std::invalid_argument);
  EXPECT_THROW(start_stop_efficiency(4.0), std::invalid_argument);
  EXPECT_THROW(start_stop_duty(0.1, 0.01, 0.005), std::invalid_argument);  // slew slower than the Sun
  EXPECT_THROW(start_stop_duty(0.1, 0.01, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(pointing_efficiency([](double) { return 0.0; }, 10.0, 3), std::invalid_argument);
  EXPECT_THROW(pointing_efficiency(nullptr, 10.0, 4), std::invalid_argument);
  EXPECT_THROW(pointing_efficiency([](double) { return std::nan(""); }, 10.0, 4), std::invalid_argument);
  EXPECT_THROW(array_power_W(100.0, 1.0, 1.5, 0.0), std::invalid_argument);
  EXPECT_THROW(array_power_W(-1.0, 1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(tracking_rate_command({0.0, 1.0}, 0.1, 0.0), std::invalid_argument);
  try {
    start_stop_efficiency(-1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha_max_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
