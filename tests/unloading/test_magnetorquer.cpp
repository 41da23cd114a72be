// The magnetorquer model (models/actuators/magnetorquer.hpp) and the chapter 6 numbers of the
// digest (reference/book_ch6_8.md §3.1) through the existing dipole field
// (models/environment/geomagnetic.hpp) and the orbital-frame adapters (models/orbit/frames.hpp).
//
// Tolerances: 1e-12 relative where an identity or a closed form is compared; half a unit of the
// last printed digit where a printed number is compared (the book's and the digest's rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "kosmodyn/models/actuators/magnetorquer.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

namespace {

using namespace kosmodyn::models;
using actuators::MagnetorquerSet;
using kosmodyn::math::Vec3;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

// Equatorial field at radius r of the default (book) dipole, from the vector dipole formula at a
// point on the geomagnetic equator.
double equatorial_field_T(double r_m) {
  const Vec3 m = Vec3::UnitZ();
  return environment::dipole_field(Vec3(r_m, 0.0, 0.0), m, environment::DipoleField{}.P3_T_m3).norm();
}

// ---- digest §3.1, the field items 6-1..6-8 --------------------------------------------------------

TEST(ChapterSixNumbers, DipoleTiltAndSurfaceFields) {
  const environment::DipoleField f;
  // 6-1: tilt "примерно равный 11,5°" (book §6.2.2)
  EXPECT_NEAR(f.tilt_rad, deg(11.5), 1e-15);
  // 6-2: B_0 = 0.31e-4 T at the equator, r = 6370 km; 6-3: B_p = 0.62e-4 T at the pole (§6.2.2)
  const double B_eq = equatorial_field_T(6370.0e3);
  const double B_pole = environment::dipole_field(Vec3(0.0, 0.0, 6370.0e3), Vec3::UnitZ(), f.P3_T_m3).norm();
  EXPECT_NEAR(B_eq, 0.31e-4, 0.005e-4);
  EXPECT_NEAR(B_pole, 0.62e-4, 0.005e-4);
  // 6-4: the pole field is twice the equatorial one, [6.2-e]/[6.2-f] (exact for a dipole)
  EXPECT_NEAR(B_pole / B_eq, 2.0, 1e-14);
  // DERIVED: P3 = B0 r^3 = 8.0127e15 T m^3, i.e. m = 4 pi P3/mu0 = 8.01e22 A m^2
  EXPECT_NEAR(f.P3_T_m3, 8.0127e15, 0.00005e15);
  EXPECT_NEAR(4.0 * kPi * f.P3_T_m3 / (4.0e-7 * kPi), 8.01e22, 0.005e22);
  // DERIVED: B0 at orbit altitude, 0.31e-4 (6370/(6370 + h))^3: 800, 850, 900 km
  EXPECT_NEAR(equatorial_field_T(7170.0e3), 2.174e-5, 0.0005e-5);
  EXPECT_NEAR(equatorial_field_T(7220.0e3), 2.129e-5, 0.0005e-5);
  EXPECT_NEAR(equatorial_field_T(7270.0e3), 2.085e-5, 0.0005e-5);
}

// The vector dipole (no tilt, inertial) rotated into F_orb-A along a circular orbit gives the
// book's (6.1); on a polar orbit B^2 ranges by a factor 4 (6-5), the hodograph is the ellipse
// with semi-axes B0 sin i and 2 B0 sin i (6-6), and B_y runs from 0 to 2 B0 sin i (6-7; 6-8:
// Meteor's polar orbit, i = pi/2).
TEST(ChapterSixNumbers, OrbitalFrameFieldMatchesEquationSixOneAndItsRanges) {
  const double r = 7220.0e3, P3 = environment::DipoleField{}.P3_T_m3;
  const double B0 = P3 / (r * r * r);
  for (double i : {deg(90.0), deg(51.6), deg(98.0), deg(30.0)}) {
    double B2min = 1e99, B2max = 0.0, Bymin = 1e99, Bymax = 0.0, xmax = 0.0, ymax = 0.0;
    for (int k = 0; k < 3600; ++k) {
      const double u = 2.0 * kPi * k / 3600.0;
      // circular orbit, node on inertial X: r = R1(i) (cos u, sin u, 0), v along d r/du
      const Vec3 r_I = r * Vec3(std::cos(u), std::sin(u) * std::cos(i), std::sin(u) * std::sin(i));
      const Vec3 v_I = Vec3(-std::sin(u), std::cos(u) * std::cos(i), std::cos(u) * std::sin(i));
      const Vec3 B_I = environment::dipole_field(r_I, Vec3::UnitZ(), P3);
      const Vec3 B_A = orbit::book_a_from_inertial(r_I, v_I) * B_I;
      const Vec3 book = environment::aligned_dipole_field_book_a(B0, i, u);
      ASSERT_NEAR((B_A - book).norm(), 0.0, 1e-12 * B0) << "i = " << i << " u = " << u;
      // hodograph [6.2-g]
      EXPECT_NEAR(std::pow(B_A.x() / (B0 * std::sin(i)), 2) + std::pow(B_A.y() / (2.0 * B0 * std::sin(i)), 2), 1.0, 1e-12);
      B2min = std::min(B2min, B_A.squaredNorm());
      B2max = std::max(B2max, B_A.squaredNorm());
      Bymin = std::min(Bymin, std::abs(B_A.y()));
      Bymax = std::max(Bymax, std::abs(B_A.y()));
      xmax = std::max(xmax, std::abs(B_A.x()));
      ymax = std::max(ymax, std::abs(B_A.y()));
    }
    EXPECT_NEAR(xmax, B0 * std::sin(i), 1e-12 * B0);         // 6-6 semi-axis along x0
    EXPECT_NEAR(ymax, 2.0 * B0 * std::sin(i), 1e-12 * B0);   // 6-6 semi-axis along y0
    EXPECT_NEAR(Bymin, 0.0, 1e-12 * B0);                     // 6-7: 0 over the equator
    EXPECT_NEAR(Bymax, 2.0 * B0 * std::sin(i), 1e-12 * B0);  // 6-7: 2 B0 sin i over the poles
    if (i == deg(90.0)) {
      EXPECT_NEAR(B2max / B2min, 4.0, 1e-12);  // 6-5: "в четыре раза"
    }
  }
}

// ---- digest §3.1, the torquer items 6-9..6-12 -----------------------------------------------------

TEST(ChapterSixNumbers, TorquerPresetsAndTheirTorque) {
  const auto m560 = actuators::magnetorquer_preset("meteor_560");
  const auto m400 = actuators::magnetorquer_preset("meteor_400");
  const auto m100 = actuators::magnetorquer_preset("small_100", Vec3(0.0, 0.0, 2.0));
  EXPECT_EQ(m560.max_dipole_Am2, 560.0);  // 6-9
  EXPECT_EQ(m560.core_length_m, 0.8);
  EXPECT_EQ(m400.max_dipole_Am2, 400.0);  // 6-9 "later reduced to 400"
  EXPECT_EQ(m100.max_dipole_Am2, 100.0);  // 6-11
  EXPECT_EQ(m100.core_length_m, 0.7);
  EXPECT_EQ(m100.mass_kg, 1.3);
  EXPECT_NEAR((m100.axis_B - Vec3::UnitZ()).norm(), 0.0, 1e-15);  // the axis is normalised
  EXPECT_EQ(m560.core_material, "electrical steel 10850");        // 6-12
  // 6-10: "more than 0.01 N m" when favourably oriented (P perpendicular to B). Meteor, 850 km,
  // polar: |B_y|max = 2 B0 = 4.26e-5 T (DERIVED): 400 -> 0.0170, 560 -> 0.0238 N m; at the
  // equatorial field 2.13e-5 T 400 -> 0.0085 N m; at the surface field 0.31e-4 T -> 0.0124 N m.
  const double B0 = equatorial_field_T(7220.0e3);
  const Vec3 B_pole_B(0.0, 2.0 * B0, 0.0);
  const double M400 = actuators::magnetic_torque_B(400.0 * Vec3::UnitX(), B_pole_B).norm();
  const double M560 = actuators::magnetic_torque_B(560.0 * Vec3::UnitX(), B_pole_B).norm();
  EXPECT_GT(M400, 0.01);
  EXPECT_NEAR(M400, 0.0170, 0.00005);
  EXPECT_NEAR(M560, 0.0238, 0.00005);
  EXPECT_NEAR(actuators::magnetic_torque_B(400.0 * Vec3::UnitX(), Vec3(0.0, B0, 0.0)).norm(), 0.0085, 0.00005);
  EXPECT_NEAR(actuators::magnetic_torque_B(400.0 * Vec3::UnitX(), Vec3(0.0, 0.31e-4, 0.0)).norm(), 0.0124, 0.00005);
  EXPECT_THROW(actuators::magnetorquer_preset("meteor_999"), std::invalid_argument);
}

// ---- M = P x B and what it cannot do -------------------------------------------------------------

TEST(Magnetorquer, TorqueIsPerpendicularToTheFieldAndTheRealisablePartIsMadeExactly) {
  std::mt19937_64 rng(16);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 B = 3e-5 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 P = 100.0 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 M = actuators::magnetic_torque_B(P, B);
    EXPECT_LE(std::abs(M.dot(B)), 1e-14 * M.norm() * B.norm());  // [E9.2]: no torque along B
    const Vec3 Mc = 1e-3 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 Pc = actuators::dipole_for_torque_B(Mc, B);
    const Vec3 b = B.normalized();
    // (B x M)/B^2 x B = M - b (b . M) (vector identity) and P . B = 0
    EXPECT_LE((actuators::magnetic_torque_B(Pc, B) - (Mc - b * b.dot(Mc))).norm(), 1e-13 * Mc.norm());
    EXPECT_LE(std::abs(Pc.dot(b)), 1e-12 * Pc.norm());
    EXPECT_LE((actuators::realisable_torque_B(Mc, B) + actuators::unrealisable_torque_B(Mc, B) - Mc).norm(), 1e-15 * Mc.norm());
    EXPECT_LE((actuators::unrealisable_torque_B(Mc, B).cross(b)).norm(), 1e-15 * Mc.norm());  // along B
  }
  // a command along B: nothing can be made of it
  const Vec3 B(1e-5, 2e-5, -2e-5);
  EXPECT_LE(actuators::realisable_torque_B(0.01 * B / B.norm(), B).norm(), 1e-17);
  EXPECT_LE(actuators::dipole_for_torque_B(0.01 * B / B.norm(), B).norm(), 1e-9);
}

TEST(Magnetorquer, CoilsAddAsVectorsWithTheResidualDipole) {
  MagnetorquerSet s;
  s.coils = {actuators::magnetorquer_preset("meteor_400", Vec3(1.0, 0.0, 0.0)),
             actuators::magnetorquer_preset("small_100", Vec3(1.0, 1.0, 0.0)),
             actuators::magnetorquer_preset("meteor_560", Vec3(0.0, 0.0, -3.0))};
  s.residual_dipole_B_Am2 = Vec3(0.5, -1.0, 2.0);
  actuators::validate(s);
  const Eigen::Vector3d m(200.0, -50.0, 100.0);
  const double r = std::sqrt(0.5);
  const Vec3 expected(200.0 - 50.0 * r, -50.0 * r, -100.0);  // [E9.1]: the moments add as vectors
  EXPECT_LE((actuators::coil_dipole_B(s, m) - expected).norm(), 1e-12);
  EXPECT_LE((actuators::spacecraft_dipole_B(s, m) - expected - s.residual_dipole_B_Am2).norm(), 1e-12);
  EXPECT_THROW(actuators::coil_dipole_B(s, Eigen::Vector2d(1.0, 2.0)), std::invalid_argument);
}

TEST(Magnetorquer, AllocationScalesTheWholeDipoleAndKeepsItsDirection) {
  const MagnetorquerSet s = actuators::orthogonal_magnetorquers(Vec3(560.0, 400.0, 100.0));
  // within the limits: exact
  auto a = actuators::allocate_dipole(s, Vec3(300.0, -200.0, 50.0));
  EXPECT_FALSE(a.saturated);
  EXPECT_LE((a.dipole_B_Am2 - Vec3(300.0, -200.0, 50.0)).norm(), 1e-10);
  // z over its 100 A m^2 by a factor 2: everything halves
  a = actuators::allocate_dipole(s, Vec3(300.0, -200.0, 200.0));
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.scale, 0.5, 1e-14);
  EXPECT_LE((a.dipole_B_Am2 - Vec3(150.0, -100.0, 100.0)).norm(), 1e-10);
  // four coils (a redundant skew one): the least-norm split still makes the dipole
  MagnetorquerSet s4 = s;
  auto skew = actuators::magnetorquer_preset("small_100", Vec3(1.0, 1.0, 1.0));
  s4.coils.push_back(skew);
  a = actuators::allocate_dipole(s4, Vec3(10.0, 20.0, -30.0));
  EXPECT_LE((a.dipole_B_Am2 - Vec3(10.0, 20.0, -30.0)).norm(), 1e-10);
  // power: p_max (m/m_max)^2
  MagnetorquerSet sp = s;
  for (auto& c : sp.coils) c.max_power_W = 10.0;
  EXPECT_NEAR(actuators::coil_power_W(sp, Eigen::Vector3d(280.0, 0.0, -100.0)), 10.0 * 0.25 + 10.0, 1e-12);
}

TEST(Magnetorquer, BadInputsAreRefused) {
  actuators::MagnetorquerCoil c;
  c.max_dipole_Am2 = 100.0;
  c.axis_B = Vec3::Zero();
  EXPECT_THROW(actuators::validate(c), std::invalid_argument);
  c.axis_B = Vec3::UnitX();
  c.max_dipole_Am2 = -1.0;
  EXPECT_THROW(actuators::validate(c), std::invalid_argument);
  c.max_dipole_Am2 = std::nan("");
  EXPECT_THROW(actuators::validate(c), std::invalid_argument);
  c.max_dipole_Am2 = 100.0;
  c.max_power_W = -1.0;
  EXPECT_THROW(actuators::validate(c), std::invalid_argument);
  MagnetorquerSet empty;
  EXPECT_THROW(actuators::validate(empty), std::invalid_argument);
  EXPECT_THROW(actuators::orthogonal_magnetorquers(Vec3(1.0, 0.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(actuators::dipole_for_torque_B(Vec3(1.0, 0.0, 0.0), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(actuators::unrealisable_torque_B(Vec3(1.0, 0.0, 0.0), Vec3(std::nan(""), 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(actuators::allocate_dipole(actuators::orthogonal_magnetorquers(Vec3::Ones()), Vec3(INFINITY, 0.0, 0.0)),
               std::invalid_argument);
}

}  // namespace
