// Thrusters and tanks in the spacecraft assembly (issue 14) against closed forms: the book's
// Example 3.2 slew fuel (digest book_ch3_4 V2), the momentum of body + expelled propellant (D2,
// book_ch1 [E9.3]), the valve's delays and on-time limits located as events, an emptying tank,
// failures, and the two definitions of the specific impulse (book_ch1 T6).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/models/actuators/thruster.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;
using testing::scenario_text;

using testing::load;
using testing::RowKeeper;
namespace act = models::actuators;
constexpr double kPi = 3.14159265358979323846;

/// A free body (no disturbance) in a high orbit, attitude and rate relative to the inertial frame.
std::string head(double t_final, double output, const std::string& moments, double mass_kg, const std::string& rate = "[0, 0, 0]",
                 double base_period = 0.1, const std::string& integrator = "{method: dop853, rtol: 1e-12, atol: 1e-14}") {
  return "name: t\nkind: spacecraft\nintegrator: " + integrator + "\nrun: {t_final: " + std::to_string(t_final) +
         ", output_interval: " + std::to_string(output) +
         "}\nconstants: modern\norbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
         "spacecraft: {mass: " + std::to_string(mass_kg) + " kg, moments_of_inertia: " + moments +
         "}\nattitude: {reference: inertial, angles: [0, 0, 0], rate: " + rate +
         "}\ndisturbances: {gravity_gradient: false}\nclock: {base_period: " + std::to_string(base_period) + "}\n";
}

std::vector<double> event_times(const sim::RunResult& r, const std::string& name) {
  std::vector<double> out;
  for (const auto& e : r.events)
    if (e.name == name) out.push_back(e.t_s);
  return out;
}

// ---- the book's slew (Example 3.2) ----------------------------------------------------------------

TEST(Thrusters, RestToRestSlewUsesTheFuelOfExample32) {
  // Example 3.2 (digest V2): J = 1e5 kg m^2, omega_n = 1 deg/s, L = 1 m, I = 100 s with the book's
  // g = 9.8: m = 2 U_m omega_n = 2 J omega_n / (g I L) = 3.5619 kg per slew (spin-up + braking).
  // The book's setup (seed line 2909): one thruster of thrust P at arm L per torque sign. Here
  // P = 100 N, so t1 = J omega_n / (P L) = 17.4533 s; each pulse is an on_time command of t1
  // (the valve's opening and closing are located events), braking 100 s after the start.
  const double J = 1e5, P = 100.0, L = 1.0, q = 100.0, g = 9.8, w_n = kPi / 180.0;
  const double t1 = J * w_n / (P * L), t_brake = 100.0;
  char t1s[32];
  std::snprintf(t1s, sizeof t1s, "%.17g", t1);
  auto r = load(head(130, 1, "[1e5, 1e5, 1e5]", 5000) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 50 kg}\n"
                "  - {type: thruster, name: up, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,"
                " tank: tank, command: spin.value, command_kind: on_time}\n"
                "  - {type: thruster, name: down, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,"
                " tank: tank, command: brake.value, command_kind: on_time}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: spin, unit: s, initial: " + std::string(t1s) + ", final: 0, step_time: 0.1 s}\n"
                "  - {type: command_profile, name: brake, unit: s, initial: 0, final: " + std::string(t1s) +
                ", step_time: 100 s, step_times: [100.1 s], step_values: [0]}\n");
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  // the valve events: each opens at its tick (no delay: at once, no event) and closes t1 later,
  // located to the event tolerance
  const std::vector<double> up = event_times(res, "up.valve"), down = event_times(res, "down.valve");
  ASSERT_EQ(up.size(), 1u);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_NEAR(up[0], t1, 1e-9);
  EXPECT_NEAR(down[0], t_brake + t1, 1e-9);
  EXPECT_EQ(r.system->thruster_record(0, res.t_end_s).pulses, 1);
  EXPECT_EQ(r.system->thruster_record(1, res.t_end_s).pulses, 1);
  // the fuel: 2 U_m omega_n with U_m = J / (g I L)
  const double U_m = J / (g * q * L);
  const double used = 50.0 - r.system->tank_propellant_kg(res.x_end, 0);
  EXPECT_NEAR(used, 2.0 * U_m * w_n, 1e-12 * used);
  EXPECT_NEAR(2.0 * U_m * w_n, 3.5619, 1e-4);  // the book: 3.56 kg
  // the rate: omega_n during the coast, zero after braking; the angle omega_n t_brake
  const std::vector<double> wx = rows.series("w_B.x");
  const std::vector<double>& t = rows.t();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > t1 + 1e-6 && t[i] < t_brake - 1e-6) {
      EXPECT_NEAR(wx[i], w_n, 1e-12) << t[i];
    }
    if (t[i] > t_brake + t1 + 1e-6) {
      EXPECT_NEAR(wx[i], 0.0, 1e-12) << t[i];
    }
  }
  const Eigen::Vector4d q_end = res.x_end.segment<4>(static_cast<Eigen::Index>(r.system->layout().block("sc.q_BI").offset));
  EXPECT_NEAR(2.0 * std::atan2(q_end.segment<3>(1).norm(), std::abs(q_end[0])), w_n * t_brake, 1e-9);
}

TEST(Thrusters, APureCoupleLeavesTheOrbitAloneAndBurnsTwiceTheBooksSingleThrusterFuel) {
  // A pair at y = +-L/2 firing along -+z: a couple P L about x and no net force. The same rate
  // change J dw = P L T as one thruster at arm L, but two thrusters burn: 2 P T / (g q) = 2 U_m dw.
  // (The book's U_m = J / (g I L) counts one thruster at arm L; for a pair it is twice that.)
  const double J = 200.0, P = 2.0, L = 1.5, q = 220.0, T = 3.0;
  auto r = load(head(10, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value}\n"
                "  - {type: thruster, name: b, position: [0, -0.75 m, 0], direction: [0, 0, -1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 3 s}\n");
  const sim::Vector x0 = r.loaded.job->initial_state();
  const sim::RunResult res = run(r);
  const Eigen::Vector3d w_end = r.system->body_rate_B(res.x_end);
  EXPECT_NEAR(w_end.x(), P * L * T / J, 1e-13);
  EXPECT_NEAR(w_end.y(), 0.0, 1e-15);
  EXPECT_NEAR(w_end.z(), 0.0, 1e-15);
  const double used = 5.0 - r.system->tank_propellant_kg(res.x_end, 0);
  EXPECT_NEAR(used, 2.0 * P * T / (act::kStandardGravity_m_s2 * q), 1e-13);
  EXPECT_NEAR(used, 2.0 * (J / (act::kStandardGravity_m_s2 * q * L)) * w_end.x(), 1e-12);
  // the orbit: the couple gives no force, so the centre of mass moves as it would without jets
  auto free = load(head(10, 0.5, "[200, 300, 250]", 400));
  const sim::RunResult res_free = run(free);
  const auto& lay = r.system->layout();
  const auto v = static_cast<Eigen::Index>(lay.block("sc.v_I").offset);
  EXPECT_LT((res.x_end.segment<3>(v) - res_free.x_end.segment<3>(v)).norm(), 1e-9);  // m/s, against ~3.9 km/s
  (void)x0;
}

// ---- momentum of body + expelled propellant ----------------------------------------------------------

TEST(Thrusters, BodyMomentumChangeEqualsTheJetsAngularImpulse) {
  // At rest, a couple about the principal x axis keeps its direction in inertial space, so the
  // body's momentum after a firing of T is P L T along the inertial x axis (book_ch1 [E9.3],
  // I w' = l m w with m w = P T): to 1e-10 relative, as the issue asks.
  auto r = load(head(6, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value}\n"
                "  - {type: thruster, name: b, position: [0, -0.75 m, 0], direction: [0, 0, -1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 3 s}\n");
  const sim::RunResult res = run(r);
  const Eigen::Vector3d H = r.system->attitude_momentum_I(res.x_end);
  const double PLT = 2.0 * 1.5 * 3.0;
  EXPECT_LT((H - Eigen::Vector3d(PLT, 0, 0)).norm() / PLT, 1e-10);
  EXPECT_LT((r.system->jets_body_angular_impulse_I(res.x_end) - Eigen::Vector3d(PLT, 0, 0)).norm() / PLT, 1e-10);
}

TEST(Thrusters, TotalMomentumAndEnergyWithTheExpelledPropellantAreInvariantsOfATumblingFiringBody) {
  // Off-axis thrusters (net force and torque) pulse on a tumbling asymmetric body on its orbit.
  // The orbit's m r x v and the body's C_IB J w change; their sum less the jets' angular impulse
  // (the moment of the thrust and of the propellant leaving at the spacecraft's velocity) stays
  // put, and so does the energy less the jets' work: the bookkeeping of a variable-mass body.
  auto r = load(head(40, 0.5, "[120, 180, 150]", 300, "[0.05, -0.03, 0.04]", 0.1, "{method: dop853, rtol: 1e-13, atol: 1e-15}") +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 20 kg}\n"
                "  - {type: thruster, name: a, position: [0.4 m, 0.9 m, -0.3 m], direction: [0.2, 0.1, 1], thrust: 10 N, isp: 200 s, tank: tank,"
                " command: pa.value, command_kind: on_time, min_on: 0.3 s}\n"
                "  - {type: thruster, name: b, position: [-0.6 m, 0.2 m, 0.8 m], direction: [1, -0.3, 0.1], thrust: 5 N, isp: 150 s, tank: tank,"
                " command: pb.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: pa, unit: s, initial: 0, final: 0.37, step_time: 2 s, step_times: [2.1 s, 9 s, 9.1 s],"
                " step_values: [0, 1.3, 0]}\n"
                "  - {type: command_profile, name: pb, unit: \"1\", initial: 0, final: 1, step_time: 5 s, step_times: [17.3 s], step_values: [0]}\n");
  RowKeeper rows(*r.system);
  const sim::Vector x0 = r.loaded.job->initial_state();
  run(r, {&rows});
  // The whole system (orbit + body; |H| ~ 3e13 N m s, so this checks the orbit's bookkeeping:
  // dropping the propellant's m_dot r x v would show at 2e-4, the thrust's r x F at 1e-4) ...
  const Eigen::Vector3d H0 = r.system->angular_momentum_I(0, x0);
  const double E0 = r.system->energy(0, x0);
  // ... and the body alone: C_IB J w less the thrust's moment about the centre of mass, and the
  // rotational energy less the torque's work (|H_body| ~ 10 N m s)
  const Eigen::Vector3d Hb0 = r.system->attitude_momentum_I(x0);
  const double Tb0 = r.system->rotational_kinetic_energy(x0);
  double worst_H = 0, worst_E = 0, worst_Hb = 0, worst_Tb = 0, moved = 0;
  for (const sim::Vector& x : rows.x()) {
    worst_H = std::max(worst_H, (r.system->angular_momentum_I(0, x) - H0).norm() / H0.norm());
    worst_E = std::max(worst_E, std::abs(r.system->energy(0, x) - E0) / std::abs(E0));
    const Eigen::Vector3d Hb = r.system->attitude_momentum_I(x);
    worst_Hb = std::max(worst_Hb, (Hb - r.system->jets_body_angular_impulse_I(x) - Hb0).norm() / Hb0.norm());
    worst_Tb = std::max(worst_Tb, std::abs(r.system->rotational_kinetic_energy(x) - r.system->jets_body_work_J(x) - Tb0) / Tb0);
    moved = std::max(moved, (Hb - Hb0).norm());
  }
  EXPECT_GT(moved, 2.0 * Hb0.norm());  // the jets did change the body's momentum
  EXPECT_LT(worst_H, 1e-12);
  EXPECT_LT(worst_E, 1e-12);
  EXPECT_LT(worst_Hb, 1e-10);
  EXPECT_LT(worst_Tb, 1e-10);
  std::printf("[measured] invariants with firing jets: H %.2e, E %.2e; body H %.2e, T %.2e relative\n", worst_H, worst_E, worst_Hb, worst_Tb);
}

// ---- the valve ------------------------------------------------------------------------------------------

TEST(Thrusters, DelaysAndMinimumAndMaximumOnTimeAreLocated) {
  // tau0 = 0.05 s, tau1 = 0.03 s, min_on = 0.5 s, max_on = 2 s. A 0.2 s command at t = 1 s opens
  // the valve at 1.05 s and closes it at max(1.2, 1 + 0.5) + 0.03 = 1.53 s. A command held from
  // 3 s opens at 3.05 s and is cut at 5.05 s by max_on; the valve stays shut until the command
  // drops (6 s) and comes back (7 s): open again at 7.05 s.
  auto r = load(head(9, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value, opening_delay: 0.05 s, closing_delay: 0.03 s, min_on: 0.5 s, max_on: 2 s}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 0, final: 1, step_time: 1 s,"
                " step_times: [1.2 s, 3 s, 6 s, 7 s], step_values: [0, 1, 0, 1]}\n");
  const sim::RunResult res = run(r);
  const std::vector<double> valve = event_times(res, "a.valve"), cut = event_times(res, "a.max_on");
  ASSERT_EQ(valve.size(), 4u);
  EXPECT_NEAR(valve[0], 1.05, 1e-9);
  EXPECT_NEAR(valve[1], 1.53, 1e-9);
  EXPECT_NEAR(valve[2], 3.05, 1e-9);
  EXPECT_NEAR(valve[3], 7.05, 1e-9);
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(cut[0], 5.05, 1e-9);
  const auto rec = r.system->thruster_record(0, res.t_end_s);
  EXPECT_EQ(rec.pulses, 3);
  EXPECT_NEAR(rec.on_time_s, 0.48 + 2.0 + (9.0 - 7.05), 1e-9);
  EXPECT_TRUE(r.system->thruster_open(0));
}

TEST(Thrusters, TheValveRampsOfFig143GiveTheClosedFormImpulse) {
  // Book Fig. 1.43, solid line (digest book_ch1 [E10.4], A3): a pure couple (2 x 2 N at +-0.75 m,
  // 3 N m at full thrust) with tau0 = 0.05 s, tau1 = 0.03 s, a rise of 0.1 s, a fall of 0.2 s (P -> 0)
  // down to a quarter of P, then a tail-off of time constant 0.05 s. The command is on from 0 s to
  // 3 s. By hand: the valve opens at 0.05 s, the rise ends at 0.15 s, the valve closes at 3.03 s,
  // the fall to 0.25 ends 0.75 x 0.2 s later (3.18 s), the tail-off at 3.18 + 0.05 ln(0.25 / 1e-6) s.
  // The thrust integral F = 0.1/2 + (3.03 - 0.15) + (1 + 0.25)/2 x 0.15 + 0.05 (0.25 - 1e-6) s; the
  // body (at rest, principal axes) ends with H = 3 N m x F about inertial x, each tank loses
  // 2 x P / (g q) x F. Tolerances: 1e-10 relative (the for the impulse), events 1e-9 s.
  auto r = load(head(5, 0.01, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value, opening_delay: 0.05 s, closing_delay: 0.03 s,"
                " ramp: {rise: 0.1 s, fall: 0.2 s, tail_fraction: 0.25, tail_time_constant: 0.05 s}}\n"
                "  - {type: thruster, name: b, position: [0, -0.75 m, 0], direction: [0, 0, -1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value, opening_delay: 0.05 s, closing_delay: 0.03 s,"
                " ramp: {rise: 0.1 s, fall: 0.2 s, tail_fraction: 0.25, tail_time_constant: 0.05 s}}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 3 s}\n");
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  const double tail_end = 3.18 + 0.05 * std::log(0.25 / 1e-6);
  const std::vector<double> ramp = event_times(res, "a.ramp"), valve = event_times(res, "a.valve");
  ASSERT_EQ(valve.size(), 2u);
  EXPECT_NEAR(valve[0], 0.05, 1e-9);
  EXPECT_NEAR(valve[1], 3.03, 1e-9);
  ASSERT_EQ(ramp.size(), 3u);
  EXPECT_NEAR(ramp[0], 0.15, 1e-9);
  EXPECT_NEAR(ramp[1], 3.18, 1e-9);
  EXPECT_NEAR(ramp[2], tail_end, 1e-9);
  const double F = 0.05 + (3.03 - 0.15) + 0.625 * 0.15 + 0.05 * (0.25 - 1e-6);
  const Eigen::Vector3d H = r.system->attitude_momentum_I(res.x_end);
  EXPECT_LT((H - Eigen::Vector3d(3.0 * F, 0, 0)).norm() / (3.0 * F), 1e-10);
  const auto rec = r.system->thruster_record(0, res.t_end_s);
  EXPECT_NEAR(rec.full_thrust_time_s, F, 1e-12);
  EXPECT_NEAR(rec.on_time_s, 3.03 - 0.05, 1e-9);  // the valve's time open, not the thrust's
  const double used = 5.0 - r.system->tank_propellant_kg(res.x_end, 0);
  EXPECT_NEAR(used, 2 * 2.0 / (act::kStandardGravity_m_s2 * 220.0) * F, 1e-10 * used);
  // the thrust signal: half of P halfway up the rise, P on the plateau, 0.25 P + the fall's half at
  // 3.105 s, the tail-off's exponential, zero after it
  const std::vector<double> thrust = rows.series("a.thrust");
  auto at = [&](double t) {
    for (std::size_t i = 0; i < rows.t().size(); ++i)
      if (std::abs(rows.t()[i] - t) < 1e-9) return thrust[i];
    ADD_FAILURE() << "no row at " << t;
    return 0.0;
  };
  EXPECT_NEAR(at(0.1), 1.0, 1e-9);
  EXPECT_NEAR(at(2.0), 2.0, 1e-12);
  EXPECT_NEAR(at(3.13), 2.0 * (1.0 - 0.1 / 0.2), 1e-9);
  EXPECT_NEAR(at(3.23), 2.0 * 0.25 * std::exp(-0.05 / 0.05), 1e-9);
  EXPECT_EQ(at(4.0), 0.0);
}

TEST(Thrusters, AnEmptyTankStopsItsThrustersAtTheLocatedTime) {
  // 0.02 kg at P / (g q) = 10 / (9.80665 * 50) kg/s lasts 0.98067 s; the thruster then stops for
  // good (its command stays on), the propellant is exactly zero and the rate stays where it was.
  auto r = load(head(4, 0.25, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 0.02 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 10 N, isp: 50 s, tank: tank,"
                " command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1}\n");
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  const double t_empty = 0.02 / (10.0 / (act::kStandardGravity_m_s2 * 50.0));
  const std::vector<double> empty = event_times(res, "tank.empty");
  ASSERT_EQ(empty.size(), 1u);
  EXPECT_NEAR(empty[0], t_empty, 1e-8);
  EXPECT_NEAR(r.system->tank_empty_at_s(0), t_empty, 1e-8);
  EXPECT_EQ(r.system->tank_propellant_kg(res.x_end, 0), 0.0);
  EXPECT_FALSE(r.system->thruster_open(0));
  EXPECT_NEAR(r.system->body_rate_B(res.x_end).x(), 10.0 * 0.75 * t_empty / 200.0, 1e-10);
  const std::vector<double> prop = rows.series("tank.propellant");
  for (double p : prop) EXPECT_GE(p, -1e-12);
}

TEST(Thrusters, FailuresOffAndStuckOnOverrideTheCommand) {
  // a fires from 0 and fails off at 2 s; b is never commanded and sticks on at 3 s.
  auto r = load(head(5, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank,"
                " command: fire.value, failure: {mode: off, time: 2 s}}\n"
                "  - {type: thruster, name: b, position: [0, -0.75 m, 0], direction: [0, 0, -1], thrust: 2 N, isp: 220 s, tank: tank,"
                " failure: {mode: stuck_on, time: 3 s}}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1}\n");
  const sim::RunResult res = run(r);
  EXPECT_NEAR(event_times(res, "a.failure").at(0), 2.0, 1e-9);
  EXPECT_NEAR(event_times(res, "b.failure").at(0), 3.0, 1e-9);
  EXPECT_FALSE(r.system->thruster_open(0));
  EXPECT_TRUE(r.system->thruster_open(1));
  EXPECT_NEAR(r.system->thruster_record(0, 5.0).on_time_s, 2.0, 1e-9);
  EXPECT_NEAR(r.system->thruster_record(1, 5.0).on_time_s, 2.0, 1e-9);
  // a and b are the two halves of a couple about +x (0.75 m arms, 1.5 N m each), 2 s each
  EXPECT_NEAR(r.system->body_rate_B(res.x_end).x(), 1.5 * (2.0 + 2.0) / 200.0, 1e-12);
}

TEST(Thrusters, BothSpecificImpulseDefinitionsGiveTheSameMassFlow) {
  // book_ch1 T6: q = w/g in s, or q = w in m/s. 100 s at the book's g = 9.8 is w = 980 m/s.
  act::ThrusterParams p;
  p.name = "t";
  p.thrust_N = 9.8;
  p.isp_s = 100.0;
  p.isp_gravity_m_s2 = act::kBookGravity_m_s2;
  EXPECT_DOUBLE_EQ(act::exhaust_velocity_m_s(p), 980.0);
  EXPECT_DOUBLE_EQ(act::mass_flow_kg_s(p), 0.01);
  EXPECT_DOUBLE_EQ(act::isp_seconds_from_exhaust_velocity(980.0, 9.8), 100.0);
  const std::string body = "  - {type: propellant_tank, name: tank, propellant: 1 kg}\n"
                           "flight_software:\n  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 2 s}\n";
  auto a = load(head(3, 0.5, "[200, 300, 250]", 400) + "actuators:\n" +
                "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 9.8 N, isp: 100 s, isp_gravity: 9.8, tank: tank,"
                " command: fire.value}\n" + body);
  auto b = load(head(3, 0.5, "[200, 300, 250]", 400) + "actuators:\n" +
                "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 9.8 N, exhaust_velocity: 980 m/s, tank: tank,"
                " command: fire.value}\n" + body);
  const sim::RunResult ra = run(a), rb = run(b);
  EXPECT_NEAR(1.0 - a.system->tank_propellant_kg(ra.x_end, 0), 0.02, 1e-13);
  EXPECT_NEAR(1.0 - b.system->tank_propellant_kg(rb.x_end, 0), 0.02, 1e-13);
}

TEST(Thrusters, ThrustAndDirectionErrorsAreTheHardwareNotTheNominal) {
  // thrust_error 0.1 and a 2 deg misalignment about x: the built thruster pushes 1.1 P along the
  // direction turned by 2 deg; the nominal values stay for an allocation.
  auto r = load(head(1, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 1 kg}\n"
                "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tank,"
                " thrust_error: 0.1, misalignment: [2 deg, 0, 0]}\n");
  const auto& th = r.system->model().thrusters.at(0);
  EXPECT_DOUBLE_EQ(th.params.thrust_N, 2.2);
  EXPECT_DOUBLE_EQ(th.nominal_thrust_N, 2.0);
  const double a = 2.0 * kPi / 180.0;
  EXPECT_NEAR((th.params.direction_B - Eigen::Vector3d(0, -std::sin(a), std::cos(a))).norm(), 0.0, 1e-15);
}

// ---- bad input ---------------------------------------------------------------------------------------------

TEST(ThrusterLoading, BadThrusterKeysAreNamed) {
  const std::string h = head(1, 0.5, "[200, 300, 250]", 400);
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what); };
  const std::string tank = "actuators:\n  - {type: propellant_tank, name: tank, propellant: 1 kg}\n";
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, exhaust_velocity: 2000 m/s, tank: tank}\n",
             "one of isp and exhaust_velocity");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, tank: tank}\n", "exhaust_velocity");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tnak}\n",
             "did you mean 'tank'");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 0], thrust: 2 N, isp: 200 s, tank: tank}\n",
             "direction");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: -2 N, isp: 200 s, tank: tank}\n",
             "thrust");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tank, min_on: 1 s, max_on: 0.5 s}\n",
             "max_on");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tank, command: p.value, command_kind: on_time}\n"
                    "flight_software:\n  - {type: command_profile, name: p, unit: \"1\", initial: 1}\n",
             "a signal in s");
  fails_with("actuators:\n  - {type: propellant_tank, name: tank, propellant: 500 kg}\n", "less than the spacecraft's mass");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tank, ramp: {fall: 1 s, tail_fraction: 0.3}}\n",
             "actuators[1].ramp: expected a consistent ramp, got thruster 'a': ramp: a tail_fraction > 0 needs a tail_time_constant > 0 s");
  fails_with(tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, propellant: cold_gas, tank: tank}\n",
             "propellant");
  // a propellant class of book §1.10 gives the midpoint of the book's range (hydrazine 180-230 s)
  auto r = load(h + tank + "  - {type: thruster, name: a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, propellant: hydrazine, tank: tank}\n");
  EXPECT_DOUBLE_EQ(r.system->model().thrusters.at(0).params.isp_s, 205.0);
  fails_with("actuators: []\nflight_software:\n  - {type: command_profile, name: p, unit: s, initial: 1, step_time: 2 s, step_times: [1 s], step_values: [0]}\n",
             "step_times");
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

std::vector<double> openings(const sim::RunResult& r, const std::string& relay, double after) {
  std::vector<double> out;
  for (const auto& e : r.events)
    if (e.name == relay + ".on" && e.t_s > after) out.push_back(e.t_s);
  return out;
}

TEST(ThrusterLoading, TheFig31SetIsTheListedTwelveThrusterLayout) {
  // A thruster_set with layout fig3_1 (book §3.1, Fig. 3.1) expands into the 12 thrusters that
  // scenarios/acs/jet_three_axis_hold.yaml lists by hand (the same sites, directions and order):
  // the run must be the same run, state for state and bit for bit, over 3000 s of relay control.
  const std::string listed = scenario_text("jet_three_axis_hold.yaml");
  const std::size_t from = listed.find("  # A1: +x couple"), to = listed.find("flight_software:");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const std::string set = listed.substr(0, from) +
                          "  - {type: thruster_set, name: rcs, layout: fig3_1, thrust: 0.5 N, arms: [2 m, 1.6 m, 1.2 m], isp: 220 s, tank: tank,\n"
                          "     command_x: rx.state, command_y: ry.state, command_z: rz.state}\n" +
                          listed.substr(to);
  auto a = load(listed);
  auto b = load(set);
  const auto& ta = a.system->model().thrusters;
  const auto& tb = b.system->model().thrusters;
  ASSERT_EQ(ta.size(), 12u);
  ASSERT_EQ(tb.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_EQ(tb[k].params.name, "rcs_" + ta[k].params.name);
    EXPECT_EQ(tb[k].params.position_B, ta[k].params.position_B) << ta[k].params.name;
    EXPECT_EQ(tb[k].params.direction_B, ta[k].params.direction_B) << ta[k].params.name;
    EXPECT_EQ(tb[k].fire_when, ta[k].fire_when) << ta[k].params.name;
  }
  // the couples of Fig. 3.1: A1 +P L1 about x, B1 +P L2 about y, C1 +P L3 about z (0.5 N x 2, 1.6, 1.2 m)
  const double expected[3] = {1.0, 0.8, 0.6};
  for (int axis = 0; axis < 3; ++axis) {
    const auto& p = tb[static_cast<std::size_t>(4 * axis)].params;
    const auto& q = tb[static_cast<std::size_t>(4 * axis + 1)].params;
    const Eigen::Vector3d couple = p.position_B.cross(p.thrust_N * p.direction_B) + q.position_B.cross(q.thrust_N * q.direction_B);
    EXPECT_NEAR(couple[axis], expected[axis], 1e-15);
    EXPECT_NEAR(couple.norm(), expected[axis], 1e-15);
    EXPECT_EQ((p.thrust_N * p.direction_B + q.thrust_N * q.direction_B).norm(), 0.0);
  }
  RowKeeper ka(*a.system), kb(*b.system);
  run(a, {&ka});
  run(b, {&kb});
  ASSERT_EQ(ka.x().size(), kb.x().size());
  for (std::size_t i = 0; i < ka.x().size(); ++i) ASSERT_EQ(ka.x()[i], kb.x()[i]) << "row " << i;
  EXPECT_GT(ka.x().size(), 3000u);
}

TEST(ThrusterLoading, BadThrusterSetKeysAreNamed) {
  const std::string h = head(1, 0.5, "[200, 300, 250]", 400);
  auto message = [&](const std::string& body) { return testing::load_error(h + body); };
  const std::string tank = "actuators:\n  - {type: propellant_tank, name: tank, propellant: 1 kg}\n";
  EXPECT_EQ(message(tank + "  - {type: thruster_set, name: rcs, thrust: 1 N, arms: [1 m, 0, 1 m], isp: 200 s, tank: tank}\n"),
            "test.yaml:13: actuators[1].arms: expected three separations L1, L2, L3 > 0, got 0 m at [1]");
  EXPECT_NE(message(tank + "  - {type: thruster_set, name: rcs, thrust: 1 N, arms: [1 m, 1 m, 1 m], isp: 200 s, tank: tnak}\n").find("did you mean 'tank'"),
            std::string::npos);
  EXPECT_NE(message(tank + "  - {type: thruster_set, name: rcs, layout: fig3_2, thrust: 1 N, arms: [1 m, 1 m, 1 m], isp: 200 s, tank: tank}\n")
                .find("actuators[1].layout"),
            std::string::npos);
  EXPECT_NE(message(tank + "  - {type: thruster_set, name: rcs, thrust: 1 N, arms: [1 m, 1 m, 1 m], isp: 200 s, tank: tank, command_y: p.value}\n"
                           "flight_software:\n  - {type: command_profile, name: p, unit: s, initial: 1}\n")
                .find("a signal in 1 for `command_y`"),
            std::string::npos);
  EXPECT_NE(message(tank + "  - {type: thruster_set, name: rcs, thrust: 1 N, arms: [1 m, 1 m, 1 m], isp: 200 s, tank: tank}\n"
                           "  - {type: thruster, name: rcs_B2a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 200 s, tank: tank}\n")
                .find("a name used once"),
            std::string::npos);
}

TEST(JetRelay, OneSidedCycleUnderAConstantDisturbanceHasTheBooksPeriodAndFuelV3) {
  // scenarios/acs/jet_one_sided_cycle.yaml: M_B = 0.01 N m, four times the onset threshold
  // J dphi'^2 / (4 phi0) = 2.5e-3 N m (digest §1.5). Only the thruster against the disturbance
  // fires; the jets' mean torque balances M_B, so the pulses (M dt = 0.1 N m s each) come every
  // M dt / M_B = 10 s, the period of two elementary cycles is T = 2 dphi' / eps_B = 20 s, and the
  // mean fuel rate is U_m eps_B = M_B / (g I L) = 1.0204e-5 kg/s: exact in the settled cycle, since
  // the impulse balance holds whatever phi0, the tilt of the switching lines and the start.
  auto r = load(scenario_text("jet_one_sided_cycle.yaml"));
  const sim::RunResult res = run(r);
  const double M_B = 0.01, M = 1.0, dt = 0.1, J = 1000.0, g = 9.8, q = 100.0, L = 1.0;
  EXPECT_EQ(r.system->thruster_record(0, res.t_end_s).pulses, 0);  // jet_p: never
  const std::vector<double> on = openings(res, "relay", 1000.0);
  ASSERT_GT(on.size(), 50u);
  // the period of the settled cycle: every second pulse, 2 dphi'/eps_B = 2 (M dt / J) / (M_B / J)
  const double T_book = 2.0 * (M * dt / J) / (M_B / J);
  EXPECT_NEAR(T_book, 20.0, 1e-12);
  for (std::size_t i = 2; i < on.size(); ++i) EXPECT_NEAR(on[i] - on[i - 2], T_book, 1e-6) << on[i];
  // mean fuel over whole periods (from the located pulses: M dt of impulse per pulse, P dt / (g q) of fuel)
  const double fuel_per_pulse = (M / L) * dt / (g * q);
  const std::size_t n = (on.size() - 1) / 2 * 2;
  const double rate = n * fuel_per_pulse / (on[n] - on[0]);
  EXPECT_NEAR(rate, (J / (g * q * L)) * (M_B / J), 1e-9 * rate);
  EXPECT_NEAR(rate, 1.0204081632653e-5, 1e-15);
}

TEST(JetRelay, BelowTheOnsetThresholdTheCycleStaysTwoSided) {
  // The same channel with M_B = 5e-4 N m, a fifth of the threshold: both thrusters keep firing.
  std::string text = scenario_text("jet_one_sided_cycle.yaml");
  const std::string from = "torque_B: [0.01 N m, 0, 0]";
  text.replace(text.find(from), from.size(), "torque_B: [5e-4 N m, 0, 0]");
  auto r = load(text);
  RowKeeper rows(*r.system);  // rows at the grid and after every event (a pulse's start among them)
  run(r, {&rows});
  const std::vector<double> vp = rows.series("jet_p.valve"), vn = rows.series("jet_n.valve");
  int late_p = 0, late_n = 0;
  for (std::size_t i = 0; i < rows.t().size(); ++i) {
    if (rows.t()[i] < 1500.0) continue;
    late_p += vp[i] > 0.5;
    late_n += vn[i] > 0.5;
  }
  EXPECT_GT(late_p, 5);
  EXPECT_GT(late_n, 5);
}

}  // namespace
}  // namespace kosmodyn

#include "kosmodyn/scenario/jet_loop_check.hpp"

namespace kosmodyn {
namespace {

TEST(JetRelay, TwoSidedCycleMatchesTheFinitePulsePhasePlanePrediction) {
  // scenarios/acs/jet_two_sided_cycle.yaml settles on an asymmetric two-sided cycle. The finite-
  // pulse closed form (control/phase_plane.hpp; derived in docs/phase_plane.md and checked there
  // against an exact piecewise integration) gives, for the measured coast rate a, the other coast
  // rate b = dphi' - a, the period and the fuel rate; the book's impulsive period is 5 % off.
  // Tolerance 1e-6: the relay reads the angle as 2 q_x (not phi), which the closed form does not
  // (about 1e-7 of the period here), and the switchings are located to 1e-10 s.
  scenario::LoadedScenario s = scenario::load_scenario_text(scenario_text("jet_two_sided_cycle.yaml"), "jet_two_sided_cycle.yaml",
                                                            scenario::builtin_registry());
  const scenario::JetLoopCheck c = scenario::check_jet_loop(s, "", true);
  ASSERT_TRUE(c.measured.has_value());
  const scenario::MeasuredJetCycle& m = *c.measured;
  const control::JetLoopPrediction p = control::predict_jet_loop(c.request);
  ASSERT_TRUE(p.two_sided_finite_given.has_value());
  const control::FinitePulseCycle& f = *p.two_sided_finite_given;
  ASSERT_TRUE(f.exists) << f.why_not;
  EXPECT_NEAR(m.rate_left_rad_s + m.rate_right_rad_s, p.rate_step_rad_s, 1e-6 * p.rate_step_rad_s);
  EXPECT_NEAR(m.rate_right_rad_s, f.rate_right_rad_s, 1e-6 * p.rate_step_rad_s);
  EXPECT_NEAR(m.period_s, f.period_s, 1e-6 * f.period_s);
  EXPECT_NEAR(m.mean_fuel_rate_kg_s, f.mean_fuel_rate_kg_s, 1e-6 * f.mean_fuel_rate_kg_s);
  EXPECT_GT(std::abs(f.impulsive_period_s - m.period_s), 0.04 * m.period_s);  // the book's impulsive estimate
  EXPECT_EQ(m.pulses_positive + m.pulses_negative, 51);
  std::printf("[measured] two-sided cycle %.9f s (predicted %.9f s, impulsive %.4f s), fuel %.6e kg/s\n", m.period_s, f.period_s,
              f.impulsive_period_s, m.mean_fuel_rate_kg_s);
}

TEST(JetRelay, ExampleThreeOneBySimulation) {
  // The book's Example 3.1 (§3.3, digest book_ch3_4 V1): J = 1e5 kg m^2, I = 100 s, L = 1 m,
  // dphi' = 1e-4 rad/s, phi0 = 1e-3 rad, started on the symmetric (maximum-fuel-rate) cycle.
  // Independent expectation, derived by hand: the pulse (P = 100 N, dt = 0.1 s) starts where
  // sigma = phi + tau phi' reaches phi0 at the coast rate a = dphi'/2, i.e. at phi_s = phi0 - tau a;
  // the rate falls linearly from a to -a, so the pulse ends at phi_s, and the coast to -phi_s takes
  // 2 phi_s / a. Hence T = 2 (dt + 2 phi_s / a) = 80.16 s, two pulses of P dt / (g I) per period.
  // Tolerance 1e-7 of the period: the relay reads 2 q_x for phi (an O(phi^3) difference) and the
  // switchings are located to 1e-10 s.
  scenario::LoadedScenario s =
      scenario::load_scenario_text(scenario_text("jet_example_3_1.yaml"), "jet_example_3_1.yaml", scenario::builtin_registry());
  const scenario::JetLoopCheck c = scenario::check_jet_loop(s, "", true);
  ASSERT_TRUE(c.measured.has_value());
  const scenario::MeasuredJetCycle& m = *c.measured;
  const double J = 1e5, I = 100.0, g = 9.8, L = 1.0, P = 100.0, dt = 0.1, phi0 = 1e-3, tau = 0.01;
  const double dphi = P * L * dt / J;  // 1e-4 rad/s, the example's pulse
  ASSERT_NEAR(dphi, 1e-4, 1e-18);
  const double a = dphi / 2, phi_s = phi0 - tau * a;
  const double period = 2 * (dt + 2 * phi_s / a);
  const double fuel_rate = 2 * P * dt / (g * I) / period;
  EXPECT_NEAR(period, 80.16, 1e-12);
  EXPECT_NEAR(m.period_s, period, 1e-7 * period);
  EXPECT_NEAR(m.rate_left_rad_s, a, 1e-7 * a);
  EXPECT_NEAR(m.rate_right_rad_s, a, 1e-7 * a);
  EXPECT_NEAR(m.mean_fuel_rate_kg_s, fuel_rate, 1e-7 * fuel_rate);
  // The book's numbers: U_m = J / (g I L) = 102.04 kg s, printed "= 100"; m_max = U_m dphi'^2 / (4 phi0)
  // is 0.918 kg/h and 22.04 kg/day exactly, printed 0.9 and 21.6 with the rounded U_m. The finite
  // pulse lengthens the period by 2 dt - 4 tau (from 80 s), so the measured rate is 80 / 80.16 of
  // the exact impulsive one, and 1.8 % above the book's rounded figures.
  const double U_m = J / (g * I * L);
  const double impulsive = U_m * dphi * dphi / (4 * phi0);
  EXPECT_NEAR(impulsive * 3600, 0.918367, 1e-6);
  EXPECT_NEAR(m.mean_fuel_rate_kg_s / impulsive, 80.0 / 80.16, 1e-7);
  EXPECT_NEAR(m.mean_fuel_rate_kg_s * 3600, 0.9, 0.021 * 0.9);      // the book's "0.9 kg per hour"
  EXPECT_NEAR(m.mean_fuel_rate_kg_s * 86400, 21.6, 0.021 * 21.6);   // the book's "21.6 kg per day"
  std::printf("[measured] Example 3.1: period %.9f s, fuel %.6f kg/h, %.4f kg/day\n", m.period_s, m.mean_fuel_rate_kg_s * 3600,
              m.mean_fuel_rate_kg_s * 86400);
}

TEST(JetRelay, ThePhasePlaneCheckNamesWhatAScenarioLacks) {
  auto refused = [](const std::string& text, const std::string& what) {
    scenario::LoadedScenario s = scenario::load_scenario_text(text, "t.yaml", scenario::builtin_registry());
    try {
      scenario::check_jet_loop(s, "", false);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string text = scenario_text("jet_two_sided_cycle.yaml");
  refused(scenario_text("jet_slew.yaml"), "no relay");
  std::string one_side = text;
  one_side.replace(one_side.find("fire_when: negative"), 19, "fire_when: positive");
  refused(one_side, "fires no thruster for -1");
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(ThrusterAllocationModule, OnePeriodDeliversTheCommandedTorqueWithPureCouples) {
  // jet_three_axis_pwm.yaml with a stiffer PD (nu = 0.06 1/s) so that every on-time of the first
  // period is above the 20 ms minimum and below the period, run for less than one period: the thrusters fire the
  // allocation of the PD's torque at t = 0. The impulse of the period, sum r_i x F_i t_i / T, is the
  // commanded torque, and sum F_i t_i = 0 (pure couples): both to 1e-12, since the torque lies
  // inside the attainable set. The valves are open exactly the on-times (located closings).
  std::string text = scenario_text("jet_three_axis_pwm.yaml");
  text.replace(text.find("natural_frequency: 0.02"), 23, "natural_frequency: 0.06");
  text.replace(text.find("run: {t_final: 3000 s, output_interval: 1 s}"), 44, "run: {t_final: 0.45 s, output_interval: 0.05 s}");
  auto r = load(text);
  const sim::RunResult res = run(r);
  const auto& m = r.system->model();
  const auto& al = m.thruster_allocations.at(0);
  const auto& bus = r.system->bus();
  const Eigen::Vector3d M_cmd(bus[m.attitude_pds[0].out_torque_B], bus[m.attitude_pds[0].out_torque_B + 1], bus[m.attitude_pds[0].out_torque_B + 2]);
  ASSERT_GT(M_cmd.norm(), 0.1);
  Eigen::Vector3d impulse_torque = Eigen::Vector3d::Zero(), impulse_force = Eigen::Vector3d::Zero();
  int firing = 0;
  for (std::size_t i = 0; i < al.thrusters.size(); ++i) {
    const auto& p = m.thrusters[al.thrusters[i]].params;
    const double t_on = bus[al.out_on_time + i];
    firing += t_on > 0.0;
    if (t_on > 0.0) {
      EXPECT_GE(t_on, 0.02 - 1e-15);
    }
    EXPECT_NEAR(r.system->thruster_record(al.thrusters[i], res.t_end_s).on_time_s, t_on, 1e-9) << p.name;
    impulse_torque += models::actuators::torque_B(p) * t_on;
    impulse_force += models::actuators::force_B(p) * t_on;
  }
  EXPECT_GE(firing, 6);  // a couple about each axis
  EXPECT_LT((impulse_torque / 0.5 - M_cmd).norm(), 1e-12 * M_cmd.norm());
  EXPECT_LT(impulse_force.norm(), 1e-12);
  EXPECT_LT(bus[al.out_error], 1e-12);
}

TEST(ThrusterAllocationModule, ThePwmHoldNeverPushesTheOrbitAndSavesFuelAgainstTheRelays) {
  // The shipped PWM hold: paired on-times are equal, so the jets' net force is zero; the hold settles inside 0.15 deg over the second half, on less propellant
  // than the relay hold of the same spacecraft (jet_three_axis_hold.yaml).
  auto r = load(scenario_text("jet_three_axis_pwm.yaml"));
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  // (at the grid rows: the two closings of a pair are events at the same instant, handled one
  // after the other, and a row between them shows the partner still open for no time at all)
  for (const char* c : {"force.jets_B.x", "force.jets_B.y", "force.jets_B.z"}) {
    const std::vector<double> f = rows.series(c);
    for (std::size_t i = 0; i < f.size(); ++i)
      if (std::abs(rows.t()[i] - std::round(rows.t()[i])) < 1e-12) {
        EXPECT_LT(std::abs(f[i]), 1e-12) << c << " at " << rows.t()[i];
      }
  }
  const std::vector<double> ex = rows.series("pd.error_B.x"), ey = rows.series("pd.error_B.y"), ez = rows.series("pd.error_B.z");
  double worst = 0;
  for (std::size_t i = 0; i < rows.t().size(); ++i)
    if (rows.t()[i] > 1500.0) worst = std::max(worst, std::sqrt(ex[i] * ex[i] + ey[i] * ey[i] + ez[i] * ez[i]));
  EXPECT_LT(worst, 0.15 * kPi / 180.0);
  auto relay = load(scenario_text("jet_three_axis_hold.yaml"));
  const sim::RunResult res_relay = run(relay);
  const double used_pwm = 20.0 - r.system->tank_propellant_kg(res.x_end, 0);
  const double used_relay = 20.0 - relay.system->tank_propellant_kg(res_relay.x_end, 0);
  EXPECT_LT(used_pwm, used_relay);
  std::printf("[measured] PWM hold: pointing %.2e rad over the second half, propellant %.4f kg (relays: %.4f kg)\n", worst, used_pwm, used_relay);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(JetRelay, ThePredictedCycleCurveForTheReportClosesOnItself) {
  // The closed curve the report draws over the phase plane is built from the finite-pulse cycle's
  // switch-on points and rates by integrating its arcs (scenario::predicted_cycle_curve): that it
  // comes back to its start checks the reading of the cycle's sign conventions, both kinds.
  for (const char* name : {"jet_two_sided_cycle.yaml", "jet_one_sided_cycle.yaml"}) {
    scenario::LoadedScenario s = scenario::load_scenario_text(scenario_text(name), name, scenario::builtin_registry());
    const scenario::JetLoopCheck c = scenario::check_jet_loop(s, "", false);
    const scenario::PhasePlaneCurve curve = scenario::predicted_cycle_curve(c.request);
    ASSERT_GT(curve.phi_rad.size(), 20u) << name;
    double lo = 1e300, hi = -1e300, rlo = 1e300, rhi = -1e300;
    for (std::size_t i = 0; i < curve.phi_rad.size(); ++i) {
      lo = std::min(lo, curve.phi_rad[i]);
      hi = std::max(hi, curve.phi_rad[i]);
      rlo = std::min(rlo, curve.rate_rad_s[i]);
      rhi = std::max(rhi, curve.rate_rad_s[i]);
    }
    EXPECT_NEAR(curve.phi_rad.back(), curve.phi_rad.front(), 1e-9 * (hi - lo)) << name;
    EXPECT_NEAR(curve.rate_rad_s.back(), curve.rate_rad_s.front(), 1e-9 * (rhi - rlo)) << name;
    EXPECT_GT(curve.period_s, 0.0);
    EXPECT_GT(curve.mean_fuel_rate_kg_s, 0.0);
  }
}

}  // namespace
}  // namespace kosmodyn

#include "kosmodyn/control/jet_slew.hpp"

namespace kosmodyn {
namespace {

TEST(SwitchingCurveModule, AMovingStartReachesTheTargetInTheTimeOptimalClosedForm) {
  // scenarios/acs/jet_time_optimal_slew.yaml (F8): from phi = 0 at 0.2 deg/s to 20 deg with eps =
  // 1e-3 rad/s^2. The closed form (control/jet_slew.hpp) gives the switching time and the arrival;
  // the law is sampled at 0.05 s (each switching late by up to one period) and stops inside its
  // dead band (rate 0.005 deg/s: about 0.09 s before the exact arrival), hence 0.1 s and 0.2 s.
  std::string text = scenario_text("jet_time_optimal_slew.yaml");
  text.replace(text.find("run: {t_final: 400 s, output_interval: 0.5 s}"), 45, "run: {t_final: 60 s, output_interval: 0.05 s}");
  auto r = load(text);
  RowKeeper rows(*r.system);
  run(r, {&rows});
  control::SwitchingCurveLaw law;
  law.accel_rad_s2 = 1.0 / 1000.0;
  law.target_rad = 20.0 * kPi / 180.0;
  const double w0 = 0.2 * kPi / 180.0;
  const double t_switch = control::switching_curve_switch_time_s(law, 0.0, w0);
  const double t_arrive = control::switching_curve_time_to_target_s(law, 0.0, w0);
  EXPECT_NEAR(t_arrive, 34.2006, 1e-4);
  const std::vector<double> st = rows.series("slew.state"), phi = rows.series("slew.angle");
  double first_brake = -1, first_stop = -1;
  for (std::size_t i = 0; i < st.size(); ++i) {
    if (first_brake < 0 && st[i] < -0.5) first_brake = rows.t()[i];
    if (first_stop < 0 && rows.t()[i] > 1.0 && std::abs(st[i]) < 0.5) first_stop = rows.t()[i];
  }
  EXPECT_NEAR(first_brake, t_switch, 0.1);
  EXPECT_NEAR(first_stop, t_arrive, 0.2);
  // at rest on the target: within the angle dead band 0.05 deg at the end
  EXPECT_LT(std::abs(phi.back() - law.target_rad), 0.05 * kPi / 180.0);
}

}  // namespace
}  // namespace kosmodyn
