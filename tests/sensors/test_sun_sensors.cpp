// Sun sensors (book §1.6; digest S6, S7): the proportional two-axis sensor's angles, field and
// noise; the slit sensor's zones (the 2 x 2 deg all-on box, the GEO fan); eclipse by the Earth.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/models/sensors/sun_sensor.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

namespace {
constexpr double kDeg = kPi / 180.0;
const Vec3 kFarEarth_B(0.0, 0.0, -7.0e6);  // the Earth 7000 km below (-z), the Sun sensors look up
Vec3 sun_at(double tan_a, double tan_b) { return Vec3(tan_a, tan_b, 1.0).normalized(); }
Vec3 sun_az_el(double a, double e) { return Vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)); }
}  // namespace

TEST(TwoAxisSunSensor, MeasuresTheTwoAnglesInsideItsField) {
  TwoAxisSunSensorParams p = two_axis_sun_sensor_preset("ss", Mat3::Identity(), 0.1);
  p.chain.white_sigma.setZero();
  validate(p);
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(1, 0, 0));
  const ChainOutput o = sample_two_axis_sun_sensor(p, s, 0.0, sun_at(std::tan(3 * kDeg), std::tan(-4 * kDeg)), kFarEarth_B);
  EXPECT_TRUE(o.valid);
  EXPECT_NEAR(o.value[0], 3 * kDeg, 1e-15);
  EXPECT_NEAR(o.value[1], -4 * kDeg, 1e-15);
  // 20 x 20 deg (book L688): 9.9 deg in, 10.1 deg out, and behind the sensor out.
  EXPECT_TRUE(sample_two_axis_sun_sensor(p, s, 0.1, sun_at(std::tan(9.9 * kDeg), 0), kFarEarth_B).valid);
  const ChainOutput out = sample_two_axis_sun_sensor(p, s, 0.2, sun_at(0, std::tan(10.1 * kDeg)), kFarEarth_B);
  EXPECT_FALSE(out.valid);
  EXPECT_TRUE(out.flags & kFlagSunOutOfField);
  EXPECT_FALSE(sample_two_axis_sun_sensor(p, s, 0.3, Vec3(0, 0, -1), kFarEarth_B).valid);
}

TEST(TwoAxisSunSensor, MountingTurnsTheBoresight) {
  // Boresight on body +x: C_SB rows (y_B, z_B, x_B).
  TwoAxisSunSensorParams p = two_axis_sun_sensor_preset("ss", Mat3::Identity(), 0.1);
  p.chain.white_sigma.setZero();
  p.chain.C_SB << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(1, 0, 0));
  const Vec3 sun_B = Vec3(1.0, std::tan(2 * kDeg), std::tan(5 * kDeg)).normalized();
  const ChainOutput o = sample_two_axis_sun_sensor(p, s, 0.0, sun_B, Vec3(0, 7e6, 0));
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.value[0], 2 * kDeg, 1e-15);
  EXPECT_NEAR(o.value[1], 5 * kDeg, 1e-15);
}

TEST(TwoAxisSunSensor, NoiseIsTheBooksOneArcminute) {
  // Preset: 1' (book L688) read as 1 sigma; N = 20000: the std's estimate has relative std
  // 1/sqrt(2N); tolerance 4 of those.
  const TwoAxisSunSensorParams p = two_axis_sun_sensor_preset("ss", Mat3::Identity(), 0.1);
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(3, 0, 0));
  const int N = 20000;
  double m = 0.0, q = 0.0;
  for (int k = 0; k < N; ++k) {
    const double e = sample_two_axis_sun_sensor(p, s, 0.1 * k, Vec3::UnitZ(), kFarEarth_B).value[0];
    m += e;
    q += e * e;
  }
  const double sd = std::sqrt(q / N - (m / N) * (m / N));
  const double arcmin = kDeg / 60.0;
  EXPECT_NEAR(sd / arcmin, 1.0, 4.0 / std::sqrt(2.0 * N));
  std::printf("[measured] two-axis Sun sensor noise %.4f arcmin (1, tol %.3f)\n", sd / arcmin, 4.0 / std::sqrt(2.0 * N));
}

TEST(SunSensors, TheEarthHidesTheSunExactlyInsideItsAngularRadius) {
  // A spacecraft at 7000 km: the Earth's disc has angular radius asin(6371/7000). The Sun a
  // micro-radian inside that cone around the Earth's direction is hidden, one outside it is not.
  TwoAxisSunSensorParams p = two_axis_sun_sensor_preset("ss", Mat3::Identity(), 0.1);
  p.chain.white_sigma.setZero();
  const Vec3 earth_B(0, 0, 7.0e6);  // the Earth straight along the boresight
  const double beta = std::asin(6371.0 / 7000.0);
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(1, 0, 0));
  p.half_fov_x_rad = 89 * kDeg;
  const ChainOutput in = sample_two_axis_sun_sensor(p, s, 0.0, Vec3(std::sin(beta - 1e-6), 0, std::cos(beta - 1e-6)), earth_B);
  EXPECT_FALSE(in.valid);
  EXPECT_TRUE(in.flags & kFlagSunOcculted);
  const ChainOutput out = sample_two_axis_sun_sensor(p, s, 0.1, Vec3(std::sin(beta + 1e-6), 0, std::cos(beta + 1e-6)), earth_B);
  EXPECT_TRUE(out.valid);
  EXPECT_FALSE(sun_occulted_by_earth(Vec3::UnitZ(), Vec3(0, 0, -7e6), 6371e3));  // the Earth behind
}

TEST(SlitSunSensor, AllFourZonesAreLitExactlyInsideTheTwoByTwoDegreeBox) {
  // Book L667-676: 116 x 42 deg, four binary zones, all four on = the Sun within 2 x 2 deg. A grid
  // over the field (0.25 deg) checks the derived zone layout has exactly that property.
  SlitSunSensorParams p = slit_sun_sensor_small_spacecraft_preset("slit", Mat3::Identity(), 0.1);
  validate(p);
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(1, 0, 0));
  int k = 0, lit = 0;
  for (double a = -57.875; a <= 57.9; a += 0.25)
    for (double e = -20.875; e <= 20.9; e += 0.25) {
      const SlitSunSensorOutput o = sample_slit_sun_sensor(p, s, 0.1 * k++, sun_az_el(a * kDeg, e * kDeg), kFarEarth_B);
      ASSERT_TRUE(o.sun_present) << a << " " << e;
      const bool in_box = std::abs(a) <= 1.0 && std::abs(e) <= 1.0;
      EXPECT_EQ(o.all_zones_lit, in_box) << a << " " << e;
      lit += o.all_zones_lit;
    }
  EXPECT_EQ(lit, 8 * 8);  // (2 deg / 0.25 deg)^2 grid points in the box
  // Particular bits: az -30, el +10 lights zones 0 (az <= 1) and 3 (el >= -1).
  const SlitSunSensorOutput o = sample_slit_sun_sensor(p, s, 1e4, sun_az_el(-30 * kDeg, 10 * kDeg), kFarEarth_B);
  EXPECT_EQ(o.zones_lit, (1u << 0) | (1u << 3));
  // Outside the field of regard (az 60 deg): no Sun.
  EXPECT_FALSE(sample_slit_sun_sensor(p, s, 1e4 + 0.1, sun_az_el(60 * kDeg, 0), kFarEarth_B).sun_present);
}

TEST(SlitSunSensor, GeoVariantSeesTheFanOfTwentyByOneHundredEightyDegrees) {
  SlitSunSensorParams p = slit_sun_sensor_geo_preset("slit_geo", Mat3::Identity(), 0.1);
  validate(p);
  SunSensorState s = make_sun_sensor_state(sensor_noise_stream(1, 0, 0));
  const Vec3 far_earth(-4.2e7, 0, 0);
  EXPECT_TRUE(sample_slit_sun_sensor(p, s, 0.0, sun_az_el(85 * kDeg, 9 * kDeg), far_earth).sun_present);
  EXPECT_TRUE(sample_slit_sun_sensor(p, s, 0.1, sun_az_el(-89 * kDeg, -9 * kDeg), far_earth).sun_present);
  EXPECT_FALSE(sample_slit_sun_sensor(p, s, 0.2, sun_az_el(0, 11 * kDeg), far_earth).sun_present);
  EXPECT_FALSE(sample_slit_sun_sensor(p, s, 0.3, sun_az_el(0, 0), Vec3(0, 0, 4.2e7)).sun_present);  // eclipse
}

TEST(SunSensors, ValidateRefusesABadField) {
  SlitSunSensorParams p = slit_sun_sensor_small_spacecraft_preset("s1", Mat3::Identity(), 0.1);
  p.zones[2].elevation_min_rad = p.zones[2].elevation_max_rad;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slit Sun sensor 's1': zones[2].elevation"), std::string::npos) << e.what();
  }
  TwoAxisSunSensorParams q = two_axis_sun_sensor_preset("s2", Mat3::Identity(), 0.1);
  q.chain.axes = 3;
  EXPECT_THROW(validate(q), std::invalid_argument);
}
