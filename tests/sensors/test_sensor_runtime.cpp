// What the assembly relies on: no sensor's sample allocates (design.md convention 10), a
// sensor's numbers do not depend on the order the sensors are sampled in (convention 11), and the
// chain's faults reach every model's output (a stuck star tracker repeats its quaternion).
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "kosmodyn/models/sensors/horizon_scanners.hpp"
#include "kosmodyn/models/sensors/horizon_sensor.hpp"
#include "kosmodyn/models/sensors/magnetometer.hpp"
#include "kosmodyn/models/sensors/rate_gyro.hpp"
#include "kosmodyn/models/sensors/star_tracker.hpp"
#include "kosmodyn/models/sensors/sun_sensor.hpp"
#include "kosmodyn/models/sensors/wheel_tachometer.hpp"

using namespace kosmodyn::models::sensors;
using kosmodyn::math::kPi;
using kosmodyn::math::Mat3;
using kosmodyn::math::Quat;
using kosmodyn::math::Vec3;
namespace km = kosmodyn::math;

namespace {

constexpr double kDeg = kPi / 180.0;

/// Every model with every error term and a fault of each kind switched on.
struct AllSensors {
  RateGyroParams gyro;
  MagnetometerParams mag;
  TwoAxisSunSensorParams sun2;
  SlitSunSensorParams slit;
  StarTrackerParams star;
  ChordHorizonSensorParams chord;
  NimbusHorizonSensorParams nimbus;
  ConicalHorizonSensorParams conical;
  WheelTachometerParams tacho;

  static void errors(OutputChainParams& c) {
    c.white_sigma = c.white_sigma.cwiseMax(Vec3::Constant(1e-6));
    c.gm_sigma = Vec3::Constant(1e-6);
    c.gm_tau_s = Vec3::Constant(100.0);
    c.rw_density = Vec3::Constant(1e-7);
    c.lsb = Vec3::Constant(1e-9);
    c.delay_samples = 3;
    c.fault_count = 4;
    c.faults[0] = {FaultKind::Spike, 1.0, 0.0, Vec3::Constant(1e-4)};
    c.faults[1] = {FaultKind::Stuck, 2.0, 0.5, Vec3::Zero()};
    c.faults[2] = {FaultKind::Off, 3.0, 0.5, Vec3::Zero()};
    c.faults[3] = {FaultKind::BiasDrift, 4.0, kInf, Vec3::Constant(1e-7)};
  }
  AllSensors() {
    gyro.name = "gyro";
    gyro.frame_dynamics = true;
    gyro.frame = frame_for_bandwidth(30.0, 0.7, 1e-5, 1e-3);
    gyro.frame.dry_friction_Nm = 1e-9;
    gyro.chain.period_s = 0.1;
    errors(gyro.chain);
    mag.name = "mag";
    mag.torquer_count = 1;
    mag.torquer_position_B[0] = Vec3(0.3, 0.1, 0);
    errors(mag.chain);
    sun2 = two_axis_sun_sensor_preset("sun2", Mat3::Identity(), 0.1);
    errors(sun2.chain);
    sun2.chain.axes = 2;
    slit = slit_sun_sensor_small_spacecraft_preset("slit", Mat3::Identity(), 0.1);
    errors(slit.chain);
    star = star_tracker_preset("star", Mat3::Identity(), 0.1, 1e-5);
    errors(star.chain);
    chord = chord_horizon_sensor_preset("chord", 6, 450e3, 1000e3, 2 * kDeg, 3 * kDeg / 60, 0.1);
    errors(chord.chain);
    chord.chain.axes = 2;
    nimbus.name = "nimbus";
    nimbus.chain.axes = 2;
    nimbus.timing_noise_s = 1e-5;
    errors(nimbus.chain);
    nimbus.chain.axes = 2;
    conical = conical_horizon_sensor_preset("conical", 700e3, 0.1);
    conical.signal_noise = 1e-3;
    errors(conical.chain);
    conical.chain.axes = 2;
    tacho.name = "tacho";
    tacho.chain.axes = 1;
    errors(tacho.chain);
    tacho.chain.axes = 1;
    validate(gyro);
    validate(mag);
    validate(sun2);
    validate(slit);
    validate(star);
    validate(chord);
    validate(nimbus);
    validate(conical);
    validate(tacho);
  }
};

struct AllStates {
  RateGyroState gyro;
  MagnetometerState mag;
  SunSensorState sun2, slit;
  StarTrackerState star;
  HorizonSensorState chord;
  ScannerState nimbus, conical;
  WheelTachometerState tacho;
  AllStates(const AllSensors& a, std::uint64_t seed)
      : gyro(make_rate_gyro_state(a.gyro, sensor_noise_stream(seed, 0, 0))),
        mag(make_magnetometer_state(a.mag, sensor_noise_stream(seed, 0, 1))),
        sun2(make_sun_sensor_state(sensor_noise_stream(seed, 0, 2))),
        slit(make_sun_sensor_state(sensor_noise_stream(seed, 0, 3))),
        star(make_star_tracker_state(sensor_noise_stream(seed, 0, 4))),
        chord(make_horizon_sensor_state(sensor_noise_stream(seed, 0, 5))),
        nimbus(make_scanner_state(sensor_noise_stream(seed, 0, 6))),
        conical(make_scanner_state(sensor_noise_stream(seed, 0, 7))),
        tacho(make_tachometer_state(sensor_noise_stream(seed, 0, 8))) {}
};

/// A slowly moving Earth-pointing truth at 700 km.
struct Truth {
  Quat q_BI;
  Vec3 w_B, B_B, sun_B, earth_B;
};
Truth truth_at(double t) {
  Truth x;
  const double roll = 0.5 * kDeg * std::sin(0.1 * t), pitch = 0.3 * kDeg * std::cos(0.07 * t);
  km::KrylovAngles a;
  a.roll_phi = roll;
  a.pitch_theta = pitch;
  const Mat3 C_BO = km::dcm_from_krylov(a);
  x.q_BI = km::quat_from_dcm(C_BO);
  x.w_B = Vec3(1e-3 * std::cos(0.1 * t), 2e-4, -1e-3);
  x.B_B = Vec3(2e-5, -1e-5 * std::sin(t), 3e-5);
  x.earth_B = C_BO * Vec3(0, -(6371e3 + 700e3), 0);
  x.sun_B = C_BO * Vec3(0.3, 0.2, 1.0).normalized();
  return x;
}

/// One tick of every sensor, in a given order; returns each sensor's output summed, by sensor.
std::array<double, 9> tick(const AllSensors& a, AllStates& s, double t, bool reversed) {
  const Truth x = truth_at(t);
  std::array<Vec3, kMaxTorquers> m;
  m.fill(Vec3::Constant(5.0));
  std::array<double, 9> out{};
  auto run = [&](int which) {
    double& sum = out[static_cast<std::size_t>(which)];
    switch (which) {
      case 0: sum += sample_rate_gyro(a.gyro, s.gyro, t, x.w_B).value.sum(); break;
      case 1: sum += sample_magnetometer(a.mag, s.mag, t, x.B_B, &m).value.sum(); break;
      case 2: sum += sample_two_axis_sun_sensor(a.sun2, s.sun2, t, x.sun_B, x.earth_B).value.sum(); break;
      case 3: sum += sample_slit_sun_sensor(a.slit, s.slit, t, x.sun_B, x.earth_B).zones_lit; break;
      case 4: sum += sample_star_tracker(a.star, s.star, t, x.q_BI, x.w_B, x.sun_B, x.earth_B, Vec3::Zero()).value.sum(); break;
      case 5: sum += sample_chord_horizon_sensor(a.chord, s.chord, t, x.earth_B, x.sun_B).attitude.value.sum(); break;
      case 6: sum += sample_nimbus_horizon_sensor(a.nimbus, s.nimbus, t, x.earth_B).attitude.value.sum(); break;
      case 7: sum += sample_conical_horizon_sensor(a.conical, s.conical, t, x.earth_B).attitude.value.sum(); break;
      case 8: sum += sample_tachometer_speed(a.tacho, s.tacho, t, 100.0 + t).value.sum(); break;
    }
  };
  for (int i = 0; i < 9; ++i) run(reversed ? 8 - i : i);
  return out;
}

}  // namespace

TEST(SensorRuntime, NoSampleAllocates) {
  const AllSensors a;
  AllStates s(a, 17);
  tick(a, s, 0.0, false);  // warm-up
  g_allocations = 0;
  g_armed = true;
  double acc = 0.0;
  for (int k = 1; k < 100; ++k)
    for (double v : tick(a, s, 0.1 * k, false)) acc += v;  // through every fault window
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(acc));
}

TEST(SensorRuntime, OutputsDoNotDependOnTheOrderSensorsAreSampledIn) {
  const AllSensors a;
  AllStates s1(a, 5), s2(a, 5), s3(a, 6);
  bool differ = false;
  for (int k = 0; k < 100; ++k) {
    const auto x = tick(a, s1, 0.1 * k, false), y = tick(a, s2, 0.1 * k, true), z = tick(a, s3, 0.1 * k, false);
    EXPECT_EQ(x, y) << k;  // same seed, reversed order: bit for bit
    differ = differ || x != z;
  }
  EXPECT_TRUE(differ);  // another seed, other numbers
  EXPECT_EQ(s1.chord.chain.gm_bias, s2.chord.chain.gm_bias);
  EXPECT_EQ(s1.star.chain.rw_bias, s2.star.chain.rw_bias);
  EXPECT_EQ(s1.gyro.frames[1].beta_rad, s2.gyro.frames[1].beta_rad);
}

TEST(SensorRuntime, AStuckStarTrackerRepeatsItsQuaternionAndStillSaysValid) {
  StarTrackerParams p = star_tracker_preset("st", Mat3::Identity(), 0.5, 2e-5);
  p.chain.fault_count = 1;
  p.chain.faults[0] = {FaultKind::Stuck, 10.0, 5.0, Vec3::Zero()};
  validate(p);
  StarTrackerState s = make_star_tracker_state(sensor_noise_stream(2, 0, 0));
  Vec4 held = Vec4::Zero();
  for (int k = 0; k < 40; ++k) {
    const double t = 0.5 * k;
    const Quat q = km::quat_from_axis_angle(Vec3::UnitX(), 1e-3 * t);  // turning slowly
    const ChainOutput o = sample_star_tracker(p, s, t, q, Vec3(1e-3, 0, 0), Vec3(-1, 0, 0), Vec3(0, -7e6, 0), Vec3::Zero());
    EXPECT_TRUE(o.valid);
    if (t == 10.0) held = o.value;
    if (t >= 10.0 && t < 15.0) {
      EXPECT_EQ(o.value, held) << t;
      EXPECT_TRUE(o.flags & kFlagStuck);
    } else {
      EXPECT_LT(km::quat_angle_between(Quat(o.value[0], o.value[1], o.value[2], o.value[3]), q), 1e-3) << t;
    }
  }
}

TEST(SensorRuntime, AnOffHorizonSensorIsInvalidThenRecovers) {
  ChordHorizonSensorParams p = chord_horizon_sensor_preset("ir", 6, 450e3, 1000e3, 2 * kDeg, 0.0, 0.5);
  p.chain.fault_count = 1;
  p.chain.faults[0] = {FaultKind::Off, 5.0, 2.0, Vec3::Zero()};
  validate(p);
  HorizonSensorState s = make_horizon_sensor_state(sensor_noise_stream(2, 0, 0));
  for (int k = 0; k < 20; ++k) {
    const double t = 0.5 * k;
    const HorizonSensorOutput o = sample_chord_horizon_sensor(p, s, t, Vec3(0, -7.0e6, 0), Vec3(0, 1, 0));
    EXPECT_EQ(o.attitude.valid, !(t >= 5.0 && t < 7.0)) << t;
    EXPECT_TRUE(o.earth_present);  // the scene is unchanged; the output is switched off
  }
}
