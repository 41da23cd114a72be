// The library's finite-pulse predictions against kosmodyn's own spacecraft simulation (the
// thrusters and relay of issue 14, run through the built binary on scenarios written here): the
// two-sided cycle's period at the coast rate the run settles on, and the one-sided cycle's
// switch-on rate, swing, period and mean fuel. The book's impulsive formulas are 5 % off for
// these relays; the finite-pulse ones are held to 1e-6 relative. That margin covers the one
// difference between the models: the simulation's relay reads an attitude angle of the full
// rotation, not phi itself, and such angles differ from phi by O(phi^2) relative (phi^2/24 =
// 4e-8 at phi = 1e-3 rad for 2 sin(phi/2)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_runner.hpp"
#include "kosmodyn/control/phase_plane.hpp"

namespace {

using namespace kosmodyn::control;

// One channel (x) of the book's setup: J = 1000 kg m^2, one 1 N thruster per torque sign at
// L = 1 m (M = 1 N m), q = 100 s at g = 9.8, relay k1 = 1, tau = 1 s, sigma = 1e-3, dt = 0.1 s.
std::string scenario(const std::string& name, double disturbance_Nm, const std::string& angles) {
  std::ostringstream os;
  os << "name: " << name << "\n"
     << "kind: spacecraft\n"
     << "integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}\n"
     << "run: {t_final: 3000 s, output_interval: 0.5 s}\n"
     << "orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
     << "spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1200, 1400]}\n"
     << "attitude: {reference: inertial, angles: " << angles << ", rate: [0, 0, 0]}\n"
     << "disturbances: {gravity_gradient: false}\n"
     << "clock: {base_period: 1 s}\n"
     << "actuators:\n";
  if (disturbance_Nm != 0.0) os << "  - {type: constant_torque, name: disturbance, torque_B: [" << disturbance_Nm << " N m, 0, 0]}\n";
  os << "  - {type: propellant_tank, name: tank, propellant: 10 kg}\n"
     << "  - {type: thruster, name: jet_p, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,\n"
     << "     tank: tank, command: relay.state, fire_when: positive}\n"
     << "  - {type: thruster, name: jet_n, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,\n"
     << "     tank: tank, command: relay.state, fire_when: negative}\n"
     << "flight_software:\n"
     << "  - {type: relay, name: relay, axis: x, k1: 1, k2: 1 s, sigma_on: 1e-3, sigma_off: 1e-3, min_on: 0.1 s, torque: 1 N m}\n";
  return os.str();
}

const FinitePulseRelay kRelay{{1.0, 1.0, 1e-3, 1e-3}, 1e-3, 0.1, 0.0, std::nullopt};  // eps = M/J = 1e-3
const double kUm = 1000.0 / (9.8 * 100.0 * 1.0);

/// A run's columns by name (the unit in brackets dropped) and its relay.on times.
struct SimRun {
  std::map<std::string, std::vector<double>> col;
  std::vector<double> ons;
  double at(const std::string& name, double t) const {  // the sample at or just before t
    const auto& ts = col.at("t");
    std::size_t k = 0;
    while (k + 1 < ts.size() && ts[k + 1] <= t) ++k;
    return col.at(name)[k];
  }
};

class PhasePlaneSimulation : public kosmodyn::testing::CliFixture {
 protected:
  std::optional<SimRun> run_scenario(const std::string& name, const std::string& text) {
    { std::ofstream(dir_ / (name + ".yaml")) << text; }
    const auto r = run("run --no-report --out out " + name + ".yaml");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    if (r.code != 0) return std::nullopt;
    SimRun out;
    std::ifstream csv(dir_ / "out" / "timeseries.csv");
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> names;
    {
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) names.push_back(c.substr(0, c.find(" [")));
    }
    while (std::getline(csv, line)) {
      std::stringstream ss(line);
      std::string c;
      for (std::size_t i = 0; std::getline(ss, c, ','); ++i) out.col[names.at(i)].push_back(std::stod(c));
    }
    const auto summary = nlohmann::json::parse(kosmodyn::testing::slurp(dir_ / "out" / "summary.json"));
    for (const auto& e : summary["events"])
      if (e["name"] == "relay.on") out.ons.push_back(e["t_s"].get<double>());
    return out;
  }
};

TEST_F(PhasePlaneSimulation, TwoSidedPeriodAtTheSettledCoastRate) {
  const auto r = run_scenario("two", scenario("two", 0.0, "[0.5 deg, 0, 0]"));
  ASSERT_TRUE(r);
  // the switch-ons of the left line (state +1) after the transient
  std::vector<double> left;
  for (double t : r->ons)
    if (t > 1500.0 && r->at("relay.state", t + 0.05) > 0.0) left.push_back(t);
  ASSERT_GE(left.size(), 5u);
  const double T_sim = (left.back() - left.front()) / static_cast<double>(left.size() - 1);
  const double a = -r->at("relay.rate", left.back() - 0.6);  // coasting leftward just before
  ASSERT_GT(a, 0.0);
  const FinitePulseCycle f = two_sided_cycle_finite_pulse(kRelay, a, kUm);
  ASSERT_TRUE(f.exists) << f.why_not;
  EXPECT_NEAR(T_sim, f.period_s, 1e-6 * f.period_s);
  EXPECT_GT(std::abs(f.impulsive_period_s - T_sim), 0.02 * T_sim);  // the book's T misses by > 2 %
  // mean fuel over whole periods: 2 U_m dphi' per period
  const double used = r->at("tank.propellant", left.front() - 0.01) - r->at("tank.propellant", left.back() - 0.01);
  EXPECT_NEAR(used / (left.back() - left.front()), f.mean_fuel_rate_kg_s, 1e-6 * f.mean_fuel_rate_kg_s);
  std::printf("[measured] two-sided: a = %.9g rad/s, T_sim = %.9f s, finite %.9f s, impulsive %.6f s\n", a, T_sim, f.period_s,
              f.impulsive_period_s);
}

TEST_F(PhasePlaneSimulation, OneSidedCycleIsTheFinitePulseOne) {
  // M_B = 0.01 N m (eps_B = 1e-5 rad/s^2), above the onset 2.5e-3 N m
  const auto r = run_scenario("one", scenario("one", 0.01, "[0, 0, 0]"));
  ASSERT_TRUE(r);
  const FinitePulseOneSidedCycle c = one_sided_cycle_finite_pulse(kRelay, 1e-5, kUm);
  ASSERT_TRUE(c.exists) << c.why_not;
  std::vector<double> on;
  for (double t : r->ons)
    if (t > 1500.0) {
      EXPECT_LT(r->at("relay.state", t + 0.05), 0.0) << "the left line fires at " << t;
      on.push_back(t);
    }
  ASSERT_GE(on.size(), 50u);
  const double Te = (on.back() - on.front()) / static_cast<double>(on.size() - 1);
  EXPECT_NEAR(Te, c.elementary_period_s, 1e-6 * c.elementary_period_s);
  // the state at the last switch-on, carried from the sample before it along the coast parabola
  // (phi'' = eps_B there: the disturbance alone)
  const double eB = 1e-5, t_on = on.back();
  const auto& t = r->col.at("t");
  std::size_t k = 0;
  while (k + 1 < t.size() && t[k + 1] < t_on) ++k;
  const double dt = t_on - t[k], w_k = r->col.at("relay.rate")[k], phi_k = r->col.at("relay.angle")[k];
  const double w_on = w_k + eB * dt, phi_on = phi_k + w_k * dt + 0.5 * eB * dt * dt;
  EXPECT_NEAR(w_on, c.switch_on_rate_rad_s, 1e-6 * c.switch_on_rate_rad_s);
  EXPECT_NEAR(phi_on, c.phi_on_rad, 1e-6 * c.phi_on_rad);
  // the coast's vertex toward the centre, from a coast sample moving away from the line (phi' < 0):
  // phi - phi'^2/(2 eps_B)
  std::size_t j = k;
  while (j > 0 && !(r->col.at("relay.rate")[j] < -1e-6 && t[j] < t_on - 1.0)) --j;
  const double w_j = r->col.at("relay.rate")[j];
  const double inner = r->col.at("relay.angle")[j] - w_j * w_j / (2.0 * eB);
  EXPECT_NEAR(inner, c.phi_inner_rad, 1e-6 * c.phi_inner_rad);
  const double used = r->at("tank.propellant", on.front() - 0.01) - r->at("tank.propellant", on.back() - 0.01);
  EXPECT_NEAR(used / (on.back() - on.front()), c.mean_fuel_rate_kg_s, 1e-6 * c.mean_fuel_rate_kg_s);
  std::printf("[measured] one-sided: T_e = %.9f s (%.9f), switch-on rate %.9g (%.9g), angle %.9g (%.9g), inner %.9g (%.9g)\n", Te,
              c.elementary_period_s, w_on, c.switch_on_rate_rad_s, phi_on, c.phi_on_rad, inner, c.phi_inner_rad);
}

}  // namespace
