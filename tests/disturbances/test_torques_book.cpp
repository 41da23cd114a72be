// Disturbance torques against the book's worked numbers (as corrected in digest book_ch2 §3/§5)
// and against independent forms: gravity gradient (vector (2.19) vs component form (2.21), Mir
// pitch example, Meteor-M example), aerodynamic plates vs the small-angle model, solar pressure
// maximum of Ex. 2.9, magnetic P x B.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/disturbances/aerodynamic.hpp"
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/disturbances/magnetic.hpp"
#include "kosmodyn/models/disturbances/solar_pressure.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"
#include "kosmodyn/models/orbit/elements.hpp"

using namespace kosmodyn::models::disturbances;
using kosmodyn::math::kPi;
namespace orbit = kosmodyn::models::orbit;
namespace env = kosmodyn::models::environment;
using kosmodyn::models::InertiaTensor;

namespace {
constexpr double deg = kPi / 180.0;
}

TEST(GravityGradient, VectorFormEqualsBookComponentForm2_21) {
  // Book (2.21) typed from the book with its positive products; e random, full tensor.
  const double Ix = 5200, Iy = 11100, Iz = 6900, Ixy = 35, Ixz = -80, Iyz = -210;
  const Mat3 J = InertiaTensor::from_moments_and_products(Ix, Iy, Iz, Ixy, Ixz, Iyz).matrix();
  const double mu = 3.986e14, r0 = 7.2e6, w2 = mu / (r0 * r0 * r0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n;
  for (int k = 0; k < 200; ++k) {
    const Vec3 e = Vec3(n(rng), n(rng), n(rng)).normalized();
    const double g1 = e.x(), g2 = e.y(), g3 = e.z();
    const Vec3 book(-3 * w2 * ((Iy - Iz) * g2 * g3 - Ixy * g1 * g3 + Ixz * g1 * g2 + Iyz * (g2 * g2 - g3 * g3)),
                    -3 * w2 * ((Iz - Ix) * g1 * g3 + Ixy * g2 * g3 - Iyz * g1 * g2 + Ixz * (g3 * g3 - g1 * g1)),
                    -3 * w2 * ((Ix - Iy) * g1 * g2 - Ixz * g2 * g3 + Iyz * g1 * g3 + Ixy * (g1 * g1 - g2 * g2)));
    EXPECT_LT((gravity_gradient_torque_B(mu, r0 * e, J) - book).norm(), 1e-12 * book.norm() + 1e-20);
  }
}

TEST(GravityGradient, MirPitchExample2_7) {
  // Book Ex. 2.7: I_x = 2e5, I_y = 22e5 kg m^2, H = 350 km, pitch 1 deg, R = 6370 km,
  // mu = 398602 km^3/s^2: M_z = 1.5 omega0^2 (I_y - I_x) sin 2 theta. The book prints 0.122 N m,
  // an arithmetic slip (digest book_ch2 §5.22): 1.5 * 1.3e-6 * 20e5 * sin 2 deg = 0.136 N m, and
  // 0.1375 N m with the exact omega0^2 = 1.3135e-6 s^-2.
  const orbit::CentralBody b = orbit::earth_book();
  const double r0 = b.radius_m + 350e3;
  EXPECT_NEAR(r0, 6720e3, 1e-6);
  const Mat3 J = InertiaTensor::diagonal(2e5, 22e5, 22e5).matrix();
  // Book main orbital frame (F_orb-A): e_r = Oy0; the body pitched by theta about z: gamma =
  // (sin theta, cos theta, 0) (book Ex. 2.7).
  const double th = 1.0 * deg;
  const Vec3 M = gravity_gradient_torque_B(b.mu_m3_s2, r0 * Vec3(std::sin(th), std::cos(th), 0.0), J);
  std::printf("[measured] Mir pitch 1 deg: M_z = %.5f N m\n", M.z());
  EXPECT_NEAR(M.z(), 0.13752, 0.00005);
  EXPECT_NEAR(M.x(), 0.0, 1e-15);
  EXPECT_NEAR(M.y(), 0.0, 1e-15);
  EXPECT_GT(std::abs(M.z() - 0.122), 0.01);  // the printed 0.122 is not reproduced (book slip)
  // With the book's rounded omega0^2 = 1.3e-6: 0.136 N m.
  EXPECT_NEAR(M.z() * 1.3e-6 / (b.mu_m3_s2 / (r0 * r0 * r0)), 0.1361, 0.0001);
}

TEST(GravityGradient, MeteorMExample2_8Exact) {
  // Book Ex. 2.8 ("Meteor-M"), frame F_orb-B (z0 radial): I_x = 5200, I_y = 11100, I_z = 6900,
  // I_yz = -210 kg m^2 (product sum m y z), phi = theta = -2 deg, psi = 0, omega0^2 = 1.0e-6 s^-2
  // (the value the book's numbers imply). The book's linearised (2.23) is inconsistent (digest
  // book_ch2 §5.26); the exact (2.22) gives (-1.885e-4, -1.769e-4, +4.0e-7) N m, and at the
  // ideal attitude M_x = 3 omega0^2 I_yz = -6.30e-4 N m (the book's 6.3e-4 in magnitude).
  const Mat3 J = InertiaTensor::from_moments_and_products(5200, 11100, 6900, 0, 0, -210).matrix();
  const double mu = 3.98602e14, w2 = 1.0e-6, r0 = std::cbrt(mu / w2);
  kosmodyn::math::MeteorAngles a;
  a.roll_phi = -2 * deg;
  a.pitch_theta = -2 * deg;
  a.yaw_psi = 0.0;
  const Mat3 A = kosmodyn::math::dcm_from_meteor(a);  // F_orb-B -> body
  const Vec3 e_r = A * Vec3::UnitZ();                 // book: e_r = 3rd column of A
  const Vec3 M = gravity_gradient_torque_B(mu, r0 * e_r, J);
  std::printf("[measured] Meteor-M exact: M = (%.4e, %.4e, %.4e) N m\n", M.x(), M.y(), M.z());
  EXPECT_NEAR(M.x(), -1.885e-4, 0.001e-4);
  EXPECT_NEAR(M.y(), -1.769e-4, 0.001e-4);
  EXPECT_NEAR(M.z(), 4.0e-7, 0.05e-7);
  const Vec3 M0 = gravity_gradient_torque_B(mu, r0 * Vec3::UnitZ(), J);
  EXPECT_NEAR(M0.x(), -6.30e-4, 1e-9);
  EXPECT_NEAR(M0.y(), 0.0, 1e-18);
  EXPECT_NEAR(M0.z(), 0.0, 1e-18);
}

TEST(GravityGradient, CircularOrbitMaximumAndStability) {
  // Book Ex. 2.7: M_z = (3/2) omega0^2 (I_y - I_x) sin 2 theta, maximum at 45 deg; dM/dtheta > 0
  // at theta = 0 when I_y > I_x (unstable), < 0 at 90 deg (stable).
  const Mat3 J = InertiaTensor::diagonal(1000, 3000, 3500).matrix();
  const double mu = 3.986e14, r0 = 7.0e6, w2 = mu / (r0 * r0 * r0);
  auto Mz = [&](double th) { return gravity_gradient_torque_B(mu, r0 * Vec3(std::sin(th), std::cos(th), 0), J).z(); };
  EXPECT_NEAR(Mz(45 * deg), 1.5 * w2 * 2000, 1e-15);
  EXPECT_GT(Mz(1e-3) - Mz(-1e-3), 0.0);
  EXPECT_LT(Mz(90 * deg + 1e-3) - Mz(90 * deg - 1e-3), 0.0);
}

TEST(Aerodynamic, FlatPlateForcesAndWindwardTest) {
  // Book §2.8.2: dF = -c q cos(gamma) dS V_hat, c = 2; leeward plates give nothing.
  SurfaceModel s;
  Plate p;
  p.normal_B = Vec3::UnitX();
  p.area_m2 = 4.0;
  p.centre_B = Vec3(0, 0.5, 0);
  s.plates.push_back(p);
  const double rho = 1e-11, V = 7700;
  const double q = 0.5 * rho * V * V;
  // Moving along +x (outer normal faces the flow): drag 2 q S along -x.
  ForceTorque ft = aerodynamic_force_torque_B(s, Vec3(V, 0, 0), rho);
  EXPECT_NEAR(ft.force_B.x(), -2.0 * q * 4.0, 1e-18);
  EXPECT_NEAR(ft.force_B.tail<2>().norm(), 0.0, 1e-20);
  // Torque r x F with r = (0, 0.5, 0): about +z... (0,0.5,0) x (-F,0,0) = (0, 0, 0.5 F).
  EXPECT_NEAR(ft.torque_B.z(), 0.5 * 2.0 * q * 4.0, 1e-18);
  // At 60 deg incidence the force is cos(60 deg) of it, along -V_hat.
  const Vec3 V60 = V * Vec3(std::cos(60 * deg), std::sin(60 * deg), 0);
  ft = aerodynamic_force_torque_B(s, V60, rho);
  EXPECT_LT((ft.force_B + 2.0 * q * 4.0 * 0.5 * V60.normalized()).norm(), 1e-15);
  // Leeward.
  EXPECT_EQ(aerodynamic_force_torque_B(s, Vec3(-V, 0, 0), rho).force_B.norm(), 0.0);
}

TEST(Aerodynamic, PlateAgreesWithBookSmallAngleModel) {
  // Book §2.8.2: M_a = c x_cp S q alpha for small alpha. A plate of area S normal to body x with
  // its centre x_cp ahead of the centre of mass, flow at angle of attack alpha in the x-y plane.
  for (double x_cp : {0.4, -0.4}) {
    SurfaceModel s;
    Plate p;
    p.normal_B = Vec3::UnitX();
    p.area_m2 = 3.0;
    p.centre_B = Vec3(x_cp, 0, 0);
    s.plates.push_back(p);
    const double rho = 2e-11, V = 7600, alpha = 1e-3;
    const double q = 0.5 * rho * V * V;
    const Vec3 v_B = V * Vec3(std::cos(alpha), std::sin(alpha), 0);
    const double M = aerodynamic_force_torque_B(s, v_B, rho).torque_B.z();
    // Angle of attack measured so that a positive torque increases alpha: the velocity turns
    // by +alpha about z relative to the body, i.e. the body by -alpha; sign check below.
    const double book = aerodynamic_torque_small_angle(2.0, x_cp, 3.0, q, alpha);
    EXPECT_NEAR(std::abs(M), std::abs(book), 1e-6 * std::abs(book));
    // Centre of pressure ahead of the CM (x_cp > 0): the torque turns the body away from the
    // flow (unstable, book Fig. 2.18); behind: towards it (stable, Fig. 2.19). The body's
    // angle of attack here is -alpha about z (the flow comes from +alpha), so stability means
    // a torque of the sign of alpha.
    if (x_cp < 0) EXPECT_GT(M, 0.0); else EXPECT_LT(M, 0.0);
  }
}

TEST(SolarPressure, MeteorMArrayMaximumExample2_9) {
  // Book Ex. 2.9: mirror array S = 30 m^2, P = 4.5e-6 N/m^2, centre of pressure (0, 1, 0.35) m,
  // normal n = (0, cos beta, sin beta), Sun from the cone model (2.26). Maximum
  // 2 P S sqrt(y0^2 + z0^2) = 2.8606e-4 N m (book: <= 3e-4) at u = pi/2, beta = i = 109.29 deg
  // (digest book_ch2 §5.34: the printed -70.7 deg is the same line with i outside [0, pi]).
  const double P = 4.5e-6, S = 30.0, y0 = 1.0, z0 = 0.35;
  auto torque = [&](double beta, double i, double u) {
    SurfaceModel s;
    Plate p;
    p.normal_B = Vec3(0, std::cos(beta), std::sin(beta));
    p.area_m2 = S;
    p.centre_B = Vec3(0, y0, z0);
    p.specular_reflectivity = 1.0;
    s.plates.push_back(p);
    return solar_pressure_force_torque_B(s, env::sun_direction_cone_book_b(i, u), P).torque_B;
  };
  double best = 0.0, best_beta = 0.0, best_i = 0.0, best_u = 0.0;
  for (double beta = 0.0; beta < 2 * kPi; beta += 0.5 * deg)
    for (double i = 0.0; i <= kPi; i += 1.0 * deg)
      for (double u : {0.25 * kPi, 0.5 * kPi, 0.75 * kPi}) {
        const double m = std::abs(torque(beta, i, u).x());
        if (m > best) { best = m; best_beta = beta; best_i = i; best_u = u; }
      }
  std::printf("[measured] Ex. 2.9 SRP max %.5e N m at beta %.2f deg, i %.2f deg, u %.1f deg\n", best,
              best_beta / deg, best_i / deg, best_u / deg);
  EXPECT_NEAR(best, 2 * P * S * std::hypot(y0, z0), 1e-3 * best);  // grid of 0.5 x 1 deg
  EXPECT_NEAR(best, 2.8606e-4, 0.0001e-4);
  EXPECT_LT(best, 3e-4);  // the book's bound
  EXPECT_NEAR(best_u, 0.5 * kPi, 1e-12);
  // At beta = i = 109.29 deg, u = pi/2: gamma = 0 and the torque is the maximum, about x only.
  const double b0 = kPi - std::asin(y0 / std::hypot(y0, z0));
  const Vec3 M = torque(b0, b0, 0.5 * kPi);
  EXPECT_NEAR(std::abs(M.x()), 2.8606e-4, 0.0001e-4);
  EXPECT_NEAR(M.tail<2>().norm(), 0.0, 1e-18);
  // The book's P is 1361 W/m^2 / c at 1 au.
  EXPECT_NEAR(solar_pressure_at(env::kAstronomicalUnit_m), 4.54e-6, 0.005e-6);
}

TEST(SolarPressure, AbsorbingAndMixedSurfaces) {
  // Absorbing (eps = 0): dF = p cos(gamma) dS e, along the rays. Mixed: the book's combination.
  SurfaceModel s;
  Plate p;
  p.normal_B = Vec3::UnitZ();
  p.area_m2 = 2.0;
  p.centre_B = Vec3(1.0, 0, 0);
  s.plates.push_back(p);
  const double pr = 4.5e-6, g = 30 * deg;
  const Vec3 s_B(std::sin(g), 0, std::cos(g));
  ForceTorque ft = solar_pressure_force_torque_B(s, s_B, pr);
  EXPECT_LT((ft.force_B - pr * std::cos(g) * 2.0 * (-s_B)).norm(), 1e-20);
  s.plates[0].specular_reflectivity = 0.3;
  ft = solar_pressure_force_torque_B(s, s_B, pr);
  const Vec3 expect = pr * std::cos(g) * 2.0 * (0.7 * (-s_B) - 2 * 0.3 * std::cos(g) * Vec3::UnitZ());
  EXPECT_LT((ft.force_B - expect).norm(), 1e-20);
  EXPECT_LT((ft.torque_B - Vec3(1, 0, 0).cross(expect)).norm(), 1e-20);
  // A plate facing away from the Sun is dark.
  EXPECT_EQ(solar_pressure_force_torque_B(s, -s_B, pr).force_B.norm(), 0.0);
}

TEST(Magnetic, ResidualDipoleAndMeteorTorquer) {
  // M = P x B (book §2.8.3, eq. (6.2)). Digest book_ch6_8 §3.1: Meteor at 850 km, polar:
  // |B_y|max = 2 B0 = 4.26e-5 T; a 400 A m^2 torquer gives 0.0170 N m (book: "> 0.01 N m").
  const double B0 = env::DipoleField{}.P3_T_m3 / std::pow(6370e3 + 850e3, 3);
  const Vec3 M = magnetic_torque_B(Vec3(400, 0, 0), Vec3(0, 2 * B0, 0));
  EXPECT_NEAR(M.z(), 0.0170, 0.0001);
  EXPECT_GT(M.norm(), 0.01);
  EXPECT_EQ(magnetic_torque_B(Vec3(1, 2, 3), Vec3(2, 4, 6)).norm(), 0.0);  // P || B: no torque
}
