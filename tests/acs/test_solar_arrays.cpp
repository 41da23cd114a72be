// Solar arrays in the spacecraft assembly (issue 16): the solar_array state component and the
// solar_array_tracking module (sim/spacecraft/spacecraft_solar_arrays.cpp, docs/solar_arrays.md).
//
// What is checked, each against an expectation that does not come from the assembly itself:
//   * the composite inertia against models::actuators::composite_inertia_B (the library's formula);
//   * the total angular momentum C_IB [(J_B + I_arr(theta)) w + sum b theta' + J_m phi' a + J_f Omega a]
//     conserved to 1e-12 with no external torque while an array with products of inertia, an offset
//     hinge, backlash and a separate flywheel slews on a tumbling bus (a conservation law);
//   * the compensating flywheel (book [7.4-g], digest §1.12, §5 item 17): without it the bus turns
//     at -(J_a - J_m i) theta'/J_tot (H = 0, closed form), with J_m = J_a/i it stays still to the
//     gear's elastic share; a 1 % mistuned flywheel (book §3.2 row 7-7) leaves 1 % of the reaction;
//   * the book's §3.2 rows that apply in the assembly: 1 deg/s through i = 14400 is 2400 rpm of the
//     motor (rows 7-19, 7-21); an orbit-stabilised array tracks at about the orbital rate, 0.06 deg/s
//     (row 7-6); the start-stop efficiency sin(a)/a at a = 6 deg, 0.998173 (row 7-14);
//   * the start-stop logic with the three-field sensor keeps alpha inside its band over an orbit;
//   * bad keys are refused with a message naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/control/solar_array_pointing.hpp"
#include "kosmodyn/models/actuators/solar_array_drive.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

namespace act = models::actuators;
using testing::load;
using testing::RowKeeper;
using testing::scenario_text;
using testing::spacecraft_head;
using math::Mat3;
using math::Vec3;
constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

/// A slew of the array: a rate command of `rate` deg/s from t = 1 s to `stop` s.
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string slew_profile(double rate_deg_s, double stop_s) {
  return "flight_software:\n  - {type: command_profile, name: cmd, unit: rad/s, initial: 0, final: " + num(deg(rate_deg_s)) +
         ", step_time: 1 s, step_times: [" + std::to_string(stop_s) + "], step_values: [0]}\n";
}

std::string array_yaml(const std::string& extra) { return testing::solar_array_entry("cmd.value", extra); }

TEST(SolarArrayAssembly, CompositeInertiaIsTheLibrarysAndTheTotalMomentumIsConservedWhileTheArraySlews) {
  // a tumbling bus (no external torque: high orbit, no gravity gradient), an array with products of
  // inertia, an offset hinge and centre of mass (on the hinge line), backlash, a separate flywheel
  // with its regulator, the motor in its speed loop: every coupling term is exercised
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-13, atol: 1e-15, max_step: 0.05 s}", 30, 0.5, "[1500, 1200, 1000]", "[0, 0, 0]",
                                "[0.01 rad/s, -0.02 rad/s, 0.015 rad/s]") +
                "actuators:\n" +
                array_yaml(", hinge_point: [0.5 m, -0.3 m, 1.2 m], cm_offset: [0, 0, 2.5 m], products_of_inertia: [15, -8, 6], backlash: 4.5 arcmin, "
                           "flywheel_inertia: 0.5, flywheel_gain: 2, motor_friction: 1e-5") +
                slew_profile(0.8, 12.0));
  const auto& sys = *r.system;
  const auto& arr = sys.model().solar_arrays.at(0).params.array;
  const Mat3 J_B = sys.model().base.rigid.J_B;
  RowKeeper keep(sys);
  testing::run(r, {&keep});
  double H0 = 0.0, max_dH = 0.0, max_composite = 0.0, max_theta_dot = 0.0;
  const Vec3 H_start = sys.attitude_momentum_I(keep.x().front());
  H0 = H_start.norm();
  for (const sim::Vector& x : keep.x()) {
    max_dH = std::max(max_dH, (sys.attitude_momentum_I(x) - H_start).norm());
    const auto st = sys.solar_array_state(x, 0);
    max_theta_dot = std::max(max_theta_dot, std::abs(st.theta_dot_rad_s));
    const Mat3 lib = act::composite_inertia_B(J_B, sys.model().base.mass_kg - arr.mass_kg, arr, st.theta_rad);
    max_composite = std::max(max_composite, (J_B + sys.solar_array_inertia_B(x) - lib).norm() / lib.norm());
  }
  ASSERT_GT(max_theta_dot, 0.9 * deg(0.8));  // the array did slew
  EXPECT_LT(max_composite, 1e-14);
  EXPECT_LT(max_dH, 1e-12 * H0);
  std::printf("[ measured ] |dH|/|H| = %.2e over the slew (H = %.3f N m s), composite inertia vs library %.1e\n", max_dH / H0, H0, max_composite);
}

struct BusReaction {
  double bus_rate = 0.0, theta_dot = 0.0, J_total = 0.0, J_a = 0.0, J_m = 0.0;
};
/// A 0.8 deg/s slew of the array about body z on a bus at rest, read at t = 8 s (steady slew).
BusReaction bus_reaction(const std::string& flywheel) {
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14, max_step: 0.05 s}", 8, 0.5, "[1500, 1200, 1000]") + "actuators:\n" +
                array_yaml(flywheel) + slew_profile(0.8, 20.0));
  const auto& sys = *r.system;
  const sim::RunResult res = testing::run(r);
  const auto& p = sys.model().solar_arrays.at(0).params;
  BusReaction b;
  b.bus_rate = sys.body_rate_B(res.x_end).z();
  b.theta_dot = sys.solar_array_state(res.x_end, 0).theta_dot_rad_s;
  b.J_a = act::array_inertia_about_hinge_axis(p.array);
  b.J_total = sys.model().base.rigid.J_B(2, 2) + b.J_a;  // hinge and centre of mass on z: no parallel-axis share about z
  b.J_m = p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2;
  return b;
}

TEST(SolarArrayAssembly, CompensatingFlywheelCancelsTheBusReaction) {
  // H = 0: J_tot w + J_a theta' + J_m phi' = 0 with phi' = N theta' = -i theta' in a steady slew, so
  // w = -(J_a - J_m i) theta'/J_tot: the book's [7.4-b] -J_a theta'/J_tot corrected by the rotor.
  const BusReaction none = bus_reaction("");
  ASSERT_NEAR(none.theta_dot, deg(0.8), 1e-6 * deg(0.8));
  const double expected = -(none.J_a - none.J_m * 14400.0) * none.theta_dot / none.J_total;
  EXPECT_NEAR(none.bus_rate, expected, 1e-6 * std::abs(expected));
  // the shaft flywheel sized to J_a/i (book [7.4-g], rotor included): the bus stays at rest to the
  // windup's rate share J_a w'/J_tot, nil in a steady slew; we ask 1e-6 of the uncompensated rate
  const BusReaction comp = bus_reaction(", compensating_shaft_flywheel: true");
  EXPECT_NEAR(comp.J_m, comp.J_a / 14400.0, 1e-15);
  EXPECT_LT(std::abs(comp.bus_rate), 1e-6 * std::abs(none.bus_rate));
  // tuned to 1 % (book §3.2 row 7-7): 1 % of the array's reaction J_a theta'/J_tot remains
  const BusReaction off = bus_reaction(", shaft_flywheel_inertia: " + num(1.01 * 40.0 / 14400.0 - 1e-3));
  EXPECT_NEAR(off.bus_rate, 0.01 * off.J_a * off.theta_dot / off.J_total, 1e-6 * off.J_a * off.theta_dot / off.J_total);
  std::printf("[ measured ] bus rate: no flywheel %.6e rad/s (closed form %.6e), compensated %.2e, 1 %% off %.6e\n", none.bus_rate, expected,
              comp.bus_rate, off.bus_rate);
}

TEST(SolarArrayAssembly, OneDegreePerSecondThroughTheBooksGearIs2400RpmOfTheMotor) {
  // book §3.2 rows 7-19, 7-21: i = 14400, 1200-2400 rpm give 0.5-1.0 deg/s at the output
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14, max_step: 0.05 s}", 8, 0.5, "[1500, 1200, 1000]") + "actuators:\n" +
                array_yaml("") + slew_profile(1.0, 20.0));
  const sim::RunResult res = testing::run(r);
  const double motor = std::abs(r.system->solar_array_state(res.x_end, 0).motor_rate_rad_s);
  EXPECT_NEAR(motor, 2400.0 * 2.0 * kPi / 60.0, 1e-6 * motor);
  EXPECT_NEAR(act::gear_output_rate_rad_s(2400.0, 14400.0), deg(1.0), 1e-15);
}

TEST(SolarArrayTracking, StartStopKeepsTheMisalignmentInItsBandOverAnOrbitAndTracksAtTheOrbitalRate) {
  // the shipped scenario: small hysteresis, sigma1 = 1 deg, sigma2 = 3 deg, slew 0.5 deg/s, 10 Hz.
  // Band (kinematics): the arrays stop one sample after alpha < sigma1 and coast while the motor
  // brakes (N slew J_m / T_max); they start one sample after alpha > sigma2 and reach the slew rate
  // after the same time: alpha in [sigma1 - slew (T + t_b), sigma2 + w0 (T + t_b)].
  auto r = load(scenario_text("solar_array_tracking.yaml"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto t = keep.t();
  const auto alpha = keep.series("array.misalignment");
  const auto theta = keep.series("array.angle");
  const auto state = keep.series("track.state");
  const double w0 = std::sqrt(3.986004418e14 / std::pow(6378137.0 + 500e3, 3));
  const double T = 0.1, slew = deg(0.5), t_b = 14400.0 * slew * 1e-3 / 0.2;
  double lo = 1e9, hi = -1e9;
  std::size_t i1 = 0, i2 = 0, starts = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] <= 300.0) continue;  // acquisition from theta = 0 (the Sun starts 91 deg away)
    lo = std::min(lo, alpha[i]);
    hi = std::max(hi, alpha[i]);
    if (i > 0 && state[i] == 1.0 && state[i - 1] == 0.0) ++starts;
    if (t[i] <= 1000.0) i1 = i;
    if (t[i] <= 5000.0) i2 = i;
  }
  EXPECT_GT(lo, deg(1.0) - slew * (T + t_b));
  EXPECT_LT(hi, deg(3.0) + w0 * (T + t_b));
  EXPECT_GT(starts, 30u);
  // book §3.2 row 7-6: the array turns at about the orbital rate (0.06 deg/s); over 4000 s the mean
  // differs from w0 by at most the band's width over the interval
  const double mean_rate = (theta[i2] - theta[i1]) / (t[i2] - t[i1]);
  EXPECT_NEAR(mean_rate, w0, (deg(3.0) - deg(1.0) + slew * (T + t_b)) / (t[i2] - t[i1]));
  EXPECT_NEAR(w0 * 180.0 / kPi, 0.06, 0.005);
  std::printf("[ measured ] alpha in [%.4f, %.4f] deg (band [%.4f, %.4f]), %zu sampled starts, mean rate %.5f deg/s (w0 %.5f)\n", lo * 180 / kPi,
              hi * 180 / kPi, (deg(1.0) - slew * (T + t_b)) * 180 / kPi, (deg(3.0) + w0 * (T + t_b)) * 180 / kPi, starts, mean_rate * 180 / kPi,
              w0 * 180 / kPi);
}

TEST(SolarArrayTracking, CommandedStartStopEfficiencyIsSinAOverA) {
  // book §7.5 [3], §3.2 row 7-14: alpha_max = 6 deg gives E = sin a / a = 0.998173 (book 0.9981).
  // The shipped orbit-stabilised scenario with the central computer's logic instead of the sensor's:
  // the Sun turns at w0 about the axis and alpha sweeps [-a, a] linearly; E is the mean of cos alpha
  // over whole cycles (7.2).
  std::string text = testing::solar_array_tracking("run: {t_final: 5680 s, output_interval: 0.5 s}",
                                                  "    law: commanded_start_stop\n    alpha_max: 6 deg\n    back_threshold: 200 deg\n    slew_rate: 0.5 deg/s\n");
  // start with the array on the Sun (no acquisition in this logic): the Sun's angle at t = 0
  text.replace(text.find("    command: track.rate_command"), 0, "    initial_angle: 90.862 deg\n");
  auto r = load(text);
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto t = keep.t();
  const auto alpha = keep.series("track.misalignment");
  const auto state = keep.series("track.state");
  // whole cycles between the first and the last start after 300 s
  std::vector<std::size_t> starts;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > 300.0 && state[i] == 1.0 && state[i - 1] == 0.0) starts.push_back(i);
  ASSERT_GE(starts.size(), 5u);
  double sum = 0.0, dur = 0.0;
  const auto a_true = keep.series("array.misalignment");
  for (std::size_t i = starts.front(); i < starts.back(); ++i) {
    sum += std::cos(a_true[i]) * (t[i + 1] - t[i]);
    dur += t[i + 1] - t[i];
  }
  const double E = sum / dur;
  // the drive's acceleration and coast (t_b = 0.63 s at 0.5 deg/s) overshoot alpha_max by about
  // slew (T + t_b) = 0.3 deg, which moves E by about a x 0.3 deg = 3e-4: the digest's 2e-4 plus that
  EXPECT_NEAR(E, control::start_stop_efficiency(deg(6.0)), 5e-4);
  EXPECT_NEAR(control::start_stop_efficiency(deg(6.0)), 0.9981, 2e-4);
  std::printf("[ measured ] E = %.6f over %zu cycles (sin a / a = %.6f, book 0.9981)\n", E, starts.size() - 1,
              control::start_stop_efficiency(deg(6.0)));
}

TEST(SolarArrayAssembly, KineticPlusGearEnergyIsConservedWhenTheMotorIsIdle) {
  // a second, independent check of the coupled equations: with no motor torque, no friction and no
  // gear damping, T (kinetic_energy: bus, array, rotor) + k windup^2 / 2 is an invariant. The bus
  // tumbles, the array's products of inertia and offset hinge make its gyroscopic terms pump the
  // gear; the windup oscillates at sqrt(k / J_a) ~ 9 rad/s.
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-13, atol: 1e-15, max_step: 0.02 s}", 20, 0.1, "[1500, 1200, 1000]", "[0, 0, 0]",
                                "[0.05 rad/s, -0.04 rad/s, 0.03 rad/s]") +
                "actuators:\n  - {type: solar_array, name: sa, hinge_axis: [0, 0, 1], normal: [1, 0, 0], mass: 80 kg, moments_of_inertia: [700, 670, 40], "
                "products_of_inertia: [15, -8, 6], hinge_point: [0.5 m, -0.3 m, 1.2 m], cm_offset: [0, 0, 2.5 m], gear_ratio: 14400, "
                "gear_stiffness: 3400, rotor_inertia: 1e-3, command_kind: motor_torque, initial_angle: 30 deg}\n");
  const auto& sys = *r.system;
  RowKeeper keep(sys);
  testing::run(r, {&keep});
  const auto T = keep.series("kinetic_energy");
  const auto windup = keep.series("sa.windup");
  double E0 = T[0] + 0.5 * 3400.0 * windup[0] * windup[0], max_dE = 0.0, max_windup = 0.0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    max_dE = std::max(max_dE, std::abs(T[i] + 0.5 * 3400.0 * windup[i] * windup[i] - E0));
    max_windup = std::max(max_windup, std::abs(windup[i]));
  }
  ASSERT_GT(max_windup, 1e-6);  // the gear was pumped
  EXPECT_LT(max_dE, 1e-11 * E0);
  std::printf("[ measured ] |dE|/E = %.2e (E = %.4f J), peak windup %.3e rad\n", max_dE / E0, E0, max_windup);
}

/// The shipped orbit-stabilised scenario with another logic in place of the start-stop one.
std::string with_logic(const std::string& logic) { return testing::solar_array_tracking("", logic); }

TEST(SolarArrayTracking, MirSectorsSlewToEachSectorsMiddleSixteenTimesAnOrbit) {
  // book §7.5 (digest §2.10, §3.2 rows 7-17, 7-18): 16 sectors of 22.5 deg, a slew at 0.8 deg/s to the
  // new sector's middle takes 22.5/0.8 = 28.1 s ("about 30 s"), the next start comes T/16 later
  // (355 s for this 5677 s orbit; the book's "6 min" for Mir's ~92 min)
  auto r = load(with_logic("    law: mir_sectors\n"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto t = keep.t();
  const auto sector = keep.series("track.state");
  const auto theta = keep.series("array.angle");
  const auto target = keep.series("track.target");
  const auto rate = keep.series("array.rate");
  const double T_orbit = 2.0 * kPi * std::sqrt(std::pow(6378137.0 + 500e3, 3) / 3.986004418e14);
  std::vector<double> changes;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (sector[i] != sector[i - 1] && t[i] > 200.0) changes.push_back(t[i]);
  ASSERT_GE(changes.size(), 14u);
  EXPECT_LE(changes.size(), 16u);
  for (std::size_t k = 1; k < changes.size(); ++k) EXPECT_NEAR(changes[k] - changes[k - 1], T_orbit / 16.0, 5.0 + 1e-9);  // 5 s: the output grid
  // after each slew the array stands on the sector's middle; the slew lasts 22.5/0.8 s plus the drive's spin-up
  double worst = 0.0, moving = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < 200.0) continue;
    if (std::abs(rate[i]) < 1e-6) worst = std::max(worst, std::abs(std::remainder(theta[i] - target[i], 2.0 * kPi)));
    if (std::abs(rate[i]) > 1e-4 && t[i] > changes.front() && t[i] < changes.back()) moving += t[i] - t[i - 1];
  }
  // the drive cannot stop in one sample: after the stop the array coasts while the motor brakes at
  // its torque limit, 1/2 v t_b with t_b = N v J_m / T_max (1 s at 0.8 deg/s: 0.4 deg), plus the
  // logic's arrival tolerance (0.05 deg)
  const double v = deg(0.8), t_b = 14400.0 * v * 1e-3 / 0.2;
  EXPECT_LT(worst, 0.5 * v * t_b + deg(0.05));
  const double per_slew = moving / static_cast<double>(changes.size() - 1);
  EXPECT_NEAR(per_slew, 22.5 / 0.8, 5.0);  // on the 5 s grid
  std::printf("[ measured ] %zu sector changes, every %.1f s (T/16 = %.1f s), %.1f s moving per slew, parked within %.4f deg\n", changes.size(),
              (changes.back() - changes.front()) / static_cast<double>(changes.size() - 1), T_orbit / 16.0, per_slew, worst * 180 / kPi);
}

TEST(SolarArrayTracking, ElektroTakesTheNearerPositionFourTimesAnOrbitWithTheSpeedProfile) {
  // book §7.5 (digest §2.11, §3.2 row 7-16): two positions 0 and 90 deg, switched when the Sun is 45
  // deg (+ hysteresis) from the current normal line: 4 turns per turn of the Sun. The turns follow the
  // speed profile (§7.5 Fig. 7.14): creep 0.05 deg/s, 0.05 deg/s^2, 0.5 deg/s, coast 0.1 deg/s^2.
  auto r = load(with_logic("    law: elektro\n    elektro_hysteresis: 2 deg\n    slew_rate: 0.5 deg/s\n"
                           "    speed_profile: {creep_rate: 0.05 deg/s, backlash: 0.01 deg, acceleration: 0.05 deg/s^2, working_rate: 0.5 deg/s,"
                           " coast_deceleration: 0.1 deg/s^2}\n"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto t = keep.t();
  const auto pos = keep.series("track.state");
  const auto theta = keep.series("array.angle");
  const auto target = keep.series("track.target");
  const auto rate = keep.series("array.rate");
  int changes = 0;
  for (std::size_t i = 1; i < t.size(); ++i) changes += pos[i] != pos[i - 1];
  EXPECT_GE(changes, 3);
  EXPECT_LE(changes, 5);
  // at rest the array is on its position, within what the profile's plan and the drive's lag leave
  double worst = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    peak = std::max(peak, std::abs(rate[i]));
    if (std::abs(rate[i]) < 1e-7 && t[i] > 400.0) worst = std::max(worst, std::abs(std::remainder(theta[i] - target[i], 2.0 * kPi)));
  }
  EXPECT_LT(peak, deg(0.5) * 1.01);  // the working rate
  EXPECT_LT(worst, deg(0.5));
  std::printf("[ measured ] %d position changes over the orbit, peak rate %.4f deg/s, parked within %.4f deg\n", changes, peak * 180 / kPi,
              worst * 180 / kPi);
}

TEST(SolarArrayTracking, ContinuousLawsTrackTheSunWithoutSteadyError) {
  // the continuous laws from 90 deg off: the rate law clamp(k alpha + ff) (k = 0.1 1/s) and the PD on
  // the pointing error as a motor torque, kp alpha + kd (ff - theta') over N, sized for the output's
  // effective inertia N^2 J_m = 2.07e5 kg m^2 (the rotor dominates; J_a = 40): w = 0.05 rad/s,
  // zeta = 0.7. With the Sun's rate fed forward (theta* differenced over the period, exact for the
  // uniform pitch motion) and no friction, neither law needs an error to turn at w0: alpha settles to
  // zero, far below the start-stop band (we ask 0.01 deg after 1000 s, about 9 time constants)
  for (const bool pd : {false, true}) {
    std::string text = testing::solar_array_tracking("run: {t_final: 1500 s, output_interval: 5 s}",
                                                    pd ? "    law: continuous\n    kp: 517 N m/rad\n    kd: 14490 N m s/rad\n    rate: \"truth.array_rates[0]\"\n"
                                                       : "    law: continuous\n    gain: 0.1 1/s\n    max_rate: 0.5 deg/s\n");
    if (pd) {
      text.replace(text.find("    command_kind: rate\n"), 22, "    command_kind: motor_torque\n");
      text.replace(text.find("    command: track.rate_command"), 31, "    command: track.torque_command");
    }
    auto r = load(text);
    RowKeeper keep(*r.system);
    testing::run(r, {&keep});
    const auto t = keep.t();
    const auto alpha = keep.series("array.misalignment");
    double late = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > 1000.0) late = std::max(late, std::abs(alpha[i]));
    EXPECT_LT(late, deg(0.01)) << (pd ? "PD" : "rate law");
    std::printf("[ measured ] continuous %s: |alpha| after 1000 s <= %.2e deg (from %.1f deg)\n", pd ? "PD (motor torque)" : "rate law",
                late * 180 / kPi, alpha.front() * 180 / kPi);
  }
}

TEST(SolarArrayLoading, BadKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.1}", 1, 0.5, "[1500, 1200, 1000]");
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what); };
  const std::string fsw = slew_profile(0.5, 5);
  fails_with("actuators:\n" + array_yaml(", cm_offset: [1 m, 0, 0]") + fsw, "cm_offset");
  fails_with("actuators:\n" + array_yaml(", normal: [1, 0, 1]") + fsw, "normal");
  fails_with("actuators:\n  - {type: solar_array, name: sa, mass: 80 kg, moments_of_inertia: [700, 670, 40], rotor_inertia: 1e-3, rate_loop_gain: 0.02}\n",
             "gear_stiffness");
  fails_with("actuators:\n  - {type: solar_array, name: sa, mass: 80 kg, moments_of_inertia: [700, 670, 40], gear_stiffness: 3400, rotor_inertia: 1e-3}\n",
             "rate_loop_gain");
  fails_with("actuators:\n" + array_yaml(", gear_sitffness: 3") + fsw, "gear_sitffness");
  fails_with("actuators:\n" + array_yaml(", flywheel_gain: 2") + fsw, "flywheel_gain");
  const std::string arr = "actuators:\n" + array_yaml("") + "sensors:\n  - {type: truth, name: truth}\n" + fsw;
  fails_with(arr + "  - {type: solar_array_tracking, name: tr, array: sb, law: start_stop, sigma1: 1 deg, sigma2: 3 deg, field_of_view: 30 deg, "
                   "slew_rate: 0.5 deg/s, sun: truth.sun_B, angle: \"truth.array_angles[0]\"}\n",
             "array");
  fails_with(arr + "  - {type: solar_array_tracking, name: tr, array: sa, law: start_stop, sigma1: 3 deg, sigma2: 1 deg, field_of_view: 30 deg, "
                   "slew_rate: 0.5 deg/s, sun: truth.sun_B, angle: \"truth.array_angles[0]\"}\n",
             "sigma1");
  fails_with(arr + "  - {type: solar_array_tracking, name: tr, array: sa, law: start_stop, sigma1: 1 deg, sigma2: 3 deg, field_of_view: 30 deg, "
                   "sun: truth.sun_B, angle: \"truth.array_angles[0]\"}\n",
             "slew_rate");
  fails_with(arr + "  - {type: solar_array_tracking, name: tr, array: sa, law: elektro, slew_rate: 0.5 deg/s, sun: truth.sun_B}\n", "angle");
  fails_with(arr + "  - {type: solar_array_tracking, name: tr, array: sa, law: sideways, slew_rate: 0.5 deg/s, sun: truth.sun_B, "
                   "angle: \"truth.array_angles[0]\"}\n",
             "law");
}

}  // namespace
}  // namespace kosmodyn
