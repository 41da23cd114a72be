// The cable drum's limit switch of a solar array in the assembly (issue 16, book §7.6, digest
// book_ch6_8 §2.13: "a cable drum with a mechanical stop and a limit switch, which reverses the
// arrays when it is reached"), and the loader's refusal of arrays with `variable_mass`.
//
// The shipped start-stop scenario (solar_array_tracking.yaml) with a drum of travel [-200, 200] deg
// and the switch 5 deg inside each end. Expectations from the kinematics, not from the assembly:
// the array tracks at the orbital rate w0 up to the switch at 195 deg; there it turns back at the
// slew rate v and meets the Sun again from the other side after closing 360 deg less the
// misalignment at the trip (alpha in [1, 3] deg, less the sensor's 30 deg field of view at which
// acquisition ends) at v + w0; it never reaches the stop at 200 deg: the coast past the switch is
// at most v (T + t_b) (one sample and the motor's reversal time from the slew speed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::RowKeeper;
using testing::scenario_text;
constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

std::string with_drum(double t_final_s) {
  const std::string anchor = "    command: track.rate_command\n";
  return testing::replace_once(testing::solar_array_tracking("run: {t_final: " + std::to_string(t_final_s) + " s, output_interval: 1 s}"), anchor,
                               anchor + "    cable_drum: {min_angle: -200 deg, max_angle: 200 deg, stop_stiffness: 1000 N m/rad, limit_switch: true, switch_margin: 5 deg}\n");
}

TEST(SolarArrayLimitSwitch, TheDriveReversesAtTheSwitchAndNeverReachesTheMechanicalStop) {
  auto r = load(with_drum(3200.0));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto t = keep.t();
  const auto theta = keep.series("array.angle");
  const auto rate = keep.series("array.rate");
  const auto alpha = keep.series("array.misalignment");
  const auto sw = keep.series("array.limit_switch");
  const double w0 = std::sqrt(3.986004418e14 / std::pow(6378137.0 + 500e3, 3));
  const double T = 0.1, v = deg(0.5), t_b = 14400.0 * v * 1e-3 / 0.2;  // the motor's reversal time from the slew speed
  // the first trip: where the latch goes to -1
  std::size_t i_trip = t.size();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (sw[i] == -1.0 && sw[i - 1] == 0.0) {
      i_trip = i;
      break;
    }
  ASSERT_LT(i_trip, t.size()) << "the switch never tripped";
  EXPECT_EQ(r.system->solar_array_switch_trips(0), 1);
  // tripped at the switch: within one output interval of the array's crossing of 195 deg
  EXPECT_NEAR(theta[i_trip], deg(195.0), 1.0 * v + 1e-9);
  const double theta_max = *std::max_element(theta.begin(), theta.end());
  EXPECT_GE(theta_max, deg(195.0));
  EXPECT_LT(theta_max, deg(195.0) + v * (2 * T + 2 * t_b));  // the coast past the switch
  EXPECT_LT(theta_max, deg(200.0));                           // the mechanical stop is never reached
  // the array runs back at the slew rate a few seconds after the trip
  std::size_t i_back = i_trip;
  while (i_back < t.size() && t[i_back] < t[i_trip] + 10.0) ++i_back;
  EXPECT_NEAR(rate[i_back], -v, 0.02 * v);
  // it meets the Sun from the other side: the field of view (30 deg) lights after closing
  // 360 - 30 - alpha_trip deg at v + w0; the latch has released by then (the logic turned round)
  std::size_t i_fov = i_back;
  while (i_fov < t.size() && !(std::abs(alpha[i_fov]) < deg(30.0) && theta[i_fov] < 0.0)) ++i_fov;
  ASSERT_LT(i_fov, t.size());
  const double expected = t[i_trip] + (2 * kPi - deg(30.0) - alpha[i_trip]) / (v + w0);
  EXPECT_NEAR(t[i_fov], expected, 2 * (T + t_b) + 1.0);
  EXPECT_EQ(sw[i_fov], 0.0);
  // and tracks in its band again at the end, a full turn below the Sun's unwrapped angle: theta + alpha
  // advances at the Sun's rate about the orbit normal, w0 (circular orbit; the Sun's own motion,
  // 1e-2 deg in the interval, and the band, 2 deg, within 3 deg)
  const double unwrapped_end = theta[i_trip] + alpha[i_trip] + w0 * (t.back() - t[i_trip]);
  EXPECT_NEAR(theta.back() + alpha.back(), unwrapped_end - 2 * kPi, deg(3.0));
  EXPECT_GT(alpha.back(), deg(1.0) - v * (T + t_b));
  EXPECT_LT(alpha.back(), deg(3.0) + w0 * (T + t_b));
  std::printf("[ measured ] trip at t = %.1f s, theta %.4f deg; peak theta %.4f deg (stop 200); Sun in view again at %.1f s (expected %.1f)\n",
              t[i_trip], theta[i_trip] * 180 / kPi, theta_max * 180 / kPi, t[i_fov], expected);
}

TEST(SolarArrayLimitSwitch, ASwitchMarginOfHalfTheTravelIsRefused) {
  testing::expect_load_fails(testing::replace_once(with_drum(10.0), "switch_margin: 5 deg", "switch_margin: 200 deg"), "switch_margin");
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(SolarArrayLoading, ArraysWithVariableMassArePlacedTanksAreRefused) {
  // docs/solar_arrays.md: the arrays' composite inertia assumes a constant mass, so a placed tank
  // (issue 14's variable_mass) beside an array is refused, and the message says why
  const std::string text =
      "name: t\nkind: spacecraft\nintegrator: {method: rk4, fixed_step: 0.05 s}\nrun: {t_final: 1 s, output_interval: 0.5 s}\n"
      "constants: modern\norbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
      "spacecraft: {mass: 300 kg, moments_of_inertia: [120, 180, 150]}\nattitude: {reference: inertial, angles: [0, 0, 0], rate: [0, 0, 0]}\n"
      "disturbances: {gravity_gradient: false}\nclock: {base_period: 0.1}\n"
      "actuators:\n"
      "  - {type: propellant_tank, name: ta, propellant: 12 kg, position: [0.5 m, -0.2 m, 0.3 m]}\n"
      "  - {type: thruster, name: a, position: [0.4 m, 0.9 m, -0.3 m], direction: [0, 0, 1], thrust: 10 N, isp: 200 s, tank: ta, command: cmd.value}\n"
      + testing::solar_array_entry("rate.value", "", "") +
      "flight_software:\n  - {type: command_profile, name: cmd, unit: \"1\", initial: 0, final: 0, step_time: 1 s}\n"
      "  - {type: command_profile, name: rate, unit: rad/s, initial: 0, final: 0, step_time: 1 s}\n";
  // the same without the tank's position (an unplaced tank: constant mass properties) loads
  EXPECT_NO_THROW(testing::load(testing::replace_once(text, ", position: [0.5 m, -0.2 m, 0.3 m]", "")));
  testing::expect_load_fails(text, "solar arrays and variable mass properties together are not modelled");
}

}  // namespace
}  // namespace kosmodyn

#include <nlohmann/json.hpp>

namespace kosmodyn {
namespace {

TEST(ThreeMagnetScenario, TheShippedScenarioRunsAndItsBudgetScalesToADay) {
  // scenarios/acs/three_magnet_unloading.yaml shortened to 6000 s. Checked: the module's entry with
  // the file's levels; the budget's per-day energy = energy x 86400/6000 (its definition, 1e-12);
  // the wheels' largest |H| below the 4.96 N m s a day of the disturbance would store and, after the
  // 1000 s acquisition, below H_p + |M| x 1000 s = 0.25 N m s (the torque cannot act while B is along H).
  auto r = testing::load(testing::replace_once(testing::scenario_text("three_magnet_unloading.yaml"), "run: {t_final: 86400 s, output_interval: 30 s}",
                                                "run: {t_final: 6000 s, output_interval: 10 s}"));
  testing::RowKeeper keep(*r.system);
  const sim::RunResult res = testing::run(r, {&keep});
  const nlohmann::json results = testing::results_of(r, res);
  const nlohmann::json& b = results["unloading_budget"];
  EXPECT_NEAR(b["duration_s"].get<double>(), 6000.0, 1e-9);
  const double e = b["magnetorquer_energy_J"].get<double>();
  EXPECT_GT(e, 0.0);
  EXPECT_NEAR(b["magnetorquer_energy_J_per_day"].get<double>(), e * 86400.0 / 6000.0, 1e-12 * e * 14.4);
  bool found = false;
  for (const auto& u : results["unloading"])
    if (u["kind"] == "three_magnet") {
      found = true;
      EXPECT_EQ(u["trigger"], "wheel_momentum");
      EXPECT_DOUBLE_EQ(u["on_level_Nms"].get<double>(), 0.2);
      EXPECT_DOUBLE_EQ(u["off_level_Nms"].get<double>(), 0.1);
    }
  EXPECT_TRUE(found);
  const auto t = keep.t();
  const auto hx = keep.series("h_wheels_B.x"), hy = keep.series("h_wheels_B.y"), hz = keep.series("h_wheels_B.z");
  double late = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 1000.0) late = std::max(late, std::sqrt(hx[i] * hx[i] + hy[i] * hy[i] + hz[i] * hz[i]));
  EXPECT_LT(late, 0.2 + 5e-5 * 1000.0);
  std::printf("[ measured ] three_magnet_unloading over 6000 s: coils %.2f J (%.1f J/day), max |H| after 1000 s %.4f N m s\n", e,
              b["magnetorquer_energy_J_per_day"].get<double>(), late);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(SolarArraySummary, TheSummarysAnglesPowerLostEnergyAndStartsMatchTheTimeseries) {
  // solar_array_tracking.yaml over 3000 s, rows at every 0.1 s tick. summary.json's solar_arrays
  // entry integrates every 0.02 s step by the trapezoid; here, independently, the trapezoid on the
  // rows: the power factor from the array.power_factor signal, and the best a one-axis drive can
  // make from the truth geometry alone, illumination x sqrt(1 - s_z^2) (the normal at theta* is
  // perpendicular to the hinge axis z, cos(sun angle) = |s_perp|), so the energy lost to pointing
  // is S A integral(illum sqrt(1 - s_z^2) - pf). Tolerances: the two quadratures (h^2 f''/12 on
  // smooth signals; the start-stop kinks add at most h x jump per switch): 1e-5 relative for the
  // means, 1e-4 of the lost energy; the angle range to the 0.1 s of motion between rows (0.05 deg);
  // the starts: 0 -> +-1 in the rows' track.state, exactly (the module runs at the 0.1 s tick).
  auto r = testing::load(testing::solar_array_tracking("run: {t_final: 3000 s, output_interval: 0.1 s}"));
  testing::RowKeeper keep(*r.system);
  const sim::RunResult res = testing::run(r, {&keep});
  const nlohmann::json results = testing::results_of(r, res);
  ASSERT_TRUE(results.contains("solar_arrays"));
  const nlohmann::json& a = results["solar_arrays"][0];
  const auto t = keep.t();
  const auto theta = keep.series("array.angle"), pf = keep.series("array.power_factor"), pw = keep.series("array.power");
  const auto sz = keep.series("sun_B.z"), illum = keep.series("illumination"), state = keep.series("track.state");
  const double SA = 120.0 * 20.0;
  double i_pf = 0, i_p = 0, i_best = 0;
  int starts = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double h = 0.5 * (t[i] - t[i - 1]);
    auto best = [&](std::size_t j) { return illum[j] * std::sqrt(1.0 - sz[j] * sz[j]); };
    i_pf += h * (pf[i] + pf[i - 1]);
    i_p += h * (pw[i] + pw[i - 1]);
    i_best += h * SA * (best(i) + best(i - 1));
    if (state[i - 1] == 0.0 && std::abs(state[i]) == 1.0) ++starts;
  }
  const double T = t.back() - t.front();
  EXPECT_NEAR(a["duration_s"].get<double>(), 3000.0, 1e-9);
  EXPECT_NEAR(a["mean_power_factor"].get<double>(), i_pf / T, 1e-5 * i_pf / T);
  EXPECT_NEAR(a["mean_power_W"].get<double>(), i_p / T, 1e-5 * i_p / T);
  EXPECT_NEAR(a["energy_J"].get<double>(), i_p, 1e-5 * i_p);
  const double lost = i_best - i_p;
  EXPECT_GT(lost, 0.0);
  EXPECT_NEAR(a["energy_lost_to_pointing_J"].get<double>(), lost, 1e-4 * lost);
  EXPECT_NEAR(a["angle_min_rad"].get<double>(), *std::min_element(theta.begin(), theta.end()), 0.05 * kPi / 180);
  EXPECT_NEAR(a["angle_max_rad"].get<double>(), *std::max_element(theta.begin(), theta.end()), 0.05 * kPi / 180);
  EXPECT_EQ(a["limit_switch_trips"].get<int>(), 0);
  ASSERT_EQ(results["solar_array_tracking"].size(), 1u);
  EXPECT_NEAR(results["solar_array_tracking"][0]["starts"].get<int>(), starts, 1);
  EXPECT_GT(starts, 20);
  std::printf("[ measured ] summary: pf %.6f (rows %.6f), %.2f W (rows %.2f), lost %.1f J (rows %.1f), theta [%.3f, %.3f] deg, starts %d (rows %d)\n",
              a["mean_power_factor"].get<double>(), i_pf / T, a["mean_power_W"].get<double>(), i_p / T,
              a["energy_lost_to_pointing_J"].get<double>(), lost, a["angle_min_rad"].get<double>() * 180 / kPi,
              a["angle_max_rad"].get<double>() * 180 / kPi, results["solar_array_tracking"][0]["starts"].get<int>(), starts);
}

}  // namespace
}  // namespace kosmodyn
