// The sensors with error models wired into the spacecraft assembly (issue 13): every sensor type
// loads, runs and measures the truth within its configured error; bad keys are refused with
// file:line:key; the ADCS day holds its attitude on a rate gyro by changing the wiring only; a
// seed reproduces the outputs bit for bit. Expected values come from the configured error model
// and the truth (the closed forms named in each test), never from a previous run's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;

using testing::load;
using testing::RowKeeper;
using testing::spacecraft_head;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerHour = kPi / 180.0 / 3600.0;

std::size_t slot_offset(const sim::spacecraft::SpacecraftSystem& sys, const std::string& name) {
  for (const auto& s : sys.model().slots)
    if (s.name == name) return s.offset;
  ADD_FAILURE() << "no slot " << name;
  return 0;
}

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

int lines_in(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}
std::string matrix_yaml(const math::Mat3& M) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) {
    s += (i ? ", [" : "[");
    for (int j = 0; j < 3; ++j) s += (j ? ", " : "") + num(M(i, j));
    s += "]";
  }
  return s + "]";
}

// A free body at 20000 km, inertial attitude, slowly turning (rates in deg/s), one wheel spinning.
const std::string kHead = spacecraft_head("{method: rk4, fixed_step: 0.1}", 20, 0.1, "[10, 20, 30]", "[0, 0, 0]",
                                          "[0.01 deg/s, -0.02 deg/s, 0.03 deg/s]");
const std::string kWheel = "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, initial_speed: 100 rad/s}\n";

/// A mounting whose boresight (sensor z) points at the Sun at t = 0 (from the truth sensor).
math::Mat3 mounting_toward_sun() {
  auto r = load(kHead + kWheel + "sensors: [{type: truth, name: truth}]\n");
  sim::Vector x = r.loaded.job->initial_state();
  r.system->on_sample(0, 0, 0.0, x);
  const std::size_t o = slot_offset(*r.system, "truth.sun_B");
  const math::Vec3 z(r.system->bus()[o], r.system->bus()[o + 1], r.system->bus()[o + 2]);
  const math::Vec3 a = std::abs(z.x()) < 0.9 ? math::Vec3::UnitX() : math::Vec3::UnitY();
  const math::Vec3 xs = (a - a.dot(z) * z).normalized();
  math::Mat3 M;
  M.row(0) = xs.transpose();
  M.row(1) = z.cross(xs).transpose();
  M.row(2) = z.transpose();
  return M;
}

std::string every_sensor(const math::Mat3& sun_mounting, const std::string& seed = "") {
  const std::string m = matrix_yaml(sun_mounting);
  return kHead + seed + kWheel +
         "sensors:\n"
         "  - {type: truth, name: truth}\n"
         "  - {type: rate_gyro, name: gyro, bias: [1e-4 rad/s, -2e-4 rad/s, 3e-4 rad/s]}\n"
         "  - {type: magnetometer, name: mag, bias: [100 nT, 200 nT, -300 nT]}\n"
         "  - {type: sun_sensor_two_axis, name: sun2, bias: [1e-3 rad, -2e-3 rad], mounting: " + m + "}\n"
         "  - {type: sun_sensor_slit, name: slit, mounting: " + m + "}\n"
         "  - {type: star_tracker, name: st, bias: [1e-4 rad, 2e-4 rad, 1e-3 rad], sun_exclusion: 0 deg, earth_exclusion: 0 deg}\n"
         "  - {type: horizon_sensor, name: hor, chords: 6}\n"
         "  - {type: wheel_tachometer, name: tach, wheel: rw}\n"
         "  - {type: rate_gyro, name: noisy, noise: 1e-5 rad/s, markov_sigma: 1e-6 rad/s, markov_tau: 100 s, random_walk: 1e-7,"
         " lsb: 1e-7 rad/s, faults: [{type: spike, start: 5 s, duration: 0 s, value: 1e-3 rad/s}]}\n";
}

TEST(SensorWiring, EverySensorTypeMeasuresTheTruthWithinItsConfiguredError) {
  const math::Mat3 M = mounting_toward_sun();
  auto r = load(every_sensor(M));
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const std::size_t n = rows.t().size();
  ASSERT_GT(n, 150u);
  const char* c[] = {"x", "y", "z"};
  // rate gyro, bias only, identity mounting: output - truth = bias (to the rounding of w + b)
  const double bg[] = {1e-4, -2e-4, 3e-4};
  for (int i = 0; i < 3; ++i) {
    const auto g = rows.series(std::string("gyro.rate_B.") + c[i]), w = rows.series(std::string("truth.w_B.") + c[i]);
    for (std::size_t k = 1; k < n; ++k) EXPECT_NEAR(g[k] - w[k], bg[i], 1e-18) << k;
  }
  // magnetometer, bias only: B_S - B_B(truth) = bias [T]
  const double bm[] = {100e-9, 200e-9, -300e-9};
  for (int i = 0; i < 3; ++i) {
    const auto b = rows.series(std::string("mag.B_S.") + c[i]), B = rows.series(std::string("truth.B_B.") + c[i]);
    for (std::size_t k = 1; k < n; ++k) EXPECT_NEAR(b[k] - B[k], bm[i], 1e-20) << k;
  }
  // two-axis Sun sensor: alpha = atan2(s_x, s_z) + b, beta = atan2(s_y, s_z) + b in the mounting's axes
  const auto sx = rows.series("truth.sun_B.x"), sy = rows.series("truth.sun_B.y"), sz = rows.series("truth.sun_B.z");
  const auto a0 = rows.series("sun2.angles[0]"), a1 = rows.series("sun2.angles[1]"), v2 = rows.series("sun2.valid");
  const auto az = rows.series("slit.angles[0]"), el = rows.series("slit.angles[1]"), present = rows.series("slit.sun_present");
  const auto all_lit = rows.series("slit.all_zones_lit");
  for (std::size_t k = 1; k < n; ++k) {
    const math::Vec3 s_S = M * math::Vec3(sx[k], sy[k], sz[k]);
    EXPECT_EQ(v2[k], 1.0) << k;
    EXPECT_NEAR(a0[k], std::atan2(s_S.x(), s_S.z()) + 1e-3, 1e-12) << k;
    EXPECT_NEAR(a1[k], std::atan2(s_S.y(), s_S.z()) - 2e-3, 1e-12) << k;
    // slit sensor without errors: the azimuth and elevation themselves; in its 2 x 2 deg box
    EXPECT_NEAR(az[k], std::atan2(s_S.x(), s_S.z()), 1e-12) << k;
    EXPECT_NEAR(el[k], std::asin(s_S.y()), 1e-12) << k;
    EXPECT_EQ(present[k], 1.0);
    EXPECT_EQ(all_lit[k], std::abs(az[k]) <= kPi / 180 && std::abs(el[k]) <= kPi / 180 ? 1.0 : 0.0) << k;
  }
  // star tracker: the error rotation C_meas C_true^T has the angle |e| of the configured bias
  const double e_norm = std::sqrt(1e-8 + 4e-8 + 1e-6);
  for (std::size_t k = 1; k < n; ++k) {
    math::Quat qm, qt;
    for (int i = 0; i < 4; ++i) {
      qm[i] = rows.series("st.q_BI.q" + std::to_string(i))[k];
      qt[i] = rows.series("truth.q_BI.q" + std::to_string(i))[k];
    }
    const math::Mat3 dC = math::dcm_from_quat(qm) * math::dcm_from_quat(qt).transpose();
    EXPECT_NEAR(std::acos(std::clamp(0.5 * (dC.trace() - 1.0), -1.0, 1.0)), e_norm, 1e-8) << k;
    if (k > 20) break;  // the series calls are slow; 20 samples suffice
  }
  EXPECT_EQ(rows.series("st.valid")[n - 1], 1.0);
  // tachometer: invalid at its first sample, then within one count 2 pi / (4 x 240 x 0.1 s) of the speed
  const auto sp = rows.series("tach.speed"), tv = rows.series("tach.valid"), Om = rows.series("rw.Omega");
  EXPECT_EQ(tv[0], 0.0);
  for (std::size_t k = 2; k < n; ++k) {
    EXPECT_EQ(tv[k], 1.0);
    EXPECT_LE(std::abs(sp[k] - Om[k]), 2 * kPi / (960 * 0.1) + 1e-12) << k;
  }
  // the noisy gyro carries its spike at t = 5 s (one sample): 1e-3 rad/s above everything else
  const auto nz = rows.series("noisy.rate_S.x"), wx = rows.series("truth.w_B.x");
  std::size_t k_spike = 0;
  for (std::size_t k = 1; k < n; ++k)
    if (std::abs(nz[k] - wx[k]) > std::abs(nz[k_spike] - wx[k_spike])) k_spike = k;
  EXPECT_NEAR(nz[k_spike] - wx[k_spike], 1e-3, 1e-4) << "the spike";
  EXPECT_GE(rows.t()[k_spike], 5.0 - 1e-9);
  EXPECT_LE(rows.t()[k_spike], 5.1 + 1e-9);  // the first tick at or after 5 s (4.999... s is before)
  for (std::size_t k = 1; k < n; ++k)
    if (k != k_spike) {
      EXPECT_LT(std::abs(nz[k] - wx[k]), 1e-4) << rows.t()[k];  // 10 sigma of the noise terms
    }
  for (const char* s : {"hor.roll_pitch[0]", "hor.earth_radius", "hor.valid"})
    for (double v : rows.series(s)) EXPECT_TRUE(std::isfinite(v)) << s;
}

TEST(SensorWiring, GyroNoiseHasTheConfiguredStandardDeviation) {
  // 3 axes x 1000 samples of white noise sigma: the sample std is within 5 / sqrt(2 N) of sigma
  // (its standard error is sigma / sqrt(2 N), N = 3000), the mean within 5 sigma / sqrt(N).
  for (const std::string& key : {std::string("noise: 2e-5 rad/s"), std::string("noise_density: 6.324555320336759e-6")}) {
    const double sigma = 2e-5;  // noise_density N gives N / sqrt(T) = 6.3246e-6 / sqrt(0.1) = 2e-5
    auto r = load(spacecraft_head("{method: rk4, fixed_step: 0.1}", 100, 0.1, "[10, 20, 30]", "[0, 0, 0]", "[0.1 deg/s, 0, 0]") +
                  "sensors:\n  - {type: truth, name: truth}\n  - {type: rate_gyro, name: gyro, " + key + "}\n");
    RowKeeper rows(*r.system);
    run(r, {&rows});
    std::vector<double> d;
    for (const char* c : {"x", "y", "z"}) {
      const auto g = rows.series(std::string("gyro.rate_B.") + c), w = rows.series(std::string("truth.w_B.") + c);
      for (std::size_t k = 1; k < g.size(); ++k) d.push_back(g[k] - w[k]);
    }
    const double N = static_cast<double>(d.size());
    ASSERT_GE(N, 2999);
    double mean = 0, var = 0;
    for (double v : d) mean += v / N;
    for (double v : d) var += (v - mean) * (v - mean) / (N - 1);
    EXPECT_LT(std::abs(mean), 5 * sigma / std::sqrt(N)) << key;
    EXPECT_NEAR(std::sqrt(var), sigma, 5 * sigma / std::sqrt(2 * N)) << key;
    std::printf("[measured] gyro %s: std %.6g (sigma %.6g, N %.0f), mean %.3g\n", key.c_str(), std::sqrt(var), sigma, N, mean);
  }
}

TEST(SensorWiring, AMountedGyroMeasuresInItsOwnAxesAndBodyAxes) {
  // rows of the mounting = input axes: rate_S = C_SB w_B + b, rate_B = C_SB^T rate_S
  const math::Mat3 C = math::dcm_from_angles(math::kSeq123, math::Vec3(0.3, -0.2, 0.5));
  auto r = load(kHead + "sensors:\n  - {type: truth, name: truth}\n  - {type: rate_gyro, name: gyro, bias: [1e-5 rad/s, 2e-5 rad/s, 3e-5 rad/s], mounting: " +
                matrix_yaml(C) + "}\n  - {type: rate_gyro, name: g2, axes: 2, mounting: " + matrix_yaml(C) + "}\n");
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const std::size_t k = rows.t().size() - 1;
  const math::Vec3 w(rows.series("truth.w_B.x")[k], rows.series("truth.w_B.y")[k], rows.series("truth.w_B.z")[k]);
  const math::Vec3 b(1e-5, 2e-5, 3e-5);
  const math::Vec3 expect_S = C * w + b, expect_B = C.transpose() * expect_S;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rows.series(std::string("gyro.rate_S.") + "xyz"[i])[k], expect_S[i], 1e-17);
    EXPECT_NEAR(rows.series(std::string("gyro.rate_B.") + "xyz"[i])[k], expect_B[i], 1e-17);
  }
  EXPECT_NEAR(rows.series("g2.rate_S[1]")[k], (C * w)[1], 1e-17);
  // a two-axis gyro has no body-axes output
  for (const auto& s : r.system->model().slots) EXPECT_NE(s.name, "g2.rate_B");
}

TEST(SensorWiring, TheHorizonSensorMeasuresRollAndPitchOnANadirPointingBody) {
  // A body on the book's orbital frame (nadir on body -y), turned by roll 0.4 deg and pitch -0.3 deg,
  // spinning at the orbital rate about its principal z (it stays there). The chord sensor with no
  // chord noise gives the truth's roll and pitch (book G2, from the nadir -C_BI r_I) plus its bias,
  // to the linear model's neglected terms (third order for the symmetric 6-chord pattern: < 1e-6 rad
  // at these angles); its earth_radius is beta = asin(R / |r|) (book (1.1)) to the linear model's
  // second-order term, whose mean rho0^2 / (4 beta) = 1.6e-5 rad at rho0 = 0.5 deg stays in r.
  auto r = load("name: t\nkind: spacecraft\nintegrator: {method: rk4, fixed_step: 0.1}\nrun: {t_final: 60, output_interval: 1}\n"
                "constants: modern\norbit: {altitude: 700 km, inclination: 98 deg, j2: false}\n"
                "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30]}\n"
                "attitude: {reference: orbital_book_a, angles: [0.4 deg, 0, -0.3 deg]}\n"
                "disturbances: {gravity_gradient: false}\nclock: {base_period: 0.1}\n"
                "sensors:\n  - {type: truth, name: truth}\n"
                "  - {type: horizon_sensor, name: hor, chords: 6, accuracy: 0 deg, bias: [0.01 deg, -0.02 deg], min_altitude: 500 km, max_altitude: 1000 km}\n");
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const double R = r.system->model().base.environment.body.radius_m;
  const auto roll = rows.series("hor.roll_pitch[0]"), pitch = rows.series("hor.roll_pitch[1]"), valid = rows.series("hor.valid");
  const auto beta = rows.series("hor.earth_radius");
  const std::size_t n = rows.t().size();
  double worst_rp = 0, worst_beta = 0;
  for (std::size_t k = 1; k < n; ++k) {
    math::Quat q;
    for (int i = 0; i < 4; ++i) q[i] = rows.series("truth.q_BI.q" + std::to_string(i))[k];
    const math::Vec3 r_I(rows.series("truth.r_I.x")[k], rows.series("truth.r_I.y")[k], rows.series("truth.r_I.z")[k]);
    const models::sensors::RollPitch rp = models::sensors::roll_pitch_from_nadir_B(math::dcm_from_quat(q) * (-r_I));
    EXPECT_EQ(valid[k], 1.0);
    EXPECT_NEAR(roll[k], rp.roll_rad + 0.01 * kPi / 180, 1e-6) << k;
    EXPECT_NEAR(pitch[k], rp.pitch_rad - 0.02 * kPi / 180, 1e-6) << k;
    EXPECT_NEAR(beta[k], std::asin(R / r_I.norm()), 3e-5) << k;  // second order: rho0^2 / (4 beta) = 1.6e-5 at 0.5 deg
    worst_rp = std::max({worst_rp, std::abs(roll[k] - rp.roll_rad - 0.01 * kPi / 180), std::abs(pitch[k] - rp.pitch_rad + 0.02 * kPi / 180)});
    worst_beta = std::max(worst_beta, std::abs(beta[k] - std::asin(R / r_I.norm())));
    if (k > 10) break;
  }
  std::printf("[measured] horizon sensor: roll/pitch - (truth + bias) max %.3g rad, earth_radius - beta max %.3g rad\n", worst_rp, worst_beta);
}

TEST(SensorWiring, BadKeysAreRefusedWithFileLineAndKey) {
  const std::string pre = kHead + kWheel + "sensors:\n  - {type: truth, name: truth}\n";
  const std::string line = "test.yaml:" + std::to_string(lines_in(pre) + 1) + ": sensors[1]";
  auto check = [&](const std::string& element, const std::string& key, const std::string& words) {
    const std::string e = error_of(pre + element + "\n");
    EXPECT_NE(e.find(line + key), std::string::npos) << e;
    EXPECT_NE(e.find(words), std::string::npos) << e;
  };
  check("  - {type: rate_gyro, name: g, noise: -1 rad/s}", ".noise", ">= 0");
  check("  - {type: rate_gyro, name: g, noise: 1 deg}", ".noise", "angular rate");
  check("  - {type: rate_gyro, name: g, biass: 1 rad/s}", ".biass", "did you mean 'bias'");
  check("  - {type: rate_gyro, name: g, misalignment: [[0.1, 0, 0], [0, 0, 0], [0, 0, 0]]}", ".misalignment", "zero on its diagonal");
  check("  - {type: magnetometer, name: m, mounting: [[1, 0, 0], [0, 2, 0], [0, 0, 1]]}", ".mounting", "a rotation matrix");
  check("  - {type: rate_gyro, name: g, period: 0.2 s, delay: 0.3 s}", ".delay", "whole number");
  check("  - {type: rate_gyro, name: g, period: 0.15 s}", ".period", "whole multiple of clock.base_period");
  check("  - {type: star_tracker, name: s, faults: [{type: stuck, start: 1 s, value: 1 rad}]}", ".faults[0].value", "no value for a stuck fault");
  check("  - {type: star_tracker, name: s, faults: [{type: jam, start: 1 s}]}", ".faults[0].type", "one of");
  check("  - {type: wheel_tachometer, name: t, wheel: rw9}", ".wheel", "the name of a reaction wheel");
  check("  - {type: horizon_sensor, name: h, min_altitude: 900 km, max_altitude: 800 km}", ".max_altitude", "max_altitude > min_altitude");
  check("  - {type: rate_gyro, name: g, noise: 1 rad/s, noise_density: 1}", ".noise_density", "one of noise and noise_density");
  check("  - {type: sun_sensor_slit, name: s, variant: leo}", ".variant", "one of");
  // wiring: the sensor-axes rate is in frame S; a body-rate input needs frame B
  const std::string w = error_of(pre + "  - {type: rate_gyro, name: g}\nflight_software:\n"
                                       "  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: g.rate_S}\n");
  EXPECT_NE(w.find("flight_software[0].rate: expected a signal in frame 'B'"), std::string::npos) << w;
  EXPECT_NE(w.find("in frame 'S'"), std::string::npos) << w;
  const std::string ok = error_of(pre + "  - {type: rate_gyro, name: g}\n  - {type: star_tracker, name: st, sun_exclusion: 0 deg}\n"
                                        "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: st.q_BI, rate: g.rate_B}\n");
  EXPECT_EQ(ok, "(no error)");
}

std::string adcs_day_text() {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void replace_once(std::string& s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  ASSERT_NE(p, std::string::npos) << a;
  s.replace(p, a.size(), b);
}

TEST(SensorWiring, TheAdcsDayHoldsItsAttitudeOnARateGyro) {
  // The closed loop of adcs_day with the PD's rate from a rate gyro instead of truth.w_B (the
  // wiring only). With a gyro bias b the PD M = -Kp e - Kd (w + b - w_c) settles where
  // Kp e = -Kd b: e = -(Kd/Kp) b = -(2 xi / nu) b per axis (Kd/Kp = 2 xi nu J / (nu^2 J)). The
  // white noise (0.1 deg/h, book §1.8) and the LSB (2e-3 deg/h) add an error of order
  // sigma/nu sqrt(nu T) ~ 1e-7 rad, below the tolerance. Checked over the second of 6 hours as
  // the mean difference from the truth-wired run (which carries the gravity-gradient error).
  const double xi = 0.8, nu = 0.05;
  const double b[] = {0.3 * kDegPerHour, -0.2 * kDegPerHour, 0.25 * kDegPerHour};
  std::string base = adcs_day_text();
  replace_once(base, "t_final: 86400 s", "t_final: 21600 s");
  std::string gyro = base;
  replace_once(gyro, "  - {type: truth, name: truth}\n",
               "  - {type: truth, name: truth}\n  - {type: rate_gyro, name: gyro, bias: [0.3 deg/h, -0.2 deg/h, 0.25 deg/h], noise: 0.1 deg/h,"
               " lsb: 2e-3 deg/h, range: 2 deg/s}\n");
  replace_once(gyro, "rate: truth.w_B", "rate: gyro.rate_B");
  auto truth_run = load(base), gyro_run = load(gyro);
  RowKeeper rt(*truth_run.system), rg(*gyro_run.system);
  run(truth_run, {&rt});
  run(gyro_run, {&rg});
  ASSERT_EQ(rt.t().size(), rg.t().size());
  const std::size_t n = rt.t().size();
  // the gyroscopic compensation w x h reads the gyro too: it adds b x h, so Kp e = -Kd b + b x h
  const math::Vec3 bv(b[0], b[1], b[2]);
  math::Vec3 bxh_mean = math::Vec3::Zero();
  {
    const auto hx = rg.series("truth.h_wheels_B.x"), hy = rg.series("truth.h_wheels_B.y"), hz = rg.series("truth.h_wheels_B.z");
    for (std::size_t k = n / 2; k < n; ++k) bxh_mean += bv.cross(math::Vec3(hx[k], hy[k], hz[k])) / static_cast<double>(n - n / 2);
  }
  const math::Vec3 J(120, 100, 80);
  double max_err = 0;
  for (int i = 0; i < 3; ++i) {
    const auto et = rt.series(std::string("pd.error_B.") + "xyz"[i]), eg = rg.series(std::string("pd.error_B.") + "xyz"[i]);
    double mean = 0;
    std::size_t m = 0;
    for (std::size_t k = n / 2; k < n; ++k, ++m) mean += eg[k] - et[k];
    mean /= static_cast<double>(m);
    const double expected = -(2 * xi / nu) * b[i] + bxh_mean[i] / (J[i] * nu * nu);
    EXPECT_NEAR(mean, expected, 0.02 * std::abs(expected)) << "axis " << i;
    std::printf("[measured] adcs_day on a gyro, axis %d: mean offset %.6g rad, closed form %.6g rad (b x h part %.3g)\n", i, mean,
                expected, bxh_mean[i] / (J[i] * nu * nu));
    for (std::size_t k = n / 2; k < n; ++k) max_err = std::max(max_err, std::abs(eg[k]));
  }
  // still holding: every axis within the bias offset plus the truth run's own error
  double max_truth = 0;
  for (int i = 0; i < 3; ++i)
    for (double v : rt.series(std::string("pd.error_B.") + "xyz"[i])) max_truth = std::max(max_truth, std::abs(v));
  std::printf("[measured] adcs_day on a gyro: max |e_i| second half %.4g rad (truth run max %.4g rad)\n", max_err, max_truth);
  EXPECT_LT(max_err, 1e-3);
  EXPECT_LT(max_err, (2 * xi / nu) * 0.3 * kDegPerHour * 1.1 + 0.1 * max_truth + 1e-4);
}

TEST(SensorWiring, ASeedReproducesTheOutputsBitForBitAndAnotherSeedDoesNot) {
  const math::Mat3 M = mounting_toward_sun();
  auto outputs = [&](const std::string& seed) {
    auto r = load(every_sensor(M, seed));
    RowKeeper rows(*r.system);
    run(r, {&rows});
    return rows.series("noisy.rate_S.y");
  };
  const auto a = outputs("seed: 7\n"), b = outputs("seed: 7\n"), c = outputs("seed: 8\n");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);  // bit-identical
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differ += a[k] != c[k];
  EXPECT_GT(differ, a.size() / 2);
  // two systems stepped interleaved in one process give what one alone gives (no shared state)
  auto s1 = load(every_sensor(M, "seed: 7\n")), s2 = load(every_sensor(M, "seed: 7\n")), s3 = load(every_sensor(M, "seed: 7\n"));
  sim::Vector x1 = s1.loaded.job->initial_state(), x2 = x1, x3 = x1;
  for (int k = 0; k < 40; ++k) {
    s1.system->on_sample(0, k, 0.1 * k, x1);
    s2.system->on_sample(0, k, 0.1 * k, x2);
  }
  for (int k = 0; k < 40; ++k) s3.system->on_sample(0, k, 0.1 * k, x3);
  EXPECT_EQ(s1.system->bus(), s3.system->bus());
  EXPECT_EQ(s2.system->bus(), s3.system->bus());
}

}  // namespace
}  // namespace kosmodyn
