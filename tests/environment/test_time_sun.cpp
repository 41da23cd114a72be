// Epoch, Earth rotation (ERFA), Sun ephemerides and the book's cone model.
#include <gtest/gtest.h>

#include <erfa.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

using namespace kosmodyn::models::environment;
using kosmodyn::math::kPi;
namespace orbit = kosmodyn::models::orbit;

namespace {
constexpr double deg = kPi / 180.0;
}

TEST(Time, EpochParsingAndScales) {
  const Epoch a = epoch_from_iso8601_utc("2026-03-20T14:46:00Z");
  const Epoch b = epoch_from_utc(2026, 3, 20, 14, 46, 0.0);
  EXPECT_EQ(a.utc_jd1 + a.utc_jd2, b.utc_jd1 + b.utc_jd2);
  // TT - UTC = 32.184 s + 37 leap seconds (since 2017) = 69.184 s.
  EXPECT_NEAR(((a.tt_jd1 - a.utc_jd1) + (a.tt_jd2 - a.utc_jd2)) * 86400.0, 69.184, 1e-4);
  EXPECT_THROW(epoch_from_iso8601_utc("2026-03-20 14:46"), std::invalid_argument);
  EXPECT_THROW(epoch_from_utc(2026, 13, 1, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(epoch_from_utc(1900, 1, 1, 0, 0, 0.0), std::invalid_argument);
}

TEST(Time, EarthRotationAngleAndSiderealTime) {
  // ERA at J2000.0 UT1 = 2 pi * 0.7790572732640 (IERS Conventions 2010, eq. 5.15).
  Epoch j2000;
  j2000.ut1_jd1 = 2451545.0;
  j2000.ut1_jd2 = 0.0;
  j2000.tt_jd1 = 2451545.0;
  EXPECT_NEAR(earth_rotation_angle(j2000, 0.0), 2 * kPi * 0.7790572732640, 1e-12);
  // The Earth turns once relative to the stars per stellar day, 86400 / 1.00273781191135448 =
  // 86164.0989 s of UT1 (IERS Conventions 2010, eq. 5.15); the 86164.0905 s sidereal day is
  // relative to the precessing equinox and must not match.
  EXPECT_NEAR(kosmodyn::math::wrap_pi(earth_rotation_angle(j2000, 86164.0989) - earth_rotation_angle(j2000, 0.0)), 0.0, 2e-8);
  EXPECT_GT(std::abs(kosmodyn::math::wrap_pi(earth_rotation_angle(j2000, 86164.0905) - earth_rotation_angle(j2000, 0.0))), 5e-7);
  // Vallado, Fundamentals of Astrodynamics, Example 3-5: 1992 Aug 20, 12:14 UT1 ->
  // GMST = 152.578787886 deg (IAU-82); IAU 2006 differs by < 1e-4 deg.
  const Epoch v = epoch_from_utc(1992, 8, 20, 12, 14, 0.0);
  EXPECT_NEAR(greenwich_mean_sidereal_time(v, 0.0) / deg, 152.578787886, 2e-4);
}

TEST(Time, EarthFixedFrameAgreesWithEquinoxBasedRotation) {
  // CIO-based C_EI = R3(ERA) C2I (ours) against the equinox-based R3(GST) NPB of ERFA
  // (eraGst06a, eraPnm06a): the same rotation, to the 1e-9 rad level of the two paths.
  const Epoch ep = epoch_from_utc(2026, 6, 1, 3, 0, 0.0);
  const EarthOrientation eo = make_earth_orientation(ep);
  const Mat3 C_EI = earth_fixed_from_inertial(eo, 0.0);
  double npb[3][3];
  eraPnm06a(ep.tt_jd1, ep.tt_jd2, npb);
  const double gst = eraGst06a(ep.ut1_jd1, ep.ut1_jd2, ep.tt_jd1, ep.tt_jd2);
  Mat3 NPB;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) NPB(i, j) = npb[i][j];
  const Mat3 ref = kosmodyn::math::passive_rotation(3, gst) * NPB;
  EXPECT_LT((C_EI - ref).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((eo.pole_I - NPB.row(2).transpose()).norm(), 1e-9);
}

TEST(Sun, LowPrecisionAgreesWithErfaEphemeris) {
  // The Astronomical Almanac low-precision Sun claims 0.01 deg over 1950-2050; eraEpv00 is the
  // reference. Sample 2000-2049 every 37 days.
  double worst_deg = 0.0, worst_dist = 0.0;
  for (int year = 2000; year < 2050; year += 7) {
    const Epoch ep = epoch_from_utc(year, 1, 1, 0, 0, 0.0);
    const SunEphemeris eph = make_sun_ephemeris(ep);
    for (double t = 0.0; t < 365.25 * 86400.0 * 7; t += 37.0 * 86400.0) {
      const Vec3 a = sun_position_low_precision_I(eph, t);
      const Vec3 b = sun_position_erfa_I(ep, t);
      worst_deg = std::max(worst_deg, std::acos(std::min(1.0, a.normalized().dot(b.normalized()))) / deg);
      worst_dist = std::max(worst_dist, std::abs(a.norm() - b.norm()) / kAstronomicalUnit_m);
    }
  }
  std::printf("[measured] low-precision Sun vs eraEpv00, 7-year runs 2000-2056: worst %.5f deg, %.2e au\n", worst_deg, worst_dist);
  EXPECT_LT(worst_deg, 0.015);  // 0.01 deg claimed for the formula
  EXPECT_LT(worst_dist, 2e-4);
}

TEST(Sun, MarchEquinox2026) {
  // The March equinox of 2026 is at 2026-03-20 14:46 UTC (almanac): the Sun's declination is 0
  // and its right ascension 0 (equator and equinox of date; GCRS differs by 0.36 deg of
  // precession in RA since J2000, so the declination is checked in the frame of date).
  const Epoch ep = epoch_from_utc(2026, 3, 20, 14, 46, 0.0);
  const SunEphemeris eph = make_sun_ephemeris(ep);
  const Vec3 s_of_date = eph.C_IM.transpose() * sun_position_erfa_I(ep, 0.0).normalized();
  // The almanac's equinox is for the apparent Sun on the true equator: aberration (20.5 arcsec in
  // longitude, 8 arcsec in declination) and nutation (<= 9 arcsec) separate it from this
  // geometric mean-of-date position, so 0.005 deg.
  EXPECT_NEAR(std::asin(s_of_date.z()) / deg, 0.0, 0.005);
  EXPECT_NEAR(std::atan2(s_of_date.y(), s_of_date.x()) / deg, 0.0, 0.01);
}

TEST(Sun, BookConeModelAndItsInverse) {
  // book eq. (2.26) in F_orb-B; sun_cone_angles recovers (i, u) from a Sun vector and an orbit.
  const double mu = orbit::earth_book().mu_m3_s2;
  const orbit::CartesianState s = orbit::state_from_elements(orbit::circular_elements(7.2e6, 1.3, 0.4, 0.9), mu);
  const Mat3 C_BI = orbit::book_b_from_inertial(s.r_I, s.v_I);
  for (double i = 0.1; i < 3.1; i += 0.3) {
    for (double u = -3.0; u < 3.1; u += 0.5) {
      const Vec3 s_B = sun_direction_cone_book_b(i, u);
      EXPECT_NEAR(s_B.norm(), 1.0, 1e-15);
      const SunConeAngles a = sun_cone_angles(C_BI.transpose() * s_B, s.r_I, s.v_I);
      EXPECT_NEAR(a.i_rad, i, 1e-12);
      EXPECT_NEAR(kosmodyn::math::wrap_pi(a.u_rad - u), 0.0, 1e-12);
    }
  }
  // u = 0 is sunrise over the local horizon plane Ox0y0 (s_z0 = 0, rising).
  EXPECT_NEAR(sun_direction_cone_book_b(1.0, 0.0).z(), 0.0, 1e-16);
  EXPECT_GT(sun_direction_cone_book_b(1.0, 0.1).z(), 0.0);
}
