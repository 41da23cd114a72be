// `kosmodyn phase-plane`: the built binary's JSON against the library's closed forms (and the book's,
// by hand), its text report, and bad input (exit 2, one line naming the option). The JSON is
// written with 17 digits, so the numbers agree to 1e-15 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/cli_runner.hpp"
#include "kosmodyn/control/jet_slew.hpp"

namespace {

using namespace kosmodyn::control;
using Result = kosmodyn::testing::CliResult;

class PhasePlaneCli : public kosmodyn::testing::CliFixture {
 protected:
  nlohmann::json read_json(const std::string& name) const {
    return nlohmann::json::parse(kosmodyn::testing::slurp(dir_ / name));
  }
  static bool one_line(const std::string& s) { return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1; }
};

void near(const nlohmann::json& v, double expected) {
  ASSERT_TRUE(v.is_number()) << v;
  EXPECT_NEAR(v.get<double>(), expected, 1e-15 * std::abs(expected) + 1e-300);
}

// Example 3.1's jets (J = 1e5, P L = 10 N m, q = 100 s at g = 9.8, dt = 1 s: dphi' = 1e-4 rad/s),
// phi0 = 1e-3 rad, tau = 5 s
const std::string kBase =
    "phase-plane --inertia 1e5 --thrust 10 --arm 1 --isp 100 --gravity book --min-on 1 --phi0 1e-3 --k2 5";

TEST_F(PhasePlaneCli, JsonAgreesWithTheClosedForms) {
  const Result r = run(kBase + " --disturbance-torque 0.5 --rate-a 3e-5 --slew-angle 0.5 --slew-time 300 --json pp.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = read_json("pp.json");
  const double Um = 1e5 / 980.0, dw = 1e-4;
  near(j["jets"]["fuel_coefficient_kgs"], Um);
  near(j["jets"]["rate_step_rad_s"], dw);
  near(j["jets"]["mass_flow_kg_s"], 10.0 / 980.0);
  near(j["jets"]["fuel_per_pulse_kg"], Um * dw);
  near(j["jets"]["angular_impulse_bit_Nms"], 10.0);
  near(j["relay"]["tau_s"], 5.0);
  near(j["relay"]["sliding_rate_rad_s"], 5e-4);
  // impulsive symmetric: T = 8 phi0/dphi' = 80 s, (3.8) 1/4 U_m dphi'^2/phi0
  const auto& imp = j["two_sided"]["impulsive"];
  near(imp["period_s"], 80.0);
  near(imp["mean_fuel_rate_kg_s"], 0.25 * Um * dw * dw / 1e-3);
  const TwoSidedCycle c = symmetric_two_sided_cycle(1e-3, dw, Um);
  near(imp["max_mean_fuel_rate_kg_s"], c.max_mean_fuel_rate_kg_s);
  // finite pulse: T = 8 phi2/dphi' - 4 tau + 4 h + 2 dt = 80 - 20 + 2 = 62 s
  const auto& fin = j["two_sided"]["finite_pulse"];
  ASSERT_TRUE(fin["exists"].get<bool>()) << fin;
  near(fin["period_s"], 62.0);
  const FinitePulseCycle f = symmetric_two_sided_cycle_finite_pulse({{1.0, 5.0, 1e-3, 1e-3}, 1e-4, 1.0, 0.0, std::nullopt}, Um);
  near(fin["phi_max_rad"], f.phi_max_rad);
  near(fin["mean_fuel_rate_kg_s"], 2.0 * Um * dw / 62.0);
  // one-sided: eps_B = 5e-6, T = 2 dphi'/eps_B = 40 s, phi'_B = dphi' - phi'_A = 7e-5, fuel U_m eps_B, duty M_B/M
  const auto& one = j["one_sided"];
  ASSERT_TRUE(one["exists"].get<bool>()) << one;
  near(one["period_s"], 40.0);
  near(one["rate_B_rad_s"], 7e-5);
  near(one["T1_s"], 12.0);
  near(one["mean_fuel_rate_kg_s"], Um * 5e-6);
  near(one["duty"], 0.05);
  near(j["one_sided_onset_torque_Nm"], 0.25);
  EXPECT_EQ(one["line_side"], 1);
  const FinitePulseOneSidedCycle of = one_sided_cycle_finite_pulse({{1.0, 5.0, 1e-3, 1e-3}, 1e-4, 1.0, 0.0, std::nullopt}, 5e-6, Um);
  ASSERT_TRUE(of.exists) << of.why_not;
  const auto& onef = j["one_sided_finite_pulse"];
  near(onef["switch_on_rate_rad_s"], 0.5 * (1e-4 - 5e-6));  // (eps - eps_B) dt / 2
  near(onef["elementary_period_s"], 20.0);                  // dphi'/eps_B
  near(onef["phi_inner_rad"], of.phi_inner_rad);
  near(onef["multiplier"], of.multiplier);
  // slews: t_min = 2 sqrt(J phi/M) = 2 sqrt(5000) s; the requested 300 s one from the library
  near(j["slew"]["time_optimal"]["duration_s"], 2.0 * std::sqrt(5000.0));
  near(j["slew"]["time_optimal"]["fuel_kg"], 4.0 * Um * 0.5 / (2.0 * std::sqrt(5000.0)));
  const JetSlewPlan p = jet_slew_for_duration({1e5, 10.0, Um}, 0.5, 300.0);
  near(j["slew"]["requested"]["coast_rate_rad_s"], p.coast_rate_rad_s);
  near(j["slew"]["requested"]["fuel_kg"], 2.0 * Um * p.coast_rate_rad_s);
  near(j["slew"]["requested"]["switch_times_s"][2], 300.0 - p.accel_time_s);
  // the text report names what it prints, with units
  for (const char* needle : {"U_m = J/(w L) = 102.041 kg s", "T = 2 phi0 dphi'/|phi'_1 phi'_2| = 80 s", "T = 2 phi_eff dphi'/(a b) = 62 s",
                             "on the right line", "T = 2 dphi'/eps_B = 40 s", "time-optimal", "wrote pp.json"})
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle << "\n" << r.out;
}

TEST_F(PhasePlaneCli, BelowTheOnsetThresholdAndKOneSigma) {
  // k1 = 2, sigma = 2e-3 is phi0 = 1e-3; M_B = 0.2 N m < 0.25 N m: no one-sided cycle
  const Result r = run("phase-plane --inertia 1e5 --thrust 10 --arm 1 --exhaust-velocity 980 --min-on 1 --k1 2 --sigma 2e-3 --k2 10"
                       " --disturbance-torque -0.2 --json pp.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json("pp.json");
  EXPECT_FALSE(j["one_sided"]["exists"].get<bool>());
  near(j["one_sided"]["onset_torque_Nm"], 0.25);
  EXPECT_NE(r.out.find("none: |M_B| = 0.2 N m is not above the onset threshold"), std::string::npos) << r.out;
  near(j["relay"]["tau_s"], 5.0);
  near(j["two_sided"]["finite_pulse"]["period_s"], 62.0);
  EXPECT_TRUE(j["slew"].is_null());
}

TEST_F(PhasePlaneCli, OpeningAndClosingDelays) {
  // h0 = 0.3 s, h1 = 0.1 s, dt = 1 s: torque p = 0.8 s, dphi' = 8e-5 rad/s;
  // T = 8 phi2/dphi' - 4 tau + 4 h0 + 2 p = 100 - 20 + 1.2 + 1.6 = 82.8 s
  const Result r = run(kBase + " --delay 0.3 --closing-delay 0.1 --json pp.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json("pp.json");
  near(j["jets"]["pulse_torque_time_s"], 0.8);
  near(j["jets"]["rate_step_rad_s"], 8e-5);
  ASSERT_TRUE(j["two_sided"]["finite_pulse"]["exists"].get<bool>()) << j["two_sided"]["finite_pulse"];
  EXPECT_NEAR(j["two_sided"]["finite_pulse"]["period_s"].get<double>(), 82.8, 1e-12);
  near(j["two_sided"]["impulsive"]["period_s"], 100.0);
}

TEST_F(PhasePlaneCli, NoSinglePulseCycleIsSaid) {
  // tau = 0 (no --k2): the finite-pulse cycle does not exist, the impulsive one is still printed
  const Result r = run("phase-plane --inertia 1e5 --thrust 10 --arm 1 --isp 100 --min-on 1 --phi0 1e-3 --json pp.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json("pp.json");
  EXPECT_FALSE(j["two_sided"]["finite_pulse"]["exists"].get<bool>());
  EXPECT_NE(r.out.find("no single-pulse cycle"), std::string::npos) << r.out;
  // standard g by default: w = 9.80665 * 100
  near(j["inputs"]["exhaust_velocity_m_s"], 980.665);
}

TEST_F(PhasePlaneCli, BadInputIsExit2WithOneLineNamingTheOption) {
  struct Bad {
    std::string args, needle;
  };
  const std::string jets = "phase-plane --inertia 1e5 --thrust 10 --arm 1 --isp 100 --min-on 1";
  for (const Bad& b : {Bad{"phase-plane --thrust 10 --arm 1 --isp 100 --min-on 1 --phi0 1e-3", "--inertia"},
                       Bad{"phase-plane --inertia -1 --thrust 10 --arm 1 --isp 100 --min-on 1 --phi0 1e-3", "--inertia"},
                       Bad{"phase-plane --inertia 1e5 --thrust 10 --arm 1 --min-on 1 --phi0 1e-3", "--isp"},
                       Bad{jets + " --exhaust-velocity 900 --phi0 1e-3", "--isp"},
                       Bad{jets, "--phi0"},
                       Bad{jets + " --phi0 1e-3 --k1 2 --sigma 1e-3", "--phi0"},
                       Bad{jets + " --k1 2", "--sigma"},
                       Bad{jets + " --phi0 0", "--phi0"},
                       Bad{jets + " --phi0 1e-3 --k2 -1", "--k2"},
                       Bad{jets + " --phi0 1e-3 --gravity moon", "--gravity"},
                       Bad{jets + " --phi0 1e-3 --cycle-rate 2e-4", "rate"},
                       Bad{jets + " --phi0 1e-3 --disturbance-torque 20", "disturbance"},
                       Bad{jets + " --phi0 1e-3 --rate-a 1e-5", "--disturbance-torque"},
                       Bad{jets + " --phi0 1e-3 --slew-time 100", "--slew-angle"},
                       Bad{jets + " --phi0 1e-3 --slew-angle 0.5 --slew-time 100", "duration_s"},
                       Bad{jets + " --phi0 1e-3 --slew-angle 0.5 --slew-time 300 --coast-rate 0.001", "not both"},
                       Bad{jets + " --phi0 nan", "--phi0"},
                       Bad{jets + " --phi0 1e-3 --delay 2 --closing-delay 0.5", "closing_delay_s"},
                       Bad{jets + " --phi0 1e-3 --closing-delay -1", "--closing-delay"}}) {
    const Result r = run(b.args);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.out << r.err;
    EXPECT_TRUE(one_line(r.err)) << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.args << "\n" << r.err;
  }
}

}  // namespace
