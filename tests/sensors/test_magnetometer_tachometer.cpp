// Magnetometer (book §1.9, §6.2; digest S16) with magnetorquer interference, and the wheel
// tachometer (book §4.2, the 240-slot quadrature encoder; digest book_ch3_4 F24).
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/models/sensors/magnetometer.hpp"
#include "kosmodyn/models/sensors/wheel_tachometer.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Vec3;

TEST(Magnetometer, MeasuresTheFieldInItsAxes) {
  MagnetometerParams p;
  p.name = "mag";
  p.chain.C_SB = kosmodyn::math::passive_rotation(1, 0.7);
  p.chain.bias = Vec3(1e-7, 0, -2e-7);  // hard iron
  validate(p);
  MagnetometerState s = make_magnetometer_state(p, sensor_noise_stream(1, 0, 0));
  const Vec3 B(2.1e-5, -3.4e-5, 1.2e-5);
  const ChainOutput o = sample_magnetometer(p, s, 0.0, B);
  EXPECT_TRUE(o.valid);
  EXPECT_LT((o.value.head<3>() - (p.chain.C_SB * B + p.chain.bias)).norm(), 1e-20);
}

TEST(Magnetometer, TorquerInterferenceIsTheDipoleField) {
  // A 10 A m^2 torquer along x, 0.5 m away: on its axis the field is mu0/(4 pi) 2 m / r^3 =
  // 1e-7 * 20 / 0.125 = 1.6e-5 T along m; broadside it is -mu0/(4 pi) m / r^3 = -8e-6 T along m.
  MagnetometerParams p;
  p.name = "mag";
  p.torquer_count = 2;
  p.torquer_position_B[0] = Vec3(0.5, 0, 0);
  p.torquer_position_B[1] = Vec3(0, -0.5, 0);
  validate(p);
  std::array<Vec3, kMaxTorquers> m;
  m.fill(Vec3::Zero());
  m[0] = Vec3(10, 0, 0);
  MagnetometerState s = make_magnetometer_state(p, sensor_noise_stream(1, 0, 0));
  Vec3 got = sample_magnetometer(p, s, 0.0, Vec3::Zero(), &m).value.head<3>();
  EXPECT_LT((got - Vec3(1.6e-5, 0, 0)).norm(), 1e-20);
  m[0].setZero();
  m[1] = Vec3(10, 0, 0);
  got = sample_magnetometer(p, s, 0.1, Vec3::Zero(), &m).value.head<3>();
  EXPECT_LT((got - Vec3(-8e-6, 0, 0)).norm(), 1e-20);
  // Without the dipoles wired, no interference.
  got = sample_magnetometer(p, s, 0.2, Vec3(1e-5, 0, 0)).value.head<3>();
  EXPECT_EQ(got, Vec3(1e-5, 0, 0));
}

TEST(Magnetometer, ValidateRefusesATorquerAtTheSensor) {
  MagnetometerParams p;
  p.name = std::string(2, 'm');  // "mm" (GCC 12 warns falsely on assigning a short literal here)
  p.torquer_count = 1;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("magnetometer 'mm': torquer_position[0]"), std::string::npos) << e.what();
  }
}

namespace {
WheelTachometerParams tacho(bool quadrature) {
  WheelTachometerParams p;
  p.name = "tach";
  p.chain.axes = 1;
  p.chain.period_s = 0.1;
  p.quadrature = quadrature;
  validate(p);
  return p;
}
}  // namespace

TEST(WheelTachometer, QuantisedSpeedSumsToTheCountedAngle) {
  // 240 slots in quadrature: 960 counts per revolution, speed step 2 pi / (960 0.1 s) =
  // 0.06545 rad/s. Every output is a whole number of steps within one step of the true speed,
  // and their sum times T is the true angle to one count (2 pi / 960).
  const WheelTachometerParams p = tacho(true);
  EXPECT_EQ(p.counts_per_revolution(), 960);
  const double lsb = 2 * kPi / (960 * 0.1);
  WheelTachometerState s = make_tachometer_state(sensor_noise_stream(1, 0, 0));
  const double Omega = 10.3;
  double sum = 0.0;
  const int n = 500;
  const ChainOutput first = sample_tachometer_angle(p, s, 0.0, 0.0);
  EXPECT_FALSE(first.valid);
  for (int k = 1; k <= n; ++k) {
    const ChainOutput o = sample_tachometer_angle(p, s, 0.1 * k, Omega * 0.1 * k);
    ASSERT_TRUE(o.valid);
    EXPECT_NEAR(o.value[0] / lsb, std::round(o.value[0] / lsb), 1e-9);
    EXPECT_LT(std::abs(o.value[0] - Omega), lsb);
    sum += o.value[0] * 0.1;
  }
  EXPECT_LT(std::abs(sum - Omega * 0.1 * n), 2 * kPi / 960 + 1e-12);
  // Reversed, the quadrature keeps the sign.
  WheelTachometerState r = make_tachometer_state(sensor_noise_stream(1, 0, 0));
  sample_tachometer_angle(p, r, 0.0, 0.0);
  EXPECT_LT(sample_tachometer_angle(p, r, 0.1, -Omega * 0.1).value[0], 0.0);
}

TEST(WheelTachometer, OneChannelCountsEdgesEitherWay) {
  const WheelTachometerParams p = tacho(false);
  EXPECT_EQ(p.counts_per_revolution(), 240);
  WheelTachometerState s = make_tachometer_state(sensor_noise_stream(1, 0, 0));
  sample_tachometer_angle(p, s, 0.0, 0.0);
  const double v = sample_tachometer_angle(p, s, 0.1, -5.0 * 0.1).value[0];
  EXPECT_GT(v, 0.0);
  EXPECT_LT(std::abs(v - 5.0), 2 * kPi / (240 * 0.1));
}

TEST(WheelTachometer, FromSpeedTheTrapezoidAngleIsExactForARamp) {
  // Omega = 2 + 3 t: the integrated angle 2 t + 1.5 t^2 is reproduced exactly by the trapezoid
  // rule, so the counts equal those of the true angle.
  const WheelTachometerParams p = tacho(true);
  WheelTachometerState a = make_tachometer_state(sensor_noise_stream(1, 0, 0)), b = a;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const ChainOutput x = sample_tachometer_speed(p, a, t, 2 + 3 * t);
    const ChainOutput y = sample_tachometer_angle(p, b, t, 2 * t + 1.5 * t * t);
    EXPECT_EQ(x.valid, y.valid);
    EXPECT_EQ(x.value[0], y.value[0]) << k;
  }
}
