// The Earth-acquisition mode logic in the loop (issue 13; control/earth_acquisition.hpp,
// scenarios/acs/earth_acquisition.yaml): the phases in order at times the geometry bounds, the
// final nadir error against the horizon sensor's noise, the bad keys named, the mode recorded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "kosmodyn/control/earth_acquisition.hpp"
#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

using testing::replace_once;

/// First output time at which the mode is `m` (-1: never).
double first_time(const std::vector<double>& t, const std::vector<double>& mode, int m) {
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::lround(mode[i]) == m) return t[i];
  return -1.0;
}

TEST(EarthAcquisition, PhasesOccurInOrderWithinTheSearchPeriodsAndEndNadirPointed) {
  auto r = testing::load(testing::scenario_text("earth_acquisition.yaml"));
  testing::RowKeeper rows(*r.system);
  testing::run(r, {&rows});
  const std::vector<double>& t = rows.t();
  const std::vector<double> mode = rows.series("acq.mode");
  // the mode never goes back (no Sun lost in this geometry) and reaches every phase
  for (std::size_t i = 1; i < mode.size(); ++i) EXPECT_GE(mode[i], mode[i - 1]) << "t = " << t[i];
  const double t1 = first_time(t, mode, 1), t2 = first_time(t, mode, 2), t3 = first_time(t, mode, 3), t4 = first_time(t, mode, 4);
  ASSERT_GT(t1, 0.0);
  ASSERT_GT(t2, t1);
  ASSERT_GT(t3, t2);
  ASSERT_GT(t4, t3);
  // damping: |J w0| = |(120, 100, 80) . (1, -0.8, 0.6) deg/s| = 2.45 N m s at max_torque 0.05 N m takes
  // >= 49 s; the wheels' 0.1 N m do not limit it; 2x for the direction changes of the limited torque
  EXPECT_GE(t1, 45.0);
  EXPECT_LE(t1, 2.0 * 49.0 + 5.0);
  // Sun search: within two turns 2 (2 pi / 0.5 deg/s) = 1440 s (the second about a x b), plus the
  // rate loop's spin-up to 0.5 deg/s (J w_s / M = 120 x 8.7e-3 / 0.05 = 21 s)
  EXPECT_LE(t2 - t1, 1440.0 + 30.0);
  // Earth search: the horizon boresight sweeps the cone of 90 deg about the Sun line, and nadir is at
  // 90 deg from the Sun (the orbit normal points at it): one turn 2 pi / 0.5 deg/s = 720 s plus spin-up
  EXPECT_LE(t4 - t3, 720.0 + 30.0);
  // the end: true nadir error of the horizon boresight (body -y) over the last 1000 s, against the
  // sensor's sigma = 0.05 deg per axis (roll, pitch): the measured nadir's error has rms sigma sqrt 2 =
  // 0.071 deg per sample; the loop of bandwidth 0.1 rad/s at a 0.5 s sample averages it (and the
  // integral takes the orbital-rate and gravity-gradient offsets), so the true error's rms is below
  // sigma sqrt 2 and its largest value below 3 sigma sqrt 2 = 0.21 deg
  const std::vector<double> q0 = rows.series("truth.q_BI.q0"), q1 = rows.series("truth.q_BI.q1"), q2 = rows.series("truth.q_BI.q2"),
                            q3 = rows.series("truth.q_BI.q3");
  const std::vector<double> rx = rows.series("truth.r_I.x"), ry = rows.series("truth.r_I.y"), rz = rows.series("truth.r_I.z");
  double worst = 0.0, sum2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t.back() - 1000.0) continue;
    const math::Mat3 C = math::dcm_from_quat(math::Quat(q0[i], q1[i], q2[i], q3[i]));
    const math::Vec3 nadir_B = -(C * math::Vec3(rx[i], ry[i], rz[i])).normalized();
    const double e = std::acos(std::clamp(-nadir_B.y(), -1.0, 1.0));
    worst = std::max(worst, e);
    sum2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_LT(worst, 3.0 * std::sqrt(2.0) * 0.05 * kDeg) << worst / kDeg << " deg";
  EXPECT_LT(std::sqrt(sum2 / n), std::sqrt(2.0) * 0.05 * kDeg) << std::sqrt(sum2 / n) / kDeg << " deg";
  std::printf("phases at %.1f %.1f %.1f %.1f s; last 1000 s nadir error max %.4f deg rms %.4f deg\n", t1, t2, t3, t4, worst / kDeg,
              std::sqrt(sum2 / n) / kDeg);
}

// ---- the law alone (control/earth_acquisition.hpp) ----

control::EarthAcquisitionParams law_params() {
  control::EarthAcquisitionParams p;
  p.kp_Nm_rad = math::Vec3(1.2, 1.0, 0.8);
  p.kd_Nms_rad = math::Vec3(16.8, 14.0, 11.2);
  p.ki_Nm_rad_s = p.kp_Nm_rad / 200.0;
  p.max_torque_Nm = 0.05;
  p.sun_axis_B = math::Vec3::UnitX();
  p.nadir_axis_B = -math::Vec3::UnitY();
  p.search_axis_B = -math::Vec3::UnitZ();
  p.damped_rate_rad_s = 0.1 * kDeg;
  p.sun_search_rate_rad_s = 0.5 * kDeg;
  p.capture_angle_rad = 2 * kDeg;
  p.settled_rate_rad_s = 0.05 * kDeg;
  p.earth_search_rate_rad_s = 0.5 * kDeg;
  return p;
}

TEST(EarthAcquisitionLaw, TransitionsAtSamplesSearchAxisSwitchAfterOneTurnAndTorqueLimit) {
  const control::EarthAcquisitionParams p = law_params();
  control::EarthAcquisitionState s;
  control::EarthAcquisitionInputs in;
  // damping: u = -K_d w, scaled to |u| = 0.05 N m along -K_d w
  in.rate_B = math::Vec3(1, -0.8, 0.6) * kDeg;
  control::EarthAcquisitionOutput o = control::earth_acquisition_step(p, s, in, 0.0);
  EXPECT_EQ(o.mode, control::AcquisitionMode::RateDamping);
  const math::Vec3 u0 = -p.kd_Nms_rad.cwiseProduct(in.rate_B);
  EXPECT_NEAR(o.torque_B.norm(), 0.05, 1e-15);
  EXPECT_NEAR(o.torque_B.normalized().dot(u0.normalized()), 1.0, 1e-15);
  // below damped_rate: Sun search from this sample, about a = -z: u = -K_d (w - w_s a) at w = 0
  in.rate_B = math::Vec3(0.05, 0, 0) * kDeg;
  o = control::earth_acquisition_step(p, s, in, 10.0);
  ASSERT_EQ(o.mode, control::AcquisitionMode::SunSearch);
  in.rate_B.setZero();
  const double turn = 2 * 3.14159265358979323846 / p.sun_search_rate_rad_s;  // 720 s
  o = control::earth_acquisition_step(p, s, in, 10.0 + turn - 0.1);
  // -K_d,z w_s = -0.0978 N m > 0.05 N m: scaled to the limit
  EXPECT_NEAR(p.kd_Nms_rad.z() * p.sun_search_rate_rad_s, 0.0977384, 1e-7);
  EXPECT_NEAR(o.torque_B.z(), -0.05, 1e-15);
  EXPECT_NEAR(o.torque_B.normalized().z(), -1.0, 1e-15);
  // after one full turn: about a x b = -z x x = -y
  o = control::earth_acquisition_step(p, s, in, 10.0 + turn + 0.1);
  EXPECT_NEAR(o.torque_B.normalized().y(), -1.0, 1e-15);
  // presence without a valid two-axis output does not end the search; with it, Sun pointing
  in.sun_present = true;
  o = control::earth_acquisition_step(p, s, in, 800.0);
  EXPECT_EQ(o.mode, control::AcquisitionMode::SunSearch);
  in.sun_valid = true;
  in.sun_B = math::Vec3(std::cos(5 * kDeg), std::sin(5 * kDeg), 0);
  o = control::earth_acquisition_step(p, s, in, 800.5);
  ASSERT_EQ(o.mode, control::AcquisitionMode::SunPointing);
  EXPECT_NEAR(o.sun_error_rad, 5 * kDeg, 1e-12);
  // K_p (b x s) = 1.0 ... about z: 0.8 sin 5 deg = 0.0697 > 0.05 (scaled)
  EXPECT_NEAR(o.torque_B.normalized().z(), 1.0, 1e-12);
  // within the capture angle but still turning: stays
  in.sun_B = math::Vec3(std::cos(1 * kDeg), std::sin(1 * kDeg), 0);
  in.rate_B = math::Vec3(0, 0, 0.1 * kDeg);
  EXPECT_EQ(control::earth_acquisition_step(p, s, in, 801.0).mode, control::AcquisitionMode::SunPointing);
  in.rate_B.setZero();
  o = control::earth_acquisition_step(p, s, in, 801.5);
  ASSERT_EQ(o.mode, control::AcquisitionMode::EarthSearch);
  // Earth present and valid: nadir hold; the Sun lost before it: back to the search
  in.earth_present = true;
  in.horizon_valid = true;
  in.nadir_B = math::Vec3(0, -std::cos(0.5 * kDeg), std::sin(0.5 * kDeg));
  o = control::earth_acquisition_step(p, s, in, 802.0);
  ASSERT_EQ(o.mode, control::AcquisitionMode::NadirHold);
  EXPECT_NEAR(o.nadir_error_rad, 0.5 * kDeg, 1e-12);
  // u = K_p (d x n) (integral still zero, w = 0): d x n = (-y) x n = (-sin 0.5 deg, 0, 0)
  EXPECT_NEAR(o.torque_B.x(), -1.2 * std::sin(0.5 * kDeg), 1e-15);
  EXPECT_NEAR(o.torque_B.y(), 0.0, 1e-15);
  // the next sample 0.5 s later adds K_i e dt
  o = control::earth_acquisition_step(p, s, in, 802.5);
  EXPECT_NEAR(o.torque_B.x(), -1.2 * std::sin(0.5 * kDeg) * (1.0 + 0.5 / 200.0), 1e-15);
  // bad parameters are named
  control::EarthAcquisitionParams bad = p;
  bad.search_axis_B = math::Vec3::UnitX();
  try {
    control::validate(bad);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("search axis"), std::string::npos);
  }
}

TEST(EarthAcquisition, BadKeysAreNamed) {
  const std::string base = testing::scenario_text("earth_acquisition.yaml");
  auto message = [&](const std::string& from, const std::string& to) { return testing::load_error(replace_once(base, from, to)); };
  EXPECT_NE(message("    gyro: gyro\n", "    gyro: gyr\n").find("a 3-axis rate_gyro"), std::string::npos);
  EXPECT_NE(message("    sun_sensor: sun\n", "    sun_sensor: horizon\n").find("sun_sensor_two_axis"), std::string::npos);
  EXPECT_NE(message("    horizon_sensor: horizon\n", "    horizon_sensor: sun\n").find("a horizon_sensor"), std::string::npos);
  EXPECT_NE(message("    damping: 0.7\n", "    damping: 0.7\n    search_axis: [2, 0, 0]\n").find("not along the Sun sensor's boresight"),
            std::string::npos);
  EXPECT_NE(message("    max_torque: 0.05 N m\n", "    max_torque: -1 N m\n").find("max_torque"), std::string::npos);
  EXPECT_NE(message("    damping: 0.7\n", "    dampng: 0.7\n").find("dampng"), std::string::npos);
}

TEST(EarthAcquisition, TheReportPlotsTheModeAndTheMeasuredErrors) {
  auto r = testing::load(testing::scenario_text("earth_acquisition.yaml"));
  const report::TimeSeries ts = testing::columns_of(*r.system);
  const auto s = report::extract_attitude(ts, nullptr, 10);
  ASSERT_TRUE(s.has_value());
  auto names = [&](const std::string& id) { return testing::plot_columns(*s, ts, id); };
  // the module's mode only (the wheels' .mode columns have no .nadir_error beside them)
  EXPECT_EQ(names("acquisition_mode"), (std::vector<std::string>{"acq.mode"}));
  EXPECT_EQ(names("acquisition_errors"), (std::vector<std::string>{"acq.sun_error", "acq.nadir_error"}));
}

}  // namespace
}  // namespace kosmodyn
