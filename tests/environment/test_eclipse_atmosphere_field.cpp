// Eclipse (book Ex. 2.9 closed form against the cylindrical and conical shadow functions),
// the exponential atmosphere (Vallado Table 8-4), the dipole field (book §6.2.2) and the book's
// closed form (6.1) in the orbital frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/environment/atmosphere.hpp"
#include "kosmodyn/models/environment/eclipse.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

using namespace kosmodyn::models::environment;
using kosmodyn::math::kPi;
namespace orbit = kosmodyn::models::orbit;

namespace {
constexpr double deg = kPi / 180.0;

/// Shadow time over one circular orbit whose normal makes angle i with the Sun line, measured
/// by sampling a shadow function every 0.05 s.
template <class F>
double measured_shadow_time(double r, double mu, double i, F illumination_of) {
  const double w0 = std::sqrt(mu / (r * r * r));
  const double T = 2 * kPi / w0;
  // Orbit in the x-y plane (normal +z); Sun at angle i from +z in the x-z plane, far away.
  const Vec3 r_sun = kAstronomicalUnit_m * Vec3(std::sin(i), 0.0, std::cos(i));
  const double dt = 0.05;
  double shadow = 0.0;
  for (double t = 0.0; t < T; t += dt) {
    const Vec3 r_I = r * Vec3(std::cos(w0 * t), std::sin(w0 * t), 0.0);
    shadow += (1.0 - illumination_of(r_I, r_sun)) * dt;
  }
  return shadow;
}
}  // namespace

TEST(Eclipse, BookClosedFormMatchesCylindricalShadow) {
  // Book Ex. 2.9 (corrected reading, digest book_ch2 §5.33): T_T = (T/pi) arccos(sqrt(1 - R^2/r^2)/sin i).
  // Digest book_ch2 §3 (book constants): H = 850 km: T_T(90 deg) = 2100.2 s, T_T(60 deg) = 1935.9 s,
  // no eclipse for i < 28.08 deg; H = 350 km, 90 deg: 2175.5 s.
  const orbit::CentralBody b = orbit::earth_book();
  const double r = b.radius_m + 850e3;
  const double T = orbit::period(orbit::circular_elements(r, 1.0, 0, 0), b.mu_m3_s2);
  EXPECT_NEAR(eclipse_duration_book(T, b.radius_m, r, 90 * deg), 2100.2, 0.1);
  EXPECT_NEAR(eclipse_duration_book(T, b.radius_m, r, 60 * deg), 1935.9, 0.1);
  EXPECT_EQ(eclipse_duration_book(T, b.radius_m, r, 28.0 * deg), 0.0);
  EXPECT_GT(eclipse_duration_book(T, b.radius_m, r, 28.2 * deg), 0.0);
  const double r350 = b.radius_m + 350e3;
  const double T350 = orbit::period(orbit::circular_elements(r350, 1.0, 0, 0), b.mu_m3_s2);
  EXPECT_NEAR(eclipse_duration_book(T350, b.radius_m, r350, 90 * deg), 2175.5, 0.1);
  // Independent method: integrate the cylindrical shadow function over the orbit.
  for (double i : {90 * deg, 60 * deg, 35 * deg}) {
    const double meas = measured_shadow_time(r, b.mu_m3_s2, i, [&](const Vec3& ri, const Vec3& rs) {
      return illumination_cylindrical(ri, rs, b.radius_m);
    });
    EXPECT_NEAR(meas, eclipse_duration_book(T, b.radius_m, r, i), 0.2) << "i = " << i / deg;
    std::printf("[measured] 850 km, i = %.0f deg: shadow %.2f s (cylinder sampled), book formula %.2f s\n", i / deg, meas,
                eclipse_duration_book(T, b.radius_m, r, i));
  }
}

TEST(Eclipse, ConicalShadowBracketsTheCylinder) {
  // Umbra shorter, umbra + penumbra longer than the cylindrical shadow; the penumbra lasts
  // about (2 * 0.267 deg of solar radius / orbital rate) * geometry: a few seconds per pass.
  const orbit::CentralBody b = orbit::earth_modern();
  const double r = b.radius_m + 500e3, i = 80 * deg;
  const double T_T = eclipse_duration_book(orbit::period(orbit::circular_elements(r, 1, 0, 0), b.mu_m3_s2), b.radius_m, r, i);
  double umbra = 0.0;
  const double any = measured_shadow_time(r, b.mu_m3_s2, i, [&](const Vec3& ri, const Vec3& rs) {
    const double nu = illumination_conical(ri, rs, b.radius_m, kSolarRadius_m);
    if (nu == 0.0) umbra += 0.05;
    return nu < 1.0 ? 0.0 : 1.0;
  });
  std::printf("[measured] 500 km, i=80 deg: cylinder %.1f s, umbra %.1f s, umbra+penumbra %.1f s\n", T_T, umbra, any);
  EXPECT_LT(umbra, T_T);
  EXPECT_GT(any, T_T);
  EXPECT_LT(any - umbra, 40.0);
  EXPECT_GT(any - umbra, 5.0);
  // Where the Earth's limb crosses the centre of the solar disc, half the disc is visible.
  const double rr = b.radius_m + 500e3;
  const double beta = std::asin(b.radius_m / rr);  // apparent Earth radius
  const Vec3 r_sun = kAstronomicalUnit_m * Vec3(1, 0, 0);
  const Vec3 r_I = rr * Vec3(-std::cos(beta), std::sin(beta), 0.0);  // Sun direction at angle pi - beta from -r
  EXPECT_NEAR(illumination_conical(r_I, r_sun, b.radius_m, kSolarRadius_m), 0.5, 0.01);
  EXPECT_EQ(illumination_conical(Vec3(-rr, 0, 0), r_sun, b.radius_m, kSolarRadius_m), 0.0);
  EXPECT_EQ(illumination_conical(Vec3(rr, 0, 0), r_sun, b.radius_m, kSolarRadius_m), 1.0);
}

TEST(Atmosphere, ValladoTable8_4) {
  const ExponentialAtmosphere m;
  // Base rows of Vallado Table 8-4 are reproduced exactly.
  EXPECT_DOUBLE_EQ(density_exponential(m, 0.0), 1.225);
  EXPECT_DOUBLE_EQ(density_exponential(m, 400e3), 3.725e-12);
  EXPECT_DOUBLE_EQ(density_exponential(m, 1000e3), 3.019e-15);
  // Inside a band: 425 km = 400 km row with H = 58.515 km.
  EXPECT_NEAR(density_exponential(m, 425e3), 3.725e-12 * std::exp(-25.0 / 58.515), 1e-25);
  // Each band, continued to the next base altitude, lands within 3 % of the next row (the
  // table's own continuity; a misread row would break this).
  double prev_h = 0.0;
  for (double h : {25., 30., 40., 50., 60., 70., 80., 90., 100., 110., 120., 130., 140., 150., 180., 200., 250., 300.,
                   350., 400., 450., 500., 600., 700., 800., 900., 1000.}) {
    const double below = density_exponential(m, h * 1e3 - 1e-6);
    const double at = density_exponential(m, h * 1e3);
    EXPECT_NEAR(below / at, 1.0, 0.03) << h << " km";
    EXPECT_LT(at, density_exponential(m, prev_h * 1e3));
    prev_h = h;
  }
  EXPECT_DOUBLE_EQ(density_exponential(m, -1.0), 1.225);  // trial steps near the ground event
  EXPECT_THROW(density_exponential(m, -200e3), std::domain_error);
  EXPECT_THROW(density_exponential(m, NAN), std::domain_error);
  ExponentialAtmosphere hi;
  hi.scale = 3.0;
  EXPECT_DOUBLE_EQ(density_exponential(hi, 400e3), 3.0 * 3.725e-12);
}

TEST(Atmosphere, EllipsoidalAltitude) {
  const double R = 6378137.0, f = 1.0 / 298.257223563;
  const Vec3 pole = Vec3::UnitZ();
  EXPECT_NEAR(altitude_above_ellipsoid(Vec3(R + 500e3, 0, 0), pole, R, f), 500e3, 1e-6);
  EXPECT_NEAR(altitude_above_ellipsoid(Vec3(0, 0, R * (1 - f) + 500e3), pole, R, f), 500e3, 1e-6);
  // 45 deg: first-order ellipsoid radius R (1 - f/2) (exact geodetic height differs by < 100 m).
  const double r45 = R * (1 - 0.5 * f) + 400e3;
  EXPECT_NEAR(altitude_above_ellipsoid(r45 * Vec3(1, 0, 1).normalized(), pole, R, f), 400e3, 100.0);
}

TEST(Geomagnetic, BookSurfaceAndOrbitValues) {
  // Book §6.2.2: B0 = 0.31e-4 T at the equator and 0.62e-4 T at the pole, r = 6370 km.
  // Digest book_ch6_8 §3.1: B0(850 km) = 2.129e-5 T, P3 = 8.0127e15 T m^3.
  DipoleField f;
  f.tilt_rad = 0.0;
  const Vec3 m = dipole_axis_E(f);
  EXPECT_NEAR(f.P3_T_m3, 8.0127e15, 0.0001e15);
  EXPECT_NEAR(dipole_field(Vec3(6370e3, 0, 0), m, f.P3_T_m3).norm(), 0.31e-4, 1e-12);
  EXPECT_NEAR(dipole_field(Vec3(0, 0, 6370e3), m, f.P3_T_m3).norm(), 0.62e-4, 1e-12);
  EXPECT_NEAR(dipole_field(Vec3(0, 7220e3, 0), m, f.P3_T_m3).norm(), 2.129e-5, 0.001e-5);
  // Northern hemisphere: the field points down (towards the Earth) and north (digest §1.5).
  const Vec3 r = 7000e3 * Vec3(1, 0, 1).normalized();
  const Vec3 B = dipole_field(r, m, f.P3_T_m3);
  EXPECT_LT(B.dot(r), 0.0);
  EXPECT_GT(B.z() - B.dot(r.normalized()) * r.normalized().z(), 0.0);
  // |B| = P3 sqrt(4 sin^2 theta + cos^2 theta) / r^3 (book [6.2-d]) at any latitude.
  for (double th = -1.5; th < 1.6; th += 0.25) {
    const Vec3 rr = 7.1e6 * Vec3(std::cos(th), 0.0, std::sin(th));
    EXPECT_NEAR(dipole_field(rr, m, f.P3_T_m3).norm(),
                f.P3_T_m3 * std::sqrt(4 * std::sin(th) * std::sin(th) + std::cos(th) * std::cos(th)) / std::pow(7.1e6, 3), 1e-15);
    EXPECT_NEAR(geomagnetic_latitude(rr, m), th, 1e-12);
  }
}

TEST(Geomagnetic, TiltedDipoleGeometry) {
  DipoleField f;  // 11.5 deg, -72.68 deg
  const Vec3 m = dipole_axis_E(f);
  EXPECT_NEAR(std::acos(m.z()) / deg, 11.5, 1e-12);
  EXPECT_NEAR(std::atan2(m.y(), m.x()) / deg, -72.68, 1e-12);
  const Mat3 C_ME = geomagnetic_from_earth_fixed(f);
  EXPECT_LT((C_ME * C_ME.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(C_ME.determinant(), 1.0, 1e-15);
  EXPECT_LT((C_ME * m - Vec3::UnitY()).norm(), 1e-15);  // y_m along the dipole axis
  // z_m lies in both equators: perpendicular to the Earth's axis and to the dipole axis.
  EXPECT_NEAR(C_ME.row(2).dot(Vec3::UnitZ()), 0.0, 1e-15);
  EXPECT_NEAR(C_ME.row(2).dot(m), 0.0, 1e-15);
  // The field in I is the Earth-fixed field rotated: check against a direct evaluation.
  const Mat3 C_EI = kosmodyn::math::passive_rotation(3, 1.234);
  const Vec3 r_I(5e6, 4e6, 3e6);
  EXPECT_LT((dipole_field_I(f, C_EI, r_I) - C_EI.transpose() * dipole_field(C_EI * r_I, m, f.P3_T_m3)).norm(), 1e-18);
}

TEST(Geomagnetic, AlignedDipoleAgreesWithBookEq6_1) {
  // The aligned dipole, evaluated in I and carried to F_orb-A, equals the book's closed form
  // (6.1) with B0 = P3 / r^3 and u = omega0 t - alpha the argument of latitude.
  const orbit::CentralBody b = orbit::earth_book();
  DipoleField f;
  f.tilt_rad = 0.0;
  const double r = b.radius_m + 850e3;
  const double B0 = f.P3_T_m3 / (r * r * r);
  double worst = 0.0, Bsq_min = 1e9, Bsq_max = 0.0;
  for (double i : {0.0, 30 * deg, 90 * deg, 98 * deg, 180 * deg}) {
    for (double u = 0.0; u < 2 * kPi; u += 0.1) {
      const orbit::CartesianState s = orbit::state_from_elements(orbit::circular_elements(r, i, 0.7, u), b.mu_m3_s2);
      const Vec3 B_A = orbit::book_a_from_inertial(s.r_I, s.v_I) * dipole_field(s.r_I, Vec3::UnitZ(), f.P3_T_m3);
      worst = std::max(worst, (B_A - aligned_dipole_field_book_a(B0, i, u)).norm() / B0);
      if (i == 90 * deg) {
        Bsq_min = std::min(Bsq_min, B_A.squaredNorm());
        Bsq_max = std::max(Bsq_max, B_A.squaredNorm());
        // Hodograph [6.2-g]: (B_x0 / (B0 sin i))^2 + (B_y0 / (2 B0 sin i))^2 = 1.
        EXPECT_NEAR(std::pow(B_A.x() / B0, 2) + std::pow(B_A.y() / (2 * B0), 2), 1.0, 1e-12);
      }
    }
  }
  EXPECT_LT(worst, 1e-14);
  // Book §6.2.3: on a polar orbit B^2 changes by a factor of 4.
  EXPECT_NEAR(Bsq_max / Bsq_min, 4.0, 0.01);
}
