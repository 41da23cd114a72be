// The centre of mass and the inertia moving with the propellant used (issue 14): tanks placed in
// the body, the variable-mass rigid-body equation about the moving centre of mass with J' and the
// exhaust's jet damping (docs/derivations/variable_mass.md), against
//   (a) the angular momentum balance of body + expelled propellant,
//   (b) the classical jet damping of a spinning body (J w' = -mu (r_e^2 - k^2) w: Thomson,
//       Eke & Mao), with a point propellant (exponential decay) and a draining sphere (power law), and
//       the transverse (nutation) damping by an axial nozzle behind the centre,
//   (c) the mass-weighted mean for the centre of mass and models::composite for the inertia,
//   (d) the thrust's arm from the moving centre (a torque from a thruster aimed through O),
// and the loader's refusals. With no tank placed, nothing changes (test_thrusters and the other
// acs tests run unchanged).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kosmodyn/models/actuators/cmg.hpp"
#include "kosmodyn/models/actuators/thruster.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/variable_mass.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::RowKeeper;
namespace act = models::actuators;
using math::Mat3;
using math::Vec3;

// testing::run by its full name: a run() of our own would be ambiguous through ADL
sim::RunResult run_all(testing::LoadedRun& r, std::vector<sim::Observer*> obs = {}) { return testing::run(r, std::move(obs)); }

std::string head(double t_final, double output, const std::string& moments, double mass_kg, const std::string& rate = "[0, 0, 0]",
                 const std::string& integrator = "{method: dop853, rtol: 1e-13, atol: 1e-15}") {
  return "name: t\nkind: spacecraft\nintegrator: " + integrator + "\nrun: {t_final: " + std::to_string(t_final) +
         ", output_interval: " + std::to_string(output) +
         "}\nconstants: modern\norbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
         "spacecraft: {mass: " + std::to_string(mass_kg) + " kg, moments_of_inertia: " + moments +
         "}\nattitude: {reference: inertial, angles: [0, 0, 0], rate: " + rate +
         "}\ndisturbances: {gravity_gradient: false}\nclock: {base_period: 0.1}\n";
}

Mat3 I_of(const Vec3& r) { return r.squaredNorm() * Mat3::Identity() - r * r.transpose(); }

/// The tumbling, firing body of Thrusters.TotalMomentumAndEnergy... with its two tanks placed off
/// the centre (a point and a draining sphere), each thruster on its own tank, and low specific
/// impulses (20 s, 10 s) so that the propellant used (0.34 kg and 1.65 kg) moves the centre by mm.
std::string tumbling_scenario() {
  return head(40, 0.25, "[120, 180, 150]", 300, "[0.05, -0.03, 0.04]") +
         "actuators:\n"
         "  - {type: propellant_tank, name: ta, propellant: 12 kg, position: [0.5 m, -0.2 m, 0.3 m]}\n"
         "  - {type: propellant_tank, name: tb, propellant: 8 kg, position: [-0.4 m, 0.3 m, -0.1 m], propellant_model: solid_sphere, radius: 0.25 m}\n"
         "  - {type: thruster, name: a, position: [0.4 m, 0.9 m, -0.3 m], direction: [0.2, 0.1, 1], thrust: 10 N, isp: 20 s, tank: ta,"
         " command: pa.value, command_kind: on_time, min_on: 0.3 s}\n"
         "  - {type: thruster, name: b, position: [-0.6 m, 0.2 m, 0.8 m], direction: [1, -0.3, 0.1], thrust: 5 N, isp: 10 s, tank: tb,"
         " command: pb.value}\n"
         "flight_software:\n"
         "  - {type: command_profile, name: pa, unit: s, initial: 0, final: 0.37, step_time: 2 s, step_times: [2.1 s, 9 s, 9.1 s],"
         " step_values: [0, 6.3, 0]}\n"
         "  - {type: command_profile, name: pb, unit: \"1\", initial: 0, final: 1, step_time: 5 s, step_times: [37.3 s], step_values: [0]}\n";
}

// ---- (c) the centre of mass and the inertia ----------------------------------------------------------

TEST(VariableMass, TheCentreOfMassIsTheMassWeightedMeanAndTheInertiaTheComposite) {
  // By hand: O is the centre of mass at t = 0, so the dry body's centre is c_d = -(m_a p_a + m_b p_b)/m_d
  // (m_d = 300 - 20 kg) and at any time c = (m_d c_d + m_a p_a + m_b p_b)/m = (m_a - m_a0) p_a/m + (m_b - m_b0) p_b/m.
  // The inertia about c: the library's composite (parallel axes about the composite's own centre,
  // book §2.1 and eq. (2.4)) of the dry body and the two propellants, the dry body itself from the
  // totals at t = 0. Tolerances: 1e-15 m for c (|c| ~ 1e-2 m), 1e-12 relative for J (rounding of
  // the two orders of summation).
  auto r = load(tumbling_scenario());
  ASSERT_TRUE(r.system->variable_mass());
  RowKeeper rows(*r.system);
  run_all(r, {&rows});
  const Vec3 p_a(0.5, -0.2, 0.3), p_b(-0.4, 0.3, -0.1);
  const double m_a0 = 12, m_b0 = 8, m0 = 300, R = 0.25;
  const double m_d = m0 - m_a0 - m_b0;
  const Vec3 c_d = -(m_a0 * p_a + m_b0 * p_b) / m_d;
  const Mat3 J0 = Vec3(120, 180, 150).asDiagonal();
  // the dry body about its centre: the totals about O less the propellants about O, moved to c_d
  const Mat3 J_dry = J0 - m_a0 * I_of(p_a) - m_b0 * (0.4 * R * R * Mat3::Identity() + I_of(p_b)) - m_d * I_of(c_d);
  const std::vector<double> ma = rows.series("ta.propellant"), mb = rows.series("tb.propellant");
  const std::vector<double> cx = rows.series("com_B.x"), cy = rows.series("com_B.y"), cz = rows.series("com_B.z");
  const std::vector<double> Jxx = rows.series("inertia_B.xx"), Jxy = rows.series("inertia_B.xy"), Jyz = rows.series("inertia_B.yz");
  double worst_c = 0, worst_J = 0, moved = 0;
  for (std::size_t i = 0; i < ma.size(); ++i) {
    const double m = m_d + ma[i] + mb[i];
    const Vec3 c = ((ma[i] - m_a0) * p_a + (mb[i] - m_b0) * p_b) / m;
    worst_c = std::max(worst_c, (Vec3(cx[i], cy[i], cz[i]) - c).norm());
    moved = std::max(moved, c.norm());
    std::vector<models::PlacedPart> parts{{{m_d, Vec3::Zero(), models::InertiaTensor(J_dry)}, c_d, Mat3::Identity()}};
    if (ma[i] > 0) parts.push_back({models::point_mass(ma[i]), p_a, Mat3::Identity()});
    if (mb[i] > 0) parts.push_back({models::solid_sphere(mb[i], R), p_b, Mat3::Identity()});
    const models::MassProperties comp = models::composite(parts);
    EXPECT_LT((comp.r_C_B - c).norm(), 1e-15);
    const Mat3 J = r.system->body_inertia_B(rows.x()[i]);
    worst_J = std::max(worst_J, (J - comp.J_C_B.matrix()).norm() / comp.J_C_B.matrix().norm());
    EXPECT_NEAR(Jxx[i], J(0, 0), 1e-12 * J.norm());
    EXPECT_NEAR(Jxy[i], J(0, 1), 1e-12 * J.norm());
    EXPECT_NEAR(Jyz[i], J(1, 2), 1e-12 * J.norm());
  }
  EXPECT_NEAR(cx.front(), 0.0, 1e-16);
  EXPECT_GT(moved, 2e-3);  // the propellant used did move the centre
  EXPECT_LT(worst_c, 1e-15);
  EXPECT_LT(worst_J, 1e-12);
  std::printf("[measured] centre of mass moved %.4e m; against the weighted mean %.2e m, inertia against composite %.2e relative\n", moved, worst_c, worst_J);
}

// ---- (a) the angular momentum balance ------------------------------------------------------------------

TEST(VariableMass, BodyMomentumChangeEqualsTheThrustMomentsLessWhatTheExhaustCarriesAway) {
  // d/dt C_IB (J_C w) = C_IB (tau_C - D w) (docs/derivations/variable_mass.md (V10)): the body's
  // momentum about the moving centre of mass changes by the thrust's moments about that centre less
  // what the exhaust carries away. J_C from the composite of the previous test's construction (not
  // the assembly's), the two integrals from the audit states. To 1e-10 relative (the issue's), and
  // the whole system (orbit + body + expelled propellant) and the energies to 1e-12 and 1e-10 as
  // for a fixed centre (test_thrusters).
  auto r = load(tumbling_scenario());
  RowKeeper rows(*r.system);
  const sim::Vector x0 = r.loaded.job->initial_state();
  run_all(r, {&rows});
  const Vec3 Hb0 = r.system->attitude_momentum_I(x0);
  const Vec3 H0 = r.system->angular_momentum_I(0, x0);
  const double E0 = r.system->energy(0, x0), Tb0 = r.system->rotational_kinetic_energy(x0);
  const Vec3 p_a(0.5, -0.2, 0.3), p_b(-0.4, 0.3, -0.1);
  const double m_d = 280, R = 0.25;
  const Vec3 c_d = -(12 * p_a + 8 * p_b) / m_d;
  const Mat3 J_dry = Mat3(Vec3(120, 180, 150).asDiagonal()) - 12 * I_of(p_a) - 8 * (0.4 * R * R * Mat3::Identity() + I_of(p_b)) - m_d * I_of(c_d);
  const auto& lay = r.system->layout();
  const auto ta = static_cast<Eigen::Index>(lay.block("ta.propellant").offset), tb = static_cast<Eigen::Index>(lay.block("tb.propellant").offset);
  double worst_Hb = 0, worst_H = 0, worst_E = 0, worst_Tb = 0, carried = 0, moved = 0;
  for (const sim::Vector& x : rows.x()) {
    std::vector<models::PlacedPart> parts{{{m_d, Vec3::Zero(), models::InertiaTensor(J_dry)}, c_d, Mat3::Identity()}};
    if (x[ta] > 0) parts.push_back({models::point_mass(x[ta]), p_a, Mat3::Identity()});
    if (x[tb] > 0) parts.push_back({models::solid_sphere(x[tb], R), p_b, Mat3::Identity()});
    const Mat3 J = models::composite(parts).J_C_B.matrix();
    const Vec3 Hb = r.system->attitude_dcm(x).transpose() * (J * r.system->body_rate_B(x));
    const Vec3 thrust_moments = r.system->jets_body_angular_impulse_I(x) + r.system->exhaust_angular_momentum_I(x);
    const Vec3 exhaust = r.system->exhaust_angular_momentum_I(x);
    worst_Hb = std::max(worst_Hb, (Hb - Hb0 - (thrust_moments - exhaust)).norm() / Hb0.norm());
    worst_H = std::max(worst_H, (r.system->angular_momentum_I(0, x) - H0).norm() / H0.norm());
    worst_E = std::max(worst_E, std::abs(r.system->energy(0, x) - E0) / std::abs(E0));
    worst_Tb = std::max(worst_Tb, std::abs(r.system->rotational_kinetic_energy(x) - r.system->jets_body_work_J(x) - Tb0) / Tb0);
    carried = std::max(carried, exhaust.norm());
    moved = std::max(moved, (Hb - Hb0).norm());
  }
  EXPECT_GT(moved, 2.0 * Hb0.norm());      // the jets changed the body's momentum
  EXPECT_GT(carried, 1e-6 * Hb0.norm());   // and the exhaust carried a measurable part away
  EXPECT_LT(worst_Hb, 1e-10);
  EXPECT_LT(worst_H, 1e-12);
  EXPECT_LT(worst_E, 1e-12);
  EXPECT_LT(worst_Tb, 1e-10);
  std::printf("[measured] variable mass: body H balance %.2e, carried away %.3e N m s (|H0| %.3f); system H %.2e, E %.2e, body T %.2e\n",
              worst_Hb, carried, Hb0.norm(), worst_H, worst_E, worst_Tb);
}

// ---- (b) jet damping of a spinning body -------------------------------------------------------------------

/// An axisymmetric body spinning at w0 about z; two thrusters at (+-a, 0, -0.8 m) firing along +z
/// (no moment about the axis, no transverse moment: the pair is symmetric), from one tank on the axis.
std::string spinning_scenario(const std::string& tank_model) {
  return head(45, 1, "[15, 15, 10]", 100, "[0, 0, 2]") +
         "actuators:\n"
         "  - {type: propellant_tank, name: tank, propellant: 5 kg, position: [0, 0, 0.3 m]" + tank_model + "}\n"
         "  - {type: thruster, name: p, position: [0.9 m, 0, -0.8 m], direction: [0, 0, 1], thrust: 10 N, isp: 100 s, isp_gravity: 9.8, tank: tank, command: fire.value}\n"
         "  - {type: thruster, name: n, position: [-0.9 m, 0, -0.8 m], direction: [0, 0, 1], thrust: 10 N, isp: 100 s, isp_gravity: 9.8, tank: tank, command: fire.value}\n"
         "flight_software:\n"
         "  - {type: command_profile, name: fire, unit: \"1\", initial: 0, final: 1, step_time: 0.1 s, step_times: [40.1 s], step_values: [0]}\n";
}

TEST(VariableMass, SpinDecaysByJetDampingAsTheClassicalFormulaPredicts) {
  // The classical result for a body spinning about its symmetry axis while mass leaves at the radius
  // r_e from the axis (Thomson; Eke & Mao; the "jet damping" moment -mu (r_e^2 - k^2) w,
  // k the radius of gyration of the propellant taken out): J_z w' = -mu (r_e^2 - k^2) w with J_z' = -mu k^2.
  // Point propellant on the axis (k = 0, J_z constant): w = w0 exp(-mu r_e^2 t / J_z).
  // Draining sphere of radius R on the axis (k^2 = 2/5 R^2): J_z(t) = J_z0 - mu k^2 t and
  //   w = w0 (J_z(t)/J_z0)^((r_e^2 - k^2)/k^2).
  // mu = 2 P/(g q) = 2 x 10/(9.8 x 100) kg/s, r_e = 0.9 m, 40 s of firing from 0.1 s; w0 = 2 rad/s.
  // The transverse rates stay zero (both thrusters symmetric about the axis). Tolerance 1e-10
  // relative (rtol 1e-13 over ~60 rad of spin).
  const double mu = 2.0 * 10.0 / (9.8 * 100.0), re = 0.9, w0 = 2.0, T = 40.0, Jz0 = 10.0;
  {
    auto r = load(spinning_scenario(""));
    const sim::RunResult res = run_all(r);
    const Vec3 w = r.system->body_rate_B(res.x_end);
    const double expected = w0 * std::exp(-mu * re * re * T / Jz0);
    EXPECT_NEAR(w.z(), expected, 1e-10 * expected);
    EXPECT_LT(std::abs(w.x()) + std::abs(w.y()), 1e-12);
    EXPECT_LT(expected, 0.99 * w0);  // a 6 % decay: the term matters
    std::printf("[measured] jet damping, point propellant: w_z %.15f against %.15f (%.2e)\n", w.z(), expected, std::abs(w.z() - expected) / expected);
  }
  {
    const double R = 0.6, k2 = 0.4 * R * R;
    auto r = load(spinning_scenario(", propellant_model: solid_sphere, radius: 0.6 m"));
    const sim::RunResult res = run_all(r);
    const Vec3 w = r.system->body_rate_B(res.x_end);
    const double Jz = Jz0 - mu * k2 * T;
    EXPECT_NEAR(r.system->body_inertia_B(res.x_end)(2, 2), Jz, 1e-12 * Jz);
    const double expected = w0 * std::pow(Jz / Jz0, (re * re - k2) / k2);
    EXPECT_NEAR(w.z(), expected, 1e-10 * expected);
    EXPECT_LT(std::abs(w.x()) + std::abs(w.y()), 1e-12);
    std::printf("[measured] jet damping, draining sphere: w_z %.15f against %.15f (%.2e)\n", w.z(), expected, std::abs(w.z() - expected) / expected);
  }
}

TEST(VariableMass, NutationDecaysByTransverseJetDamping) {
  // The transverse jet damping: an axisymmetric body (J_t = 15, J_z = 10 kg m^2) spinning at
  // Omega = 2 rad/s with a transverse rate 0.1 rad/s; one nozzle on the axis at l = 1 m behind the
  // centre, thrusting along +z (no moment), from a point tank at the centre itself (O, with the dry
  // body's centre there too: c stays at O, J' = 0). Then D = mu l^2 diag(1, 1, 0) and Euler's
  // equations with (V8) give, for w = w_x + i w_y,
  //   w' = (i lambda Omega - gamma) w,  lambda = (J_z - J_t)/J_t,  gamma = mu l^2 / J_t,
  // the nutation turning at lambda Omega and its amplitude decaying as exp(-gamma t) (stabilising
  // while l exceeds the propellant's radius of gyration, here 0). mu = 30/(9.8 x 100) kg/s, 40 s.
  // Tolerance 1e-10 relative to |w0|; w_z stays Omega (D_zz = 0, J_z constant).
  auto r = load(head(40, 1, "[15, 15, 10]", 100, "[0.1, 0, 2]") +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg, position: [0 m, 0 m, 0 m]}\n"
                "  - {type: thruster, name: main, position: [0, 0, -1 m], direction: [0, 0, 1], thrust: 30 N, isp: 100 s, isp_gravity: 9.8,"
                " tank: tank, command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 50 s}\n");
  const sim::RunResult res = run_all(r);
  const double mu = 30.0 / (9.8 * 100.0), Jt = 15.0, Jz = 10.0, Omega = 2.0, T = 40.0;
  const double lambda = (Jz - Jt) / Jt, gamma = mu * 1.0 / Jt;
  const double amp = 0.1 * std::exp(-gamma * T), phase = lambda * Omega * T;
  const Vec3 w = r.system->body_rate_B(res.x_end);
  EXPECT_NEAR(w.x(), amp * std::cos(phase), 1e-10 * 0.1);
  EXPECT_NEAR(w.y(), amp * std::sin(phase), 1e-10 * 0.1);
  EXPECT_NEAR(w.z(), Omega, 1e-12);
  EXPECT_LT(std::hypot(w.x(), w.y()), 0.93 * 0.1);  // an 8 % decay: the term matters
  std::printf("[measured] transverse jet damping: |w_t| %.15f against %.15f; w (%.3e, %.3e) off by (%.2e, %.2e)\n", std::hypot(w.x(), w.y()), amp,
              w.x(), w.y(), w.x() - amp * std::cos(phase), w.y() - amp * std::sin(phase));
}

TEST(VariableMass, TheShippedSpinDampingScenarioEndsAtTheClassicalRate) {
  // scenarios/acs/jet_spin_damping.yaml is the sphere case above at rtol 1e-12: the same closed form,
  // tolerance 1e-9 relative.
  auto r = load(testing::scenario_text("jet_spin_damping.yaml"));
  ASSERT_TRUE(r.system->variable_mass());
  const sim::RunResult res = run_all(r);
  const double mu = 2.0 * 10.0 / (9.8 * 100.0), k2 = 0.4 * 0.36, re2 = 0.81;
  const double expected = 2.0 * std::pow((10.0 - mu * k2 * 40.0) / 10.0, (re2 - k2) / k2);
  EXPECT_NEAR(r.system->body_rate_B(res.x_end).z(), expected, 1e-9 * expected);
}

// ---- (d) the arm from the moving centre ---------------------------------------------------------------------

TEST(VariableMass, AThrusterAimedThroughTheInitialCentreTurnsTheBodyAsTheCentreMoves) {
  // A thruster at O pushing along x, drawing on a tank at p = (0, 0.8 m, 0): at t = 0 its line passes
  // through the centre of mass, and with a fixed centre it would never turn the body. As the tank
  // drains, c = -mu t p/(m0 - mu t) and the moment about c is tau = (0 - c) x F; with F = P x,
  // (c x F)_z = c_x F_y - c_y F_x = -c_y P, so tau_z = c_y P < 0.
  // Planar (everything in the x-y plane, rotation about z), from rest: dH_z/dt = tau_z - D_zz w_z with
  //   int tau_z dt = -P p_y [-t - (m0/mu) ln(1 - mu t/m0)] =: H1(t)   (closed form),
  //   D_zz = mu |r_n - c|^2 = mu c_y^2 (the nozzle at O), w_z = H_z / J_zz(t),
  //   J_zz(t) = (J_zz0 - mu t p_y^2) - m(t) c_y^2   (about O, then to the centre: (V2)).
  // The exhaust's share is ~2e-8 of H here: H_z(T) = H1(T) - int mu c_y^2 H1/J_zz dt to second order
  // (1e-16), the integral of smooth closed forms by Simpson's rule (2000 intervals). Tolerance
  // 1e-11 relative (the integration's; a fixed centre gives 0, dropping the exhaust 2e-8).
  const double P = 20.0, q = 50.0, g = 9.8, m0 = 200.0, py = 0.8, T = 20.0;
  const double mu = P / (g * q);
  auto r = load(head(T + 0.1, 1, "[80, 90, 100]", m0) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 10 kg, position: [0, 0.8 m, 0]}\n"
                "  - {type: thruster, name: j, position: [0 m, 0 m, 0 m], direction: [1, 0, 0], thrust: 20 N, isp: 50 s, isp_gravity: 9.8, tank: tank,"
                " command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 20 s}\n");
  const sim::RunResult res = run_all(r);
  const double burned = 10.0 - r.system->tank_propellant_kg(res.x_end, 0);
  EXPECT_NEAR(burned, mu * T, 1e-12);
  const Vec3 H = r.system->attitude_momentum_I(res.x_end);
  auto H1 = [&](double t) { return -P * py * (-t - (m0 / mu) * std::log1p(-mu * t / m0)); };
  auto damping = [&](double t) {
    const double m = m0 - mu * t, cy = -mu * t * py / m;
    const double Jzz = (100.0 - mu * t * py * py) - m * cy * cy;
    return mu * cy * cy * H1(t) / Jzz;
  };
  const int n = 2000;
  double integral = damping(0) + damping(T);
  for (int i = 1; i < n; ++i) integral += (i % 2 ? 4.0 : 2.0) * damping(T * i / n);
  integral *= T / (3.0 * n);
  const double expected = H1(T) - integral;
  EXPECT_NEAR(H.z(), expected, 1e-11 * std::abs(expected));
  EXPECT_GT(std::abs(integral), 1e-8 * std::abs(expected));  // the exhaust's share is resolved
  EXPECT_LT(std::abs(H.x()) + std::abs(H.y()), 1e-12 * std::abs(expected));
  EXPECT_LT(expected, -1e-3);  // a fixed centre gives 0
  std::printf("[measured] arm from the moving centre: H_z %.12e against %.12e (%.2e)\n", H.z(), expected, std::abs(H.z() - expected) / std::abs(expected));
}

// ---- a CMG failure with placed tanks (the cached gimbal coupling) ---------------------------------------

/// At every output row and event during the run (so with the assembly's failure flags of that time),
/// the evaluation's reduced inertia against a fresh computation: the inertia about the moving centre
/// (body_inertia_B: the composite of the tanks now) less I_g h h^T of the CMG once it free-wheels
/// (docs/derivations/variable_mass.md; spacecraft_cmgs.cpp, the gimbal's beta'' takes h.w').
class ReducedInertiaCheck final : public sim::Observer {
 public:
  explicit ReducedInertiaCheck(const sim::spacecraft::SpacecraftSystem& sys) : sys_(sys) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason) override {
    sys_.evaluate(t, x, e_, we_);
    const models::actuators::CmgParams& p = sys_.model().cmgs[0].params;
    Mat3 J = sys_.body_inertia_B(x);
    if (sys_.cmg_failed(0)) J -= p.gimbal_inertia_kgm2 * p.gimbal_axis_B * p.gimbal_axis_B.transpose();
    const Mat3 fresh_inv = J.inverse();
    worst = std::max(worst, (e_.J_reduced_inv_now_B - fresh_inv).norm() / fresh_inv.norm());
    coupling = std::max(coupling, (sys_.body_inertia_B(x).inverse() - fresh_inv).norm() / fresh_inv.norm());
    (sys_.cmg_failed(0) ? after : before) += 1;
  }
  double worst = 0, coupling = 0;  ///< against the fresh computation; the coupling's own size
  int before = 0, after = 0;

 private:
  const sim::spacecraft::SpacecraftSystem& sys_;
  sim::spacecraft::SpacecraftEvaluation e_;
  std::vector<sim::spacecraft::WheelEvaluation> we_;
};

TEST(VariableMass, ACmgFailureDuringARunKeepsTheReducedInertiaRight) {
  // A free-wheeling CMG failure at 7.3 s (a located event) on a body whose tank drains through a
  // firing thruster: the gimbal coupling I_g h h^T (0.2 kg m^2, about 1e-3 of J_zz) enters the
  // reduced inertia from the failure on, while J_C follows the propellant. Against the fresh
  // computation to 1e-13 relative (the same sums in another order); a coupling left out or kept
  // from before the failure would be off by ~1e-3.
  auto r = load(head(15, 0.25, "[120, 180, 150]", 300, "[0.05, -0.03, 0.04]") +
                "actuators:\n"
                "  - {type: propellant_tank, name: ta, propellant: 12 kg, position: [0.5 m, -0.2 m, 0.3 m]}\n"
                "  - {type: thruster, name: a, position: [0.4 m, 0.9 m, -0.3 m], direction: [0.2, 0.1, 1], thrust: 10 N, isp: 20 s, tank: ta,"
                " command: fire.value}\n"
                "  - {type: cmg, name: c, momentum: 20 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], gimbal_inertia: 0.2, "
                "drive: {model: rate_loop, time_constant: 0.1 s}, failure: {mode: free_wheel, time: 7.3 s, brake: 0.05, brake_activation: 0.05 rad/s}, "
                "command: p.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1}\n"
                "  - {type: command_profile, name: p, unit: rad/s, initial: 0.1}\n");
  ASSERT_TRUE(r.system->variable_mass());
  ReducedInertiaCheck check(*r.system);
  RowKeeper rows(*r.system);
  run_all(r, {&check, &rows});
  const std::vector<double> m = rows.series("ta.propellant");
  EXPECT_GT(m.front() - m.back(), 0.5);  // the centre and the inertia did move (10 N at 20 s: 0.051 kg/s)
  EXPECT_GT(check.before, 10);
  EXPECT_GT(check.after, 10);
  EXPECT_GT(check.coupling, 1e-4);  // the coupling matters far beyond the tolerance
  EXPECT_LT(check.worst, 1e-13);
  std::printf("[measured] reduced inertia against a fresh computation: %.2e relative (coupling %.2e; %d rows before the failure, %d after)\n",
              check.worst, check.coupling, check.before, check.after);
}

// ---- the option off, and the loader ----------------------------------------------------------------------------

TEST(VariableMass, WithoutPlacedTanksTheAssemblyHasNoNewStatesOrSignals) {
  // The option off: no com_B or inertia_B signal, no exhaust state, the fixed J (the bit-identical
  // path: Thrusters.* and the other acs tests run unchanged).
  auto r = load(head(1, 0.5, "[200, 300, 250]", 400) +
                "actuators:\n"
                "  - {type: propellant_tank, name: tank, propellant: 5 kg}\n"
                "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: tank, command: fire.value}\n"
                "flight_software:\n"
                "  - {type: command_profile, name: fire, unit: \"1\", initial: 1, final: 0, step_time: 3 s}\n");
  EXPECT_FALSE(r.system->variable_mass());
  for (const auto& s : r.system->signals()) EXPECT_EQ(s.name.rfind("com_B", 0), std::string::npos) << s.name;
  for (std::size_t i = 0; i < r.system->state_size(); ++i) EXPECT_EQ(r.system->state_name(i).find("exhaust"), std::string::npos);
  const sim::RunResult res = run_all(r);
  EXPECT_EQ(r.system->body_inertia_B(res.x_end), Mat3(Vec3(200, 300, 250).asDiagonal()));
}

TEST(VariableMass, BadTankPlacementsAreNamed) {
  auto refuse = [](const std::string& tanks, const std::string& needle) {
    const std::string text = head(1, 0.5, "[20, 30, 25]", 100) + "actuators:\n" + tanks +
                             "  - {type: thruster, name: a, position: [0, 0.75 m, 0], direction: [0, 0, 1], thrust: 2 N, isp: 220 s, tank: t1}\n";
    testing::expect_load_fails(text, needle);
  };
  // one tank placed, the other not
  refuse("  - {type: propellant_tank, name: t1, propellant: 5 kg, position: [0, 0, 0.5 m]}\n"
         "  - {type: propellant_tank, name: t2, propellant: 5 kg}\n",
         "every tank must be");
  refuse("  - {type: propellant_tank, name: t1, propellant: 5 kg, position: [0, 0, 0.5 m], propellant_model: solid_sphere}\n", "radius");
  refuse("  - {type: propellant_tank, name: t1, propellant: 5 kg, position: [0, 0, 0.5 m], radius: 0.2 m}\n", "radius");
  // 40 kg at 1.5 m: 90 kg m^2 about x and y, more than the spacecraft's 20 and 30
  refuse("  - {type: propellant_tank, name: t1, propellant: 40 kg, position: [0, 0, 1.5 m]}\n", "not a rigid body");
}

// ---- the pure pieces ----------------------------------------------------------------------------------------------

TEST(VariableMassModel, InertiaRateIsTheDerivativeOfTheSnapshot) {
  // dJ_C/dt against a central difference of mass_snapshot in the propellant (h = 1e-3 s of the
  // outflows: truncation ~ (h out/m)^2, rounding ~ 1e-16 |J|/h ~ 1e-11 of |J'| ~ 0.03; tolerance 1e-9 relative).
  models::VariableMassModel vm;
  vm.dry = {150.0, Vec3(0.02, -0.05, 0.1), models::InertiaTensor::from_moments_and_products(60, 80, 70, 3, -2, 1)};
  vm.tanks = {{Vec3(0.6, 0.1, -0.3), models::PropellantShape::Point, 0.0}, {Vec3(-0.2, 0.5, 0.4), models::PropellantShape::SolidSphere, 0.3}};
  const std::vector<double> m{7.0, 4.0}, out{0.03, 0.05};
  const double h = 1e-3;
  std::vector<double> mp{m[0] - out[0] * h, m[1] - out[1] * h}, mm{m[0] + out[0] * h, m[1] + out[1] * h};
  const Mat3 numeric = (models::mass_snapshot(vm, mp).J_C_B - models::mass_snapshot(vm, mm).J_C_B) / (2 * h);
  const Mat3 analytic = models::inertia_rate(vm, models::mass_snapshot(vm, m), out);
  EXPECT_LT((numeric - analytic).norm(), 1e-9 * analytic.norm());
  // and the snapshot against the composite
  const models::MassProperties comp = models::mass_properties_composite(vm, m);
  const models::MassSnapshot s = models::mass_snapshot(vm, m);
  EXPECT_NEAR(s.mass_kg, comp.mass_kg, 1e-13);
  EXPECT_LT((s.com_B - comp.r_C_B).norm(), 1e-15);
  EXPECT_LT((s.J_C_B - comp.J_C_B.matrix()).norm(), 1e-13 * s.J_C_B.norm());
  // the dry body back from the totals
  const models::MassProperties dry = models::dry_body_from_total(comp, vm.tanks, m);
  EXPECT_NEAR(dry.mass_kg, 150.0, 1e-12);
  EXPECT_LT((dry.r_C_B - vm.dry.r_C_B).norm(), 1e-15);
  EXPECT_LT((dry.J_C_B.matrix() - vm.dry.J_C_B.matrix()).norm(), 1e-12 * 80);
}

}  // namespace
}  // namespace kosmodyn
