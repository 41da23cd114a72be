// The Sun coordinator in the assembly (issue 13, S9; scenarios/acs/sun_coordinator.yaml): tracking
// within the book's 1' (L665) at the lag the servo's closed form gives for the orbital rate, the
// loss at the shadow's entry and the re-acquisition after its exit at the times the orbit's geometry
// and the slew give, its Sun direction read by the MEKF, bad keys named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0, kArcmin = kDeg / 60.0, kArcsec = kDeg / 3600.0;

using testing::replace_once;

/// The Sun ray's miss distance from the Earth's centre minus R (<= 0: the ray from r along the unit
/// s hits the sphere, the Sun hidden); +1 where the Earth's centre is behind the spacecraft.
double shadow_margin(const Eigen::Vector3d& r, const Eigen::Vector3d& s, double R) {
  const double along = -r.dot(s);  // the Earth centre's distance along the ray
  if (along <= 0.0) return 1.0;
  return (-r - along * s).norm() - R;
}

}  // namespace

// One orbit of the shipped scenario, recorded every 0.5 s up to past the eclipse.
TEST(SunCoordinatorLoop, TracksWithinOneArcminuteLosesTheSunAtTheShadowAndRegainsItAfterTheSlew) {
  std::string text = testing::scenario_text("sun_coordinator.yaml");
  text = replace_once(text, "run: {t_final: 5700 s, output_interval: 5 s}", "run: {t_final: 4600 s, output_interval: 0.5 s}");
  auto r = testing::load(text);
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  const std::vector<double>& t = rows.t();
  const auto mode = rows.series("coord.mode"), valid = rows.series("coord.valid"), err = rows.series("coord.tracking_error");
  const auto o = rows.series("coord.gimbal[0]");
  const auto rx = rows.series("truth.r_I.x"), ry = rows.series("truth.r_I.y"), rz = rows.series("truth.r_I.z");
  const auto sx = rows.series("truth.sun_B.x"), sy = rows.series("truth.sun_B.y"), sz = rows.series("truth.sun_B.z");
  const auto q0 = rows.series("truth.q_BI.q0"), q1 = rows.series("truth.q_BI.q1"), q2 = rows.series("truth.q_BI.q2"), q3 = rows.series("truth.q_BI.q3");
  // the Sun's direction in inertial axes at each row: C_BI^T sun_B
  auto sun_I = [&](std::size_t i) {
    const math::Mat3 C_BI = math::dcm_from_quat(math::Quat(q0[i], q1[i], q2[i], q3[i]).normalized());
    return Eigen::Vector3d(C_BI.transpose() * Eigen::Vector3d(sx[i], sy[i], sz[i]));
  };
  // ---- the shadow's entry and exit from the truth (linear interpolation of the margin between rows)
  const double R_earth = r.system->model().base.environment.body.radius_m;
  double t_in = -1, t_out = -1, prev = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double m = shadow_margin(Eigen::Vector3d(rx[i], ry[i], rz[i]), sun_I(i), R_earth);
    if (i > 0 && prev > 0 && m <= 0 && t_in < 0) t_in = t[i - 1] + (t[i] - t[i - 1]) * prev / (prev - m);
    if (i > 0 && prev <= 0 && m > 0 && t_in > 0 && t_out < 0) t_out = t[i - 1] + (t[i] - t[i - 1]) * prev / (prev - m);
    prev = m;
  }
  ASSERT_GT(t_in, 1000.0);
  ASSERT_GT(t_out, t_in + 1800.0);  // ~35 min of shadow at 500 km with the Sun in the orbit plane
  // ---- tracking: every valid sample within 1' (book L665), at the lag n/K of the orbital rate n
  const double n = std::sqrt(3.986004418e14 / std::pow(Eigen::Vector3d(rx[0], ry[0], rz[0]).norm(), 3));
  const double lag = n / 5.0, step = 1.8 * kDeg / 1620.0;
  double worst = 0, sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (valid[i] != 1.0 || mode[i] != 2.0) continue;
    worst = std::max(worst, err[i]);
    sum += err[i];
    ++count;
  }
  ASSERT_GT(count, 4000);  // 0.5 s rows: ~1760 s before the shadow, ~540 s after
  EXPECT_LT(worst, 1.0 * kArcmin);
  // the error is the lag along the Sun's path, within 2 steps (whole steps) plus the head noise
  // passed by the loop (2'' x sqrt(K T/(2 - K T)) = 0.76'') and the output's 1'' noise and 2'' LSB
  EXPECT_NEAR(sum / count, lag, 2.0 * step);
  EXPECT_LT(worst, lag + 2.0 * step + 3.0 * (0.76 + 1.0) * kArcsec + std::sqrt(2.0) * kArcsec);
  // ---- the loss: the first invalid row after tracking is the first row at or after t_in
  double t_loss = -1, t_capture = -1, t_track = -1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t_loss < 0 && t[i] > 100.0 && valid[i] == 0.0) t_loss = t[i];
    if (t_loss > 0 && t_capture < 0 && t[i] > t_out - 1.0 && mode[i] == 1.0) t_capture = t[i];
    if (t_capture > 0 && t_track < 0 && mode[i] == 2.0) t_track = t[i];
  }
  EXPECT_GE(t_loss, t_in);
  EXPECT_LT(t_loss, t_in + 0.5 + 1e-9);
  // ---- the re-acquisition: at t_out the coarse channel starts a slew at f_max step = 1.11 deg/s
  // toward the Sun, which moves at n about the outer axis; the head (+-2 deg) sees it when the
  // outer angle is within 2 deg of the Sun's (the inner's 1 deg move is shorter)
  std::size_t i_out = 0;
  while (t[i_out] < t_out) ++i_out;
  const double w_max = 1000.0 * step;
  const double d0 = std::abs(o[i_out] - o[i_out + 20]);  // 10 s into the slew: its direction and progress
  EXPECT_NEAR(d0, 10.0 * w_max, 1.0 * w_max);            // the slew runs at the stepper's max rate
  ASSERT_GT(t_capture, t_out);
  // the gimbal moved at w_max from t_out to the capture: its travel against the distance to the Sun
  const double travel = std::abs(o[i_out] - o[static_cast<std::size_t>(std::lround((t_capture - t[0]) / 0.5))]);
  EXPECT_NEAR(travel, w_max * (t_capture - t_out), 2.0 * 0.5 * w_max);
  EXPECT_GT(t_track, t_capture);
  EXPECT_LT(t_track, t_capture + 10.0);  // the capture's transient: 5 samples after a few 1/K
}

// The MEKF reads the coordinator's sun_B like a Sun sensor's: its Sun residuals' NIS is in family
// with R = lsb^2/12 + noise^2 + track_threshold^2/3 (a chi-square(2)-like mean of order 1 or below).
TEST(SunCoordinatorLoop, TheMekfUsesItsSunDirection) {
  std::string text = testing::scenario_text("sun_coordinator.yaml");
  text = replace_once(text, "run: {t_final: 5700 s, output_interval: 5 s}", "run: {t_final: 1000 s, output_interval: 1 s}");
  auto r = testing::load(text);
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  const auto nis = rows.series("mekf.nis_sun"), valid = rows.series("mekf.valid");
  double sum = 0;
  int count = 0;
  for (std::size_t i = 100; i < nis.size(); ++i)
    if (valid[i] == 1.0 && nis[i] > 0.0) {
      sum += nis[i];
      ++count;
    }
  ASSERT_GT(count, 100);
  EXPECT_LT(sum / count, 3.0);
  RecordProperty("mean_nis_sun", std::to_string(sum / count));
}

// The report plots the mode, the gimbal angles and the tracking error with the 1' line.
TEST(SunCoordinatorLoop, TheReportPlotsModeGimbalAnglesAndErrorAgainstOneArcminute) {
  auto r = testing::load(testing::scenario_text("sun_coordinator.yaml"));
  const report::TimeSeries ts = testing::columns_of(*r.system);
  const auto s = report::extract_attitude(ts, nullptr, 10);
  ASSERT_TRUE(s.has_value());
  const report::AttitudePlot* error = testing::plot(*s, "sun_coordinator_error");
  auto names = [&](const std::string& id) { return testing::plot_columns(*s, ts, id); };
  EXPECT_EQ(names("sun_coordinator_mode"), (std::vector<std::string>{"coord.mode"}));
  EXPECT_EQ(names("sun_coordinator_gimbal"), (std::vector<std::string>{"coord.gimbal[0]", "coord.gimbal[1]"}));
  EXPECT_EQ(names("sun_coordinator_error"), (std::vector<std::string>{"coord.tracking_error"}));
  ASSERT_NE(error, nullptr);
  ASSERT_EQ(error->limits.size(), 1u);
  EXPECT_NEAR(error->limits[0].value, 1.0 * kArcmin, 1e-15);
  EXPECT_EQ(error->display_unit, "arcmin");
}

TEST(SunCoordinatorLoop, BadKeysAreNamed) {
  const std::string text = testing::scenario_text("sun_coordinator.yaml");
  auto message = [](const std::string& t) { return testing::load_error(t); };
  const std::string m1 = message(replace_once(text, "loop_gain: 5 1/s", "loop_gain: 50 1/s"));
  EXPECT_NE(m1.find("loop_gain"), std::string::npos) << m1;
  EXPECT_NE(m1.find("below 2 / period"), std::string::npos) << m1;
  const std::string m2 = message(replace_once(text, "inner_max: 10 deg", "inner_max: -20 deg"));
  EXPECT_NE(m2.find("inner_max"), std::string::npos) << m2;
  const std::string m3 = message(replace_once(text, "coarse_lsb: 1 deg", "coarse_lsb: 3 deg"));
  EXPECT_NE(m3.find("coarse_lsb"), std::string::npos) << m3;
  const std::string m4 = message(replace_once(text, "head_half_fov: 2 deg", "head_half_fov: 2 kg"));
  EXPECT_NE(m4.find("head_half_fov"), std::string::npos) << m4;
  const std::string m5 = message(replace_once(text, "sun_sensor: coord", "sun_sensor: nothing"));
  EXPECT_NE(m5.find("sun_coordinator"), std::string::npos) << m5;
}

}  // namespace kosmodyn
