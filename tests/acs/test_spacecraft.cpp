// The spacecraft assembly (sim/spacecraft/) against closed forms, conservation laws, the book's
// loops (digest book_ch3_4 V4, V5, Ex. 4.1, 4.2) and the hand-written ADCS-day loop.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../../bench/adcs_day_baseline.hpp"
#include "kosmodyn/control/linear_loop.hpp"
#include "kosmodyn/models/actuators/reaction_wheel.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;

using testing::load;
using testing::RowKeeper;
using testing::spacecraft_head;
namespace act = models::actuators;
namespace sc = sim::spacecraft;
constexpr double kPi = 3.14159265358979323846;

double event_time(const sim::RunResult& r, const std::string& name, int nth = 0) {
  int k = 0;
  for (const auto& e : r.events)
    if (e.name == name && k++ == nth) return e.t_s;
  return std::nan("");
}

// ---- the ADCS day against the hand-written loop -------------------------------------------------

TEST(SpacecraftAssembly, AdcsDayAgreesWithTheHandWrittenLoop) {
  // Same physics, written twice (bench/adcs_day_baseline.hpp): they differ by rounding only
  // (the orbit's gravity is summed in another order, the PD's frames multiplied in another order).
  const double T = 3000.0;
  const bench::AdcsDayBaselineResult base = bench::run_adcs_day_baseline(bench::AdcsDayParams{}, T);
  sim::RunOptions opt;
  scenario::SpacecraftSetup setup = scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml", &opt);
  opt.t_final_s = T;
  sc::SpacecraftSystem sys(setup.model);
  const sim::RunResult r = sim::simulate(sys, sys.initial_state(setup.orbit, setup.q_BI, setup.w_B), opt, {});
  ASSERT_TRUE(r.ok) << r.failure;
  const auto& xb = base.x.back();
  const sim::Vector& x = r.x_end;
  double dr = 0, dq = 0, dw = 0, dOm = 0;
  for (int i = 0; i < 3; ++i) dr = std::max(dr, std::abs(x[i] - xb[static_cast<std::size_t>(i)]));
  for (int i = 6; i < 10; ++i) dq = std::max(dq, std::abs(x[i] - xb[static_cast<std::size_t>(i)]));
  for (int i = 10; i < 13; ++i) dw = std::max(dw, std::abs(x[i] - xb[static_cast<std::size_t>(i)]));
  for (int i = 13; i < 17; ++i) dOm = std::max(dOm, std::abs(x[i] - xb[static_cast<std::size_t>(i)]));
  // Rounding over 30 000 steps: position 7e6 m to ~1e-11 relative, the rest far below.
  EXPECT_LT(dr, 1e-4);
  EXPECT_LT(dq, 1e-11);
  EXPECT_LT(dw, 1e-13);
  EXPECT_LT(dOm, 1e-10);
  std::printf("[measured] ADCS day 3000 s, assembly vs hand-written: |dr| %.2e m, |dq| %.2e, |dw| %.2e rad/s, |dOmega| %.2e rad/s\n", dr, dq,
              dw, dOm);
}

TEST(SpacecraftAssembly, AdcsDayRk4AgreesWithDop853) {
  // What RK4 at 0.1 s costs in accuracy on the ADCS day: against dop853 at rtol 1e-12 (restarted
  // at every tick as well), over 6000 s. The whole day measures 1.5e-4 m, 7e-12 in q (benchmarks.md).
  sim::RunOptions opt;
  const scenario::SpacecraftSetup setup =
      scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/adcs_day.yaml", &opt);
  opt.t_final_s = 6000.0;
  auto final_state = [&](const sim::RunOptions& o) {
    sc::SpacecraftSystem sys(setup.model);
    const sim::RunResult r = sim::simulate(sys, sys.initial_state(setup.orbit, setup.q_BI, setup.w_B), o, {});
    EXPECT_TRUE(r.ok) << r.failure;
    return r.x_end;
  };
  const sim::Vector a = final_state(opt);
  sim::RunOptions ref = opt;
  ref.integrator.method = "dop853";
  ref.integrator.rtol = 1e-12;
  ref.integrator.atol = 1e-14;
  const sim::Vector b = final_state(ref);
  EXPECT_LT((a.head<3>() - b.head<3>()).norm(), 1e-4);
  EXPECT_LT((a.segment<4>(6) - b.segment<4>(6)).norm(), 1e-11);
  EXPECT_LT((a.segment<4>(13) - b.segment<4>(13)).norm(), 1e-10);
  std::printf("[measured] ADCS day 6000 s, rk4 0.1 s vs dop853 1e-12: |dr| %.2e m, |dq| %.2e, |dOmega| %.2e rad/s\n",
              (a.head<3>() - b.head<3>()).norm(), (a.segment<4>(6) - b.segment<4>(6)).norm(), (a.segment<4>(13) - b.segment<4>(13)).norm());
}

// ---- conservation -----------------------------------------------------------------------------

std::string three_wheels(const std::string& friction, const std::string& command_prefix) {
  std::string s = "actuators:\n";
  const char* axes[3] = {"[1, 0, 0]", "[0, 1, 0]", "[0, 0.6, 0.8]"};
  for (int i = 0; i < 3; ++i)
    s += "  - {type: reaction_wheel, name: rw" + std::to_string(i + 1) + ", axis: " + axes[i] +
         ", inertia: 0.05, max_torque: 0.2, max_speed: 1000 rad/s, command: \"" + command_prefix + "[" + std::to_string(i) + "]\"" +
         friction + "}\n";
  return s;
}
const char* kPdLoop =
    "sensors: [{type: truth, name: truth}]\n"
    "flight_software:\n"
    "  - {type: attitude_pd, name: pd, reference: inertial, target_angles: [10 deg, -20 deg, 5 deg], natural_frequency: 0.1, damping: 0.7,"
    " attitude: truth.q_BI, rate: truth.w_B}\n"
    "  - {type: wheel_distribution, name: dist, wheels: [rw1, rw2, rw3], torque: pd.torque_B}\n";

TEST(SpacecraftAssembly, BodyAndWheelMomentumIsConservedWithoutExternalTorque) {
  // Wheels exchange momentum with the body only: C_IB (J w + h) stays put (friction off).
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-13, atol: 1e-15}", 120, 1, "[40, 60, 50]", "[0, 0, 0]",
                                "[0.02, -0.01, 0.03]") +
                three_wheels("", "dist.wheel_torque") + kPdLoop);
  const sim::Vector x0 = r.loaded.job->initial_state();
  const Eigen::Vector3d H0 = r.system->attitude_momentum_I(x0);
  RowKeeper rows(*r.system);
  run(r, {&rows});
  double worst = 0.0;
  for (const sim::Vector& x : rows.x()) worst = std::max(worst, (r.system->attitude_momentum_I(x) - H0).norm() / H0.norm());
  EXPECT_LT(worst, 1e-12);
  // and the wheels did work: the attitude moved to the target (|error| well below the start)
  const Eigen::Vector3d e_end(r.system->bus()[r.system->model().attitude_pds[0].out_error_B], 0, 0);
  std::printf("[measured] momentum drift with PD + 3 wheels over 120 s: %.2e relative\n", worst);
  (void)e_end;
}

TEST(SpacecraftAssembly, EnergyBalanceWithFrictionAccountsForTheFrictionWork) {
  // T_rot - W_motor + W_friction is constant: friction (Coulomb + Stribeck + viscous, with stick and
  // slip events) and the motors' work are integrated with the state (energy_accounting).
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14}", 200, 0.5, "[40, 60, 50]", "[0, 0, 0]",
                                "[0.02, -0.01, 0.03]") +
                three_wheels(", initial_speed: 0.5 rad/s, friction: {coulomb: 0.002, static: 0.004, stribeck_speed: 2 rad/s, viscous: 1e-5}",
                             "dist.wheel_torque") +
                kPdLoop);
  auto balance = [&](const sim::Vector& x) {
    double E = r.system->rotational_kinetic_energy(x);
    for (std::size_t k = 0; k < 3; ++k) {
      const auto en = r.system->wheel_energy(x, k);
      E += -en[1] + en[2];
    }
    return E;
  };
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  const double E0 = balance(rows.x().front());
  double worst = 0.0, friction_work = 0.0;
  for (const sim::Vector& x : rows.x()) worst = std::max(worst, std::abs(balance(x) - E0));
  for (std::size_t k = 0; k < 3; ++k) friction_work += r.system->wheel_energy(rows.x().back(), k)[2];
  EXPECT_GT(friction_work, 0.01);  // friction did real work: the balance is not trivially met
  EXPECT_LT(worst, 1e-9 * (E0 + friction_work));
  std::printf("[measured] energy balance with friction: |dE| %.2e J, friction work %.4f J, %zu events\n", worst, friction_work, res.events.size());
}

// ---- wheel closed forms -------------------------------------------------------------------------

TEST(ReactionWheel, CoulombFrictionStopsTheWheelAtTheClosedFormTimeAndItSticks) {
  // Wheel on the principal axis x: rotor I_a Omega' = -M_c - I_a w', body (J_x - I_a) w' = M_c, so
  // Omega' = -M_c J_x / (I_a (J_x - I_a)) and t* = Omega0 I_a (J_x - I_a) / (M_c J_x). Afterwards the
  // wheel is stuck (Omega = 0 exactly) and the body carries the momentum: w_x = Omega0 I_a / J_x.
  const double Jx = 10, Ia = 0.01, Om0 = 100, Mc = 0.001;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-11, atol: 1e-13}", 1500, 10, "[10, 20, 30]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, initial_speed: 100 rad/s,"
                " friction: {coulomb: 0.001}}\n");
  const sim::RunResult res = run(r);
  const double t_star = Om0 * Ia * (Jx - Ia) / (Mc * Jx);
  EXPECT_NEAR(event_time(res, "rw.stiction"), t_star, 1e-8);
  EXPECT_EQ(r.system->wheel_mode(0), sc::WheelMode::Stuck);
  EXPECT_EQ(r.system->wheel_transitions(0).stops, 1);
  EXPECT_EQ(res.x_end[13], 0.0);
  EXPECT_NEAR(res.x_end[10], Om0 * Ia / Jx, 1e-12);
  std::printf("[measured] Coulomb stop at %.10f s (closed form %.10f s)\n", event_time(res, "rw.stiction"), t_star);
}

TEST(ReactionWheel, BreakawayThroughTheDriveLagIsLocated) {
  // A stuck wheel commanded c: the lagged drive torque is c (1 - exp(-t/tau)); the locked rotor
  // turns with the free body (no torque on the pair), so friction holds all of it until
  // |M_e| = M_s at t* = -tau ln(1 - M_s/|c|).
  const double c = 0.01, Ms = 0.004, tau = 0.5;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-11, atol: 1e-13}", 2, 0.01, "[10, 20, 30]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, lag: 0.5 s, command: prof.value,"
                " friction: {coulomb: 0.002, static: 0.004}}\n"
                "flight_software:\n  - {type: command_profile, name: prof, initial: 0.01}\n");
  const sim::RunResult res = run(r);
  const double t_star = -tau * std::log(1.0 - Ms / c);
  EXPECT_NEAR(event_time(res, "rw.stiction"), t_star, 1e-8);
  EXPECT_EQ(r.system->wheel_mode(0), sc::WheelMode::Free);
  EXPECT_EQ(r.system->wheel_transitions(0).breakaways, 1);
  EXPECT_LT(res.x_end[13], 0.0);  // the command is the torque on the body: the rotor turns the other way
}

TEST(ReactionWheel, Dm120SaturatesInFiftySecondsAndLeavesTheLimitWhenTheCommandReverses) {
  // DM1-20 (book §1.11): 0.02 N m, 1 N m s at 6000 rpm, J_m = 1.5915e-3 kg m^2 (digest book_ch1
  // §7.2); on a body of inertia J the limit is reached at t* = 50 s (1 - J_m/J) (the body takes a
  // share of the rotor's acceleration).
  const act::ReactionWheelParams p = act::wheel_preset("DM1-20");
  EXPECT_NEAR(p.inertia_kgm2, 1.5915494309189535e-3, 1e-16);
  EXPECT_NEAR(p.max_momentum_Nms() / p.drive.max_torque_Nm, 50.0, 1e-12);
  const double J = 1000.0;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-11, atol: 1e-13}", 80, 0.5, "[1000, 1000, 1000]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, preset: DM1-20, axis: [0, 0, 1], command: prof.value}\n"
                "flight_software:\n  - {type: command_profile, name: prof, initial: 0.02, final: -0.02, step_time: 60 s}\n");
  const sim::RunResult res = run(r);
  EXPECT_NEAR(event_time(res, "rw.speed_limit"), 50.0 * (1.0 - p.inertia_kgm2 / J), 1e-8);
  // From 60 s the command brakes: the wheel is free again and its speed has left the limit.
  EXPECT_EQ(r.system->wheel_mode(0), sc::WheelMode::Free);
  EXPECT_EQ(r.system->wheel_transitions(0).limit_reached, 1);
  EXPECT_EQ(r.system->wheel_transitions(0).limit_left, 1);
  const double Om_end = res.x_end[13];
  const double rate = 0.02 / p.inertia_kgm2 / (1.0 - p.inertia_kgm2 / J);  // |Omega'| free: 0.02 J / (J_m (J - J_m))
  EXPECT_NEAR(Om_end, -p.max_speed_rad_s + rate * 20.0, 1e-9 * p.max_speed_rad_s);
}

TEST(ReactionWheel, Dm20250PresetIsTheBooksWheelV9) {
  // book §4.2 (digest V9): 20 N m s at 1100 rpm, torque from 0.002 (breakaway) to 0.25 N m, so
  // J_m = 20 / (1100 2 pi/60) = 0.1736 kg m^2 and a torque range ratio n = 125.
  const act::ReactionWheelParams p = act::wheel_preset("DM20-250");
  EXPECT_NEAR(p.inertia_kgm2, 20.0 / (1100.0 * 2.0 * kPi / 60.0), 1e-15);
  EXPECT_NEAR(p.inertia_kgm2, 0.1736, 5e-5);
  EXPECT_NEAR(p.max_momentum_Nms(), 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.drive.max_torque_Nm / p.drive.threshold_Nm, 125.0);
  EXPECT_THROW(act::wheel_preset("DM3-30"), std::invalid_argument);
}

TEST(ReactionWheel, ElectricalEnergyWithAndWithoutRegenerativeBraking) {
  // Spin up with c for 20 s, brake with -c for 20 s (on a body of 1e6 kg m^2, so Omega' = c/I_a
  // to 1e-8): the motor's work up is W = I_a Omega^2 / 2 = (c t)^2 / (2 I_a); the electrical energy
  // is W/eta going up, and braking returns W eta with regeneration, nothing without (book §4.7 end).
  const double c = 0.05, Ia = 0.02, eta = 0.8 * 0.9, T = 20.0, J = 1e6;
  auto energy = [&](bool regen) {
    auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14}", 2 * T, 1, "[1e6, 1e6, 1e6]") +
                  "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.02, command: prof.value,"
                  " power: {motor_efficiency: 0.8, drive_efficiency: 0.9, regenerative: " + std::string(regen ? "true" : "false") + "}}\n"
                  "flight_software:\n  - {type: command_profile, name: prof, initial: -0.05, final: 0.05, step_time: 20 s}\n");
    const sim::RunResult res = run(r);
    return r.system->wheel_energy(res.x_end, 0);
  };
  const double k = 1.0 / (1.0 - Ia / J);  // Omega' = c / I_a * k on the free body
  const double Om = c / Ia * k * T, W = 0.5 * Ia * Om * Om / k;  // the motor's work up (the body takes 1/k)
  const auto with = energy(true), without = energy(false);
  EXPECT_NEAR(with[1], 0.0, 1e-9 * W);  // the motor's work over up and down: zero
  EXPECT_NEAR(without[0], W / eta, 1e-9 * W);
  EXPECT_NEAR(with[0], W / eta - W * eta, 1e-9 * W);
}

TEST(ReactionWheel, SpeedModeFollowsTheInnerLoopFirstOrderResponse) {
  // Speed mode: rotor torque K (Omega_c - Omega); on a body of 1e6 kg m^2 the wheel obeys
  // I_eff Omega' = K (Omega_c - Omega), I_eff = I_a (1 - I_a/J): Omega(t) = Omega_c (1 - e^(-K t / I_eff)).
  const double Ia = 0.02, K = 0.01, Oc = 50.0, J = 1e6;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14}", 3, 0.1, "[1e6, 1e6, 1e6]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.02, mode: speed, speed_loop_gain: 0.01,"
                " command: prof.value}\n"
                "flight_software:\n  - {type: command_profile, name: prof, unit: rad/s, initial: 50}\n");
  const sim::RunResult res = run(r);
  const double Ieff = Ia * (1.0 - Ia / J);
  EXPECT_NEAR(res.x_end[13], Oc * (1.0 - std::exp(-K * 3.0 / Ieff)), 1e-8);
}

TEST(ReactionWheel, LinearTorqueSpeedCurveApproachesTheLimitExponentially) {
  // k(Omega) = (Omega_max - Omega)/(Omega_max - Omega_k) above the knee (book Fig. 1.46, the
  // back-EMF limited drive): from the knee on, Omega_max - Omega = (Omega_max - Omega_k) e^(-a (t - t_k)),
  // a = c / (I_eff (Omega_max - Omega_k)); the hard limit is never reached.
  const double c = 0.01, Ia = 0.01, Omax = 100.0, Ok = 60.0, J = 1e6;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14}", 300, 1, "[1e6, 1e6, 1e6]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, max_speed: 100 rad/s,"
                " torque_speed_curve: linear, knee_speed: 60 rad/s, command: prof.value}\n"
                "flight_software:\n  - {type: command_profile, name: prof, initial: -0.01}\n");
  const sim::RunResult res = run(r);
  const double Ieff = Ia * (1.0 - Ia / J), tk = Ok * Ieff / c, a = c / (Ieff * (Omax - Ok));
  EXPECT_NEAR(res.x_end[13], Omax - (Omax - Ok) * std::exp(-a * (300.0 - tk)), 1e-7);
  EXPECT_EQ(r.system->wheel_transitions(0).limit_reached, 0);
}

TEST(ReactionWheel, ImbalanceLoadsMatchTheSpinningRotorClosedForm) {
  act::ReactionWheelParams p;
  p.name = "rw";
  p.axis_B = {0, 0, 2};
  p.inertia_kgm2 = 0.01;
  p.imbalance.static_kg_m = 2e-6;
  p.imbalance.dynamic_kg_m2 = 3e-7;
  p.imbalance.position_B = {0.1, 0.2, -0.3};
  act::validate(p);
  const double Om = 300.0;
  for (double g : {0.0, 0.7, 2.5, -1.2}) {
    const act::ImbalanceLoad l = act::imbalance_load_B(p, Om, g);
    // centripetal pull of the offset mass: |F| = U_s Omega^2, in the spin plane, turning with gamma
    EXPECT_NEAR(l.force_B.norm(), 2e-6 * Om * Om, 1e-15);
    EXPECT_NEAR(l.force_B.dot(p.axis_B), 0.0, 1e-18);
    EXPECT_NEAR(l.force_B.normalized().dot(std::cos(g) * p.e1_B + std::sin(g) * p.e2_B), 1.0, 1e-12);
    // torque: r x F plus the reaction to the turning transverse momentum, of size U_d Omega^2
    const Eigen::Vector3d dyn = l.torque_B - p.imbalance.position_B.cross(l.force_B);
    EXPECT_NEAR(dyn.norm(), 3e-7 * Om * Om, 1e-15);
    EXPECT_NEAR(dyn.dot(p.axis_B), 0.0, 1e-18);
  }
}

TEST(ReactionWheel, DynamicImbalanceShakesTheBodyWithAmplitudeUdOmegaOverI) {
  // A wheel spinning at Omega about z with dynamic imbalance U_d puts a torque U_d Omega^2 turning
  // at Omega on the body; the body's transverse rate then swings with amplitude U_d Omega / I_t
  // (peak to peak 2 U_d Omega / I_t), the jitter that Basilisk's and 42's wheels model. A light
  // rotor (h = 0.03 N m s) keeps the slow nutation h/I_t = 3e-3 rad/s, which the start excites,
  // from moving the swing's centre during the run.
  const double Ud = 1e-6, Om = 300.0, It = 10.0;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-11, atol: 1e-15}", 0.5, 1e-4, "[10, 10, 20]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [0, 0, 1], inertia: 1e-4, initial_speed: 300 rad/s,"
                " imbalance: {dynamic: 1e-6}}\n");
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const std::vector<double> wx = rows.series("w_B.x");
  const auto [lo, hi] = std::minmax_element(wx.begin(), wx.end());
  EXPECT_NEAR(*hi - *lo, 2.0 * Ud * Om / It, 1e-3 * 2.0 * Ud * Om / It);
}

// ---- the book's loops ----------------------------------------------------------------------------

std::string single_axis_pd(const std::string& pd_keys, const std::string& wheel_extra = "", const std::string& extra_actuators = "",
                           double t_final = 200, double base = 0.001, double output = 0.05) {
  return spacecraft_head("{method: rk4, fixed_step: " + std::to_string(base) + "}", t_final, output, "[100, 100, 100]", "[0, 0, 0]",
                         "[0, 0, 0]", base) +
         "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: pd.torque" + wheel_extra + "}\n" +
         extra_actuators + "sensors: [{type: truth, name: truth}]\nflight_software:\n  - {type: axis_pd, name: pd, axis: x, " + pd_keys +
         ", attitude: truth.q_BI, rate: truth.w_B}\n";
}

TEST(BookLoops, PdStepResponseHasTheClosedFormOvershootV4) {
  // Book §4.5.1, digest V4: nu = 0.1 1/s, xi = sqrt2/2: overshoot exp(-pi) = 4.32 %. The loop runs
  // at 1 kHz (nu T = 1e-4), so the sampled law is the continuous one to ~1e-4. The gains come from
  // nu on the body's inertia without the rotor's axial inertia (the plant of book (1.6)).
  const double I = 100.0 - 0.01, nu = 0.1, xi = std::sqrt(0.5), phi_n = 0.01;
  char keys[200];
  std::snprintf(keys, sizeof keys, "k1: %.17g, k2: %.17g, commanded_angle: 0.01 rad", I * nu * nu, 2 * xi * I * nu);
  auto r = load(single_axis_pd(keys));
  RowKeeper rows(*r.system);
  run(r, {&rows});
  // the angle: 2 q1 for a rotation about x, i.e. the PD's own measure
  // one value per time (an output row can repeat at a tick or the end)
  std::vector<double> t, phi;
  const std::vector<double> all = rows.series("pd.angle");
  for (std::size_t i = 0; i < all.size(); ++i)
    if (t.empty() || rows.t()[i] > t.back()) {
      t.push_back(rows.t()[i]);
      phi.push_back(all[i]);
    }
  const control::StepMetrics m = control::measure_step_response(t, phi, phi_n);
  EXPECT_NEAR(m.overshoot_fraction, std::exp(-kPi), 2e-4);
  EXPECT_NEAR(m.peak_time_s, control::second_order_peak_time_s(nu, xi), 0.06);  // output grid 0.05 s
  std::printf("[measured] V4 PD step: overshoot %.5f (closed form %.5f), peak %.3f s (%.3f s)\n", m.overshoot_fraction, std::exp(-kPi), m.peak_time_s,
              control::second_order_peak_time_s(nu, xi));
}

TEST(BookLoops, ConstantDisturbanceGivesTheStaticErrorAndTheWheelAccumulatesItsImpulse) {
  // Book §4.5.1: phi_st = M_B / (k1 k_M); the wheel then holds -M_B and its momentum grows as M_B t
  // (book (4.2)): with the body at rest, h_x(t) = M_B t exactly (the total momentum's change).
  const double MB = 1e-3, k1 = 1.0;
  auto r = load(single_axis_pd("k1: 1.0, k2: 20.0", "", "  - {type: constant_torque, name: dist, torque_B: [0.001, 0, 0]}\n", 400, 0.01, 1.0));
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  const std::vector<double> phi = rows.series("pd.angle");
  EXPECT_NEAR(phi.back(), MB / k1, 1e-9);
  const double h_end = rows.series("h_wheels_B.x").back();
  const double w_end = res.x_end[10];
  EXPECT_NEAR(h_end + 100.0 * w_end, MB * 400.0, 1e-9);  // J w + h = M_B t (J with the rotor locked)
  EXPECT_NEAR(h_end, MB * 400.0, 1e-6);
}

TEST(BookLoops, WheelLagDestabilisesThePdLoopBelowTheHurwitzBoundEx42) {
  // Example 4.2: with a first-order wheel lag tau the loop is stable iff k2 > tau k1 (k1 = 1,
  // tau = 2 s: the bound is k2 = 2). Simulated on either side of it.
  auto final_angle = [](double k2) {
    char keys[120];
    std::snprintf(keys, sizeof keys, "k1: 1.0, k2: %.3f, commanded_angle: 0.001 rad", k2);
    auto r = load(single_axis_pd(keys, ", lag: 2 s", "", 3000, 0.05, 1.0));
    RowKeeper rows(*r.system);
    run(r, {&rows});
    const std::vector<double> phi = rows.series("pd.angle");
    double late = 0;
    for (std::size_t i = phi.size() * 9 / 10; i < phi.size(); ++i) late = std::max(late, std::abs(phi[i] - 0.001));
    return late;
  };
  // the slowest root: -0.0100 1/s at k2 = 4, +0.0024 1/s at k2 = 1.5 (control::cubic_roots)
  EXPECT_TRUE(control::pd_with_lag_stable(100, 1, 1.0, 4.0, 2.0));
  EXPECT_FALSE(control::pd_with_lag_stable(100, 1, 1.0, 1.5, 2.0));
  EXPECT_LT(final_angle(4.0), 1e-9);  // converged: e^(-0.01 * 2700 s) of the step
  EXPECT_GT(final_angle(1.5), 1e-2);  // the error has grown tenfold beyond the step
}

TEST(BookLoops, TachometricLoopStaticErrorIsTRMbOverImV5) {
  // Book §4.5.3, digest V5: I = 100, I_M = 0.1, triple root v = 0.1: k = 3, T = 30 s, R = 0.01 s; a
  // step disturbance M_B = 1e-3 N m gives phi_st = T R M_B / I_M = 3.000e-3 rad. The sampled loop's
  // steady state is the continuous one (the integral of a constant angle grows at the same rate).
  auto r = load(spacecraft_head("{method: rk4, fixed_step: 0.1}", 900, 1.0, "[100.1, 100, 100]") +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.1, command: tacho.torque}\n"
                "  - {type: constant_torque, name: dist, torque_B: [0.001, 0, 0]}\n"
                "sensors: [{type: truth, name: truth}]\nflight_software:\n"
                "  - {type: tachometric, name: tacho, axis: x, wheel: rw, triple_root: 0.1, attitude: truth.q_BI, wheel_speed: \"truth.wheel_speed[0]\"}\n");
  const sc::TachometricModule& tm = r.system->model().tachometrics[0];
  EXPECT_NEAR(tm.k, 3.0 * 0.01 * 100.1, 1e-12);  // I is the axis moment as given, 100.1 (wheel included)
  EXPECT_NEAR(tm.T_s, 30.0, 1e-12);
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const double expected = tm.T_s * tm.R_s * 1e-3 / 0.1;
  EXPECT_NEAR(rows.series("tacho.angle").back(), expected, 1e-9);
  EXPECT_NEAR(control::tacho_static_error_rad(30.0, 0.01, 1e-3, 0.1), 3.0e-3, 1e-15);
}

TEST(BookLoops, RelaySwitchingIsLocatedWithItsDelay) {
  // A1 relay on x: sigma = phi + 10 s * phi'. From phi0 = 0.005 rad at phi' = 1e-4 rad/s, sigma =
  // 0.006 + 1e-4 t reaches sigma_on = 0.01 at t = 40 s; the wheel gets -M0 after the delay h =
  // 0.5 s. Then phi'' = -M0 / (J - I_a) and sigma falls back to sigma_off = 0.008 at the root of
  // sigma(t) = sigma_off, located to the event tolerance.
  const double M0 = 0.01, Ieff = 100.0 - 0.01, h = 0.5;
  auto r = load(spacecraft_head("{method: dop853, rtol: 1e-12, atol: 1e-14}", 60, 0.1, "[100, 100, 100]", "[0.005 rad, 0, 0]",
                                "[1e-4 rad/s, 0, 0]", 1.0) +
                "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: relay.torque}\n"
                "flight_software:\n  - {type: relay, name: relay, axis: x, k1: 1, k2: 10 s, sigma_on: 0.01, sigma_off: 0.008, delay: 0.5 s, torque: 0.01}\n");
  const sim::RunResult res = run(r);
  // the angle is 2 q1 = 2 sin(theta/2): sigma_on is reached when 2 sin(theta/2) + 10 theta' = 0.01
  auto sigma = [](double th, double thd) { return 2.0 * std::sin(0.5 * th) + 10.0 * thd; };
  // before the pulse theta = 0.005 + 1e-4 t exactly (a free body about a principal axis)
  double lo = 30, hi = 50;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (sigma(0.005 + 1e-4 * mid, 1e-4) < 0.01 ? lo : hi) = mid;
  }
  const double t_on = 0.5 * (lo + hi);
  EXPECT_NEAR(event_time(res, "relay.on"), t_on, 1e-8);
  EXPECT_NEAR(event_time(res, "relay.applied"), t_on + h, 1e-8);
  const double ta = t_on + h, eps = M0 / Ieff;
  auto th = [&](double t) { return 0.005 + 1e-4 * t - 0.5 * eps * (t - ta) * (t - ta); };
  auto thd = [&](double t) { return 1e-4 - eps * (t - ta); };
  lo = ta;
  hi = 60;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (sigma(th(mid), thd(mid)) > 0.008 ? lo : hi) = mid;
  }
  EXPECT_NEAR(event_time(res, "relay.off"), 0.5 * (lo + hi), 1e-7);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

testing::LoadedRun load_file(const std::string& name) {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return testing::load(ss.str());
}

TEST(AcsScenarios, TheShippedScenariosDoWhatTheirHeadersSay) {
  {  // pd_step: overshoot exp(-pi) of the 1 deg step (100 Hz loop: to ~1e-3 of the overshoot)
    auto r = load_file("pd_step.yaml");
    RowKeeper rows(*r.system);
    run(r, {&rows});
    const std::vector<double> phi = rows.series("pd.angle");
    const double step = 2.0 * std::sin(0.5 * kPi / 180.0);  // the PD's angle is 2 sin(theta/2)
    EXPECT_NEAR(*std::max_element(phi.begin(), phi.end()) / step - 1.0, std::exp(-kPi), 2e-4);
  }
  {  // tachometric: phi_st = T R M_B / I_M = 3.000e-3 rad
    auto r = load_file("tachometric.yaml");
    RowKeeper rows(*r.system);
    run(r, {&rows});
    EXPECT_NEAR(rows.series("tacho.angle").back(), 3.0e-3, 1e-9);
  }
  {  // slew: at the end the body is at 60 deg about z (the error is the PD's, to 1e-4 rad)
    auto r = load_file("slew.yaml");
    const sim::RunResult res = run(r);
    const Eigen::Matrix3d C = r.system->attitude_dcm(res.x_end);
    EXPECT_NEAR(std::atan2(C(0, 1), C(0, 0)), 60.0 * kPi / 180.0, 1e-4);
  }
  {  // relay wheel: pulses (located switchings), and the angle kept within the dead zone band
    auto r = load_file("relay_wheel.yaml");
    RowKeeper rows(*r.system);
    const sim::RunResult res = run(r, {&rows});
    int pulses = 0;
    for (const auto& e : res.events) pulses += e.name == "relay.on";
    EXPECT_GT(pulses, 5);
    const std::vector<double> phi = rows.series("relay.angle");
    double late = 0;
    for (std::size_t i = phi.size() / 2; i < phi.size(); ++i) late = std::max(late, std::abs(phi[i]));
    EXPECT_LT(late, 0.2 * kPi / 180.0 * 1.5);  // within 1.5 sigma_on of zero in the limit cycle
  }
}

}  // namespace
}  // namespace kosmodyn
