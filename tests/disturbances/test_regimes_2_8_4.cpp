// Book §2.8.4 (digest book_ch2 §3 row F7): which disturbance dominates where. Aerodynamic at
// 200-300 km, gravity gradient above 400 km, solar pressure above aerodynamic from ~700 km and
// dominant at several Earth radii (GEO, "Elektro"). Checked with a reference spacecraft
// (scenarios/book/disturbance_breakdown_*.yaml use the same one) held 2 deg off orbital pointing,
// sampled along one orbit at each altitude.
#include <gtest/gtest.h>

#include <cstdio>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/disturbances/survey.hpp"
#include "kosmodyn/models/mass_properties.hpp"

using namespace kosmodyn::models::disturbances;
namespace orbit = kosmodyn::models::orbit;
namespace env = kosmodyn::models::environment;
using kosmodyn::math::kPi;

namespace {
constexpr double deg = kPi / 180.0;

/// The reference spacecraft: a 2 m cube bus (centre of mass 0.1, 0.2, 0.2 m off its centre)
/// and a 6 m^2 solar panel on a boom 1.5 m along +z with normals +-y; I = diag(6000, 2000,
/// 6500) kg m^2 (I_z > I_x > I_y: gravity-gradient stable in book axes); residual dipole 0.5 A m^2 along x.
DisturbanceBody reference_spacecraft() {
  DisturbanceBody b;
  b.I_B = kosmodyn::models::InertiaTensor::diagonal(6000, 2000, 6500).matrix();
  b.surface = box_surface(Vec3(2, 2, 2), Vec3::Zero(), 0.1);
  b.surface.cm_B = Vec3(0.1, 0.2, 0.2);
  for (double sgn : {1.0, -1.0}) {
    Plate p;
    p.name = sgn > 0 ? "panel+y" : "panel-y";
    p.normal_B = Vec3(0, sgn, 0);
    p.area_m2 = 6.0;
    p.centre_B = Vec3(0, 0, 1.5);
    p.specular_reflectivity = 0.1;
    b.surface.plates.push_back(p);
  }
  b.residual_dipole_B = Vec3(0.5, 0, 0);
  return b;
}

BreakdownAccumulator survey(double altitude_m, double inclination) {
  const env::EnvironmentModel m = env::make_environment(env::epoch_from_utc(2026, 3, 20, 0, 0, 0.0), orbit::earth_modern());
  DisturbanceSwitches on;
  on.gravity_gradient = on.aerodynamic = on.solar_pressure = on.magnetic = true;
  const auto el = orbit::circular_elements(m.body.radius_m + altitude_m, inclination, 0.5, 0.0);
  const BreakdownAccumulator acc =
      survey_along_orbit(reference_spacecraft(), on, m, el, kosmodyn::math::passive_rotation(3, 2 * deg), 360);
  std::printf("[measured] %8.0f km max |M| [N m]: gg %.2e  aero %.2e  srp %.2e  mag %.2e  -> %s\n", altitude_m / 1e3,
              acc.stats(Component::GravityGradient).max_N_m, acc.stats(Component::Aerodynamic).max_N_m,
              acc.stats(Component::SolarPressure).max_N_m, acc.stats(Component::Magnetic).max_N_m, to_string(acc.dominant()).c_str());
  return acc;
}
}  // namespace

TEST(Regimes2_8_4, AerodynamicDominatesLow) {
  const BreakdownAccumulator a = survey(300e3, 51.6 * deg);
  EXPECT_EQ(a.dominant(), Component::Aerodynamic);
}

TEST(Regimes2_8_4, GravityGradientDominatesAbove400km) {
  for (double h : {500e3, 850e3}) {
    const BreakdownAccumulator a = survey(h, 98 * deg);
    EXPECT_EQ(a.dominant(), Component::GravityGradient) << h;
  }
}

TEST(Regimes2_8_4, SolarPressureExceedsAeroAbove700km) {
  const BreakdownAccumulator a = survey(850e3, 98 * deg);
  EXPECT_GT(a.stats(Component::SolarPressure).max_N_m, a.stats(Component::Aerodynamic).max_N_m);
  // Book §2.8.2: "Meteor" at 850 km has aerodynamic torque <= 2e-6 N m; the reference
  // spacecraft has the same order.
  EXPECT_LT(a.stats(Component::Aerodynamic).max_N_m, 1e-5);
}

TEST(Regimes2_8_4, SolarPressureDominatesAtGeo) {
  const BreakdownAccumulator a = survey(35786e3, 0.1 * deg);
  EXPECT_EQ(a.dominant(), Component::SolarPressure);
  // Book §2.8.3: GEO ("Elektro") disturbances <= 1e-5 N m... for that spacecraft; here the
  // total stays within an order of it.
  EXPECT_LT(a.stats(Component::Total).max_N_m, 1e-4);
  EXPECT_LT(a.stats(Component::GravityGradient).max_N_m, 0.1 * a.stats(Component::SolarPressure).max_N_m);
}

TEST(Regimes2_8_4, EclipseRemovesSolarPressure) {
  // Every sample in the Earth's shadow has zero solar-pressure torque.
  const env::EnvironmentModel m = env::make_environment(env::epoch_from_utc(2026, 3, 20, 0, 0, 0.0), orbit::earth_modern());
  const Vec3 r_sun = env::sun_position_low_precision_I(m.sun, 0.0);
  const Vec3 r_I = -(m.body.radius_m + 500e3) * r_sun.normalized();  // anti-Sun point
  const Vec3 v_I = 7.6e3 * r_sun.normalized().cross(Vec3::UnitZ()).normalized();
  DisturbanceSwitches on;
  on.solar_pressure = true;
  const env::EnvironmentSample s = env::sample_environment(m, needs_of(on), 0.0, r_I, v_I);
  EXPECT_EQ(s.illumination, 0.0);
  EXPECT_EQ(disturbance_torques(reference_spacecraft(), on, m, s, r_I, Mat3::Identity()).solar_pressure_B.norm(), 0.0);
}
