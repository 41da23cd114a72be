// The spacecraft kind's loader: wiring by name refused with file:line:key for every class of
// mistake the issue names, and the assembly's hot paths free of allocation.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::spacecraft_head;

const std::string kHead = spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[10, 20, 30]");
const std::string kWheel = "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: pd.torque}\n";
const std::string kWheels3 =
    "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: pd.torque}\n"
    "  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.01}\n  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.01}\n";
const std::string kTruth = "sensors: [{type: truth, name: truth}]\n";
const std::string kPd = "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.w_B}\n";

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

/// Allocations while the hot paths run at ticks first .. last - 1 (testing::HotPaths::step), the
/// counter armed around them only.
long allocations_over(testing::HotPaths& p, int first, int last, bool events, bool outputs) {
  g_allocations = 0;
  g_armed = true;
  p.step(first, last, events, outputs);
  g_armed = false;
  return g_allocations.load();
}

TEST(SpacecraftLoading, AWellWiredScenarioLoads) { EXPECT_NO_THROW(load(kHead + kWheel + kTruth + kPd)); }

TEST(SpacecraftLoading, UnknownNameIsRefusedWithASuggestion) {
  const std::string e = error_of(kHead + kWheel + kTruth +
                                 "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truht.q_BI, rate: truth.w_B}\n");
  EXPECT_NE(e.find("test.yaml:15: flight_software[0].attitude"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'truth'"), std::string::npos) << e;
}

TEST(SpacecraftLoading, UnknownPortListsThePorts) {
  const std::string e = error_of(kHead + kWheel + kTruth +
                                 "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q, rate: truth.w_B}\n");
  EXPECT_NE(e.find("one of truth.q_BI, truth.w_B"), std::string::npos) << e;
}

TEST(SpacecraftLoading, UnitAndFrameMismatchesAreRefused) {
  const std::string unit = error_of(kHead + kWheel + kTruth +
                                    "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.h_wheels_B}\n");
  EXPECT_NE(unit.find("flight_software[0].rate: expected a signal in rad/s"), std::string::npos) << unit;
  EXPECT_NE(unit.find("in N m s"), std::string::npos) << unit;
  // a wheel speed list has no frame: it cannot stand for a body rate
  const std::string frame = error_of(kHead + kWheel + kTruth +
                                     "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI,"
                                     " rate: truth.wheel_speed}\n");
  EXPECT_NE(frame.find("expected a signal of 3 value(s)"), std::string::npos) << frame;
  const std::string frame2 = error_of(kHead + kWheel + kTruth +
                                      "flight_software:\n  - {type: attitude_pd, name: pd2, reference: inertial, kp: [1, 1, 1], kd: [1, 1, 1],"
                                      " attitude: truth.q_BI, rate: truth.sun_B}\n" +
                                      "  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.w_B}\n");
  EXPECT_NE(frame2.find("expected a signal in rad/s"), std::string::npos) << frame2;
  const std::string frame3 = error_of(kHead + kWheels3 + kTruth +
                                      "flight_software:\n  - {type: attitude_pd, name: pd2, reference: orbital_book_a, kp: [1, 1, 1], kd: [1, 1, 1],"
                                      " attitude: truth.q_BI, rate: truth.w_B, position: truth.r_I, velocity: truth.v_I}\n"
                                      "  - {type: wheel_distribution, name: d, wheels: [rw, rwy, rwz], torque: truth.h_wheels_B}\n" +
                                      "  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.w_B}\n");
  EXPECT_NE(frame3.find("torque: expected a signal in N m"), std::string::npos) << frame3;
}

TEST(SpacecraftLoading, UnwiredRequiredInputIsRefused) {
  const std::string e = error_of(kHead + kWheel + kTruth + "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI}\n");
  EXPECT_NE(e.find("flight_software[0]: expected an input `rate` wired to a signal"), std::string::npos) << e;
}

TEST(SpacecraftLoading, InputWrittenTwiceIsRefused) {
  const std::string e = error_of(kHead + kWheel + kTruth +
                                 "flight_software:\n  - type: axis_pd\n    name: pd\n    axis: x\n    k1: 1\n    k2: 10\n"
                                 "    attitude: truth.q_BI\n    rate: truth.w_B\n    rate: truth.w_B\n");
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("rate"), std::string::npos) << e;
}

TEST(SpacecraftLoading, ReadingALaterModuleNeedsADeclaredDelay) {
  const std::string order = "flight_software:\n"
                            "  - {type: wheel_distribution, name: d, wheels: [rw, rwy, rwz], torque: pd2.torque_B}\n"
                            "  - {type: attitude_pd, name: pd2, reference: inertial, kp: [1, 1, 1], kd: [1, 1, 1], attitude: truth.q_BI, rate: truth.w_B}\n"
                            "  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.w_B}\n";
  const std::string e = error_of(kHead + kWheels3 + kTruth + order);
  EXPECT_NE(e.find("flight_software[0].torque: expected a signal computed earlier in the tick"), std::string::npos) << e;
  EXPECT_NE(e.find("later in the tick"), std::string::npos) << e;
  std::string delayed = order;
  delayed.replace(delayed.find("torque: pd2.torque_B"), 20, "torque: {signal: pd2.torque_B, delay: one_tick}");
  EXPECT_NO_THROW(load(kHead + kWheels3 + kTruth + delayed));
}

TEST(SpacecraftLoading, PeriodMustBeAMultipleOfTheBaseClock) {
  const std::string e = error_of(kHead + kWheel + "sensors: [{type: truth, name: truth, period: 0.25 s}]\n" + kPd);
  EXPECT_NE(e.find("sensors[0].period: expected a whole multiple of clock.base_period = 0.1 s"), std::string::npos) << e;
  EXPECT_NO_THROW(load(kHead + kWheel + "sensors: [{type: truth, name: truth, period: 0.3 s}]\n" + kPd));
}

TEST(SpacecraftLoading, DuplicateNamesAndUnknownTypesAreRefused) {
  const std::string e = error_of(kHead + kWheel + "sensors: [{type: truth, name: rw}]\n" + kPd);
  EXPECT_NE(e.find("sensors[0].name: expected a name used once"), std::string::npos) << e;
  const std::string t = error_of(kHead + "actuators:\n  - {type: reaction_wheal, name: rw, axis: [1, 0, 0], inertia: 0.01}\n");
  EXPECT_NE(t.find("actuators[0].type"), std::string::npos) << t;
  EXPECT_NE(t.find("reaction_wheel"), std::string::npos) << t;
  const std::string k = error_of(kHead + "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, intertia: 2}\n");
  EXPECT_NE(k.find("actuators[0].intertia"), std::string::npos) << k;
}

TEST(SpacecraftLoading, HeldAttitudeAndTooMuchWheelInertiaAreRefused) {
  std::string held = kHead;
  held.replace(held.find("attitude: {reference: inertial"), 30, "attitude: {mode: held, reference: orbital_book_a");
  EXPECT_NE(error_of(held).find("attitude.mode: expected mode: free"), std::string::npos) << error_of(held);
  const std::string e = error_of(kHead + "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 11}\n");
  EXPECT_NE(e.find("the wheels' axial inertia exceeds the spacecraft's inertia"), std::string::npos) << e;
}

TEST(SpacecraftLoading, TheRightHandSideAndATickDoNotAllocate) {
  auto r = load(spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[10, 20, 30]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: pd.torque, lag: 0.1 s,"
                " friction: {coulomb: 1e-4, static: 2e-4, stribeck_speed: 1, viscous: 1e-6}, cogging: {amplitude: 0.01, pole_pairs: 8},"
                " imbalance: {static: 1e-6, dynamic: 1e-7}}\n"
                "  - {type: reaction_wheel, name: rw2, axis: [0, 1, 0], inertia: 0.01, command: \"d.wheel_torque[0]\"}\n"
                "  - {type: reaction_wheel, name: rw3, axis: [0, 0, 1], inertia: 0.01, command: \"d.wheel_torque[1]\"}\n"
                "  - {type: reaction_wheel, name: rw4, axis: [1, 1, 0], inertia: 0.01, mode: speed, speed_loop_gain: 0.01, command: prof.value,"
                " torque_speed_curve: linear, knee_speed: 50 rad/s, max_speed: 100 rad/s, power: {motor_efficiency: 0.8, regenerative: true}}\n"
                "  - {type: constant_torque, name: dist, torque_B: [1e-4, 0, 0], torque_I: [0, 1e-4, 0]}\n" +
                kTruth +
                "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: truth.q_BI, rate: truth.w_B}\n"
                "  - {type: attitude_pd, name: ap, reference: orbital_book_a, natural_frequency: 0.1, damping: 0.7, gyroscopic_compensation: true,"
                " attitude: truth.q_BI, rate: {signal: truth.w_B, delay: one_tick}, position: truth.r_I, velocity: truth.v_I, wheel_momentum: truth.h_wheels_B,"
                " slew: {axis: [0, 0, 1], angle: 30 deg, max_rate: 1 deg/s, max_acceleration: 0.1 deg/s^2}}\n"
                "  - {type: wheel_distribution, name: d, wheels: [rw2, rw3, rw], torque: ap.torque_B}\n"
                "  - {type: tachometric, name: ta, axis: y, wheel: rw2, triple_root: 0.1, attitude: truth.q_BI, wheel_speed: \"truth.wheel_speed[1]\"}\n"
                "  - {type: relay, name: re, axis: z, sigma_on: 0.01, sigma_off: 0.005, delay: 0.1 s, torque: 0.01}\n"
                "  - {type: command_profile, name: prof, unit: rad/s, initial: 20, final: -20, step_time: 2 s}\n");
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);  // warm up
  EXPECT_EQ(allocations_over(p, 1, 50, true, false), 0);
}

TEST(SpacecraftLoading, TheEventPathDoesNotAllocatePerEvent) {
  // A relay switching about a hundred times: the allocations of the whole run must not grow with
  // the number of events (the loop's buffers are members; only the events list grows, amortised).
  auto count = [](double t_final) {
    auto r = load(spacecraft_head("{method: dop853, rtol: 1e-9, atol: 1e-12}", t_final, 1000, "[10, 10, 10]", "[0.02 rad, 0, 0]", "[0, 0, 0]", 1.0) +
                  "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: relay.torque}\n"
                  "flight_software:\n  - {type: relay, name: relay, axis: x, k1: 1, k2: 0 s, sigma_on: 0.01, sigma_off: 0.005, torque: 0.001}\n");
    const sim::Vector x0 = r.loaded.job->initial_state();
    g_allocations = 0;
    g_armed = true;
    const sim::RunResult res = sim::simulate(*r.system, x0, r.loaded.job->run_options(), {});
    g_armed = false;
    EXPECT_TRUE(res.ok) << res.failure;
    return std::make_pair(g_allocations.load(), res.events.size());
  };
  const auto [a1, n1] = count(200.0);
  const auto [a2, n2] = count(2000.0);
  ASSERT_GT(n2, 5 * n1);
  EXPECT_LT(a2 - a1, 30 + static_cast<long>(n2 - n1) / 10) << n1 << " events: " << a1 << " allocations; " << n2 << " events: " << a2;
}

TEST(SpacecraftLoading, ATickWithEverySensorTypeDoesNotAllocate) {
  // every sensor type with its error terms and a fault, a PD on the gyro and the star tracker
  auto r = load(spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[10, 20, 30]", "[0, 0, 0]", "[0.01 deg/s, 0, 0]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, initial_speed: 10, command: pd.torque, lag: 0.1 s}\n"
                "sensors:\n  - {type: truth, name: truth}\n"
                "  - {type: rate_gyro, name: gyro, bias: 1e-6 rad/s, noise: 1e-6 rad/s, markov_sigma: 1e-7 rad/s, markov_tau: 10 s,"
                " random_walk: 1e-8, lsb: 1e-9 rad/s, delay: 0.2 s, frame_dynamics: true, natural_frequency: 31 1/s,"
                " faults: [{type: spike, start: 1 s, duration: 0 s, value: 1e-3 rad/s}, {type: stuck, start: 3 s, duration: 0.5 s}]}\n"
                "  - {type: magnetometer, name: mag, noise: 10 nT, scale_factor: 0.01}\n"
                "  - {type: sun_sensor_two_axis, name: sun2, noise: 1 arcmin}\n"
                "  - {type: sun_sensor_slit, name: slit, noise: 0.1 deg, variant: geo}\n"
                "  - {type: star_tracker, name: st, noise: [5 arcsec, 5 arcsec, 50 arcsec], period: 0.5 s, sun_exclusion: 0 deg,"
                " faults: [{type: bias_drift, start: 2 s, value: 1e-4 rad/s}]}\n"
                "  - {type: horizon_sensor, name: hor, chords: 8, noise: 0.01 deg}\n"
                "  - {type: wheel_tachometer, name: tach, wheel: rw, noise: 1e-3 rad/s}\n"
                "flight_software:\n  - {type: axis_pd, name: pd, axis: x, k1: 1, k2: 10, attitude: st.q_BI, rate: gyro.rate_B}\n");
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);  // warm up
  EXPECT_EQ(allocations_over(p, 1, 60, false, false), 0);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {
// Magnetorquers and the magnetic modules (issue 16): the right-hand side (the field at r_I, P x B), the
// event functions and the ticks (the modules, the allocation over the coils) do not allocate. Here
// because the allocation counter may live in one source of test_acs only.
TEST(SpacecraftLoading, TheMagnetorquerPathsDoNotAllocate) {
  auto r = testing::load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[10, 20, 30]", "[0, 0, 0]", "[0.01, 0.02, 0.03]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01}\n"
                "  - {type: magnetorquer, name: mtq, max_dipole: 0.01 A m^2, command: b.dipole_B, max_power: 1 W}\n"
                "  - {type: magnetorquer, name: m2, coils: [{axis: [0, 1, 1], max_dipole: 1}], command_kind: per_coil, command: \"u.dipole_B[0]\"}\n"
                "  - {type: magnetorquer, name: m3, max_dipole: 1, command: me.dipole_B}\n"
                "sensors: [{type: truth, name: truth}, {type: magnetometer, name: mag}]\n"
                "flight_software:\n  - {type: bdot, name: b, field: mag.B_B}\n"
                "  - {type: magnetic_unloading, name: u, gain: 1e-3, on_level: 1e-9, off_level: 0, momentum: truth.h_wheels_B, field: truth.B_B, rate: truth.w_B}\n"
                "  - {type: meteor_relay, name: me, on_level: 1e-9, off_level: 0, momentum: truth.h_wheels_B, field: truth.B_B}\n"
                "  - {type: bdot, name: b2, derivative: rate, field: truth.B_B, rate: truth.w_B}\n");
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);
  EXPECT_EQ(allocations_over(p, 1, 50, true, false), 0);
  EXPECT_GT(r.system->magnetorquer_dipole_B(0).norm(), 0.0);
}
}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {
// CMGs and cmg_steering (issue 15): the right-hand side (the cluster's momentum and its rate), the
// ticks (truth.cmg_angles, each law of the module including two_pair with the numeric Gram selector, the latch) and the outputs do not allocate.
TEST(SpacecraftLoading, TheCmgPathsDoNotAllocate) {
  std::string text = testing::spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, 0.02, 0.03]") +
                     "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01}\n";
  // the pyramid c0 ... c3, member k steered by module s(k mod 3)
  text += testing::cmg_pyramid(
      100.0, [](int k) { return "s" + std::to_string(k % 3) + ".rates[" + std::to_string(k) + "]"; }, testing::same_keys(", initial_angle: 10 deg"), 0);
  text += "  - {type: cmg, name: p0, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 60 deg, command: \"sp.rates[0]\"}\n"
          "  - {type: cmg, name: p1, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: -60 deg, command: \"sp.rates[1]\"}\n"
          "  - {type: cmg, name: t1, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: -30 deg, command: \"st.rates[0]\"}\n"
          "  - {type: cmg, name: t2, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 50 deg, command: \"st.rates[1]\"}\n"
          "  - {type: cmg, name: t3, momentum: 100 N m s, gimbal_axis: [0, -1, 0], spin_ref: [1, 0, 0], initial_angle: 120 deg, command: \"st.rates[2]\"}\n"
          "  - {type: cmg, name: t4, momentum: 100 N m s, gimbal_axis: [0, -1, 0], spin_ref: [1, 0, 0], initial_angle: -140 deg, command: \"st.rates[3]\"}\n"
          "sensors: [{type: truth, name: truth}]\nflight_software:\n"
          "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1, damping: 0.7, target_angles: [5 deg, 3 deg, 1 deg], "
          "gyroscopic_compensation: true, wheel_momentum: truth.h_cmg_B, attitude: truth.q_BI, rate: truth.w_B}\n";
  const char* laws[3] = {"sr_inverse", "pseudo_inverse", "weighted, weights: [1, 2, 1, 0.5]"};
  for (int k = 0; k < 3; ++k)
    text += "  - {type: cmg_steering, name: s" + std::to_string(k) + ", cmgs: [c0, c1, c2, c3], law: " + laws[k] +
            ", torque: pd.torque_B, angles: truth.cmg_angles, rate: truth.w_B}\n";
  text += "  - {type: cmg_steering, name: sp, cmgs: [p0, p1], law: pair, torque: pd.torque_B, angles: truth.cmg_angles}\n"
          "  - {type: cmg_steering, name: sq, cmgs: [p0, p1], law: parallel, torque: pd.torque_B, angles: truth.cmg_angles}\n"
          "  - {type: cmg_steering, name: st, cmgs: [t1, t2, t3, t4], law: two_pair, delta_selector: gram, torque: pd.torque_B, angles: truth.cmg_angles}\n";
  auto r = testing::load(text);
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);
  EXPECT_EQ(allocations_over(p, 1, 50, true, true), 0);
  EXPECT_GT(std::abs(r.system->cmg_rate_rad_s(0)), 0.0);
  EXPECT_GT(std::abs(r.system->cmg_rate_rad_s(4)), 0.0);
  EXPECT_GT(std::abs(r.system->cmg_rate_rad_s(6)), 0.0);
}

// ---- CMG gimbal dynamics, failures, rotor, three-parallel law (issue 15): the book drive, the rate
// loop, a free-wheeling gimbal (failed at t = 0), a stopped one, a variable-speed rotor and the
// three_parallel law allocate nothing in the right-hand side, the event functions, the ticks or the outputs.
TEST(SpacecraftLoading, TheCmgDynamicsPathsDoNotAllocate) {
  const std::string c = "momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]";
  auto r = testing::load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, 0.02, 0.03]") +
                         "actuators:\n"
                         "  - {type: cmg, name: a, " + c + ", initial_angle: -80 deg, gimbal_inertia: 0.5, drive: {model: book}, command: \"s.rates[0]\"}\n"
                         "  - {type: cmg, name: b, " + c + ", initial_angle: 10 deg, gimbal_inertia: 0.5, drive: {model: rate_loop}, "
                         "rotor: {inertia: 0.1, initial_speed: 900, speed_reference: 1000, gain: 1, max_torque: 1}, command: \"s.rates[1]\"}\n"
                         "  - {type: cmg, name: d, " + c + ", initial_angle: 70 deg, command: \"s.rates[2]\", failure: {mode: stop, time: 3 s}}\n"
                         "  - {type: cmg, name: e, " + c + ", gimbal_inertia: 0.5, drive: {model: rate_loop}, failure: {mode: free_wheel, time: 0 s, brake: 0.1}}\n"
                         "  - {type: cmg, name: f, " + c + ", command: \"s.rates[0]\", inner_gimbal: {axis: [0, 1, 0], command: \"s.rates[1]\"}}\n"  // G29
                         "sensors: [{type: truth, name: truth}]\nflight_software:\n"
                         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1, damping: 0.7, target_angles: [5 deg, 3 deg, 1 deg], "
                         "attitude: truth.q_BI, rate: truth.w_B}\n"
                         "  - {type: cmg_steering, name: s, cmgs: [a, b, d], law: three_parallel, tau: 5 s, torque: pd.torque_B, angles: truth.cmg_angles, rate: truth.w_B}\n");
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);
  EXPECT_EQ(allocations_over(p, 1, 50, true, true), 0);
  EXPECT_TRUE(r.system->cmg_failed(3));
  EXPECT_GT(std::abs(r.system->cmg_rate_rad_s(0)), 0.0);
  EXPECT_TRUE(p.xdot.allFinite());
}
}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {
// Thrusters (with ramps, and a Fig. 3.1 set), tanks, mekf, thruster_allocation, switching_curve, a jet
// relay and a jet_unloading module (issues 13, 14, 16): the
// right-hand side, the event functions and the ticks (valve scheduling, PWM, the filter's
// propagation and update) do not allocate.
TEST(SpacecraftLoading, TheJetAndEstimatorPathsDoNotAllocate) {
  auto r = testing::load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[100, 120, 140]", "[1 deg, 0, 0]", "[0.01, 0.02, 0.03]") +
                "actuators:\n  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 1 N, isp: 200 s, tank: tank, command: \"al.on_time[0]\", command_kind: on_time, min_on: 0.01 s, opening_delay: 0.02 s}\n"
                "  - {type: thruster, name: b, position: [0, -1 m, 0], direction: [0, 0, -1], thrust: 1 N, isp: 200 s, tank: tank, command: \"al.on_time[1]\", command_kind: on_time, min_on: 0.01 s}\n"
                "  - {type: thruster, name: c, position: [0, 0, 1 m], direction: [1, 0, 0], thrust: 1 N, isp: 200 s, tank: tank, command: sw.state, max_on: 0.5 s}\n"
                "  - {type: thruster, name: d, position: [0, 0, 1 m], direction: [-1, 0, 0], thrust: 1 N, isp: 200 s, tank: tank, command: rl.state, fire_when: negative, closing_delay: 0.03 s,"
                " ramp: {rise: 0.01 s, fall: 0.02 s, tail_fraction: 0.2, tail_time_constant: 0.01 s}}\n"
                // opens at the first tick and stays in its (unhandled) rise: jets_at runs in every evaluation
                "  - {type: thruster, name: e, position: [1 m, 0, 0], direction: [0, 1, 0], thrust: 0.1 N, isp: 200 s, tank: tank, command: on.value,"
                " ramp: {rise: 100 s}}\n"
                // the Fig. 3.1 set driven by a jet_unloading module that is unloading on every axis
                // from the first tick (k_c = J w of 1 to 4 N m s > H_p = 0.5 N m s)
                "  - {type: thruster_set, name: rcs, thrust: 0.01 N, arms: [1 m, 1 m, 1 m], isp: 200 s, tank: tank,"
                " command_x: \"un.state[0]\", command_y: \"un.state[1]\", command_z: \"un.state[2]\"}\n"
                "sensors:\n  - {type: truth, name: truth}\n  - {type: rate_gyro, name: gyro, noise: 0.1 deg/h}\n"
                "  - {type: star_tracker, name: st, noise: [5 arcsec, 5 arcsec, 50 arcsec], max_rate: 10 deg/s}\n"
                "flight_software:\n  - {type: mekf, name: mk, gyro: gyro, star_tracker: st}\n"
                "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1, damping: 0.7, attitude: mk.q_BI, rate: mk.w_B}\n"
                "  - {type: thruster_allocation, name: al, thrusters: [a, b], torque: pd.torque_B, force_free: false}\n"
                "  - {type: switching_curve, name: sw, axis: y, torque: 1 N m, target: 1 deg, attitude: truth.q_BI, rate: truth.w_B}\n"
                "  - {type: relay, name: rl, axis: y, k1: 1, k2: 1 s, sigma_on: 1e-3, sigma_off: 1e-3, min_on: 0.1 s, torque: 1 N m}\n"
                "  - {type: command_profile, name: on, unit: \"1\", initial: 1}\n"
                "  - {type: jet_unloading, name: un, scheme: feed_forward, trigger: total_momentum, on_level: [0.5, 0.5, 0.5],"
                " off_level: [0.1, 0.1, 0.1], jet_torque: [0.01, 0.01, 0.01], momentum: truth.h_wheels_B, rate: truth.w_B}\n");
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);
  p.sys.on_sample(0, 1, 0.1, p.x);  // the filter starts at its first measurement
  EXPECT_EQ(allocations_over(p, 2, 50, true, false), 0);
  EXPECT_TRUE(r.system->mekf_started(0));
  EXPECT_TRUE(r.system->thruster_open(4));  // e ramps: the ramp path was the one evaluated
  // the unloading module fired the set against k_x = J_x w_x = 1 N m s > 0: the -x couple A2
  // (rcs_A2a, thruster 7 after a..e and rcs_A1a, rcs_A1b), not A1
  EXPECT_TRUE(r.system->thruster_open(7));
  EXPECT_FALSE(r.system->thruster_open(5));
}
// ---- solar arrays (issue 16) ----
TEST(SpacecraftLoading, SolarArrayDriveAndTrackingDoNotAllocate) {
  // the shipped start-stop scenario: the array's drive in the right-hand side (library calls, the
  // 3x3 solve), the tracking module and the latch at the ticks
  auto r = load(testing::scenario_text("solar_array_tracking.yaml"));
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);  // warm up
  EXPECT_EQ(allocations_over(p, 1, 50, true, false), 0);
  EXPECT_NE(p.xdot[static_cast<Eigen::Index>(r.system->layout().block("array.theta_dot").offset)], 0.0);  // the drive is moving (acquisition)
}
// ---- the modules and components added in session 8 (issues 13, 14, 16) ----
TEST(SpacecraftLoading, TheAcquisitionUnloadingVariableMassAndVectorEstimatorPathsDoNotAllocate) {
  // the shipped scenarios of earth_acquisition, three_magnet, gravity_unloading, placed tanks
  // (variable mass: the composite and its rate in the right-hand side) and the mekf's Sun and
  // field updates; the axis hand-over of closed-loop jet unloading (axis_select, the relays' enable)
  // and the Sun-Earth yaw steering of the nadir hold; the VSCMG null motion (law vscmg with null_gain)
  // and the DGCMG drives and gimbal failures (review after issue 15); the switching curve's enable and
  // the tachometric loop's hold, frozen and bumpless (review of issue 16): right-hand side, event functions and the ticks
  for (const char* file : {"earth_acquisition.yaml", "three_magnet_unloading.yaml", "gg_unloading.yaml", "jet_spin_damping.yaml",
                           "sun_magnetometer_gyro_estimator.yaml", "jet_unloading_handover.yaml", "sun_earth_orientation.yaml",
                           "vscmg_null_motion.yaml", "dgcmg_drive_failure.yaml", "jet_acquisition_handover.yaml",
                           "tachometric_handover.yaml", "tachometric_bumpless.yaml"}) {
    auto r = load(testing::scenario_text(file));
    testing::HotPaths p(r);
    p.sys.on_sample(0, 0, 0.0, p.x);  // warm up
    p.sys.derivatives(0.0, p.x, p.xdot);
    p.sys.event_functions(0.0, p.x, p.g);
    EXPECT_EQ(allocations_over(p, 1, 50, true, false), 0) << file;
    EXPECT_TRUE(p.xdot.allFinite()) << file;
  }
  // ---- DGCMG drives and failures (review): the same file with its inner gimbal locked from t = 0, so that the
  // steering without the locked column (run_dgcmg_steering with its failed mask) runs at every tick
  auto r = load(testing::replace_once(testing::scenario_text("dgcmg_drive_failure.yaml"), "time: 15 s", "time: 0 s"));
  testing::HotPaths p(r);
  p.sys.on_sample(0, 0, 0.0, p.x);
  p.sys.derivatives(0.0, p.x, p.xdot);
  EXPECT_TRUE(r.system->cmg_inner_failed(1));
  EXPECT_EQ(allocations_over(p, 1, 50, true, false), 0);
  EXPECT_TRUE(p.xdot.allFinite());
}

// ---- rotor suspension (issue 15, G17/G18): elastic rotors on the ideal and the book drive, EM bearings (PID) on
// the rate loop, allocate nothing in the right-hand side, the ticks or the outputs.
TEST(SpacecraftLoading, TheCmgSuspensionPathsDoNotAllocate) {
  const std::string c = "momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]";
  auto r = testing::load(testing::spacecraft_head("{method: rk4, fixed_step: 0.01}", 10, 1, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, 0.02, 0.03]") +
                         "actuators:\n"
                         "  - {type: cmg, name: a, " + c + ", initial_angle: 45 deg, command: \"s.rates[0]\", "
                         "suspension: {model: elastic, transverse_inertia: 0.5, stiffness: 5000, damping: 5, initial_tilt: [1e-4, 0]}}\n"
                         "  - {type: cmg, name: b, " + c + ", initial_angle: -45 deg, gimbal_inertia: 0.5, drive: {model: rate_loop}, command: \"s.rates[1]\", "
                         "suspension: {model: em_bearing, stiffness: 1000, derivative_time: 0.08 s, integral_time: 0.6 s}}\n"
                         "  - {type: cmg, name: d, " + c + ", gimbal_inertia: 0.5, drive: {model: book}, "
                         "suspension: {model: elastic, transverse_inertia: 0.5, stiffness: 5000}}\n"
                         "sensors: [{type: truth, name: truth}]\nflight_software:\n"
                         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1, damping: 0.7, target_angles: [5 deg, 3 deg, 1 deg], "
                         "attitude: truth.q_BI, rate: truth.w_B}\n"
                         "  - {type: cmg_steering, name: s, cmgs: [a, b], law: pair, torque: pd.torque_B, angles: truth.cmg_angles, rate: truth.w_B}\n");
  sim::HybridSystem& sys = *r.system;
  sim::Vector x = r.loaded.job->initial_state();
  sim::Vector xdot(x.size()), y(static_cast<Eigen::Index>(sys.signals().size()));
  sys.on_sample(0, 0, 0.0, x);
  g_allocations = 0;
  g_armed = true;
  for (int i = 1; i < 50; ++i) {
    sys.derivatives(0.1 * i, x, xdot);
    sys.on_sample(0, i, 0.1 * i, x);
    sys.outputs(0.1 * i, x, y);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(xdot.allFinite());
  EXPECT_NE(xdot[static_cast<Eigen::Index>(r.system->layout().find("a.tilt")->offset) + 1], 0.0);  // the tilt moves
}
}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {
// ---- sun coordinator (issue 13): its ticks (capture, track, the chain, the mekf reading
// it) do not allocate. Here because the allocation counter may live in one source of test_acs only.
TEST(SpacecraftLoading, TheSunCoordinatorTicksDoNotAllocate) {
  auto r = testing::load(testing::scenario_text("sun_coordinator.yaml"));
  sim::HybridSystem& sys = *r.system;
  sim::Vector x = r.loaded.job->initial_state();
  sim::Vector xdot(x.size());
  sys.on_sample(0, 0, 0.0, x);  // warm up
  g_allocations = 0;
  g_armed = true;
  for (int i = 1; i < 200; ++i) {  // 10 s: capture and track
    sys.derivatives(0.05 * i, x, xdot);
    sys.on_sample(0, i, 0.05 * i, x);
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
}
}  // namespace
}  // namespace kosmodyn

// ---- DGCMG / VSCMG steering (issue 15): the shipped dgcmg_slew (the DGCMG law with the lock guard, its
// hard limit acting) and vscmg_singularity (law vscmg, the rotors' acceleration commands) do not allocate
// in the right-hand side, the ticks or the outputs.
namespace kosmodyn {
namespace {
TEST(SpacecraftLoading, TheDgcmgAndVscmgSteeringPathsDoNotAllocate) {
  for (const char* name : {"dgcmg_slew.yaml", "vscmg_singularity.yaml"}) {
    auto r = testing::load(testing::scenario_text(name));
    sim::HybridSystem& sys = *r.system;
    sim::Vector x = r.loaded.job->initial_state();
    sim::Vector xdot(x.size()), g_(static_cast<Eigen::Index>(sys.event_count())), y(static_cast<Eigen::Index>(sys.signals().size()));
    sys.on_sample(0, 0, 0.0, x);
    g_allocations = 0;
    g_armed = true;
    for (int i = 1; i < 300; ++i) {
      sys.derivatives(0.1 * i, x, xdot);
      x += 0.1 * xdot;  // move the state along so that the laws see changing angles
      sys.event_functions(0.1 * i, x, g_);
      sys.on_sample(0, i, 0.1 * i, x);
      sys.outputs(0.1 * i, x, y);
    }
    g_armed = false;
    EXPECT_EQ(g_allocations.load(), 0) << name;
    EXPECT_TRUE(xdot.allFinite()) << name;
  }
}
}  // namespace
}  // namespace kosmodyn
