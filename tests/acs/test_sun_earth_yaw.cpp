// Yaw from the Sun in the nadir hold of the Earth acquisition (issue 13; control/sun_earth_yaw.hpp,
// the `yaw_steering` section of earth_acquisition, scenarios/acs/sun_earth_orientation.yaml): the
// book's Sun-Earth orientation (§1.3 L349, §1.6 L638). Checked: the measured yaw error on built
// geometry; in the loop, the convergence from a yaw offset against the closed-form PD response, the
// steady yaw error against the PD lag of the Sun-Earth reference (the truth geometry from the
// truth state and the simulator's ephemeris, not the sensors), the gate switching at the predicted
// Sun-zenith angle, the gyro hold in eclipse, and the bad keys named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/control/sun_earth_yaw.hpp"
#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Mat3;
using math::Vec3;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

using testing::replace_once;

// Rodrigues: v turned by angle a about the unit axis k.
Vec3 turned(const Vec3& v, const Vec3& k, double a) { return v * std::cos(a) + k.cross(v) * std::sin(a) + k * k.dot(v) * (1.0 - std::cos(a)); }

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(SunEarthYaw, TheMeasuredYawIsTheTurnAboutNadirThatPutsTheAxisInTheSolarMeridian) {
  // Built geometry: n = -y, p = -x; the Sun at zeta from zenith, its horizontal part p turned by
  // psi about n. The function must give psi (to rounding) and eta = pi - zeta, for psi on all four
  // quadrants and a nadir tilted off the body axes; inside the gate it is not usable.
  const Vec3 n0 = -Vec3::UnitY(), p0 = -Vec3::UnitX();
  for (const double tilt : {0.0, 0.3})
    for (const double psi : {-170.0, -95.0, -20.0, 0.0, 7.5, 80.0, 135.0, 179.0})
      for (const double zeta : {15.0, 60.0, 100.0, 160.0}) {
        const Vec3 axis = Vec3(0.2, 0.0, 1.0).normalized();
        const Vec3 n = turned(n0, axis, tilt), p = turned(p0, axis, tilt);  // p stays perpendicular to n
        const Vec3 s = std::cos(zeta * kDeg) * (-n) + std::sin(zeta * kDeg) * turned(p, n, psi * kDeg);
        const control::SunEarthYawMeasurement m = control::sun_earth_yaw_error(p, n, s, 10 * kDeg);
        ASSERT_TRUE(m.usable);
        EXPECT_NEAR(wrap(m.yaw_error_rad - psi * kDeg), 0.0, 1e-12) << psi << " " << zeta;
        EXPECT_NEAR(m.sun_nadir_angle_rad, kPi - zeta * kDeg, 1e-12);
      }
  // the gate: 10 deg from zenith and from nadir, to 1e-9 rad either side
  for (const double zeta : {10.0 * kDeg + 1e-9, 170.0 * kDeg - 1e-9}) {
    const Vec3 s = std::cos(zeta) * Vec3::UnitY() + std::sin(zeta) * (-Vec3::UnitX());
    EXPECT_TRUE(control::sun_earth_yaw_error(p0, n0, s, 10 * kDeg).usable) << zeta / kDeg;
  }
  for (const double zeta : {10.0 * kDeg - 1e-9, 170.0 * kDeg + 1e-9, 0.0, kPi}) {
    const Vec3 s = std::cos(zeta) * Vec3::UnitY() + std::sin(zeta) * (-Vec3::UnitX());
    EXPECT_FALSE(control::sun_earth_yaw_error(p0, n0, s, 10 * kDeg).usable) << zeta / kDeg;
  }
}

// --- in the loop -----------------------------------------------------------------------------

struct Truth {
  std::vector<double> t, yaw_error, sun_zenith, yaw_body, yaw_ref, source, fsw_yaw, occulted;
};

// The truth geometry at every row: the true nadir n = -C_BI r_hat, the true Sun (truth.sun_B: the
// simulator's ephemeris), the body axis p; the true yaw error (angle about n from p_h to s_h), the
// Sun's angle from zenith, and the yaw of p_h and of s_h about n from the orbital frame's along-track
// axis x0 = v_hat (the body's yaw and the Sun-Earth reference's, relative to the orbital frame).
Truth truth_geometry(const testing::RowKeeper& rows, const Vec3& p_B) {
  Truth g;
  g.t = rows.t();
  auto v3 = [&](const std::string& n) { return std::array<std::vector<double>, 3>{rows.series(n + ".x"), rows.series(n + ".y"), rows.series(n + ".z")}; };
  const auto r = v3("truth.r_I"), v = v3("truth.v_I"), sun = v3("truth.sun_B");
  const std::vector<double> q0 = rows.series("truth.q_BI.q0"), q1 = rows.series("truth.q_BI.q1"), q2 = rows.series("truth.q_BI.q2"),
                            q3 = rows.series("truth.q_BI.q3");
  g.source = rows.series("acq.yaw_source");
  g.fsw_yaw = rows.series("acq.yaw_error");
  for (std::size_t i = 0; i < g.t.size(); ++i) {
    const Mat3 C = math::dcm_from_quat(math::Quat(q0[i], q1[i], q2[i], q3[i]));
    const Vec3 r_B = C * Vec3(r[0][i], r[1][i], r[2][i]), v_B = C * Vec3(v[0][i], v[1][i], v[2][i]);
    const Vec3 n = -r_B.normalized(), s = Vec3(sun[0][i], sun[1][i], sun[2][i]).normalized();
    auto horizontal = [&](const Vec3& a) { return Vec3(a - a.dot(n) * n); };
    auto about_n = [&](const Vec3& a, const Vec3& b) { return std::atan2(n.dot(a.cross(b)), a.dot(b)); };
    const Vec3 x0 = horizontal(v_B), p_h = horizontal(p_B), s_h = horizontal(s);
    g.yaw_error.push_back(about_n(p_h, s_h));
    g.sun_zenith.push_back(std::acos(std::clamp(-s.dot(n), -1.0, 1.0)));
    g.yaw_body.push_back(about_n(x0, p_h));
    g.yaw_ref.push_back(about_n(x0, s_h));
    // the Earth's disc (R = 6378137 m) hides the Sun: angle(s, n) below its angular radius, with a
    // 0.5 deg margin for the sensors' own occultation test
    g.occulted.push_back(std::acos(std::clamp(s.dot(n), -1.0, 1.0)) < std::asin(6378137.0 / r_B.norm()) - 0.5 * kDeg ? 1.0 : 0.0);
  }
  return g;
}

// The shipped Sun-Earth scenario without sensor noise or gyro bias, recorded every second.
std::string quiet_sun_earth() {
  std::string s = testing::scenario_text("sun_earth_orientation.yaml");
  s = replace_once(s, "output_interval: 5 s", "output_interval: 1 s");
  s = replace_once(s, "bias: 0.3 deg/h, noise: 0.1 deg/h, lsb: 2e-3 deg/h, ", "");
  s = replace_once(s, "    noise: 1 arcmin\n", "");
  s = replace_once(s, "    noise: 1 arcmin\n", "");
  s = replace_once(s, "accuracy: 0.05 deg", "accuracy: 0 deg");
  return s;
}

TEST(SunEarthYaw, ConvergenceFromAYawOffsetIsTheClosedLoopPdResponse) {
  // The orbit normal at the Sun (polar, raan 90 deg at the March equinox): the Sun-Earth reference
  // is fixed in the orbital frame (the Sun along -z0), so with p = body -z and a 2 deg yaw offset
  // about the vertical the yaw error obeys J psi'' = -K_p psi - K_d psi' with psi'(0) = 0 (the body
  // co-rotates with the orbital frame at t = 0; the gyro's w . n is the yaw rate relative to it):
  //   psi(t) = psi0 e^(-zeta wn t) (cos wd t + zeta wn / wd sin wd t),  wd = wn sqrt(1 - zeta^2).
  // Noise-free sensors at the module's 0.1 s; to 2 % of psi0 over 120 s (the sample-and-hold's delay
  // ~0.05-0.1 s against 1/wn = 10 s, the orbit-rate couplings ~ (w0/wn)^2).
  std::string s = quiet_sun_earth();
  s = replace_once(s, "raan: 6 deg", "raan: 90 deg");
  s = replace_once(s, "true_anomaly: 30 deg", "true_anomaly: 0 deg");
  s = replace_once(s, "angles: [0 deg, 3 deg, 0 deg]", "angles: [0 deg, 2 deg, 0 deg]");
  s = replace_once(s, "t_final: 6500 s", "t_final: 300 s");
  // a narrow sensor on body -z (sensor x on body x, y on -y) and p = -z
  s = replace_once(s, "    half_fov_x: 65 deg\n    half_fov_y: 60 deg\n    mounting: [[0.5735764363510461, 0.8191520442889918, 0], [0, 0, -1], [-0.8191520442889918, 0.5735764363510461, 0]]",
                   "    mounting: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]");
  s = replace_once(s, "axis: [-1, 0, 0]", "axis: [0, 0, -1]");
  auto r = testing::load(s);
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  const Truth g = truth_geometry(rows, -Vec3::UnitZ());
  const double wn = 0.1, zeta = 0.7, wd = wn * std::sqrt(1 - zeta * zeta);
  const double psi0 = g.yaw_error[0];
  // the offset as the truth sees it: 2 deg, less the Sun's ~0.4 deg off the orbit normal at this
  // epoch (14 h before the equinox)
  EXPECT_NEAR(std::abs(psi0), 2.0 * kDeg, 0.5 * kDeg);
  double worst = 0.0;
  for (std::size_t i = 0; i < g.t.size(); ++i) {
    if (g.t[i] > 120.0) break;
    const double t = g.t[i];
    const double expected = psi0 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(g.yaw_error[i] - expected));
    EXPECT_EQ(std::lround(g.source[i]), 1) << t;
  }
  EXPECT_LT(worst, 0.02 * std::abs(psi0));
  std::printf("[measured] yaw offset %.4f deg: worst deviation from the closed-form PD response %.5f deg (%.2f %% of psi0)\n", psi0 / kDeg,
              worst / kDeg, 100 * worst / std::abs(psi0));
}

// One run of the quiet Sun-Earth scenario for the next tests.
struct SunEarthRun {
  Truth g;
  SunEarthRun() {
    auto r = testing::load(quiet_sun_earth());
    testing::RowKeeper rows(*r.system);
    testing::run(r, {&rows});
    g = truth_geometry(rows, -Vec3::UnitX());
  }
};
const SunEarthRun& sun_earth_run() {
  static const SunEarthRun run;
  return run;
}

TEST(SunEarthYaw, SteadyYawErrorIsThePdLagOfTheSunEarthReference) {
  // The Sun-Earth reference psi_ref (yaw of the Sun's horizontal projection from x0 = v_hat, truth)
  // turns over the orbit; the loop J psi'' = K_p (psi_ref - psi) - K_d psi' leaves the error
  // x = psi_ref - psi of  x'' + 2 zeta wn x' + wn^2 x = psi_ref'' + 2 zeta wn psi_ref', whose
  // quasi-steady solution is the series x = a1 psi_ref' + a2 psi_ref'' + a3 psi_ref''' with
  //   a1 = 2 zeta / wn,  a2 = (1 - 4 zeta^2) / wn^2,  a3 = -(2 zeta wn a2 + a1) / wn^2.
  // psi_ref's derivatives by central differences of the truth over 1 s rows. Checked where the Sun
  // has been measured for 200 s (the transient of the last switch has died, e^(-zeta wn 200) ~ 1e-6)
  // and the Sun is 25 deg or more from zenith; to 3e-4 rad + 5 % (the next term of the series and the
  // differences). Also the flight software's measured yaw error against the truth's, noise-free, to
  // 1e-4 rad (the chord horizon sensor's own geometry).
  const Truth& g = sun_earth_run().g;
  const double wn = 0.1, zeta = 0.7;
  const double a1 = 2 * zeta / wn, a2 = (1 - 4 * zeta * zeta) / (wn * wn), a3 = -(2 * zeta * wn * a2 + a1) / (wn * wn);
  int checked = 0;
  double worst = 0.0, largest_lag = 0.0, worst_meas = 0.0;
  double since = 0.0;
  for (std::size_t i = 2; i + 2 < g.t.size(); ++i) {
    since = std::lround(g.source[i]) == 1 ? since + (g.t[i] - g.t[i - 1]) : 0.0;
    if (since < 200.0 || g.sun_zenith[i] < 25 * kDeg) continue;
    const double h = g.t[i + 1] - g.t[i];
    if (std::abs(h - 1.0) > 1e-6 || std::abs(g.t[i + 2] - g.t[i - 2] - 4.0) > 1e-6) continue;  // 1 s rows only (not the final row)
    const double d1 = wrap(g.yaw_ref[i + 1] - g.yaw_ref[i - 1]) / (2 * h);
    const double d2 = wrap(g.yaw_ref[i + 1] - 2 * g.yaw_ref[i] + g.yaw_ref[i - 1]) / (h * h);
    const double d3 = (wrap(g.yaw_ref[i + 2] - g.yaw_ref[i - 2]) - 2 * wrap(g.yaw_ref[i + 1] - g.yaw_ref[i - 1])) / (2 * h * h * h);
    const double expected = a1 * d1 + a2 * d2 + a3 * d3;
    const double err = std::abs(g.yaw_error[i] - expected);
    EXPECT_LT(err, 3e-4 + 0.05 * std::abs(expected)) << g.t[i] << " expected " << expected << " truth " << g.yaw_error[i];
    worst = std::max(worst, err);
    largest_lag = std::max(largest_lag, std::abs(expected));
    worst_meas = std::max(worst_meas, std::abs(wrap(g.fsw_yaw[i] - g.yaw_error[i])));
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(largest_lag, 1e-3);  // the lag is not a trivial zero
  EXPECT_LT(worst_meas, 1e-4);
  std::printf("[measured] %d rows: largest predicted lag %.4f deg, worst |truth - series| %.5f deg, worst |measured - truth| %.2e rad\n", checked,
              largest_lag / kDeg, worst / kDeg, worst_meas);
}

TEST(SunEarthYaw, TheGateSwitchesToTheGyroHoldAtThePredictedSunZenithAngleAndHoldsInEclipse) {
  // The yaw source (1 Sun, 2 gyro hold) must turn to 2 where the true Sun-zenith angle falls below
  // the 10 deg gate (predicted by interpolating the truth's angle between rows) and back to 1 where it
  // rises above it again: each within one 1 s row of the prediction (the module decides at 0.1 s on
  // the measured angle; noise-free the measured and true angles differ by < 1e-4 rad, 0.1 s of the
  // angle's rate ~ w0). In eclipse (Sun sensor invalid) the source is 2 and the body's yaw relative
  // to the orbital frame stays within 0.05 deg of its value at the eclipse entry (no gyro bias here;
  // the hold's PD against the gravity gradient and the couplings).
  const Truth& g = sun_earth_run().g;
  const double gate = 10 * kDeg;
  std::vector<double> predicted_in, predicted_out, switched_in, switched_out;
  for (std::size_t i = 1; i < g.t.size(); ++i) {
    const double z0 = g.sun_zenith[i - 1], z1 = g.sun_zenith[i];
    if ((z0 - gate) * (z1 - gate) < 0) {
      const double tc = g.t[i - 1] + (gate - z0) / (z1 - z0) * (g.t[i] - g.t[i - 1]);
      (z1 < gate ? predicted_in : predicted_out).push_back(tc);
    }
    const long s0 = std::lround(g.source[i - 1]), s1 = std::lround(g.source[i]);
    if (g.sun_zenith[i] < 60 * kDeg && s0 == 1 && s1 == 2) switched_in.push_back(g.t[i]);
    if (g.sun_zenith[i] < 60 * kDeg && s0 == 2 && s1 == 1) switched_out.push_back(g.t[i]);
  }
  ASSERT_EQ(predicted_in.size(), 1u);
  ASSERT_EQ(predicted_out.size(), 1u);
  ASSERT_EQ(switched_in.size(), 1u);
  ASSERT_EQ(switched_out.size(), 1u);
  EXPECT_GE(switched_in[0], predicted_in[0] - 0.2);
  EXPECT_LE(switched_in[0], predicted_in[0] + 1.0 + 0.2);
  EXPECT_GE(switched_out[0], predicted_out[0] - 0.2);
  EXPECT_LE(switched_out[0], predicted_out[0] + 1.0 + 0.2);
  // eclipse (the truth's occultation): the source is the gyro hold throughout, and from 150 s after
  // the entry (the PD's transient to the held target, e^(-zeta wn 150) ~ 3e-5) the body's yaw
  // relative to the orbital frame stays at the reference's yaw of the last lit row
  std::size_t e0 = 0, e1 = 0;
  for (std::size_t i = 1; i < g.t.size(); ++i) {
    if (g.occulted[i - 1] < 0.5 && g.occulted[i] > 0.5 && e0 == 0) e0 = i;
    if (e0 != 0 && g.occulted[i - 1] > 0.5 && g.occulted[i] < 0.5 && e1 == 0) e1 = i - 1;
  }
  ASSERT_GT(e1, e0 + 1500);  // a ~35 min eclipse
  double drift = 0.0;
  for (std::size_t i = e0; i <= e1; ++i) {
    EXPECT_EQ(std::lround(g.source[i]), 2) << g.t[i];
    if (g.t[i] > g.t[e0] + 150.0) drift = std::max(drift, std::abs(wrap(g.yaw_body[i] - g.yaw_ref[e0 - 1])));
  }
  EXPECT_LT(drift, 0.05 * kDeg);
  std::printf("[measured] gate in predicted %.2f s switched %.2f s; out predicted %.2f s switched %.2f s; eclipse %.0f-%.0f s yaw drift %.2e deg\n",
              predicted_in[0], switched_in[0], predicted_out[0], switched_out[0], g.t[e0], g.t[e1], drift / kDeg);
}

TEST(SunEarthYaw, TheReportPlotsTheYawErrorAndItsSource) {
  // report/attitude.cpp's rule: a <name>.yaw_source column brings the plots of <name>.yaw_error with
  // <name>.sun_nadir_angle, and of the source; without yaw_steering (earth_acquisition.yaml) neither
  auto plot_columns = [](const std::string& file, const std::string& id) {
    auto r = testing::load(testing::scenario_text(file));
    const report::TimeSeries ts = testing::columns_of(*r.system);
    const auto s = report::extract_attitude(ts, nullptr, 10);
    return s ? testing::plot_columns(*s, ts, id) : std::vector<std::string>();
  };
  EXPECT_EQ(plot_columns("sun_earth_orientation.yaml", "acquisition_yaw"), (std::vector<std::string>{"acq.yaw_error", "acq.sun_nadir_angle"}));
  EXPECT_EQ(plot_columns("sun_earth_orientation.yaml", "acquisition_yaw_source"), (std::vector<std::string>{"acq.yaw_source"}));
  EXPECT_TRUE(plot_columns("earth_acquisition.yaml", "acquisition_yaw").empty());
}

TEST(SunEarthYaw, BadKeysAreRefusedNamingTheKey) {
  auto fails_with = [](const std::string& text, const std::string& what1, const std::string& what2) {
    testing::expect_load_fails_with_all(text, {what1, what2});
  };
  const std::string s = testing::scenario_text("sun_earth_orientation.yaml");
  fails_with(replace_once(s, "axis: [-1, 0, 0]", "axis: [-1, 1, 0]"), "axis", "perpendicular");
  fails_with(replace_once(s, "axis: [-1, 0, 0]", "axis: [0, 0, 0]"), "axis", "non-zero");
  fails_with(replace_once(s, "gate: 10 deg", "gate: 95 deg"), "gate", "");
  fails_with(replace_once(s, "gate: 10 deg", "gate: 0 deg"), "gate", "");
  fails_with(replace_once(s, "yaw_error_limit: 20 deg", "yaw_error_limit: -1 deg"), "yaw_error_limit", "");
  fails_with(replace_once(s, "sun_sensors: [sun, sun_fwd]", "sun_sensors: [sun, nosuch]"), "sun_sensors", "'nosuch'");
  fails_with(replace_once(s, "sun_sensors: [sun, sun_fwd]", "sun_sensors: []"), "sun_sensors", "1 to 4");
  fails_with(replace_once(s, "gate: 10 deg", "gate: 10 deg\n      gain: 3"), "gain", "");
  fails_with(replace_once(s, "initial_mode: nadir_hold", "initial_mode: hold"), "initial_mode", "nadir_hold");
}

}  // namespace
}  // namespace kosmodyn
