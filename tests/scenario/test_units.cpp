// Unit parsing and conversion. Expected factors are the exact definitions (SI brochure, 9th
// ed., Table 8 for min, h, d, degree, arcmin, arcsec), written out independently of units.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/scenario/units.hpp"

namespace ks = kosmodyn::scenario;
namespace dim = kosmodyn::scenario::dim;

namespace {
constexpr double kPi = 3.14159265358979323846;

double convert(const std::string& value, const ks::Dimension& d) {
  return ks::Node::load_string("x: " + value, "u.yaml").child("x").as_quantity(d);
}
std::string error_of(const std::string& yaml, const ks::Dimension& d) {
  try {
    ks::Node::load_string(yaml, "u.yaml").child("x").as_quantity(d);
  } catch (const ks::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

struct UnitCase {
  const char* text;
  ks::Dimension d;
  double si;
};

TEST(Units, EachUnitConvertsToSI) {
  const UnitCase cases[] = {
      {"1 m", dim::length, 1.0},
      {"500 km", dim::length, 500e3},
      {"3 cm", dim::length, 0.03},
      {"7 mm", dim::length, 7e-3},
      {"2 um", dim::length, 2e-6},
      {"5 kg", dim::mass, 5.0},
      {"250 g", dim::mass, 0.25},
      {"1.5 s", dim::time, 1.5},
      {"20 ms", dim::time, 0.02},
      {"3 us", dim::time, 3e-6},
      {"20 min", dim::time, 1200.0},
      {"2 h", dim::time, 7200.0},
      {"1 day", dim::time, 86400.0},
      {"2 A", dim::current, 2.0},
      {"4 mA", dim::current, 4e-3},
      {"300 K", dim::temperature, 300.0},
      {"0.5 rad", dim::angle, 0.5},
      {"3 mrad", dim::angle, 3e-3},
      {"5 urad", dim::angle, 5e-6},
      {"10 deg", dim::angle, 10.0 * kPi / 180.0},
      {"30 arcmin", dim::angle, 0.5 * kPi / 180.0},
      {"3600 arcsec", dim::angle, kPi / 180.0},
      {"0.25 rev", dim::angle, kPi / 2.0},
      {"3000 rpm", dim::angular_rate, 3000.0 * 2.0 * kPi / 60.0},
      {"2 deg/s", dim::angular_rate, 2.0 * kPi / 180.0},
      {"1 rad/s", dim::angular_rate, 1.0},
      {"50 Hz", dim::rate, 50.0},
      {"2 kHz", dim::rate, 2000.0},
      {"0.1 1/s", dim::rate, 0.1},
      {"2 N", dim::force, 2.0},
      {"3 kN", dim::force, 3000.0},
      {"4 mN", dim::force, 4e-3},
      {"5 uN", dim::force, 5e-6},
      {"0.2 N m", dim::torque, 0.2},
      {"7 mN m", dim::torque, 7e-3},
      {"3 J", dim::energy, 3.0},
      {"2 kJ", dim::energy, 2000.0},
      {"5 W", dim::power, 5.0},
      {"5 mW", dim::power, 5e-3},
      {"5 kW", dim::power, 5e3},
      {"101 kPa", dim::pressure, 101e3},
      {"4 Pa", dim::pressure, 4.0},
      {"320 kg m^2", dim::inertia, 320.0},
      {"320 kg*m^2", dim::inertia, 320.0},
      {"1e4 g cm^2", dim::inertia, 1e4 * 1e-3 * 1e-4},
      {"10 N m s", dim::angular_momentum, 10.0},
      {"7.5 km/s", dim::velocity, 7500.0},
      {"9.8 m/s^2", dim::acceleration, 9.8},
      {"2 m s^-2", dim::acceleration, 2.0},
      {"398600.4418 km^3/s^2", dim::gravitational_parameter, 398600.4418e9},
      {"1000 N/m", dim::stiffness, 1000.0},
      {"3 N s/m", dim::damping, 3.0},
      {"0.5 kg/(m s)", ks::Dimension{{-1, 1, -1, 0, 0, 0}}, 0.5},
      {"2 N m/deg", dim::torsional_stiffness, 2.0 * 180.0 / kPi},
      {"2 T", dim::magnetic_field, 2.0},
      {"3 mT", dim::magnetic_field, 3e-3},
      {"30 uT", dim::magnetic_field, 30e-6},
      {"45000 nT", dim::magnetic_field, 45000e-9},
      {"100 A m^2", dim::magnetic_dipole, 100.0},
      {"12 g/m", dim::linear_density, 0.012},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    // Conversion is one multiplication by a factor that is itself a product of exact
    // definitions, so it agrees with the hand value to a few ulps.
    EXPECT_NEAR(convert(c.text, c.d), c.si, 4e-16 * std::abs(c.si));
  }
}

TEST(Units, BareNumberIsSI) {
  EXPECT_EQ(convert("6378137", dim::length), 6378137.0);
  EXPECT_EQ(convert("0.1", dim::angle), 0.1);
  EXPECT_EQ(convert("\"12.5\"", dim::length), 12.5);
  EXPECT_EQ(convert("+3", dim::length), 3.0);
  EXPECT_EQ(convert("-1.5e-3", dim::length), -1.5e-3);
}

TEST(Units, MappingForm) {
  EXPECT_NEAR(convert("{value: 10, unit: deg}", dim::angle), 10.0 * kPi / 180.0, 1e-17);
  EXPECT_EQ(convert("{value: 500, unit: km}", dim::length), 500e3);
}

TEST(Units, DimensionMismatchNamesWhatWasExpected) {
  EXPECT_EQ(error_of("x: 10 kg", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got \"10 kg\" (a mass)");
  EXPECT_EQ(error_of("\n\nx: 10 deg", dim::length), "u.yaml:3: x: expected a length (m, km, mm), got \"10 deg\" (an angle)");
  // rpm is an angular rate, not a frequency in 1/s, and Hz is not an angular rate.
  EXPECT_EQ(error_of("x: 3000 rpm", dim::rate), "u.yaml:1: x: expected a rate (1/s, Hz), got \"3000 rpm\" (an angular rate)");
  EXPECT_EQ(error_of("x: 5 Hz", dim::angular_rate),
            "u.yaml:1: x: expected an angular rate (rad/s, deg/s, rpm), got \"5 Hz\" (a rate)");
  EXPECT_EQ(error_of("x: {value: 1, unit: s}", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got \"1 s\" (a time)");
  EXPECT_EQ(error_of("x: 1 kg m s^-3", dim::length),
            "u.yaml:1: x: expected a length (m, km, mm), got \"1 kg m s^-3\" (a quantity in m kg/s^3)");
}

TEST(Units, BadUnitText) {
  EXPECT_EQ(error_of("x: 10 kmh", dim::velocity), "u.yaml:1: x: expected a velocity (m/s, km/s), got \"10 kmh\" (unknown unit 'kmh')");
  EXPECT_EQ(error_of("x: 10 m/s/s", dim::acceleration),
            "u.yaml:1: x: expected an acceleration (m/s^2), got \"10 m/s/s\" (more than one '/' in unit 'm/s/s')");
  EXPECT_EQ(error_of("x: 10 m^x", dim::area), "u.yaml:1: x: expected an area (m^2, cm^2), got \"10 m^x\" (bad exponent in 'm^x')");
  EXPECT_EQ(error_of("x: 10km", dim::length), "u.yaml:1: x: expected a length (m, km, mm) with a space before the unit, got \"10km\"");
  EXPECT_EQ(error_of("x: fast", dim::velocity), "u.yaml:1: x: expected a velocity (m/s, km/s), got \"fast\"");
  EXPECT_EQ(error_of("x: .inf", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got \".inf\"");
  EXPECT_EQ(error_of("x: nan", dim::length), "u.yaml:1: x: expected a finite number, got \"nan\"");
  EXPECT_EQ(error_of("x: 1e400", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got \"1e400\"");
  EXPECT_EQ(error_of("x: [1, 2]", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got a list of 2 elements");
  EXPECT_EQ(error_of("x:", dim::length), "u.yaml:1: x: expected a length (m, km, mm), got an empty value");
}

TEST(Units, DimensionPhrasesAndSIUnits) {
  EXPECT_EQ(ks::si_unit(dim::angular_rate), "rad/s");
  EXPECT_EQ(ks::si_unit(dim::inertia), "kg m^2");
  EXPECT_EQ(ks::si_unit(ks::Dimension{{1, 1, -3, 0, 0, 0}}), "m kg/s^3");
  EXPECT_EQ(ks::si_unit(ks::Dimension{{0, 0, -1, 0, 0, 0}}), "1/s");
  EXPECT_EQ(ks::dimension_phrase(dim::time), "a time");
  auto u = ks::parse_unit("deg/s");
  ASSERT_TRUE(u);
  EXPECT_TRUE(u->dimension == dim::angular_rate);
}

TEST(Units, FormatNumberRoundTrips) {
  for (double v : {0.1, 1e-9, 6378137.0, 1.0 / 3.0, -2.5e300}) {
    EXPECT_EQ(std::stod(ks::format_number(v)), v);
  }
  EXPECT_EQ(ks::format_number(0.1), "0.1");
  EXPECT_EQ(ks::format_number(1e-9), "1e-09");
}
