// Scenario kind `orbit_attitude`: the book scenario files load, run through kosmodyn's own
// integrator and hybrid loop (sim::simulate, dop853), and give the expected results; bad keys
// are reported with file, line and key path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/scenario/orbit_scenario.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/audit.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

using namespace kosmodyn;
using kosmodyn::math::Vec3;

namespace {
const std::string kBook = std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/book/";

nlohmann::json run_file(const std::string& file, sim::RunResult* out = nullptr) {
  const scenario::Registry reg = scenario::builtin_registry();
  scenario::LoadedScenario ls = scenario::load_scenario_file(file, reg);
  const sim::RunResult r = sim::simulate(ls.job->system(), ls.job->initial_state(), ls.job->run_options(), ls.job->observers());
  EXPECT_TRUE(r.ok) << r.failure;
  nlohmann::json results;
  std::vector<std::string> warnings;
  ls.job->add_results(r, results, warnings);
  EXPECT_TRUE(warnings.empty());
  if (out) *out = r;
  return results;
}

std::string load_error(const std::string& text) {
  try {
    scenario::load_scenario_text(text, "test.yaml", scenario::builtin_registry());
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(name: t
kind: orbit_attitude
run: {t_final: 10 s, output_interval: 1 s}
orbit: {altitude: 500 km, inclination: 51.6 deg}
spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30]}
)";
}  // namespace

TEST(OrbitScenario, PitchLibrationThroughSimulate) {
  // Same analytic truth as the model test, now through sim::simulate with dop853.
  const nlohmann::json r = run_file(kBook + "pitch_libration.yaml");
  const double measured = r["attitude_book_a"]["pitch_frequency_rad_s"].get<double>();
  const double w0 = r["initial_orbital_rate_rad_s"].get<double>();
  const double analytic = w0 * std::sqrt(3.0 * (1200.0 - 800.0) / 1000.0);
  std::printf("[measured] pitch_libration.yaml: Omega %.6e rad/s, analytic %.6e (ratio %.6f)\n", measured, analytic, measured / analytic);
  EXPECT_NEAR(measured / analytic, 1.0, 1e-3);
  EXPECT_NEAR(r["attitude_book_a"]["max_abs_pitch_rad"].get<double>(), 0.5 * M_PI / 180.0, 1e-6);
  EXPECT_LT(r["attitude_book_a"]["max_abs_roll_rad"].get<double>(), 1e-8);
}

TEST(OrbitScenario, DisturbanceBreakdownFilesShowTheBookRegimes) {
  // Book §2.8.4: aerodynamic dominant low, gravity gradient above 400 km, solar pressure at GEO,
  // solar pressure above aerodynamic at 850 km; here along an integrated orbit (J2 on) with the
  // attitude held 2 deg off orbital pointing (ideal stabilisation).
  struct Case { const char* file; const char* dominant; };
  for (const Case c : {Case{"disturbance_breakdown_300km.yaml", "aerodynamic"}, Case{"disturbance_breakdown_500km.yaml", "gravity_gradient"},
                       Case{"disturbance_breakdown_850km.yaml", "gravity_gradient"}, Case{"disturbance_breakdown_geo.yaml", "solar_pressure"}}) {
    SCOPED_TRACE(c.file);
    const nlohmann::json r = run_file(kBook + c.file);
    const nlohmann::json& b = r["disturbance_breakdown"];
    std::printf("[measured] %-34s max |M| [N m]: gg %.2e aero %.2e srp %.2e mag %.2e -> %s\n", c.file,
                b["gravity_gradient"]["max_N_m"].get<double>(), b["aerodynamic"]["max_N_m"].get<double>(),
                b["solar_pressure"]["max_N_m"].get<double>(), b["magnetic"]["max_N_m"].get<double>(),
                b["dominant"].get<std::string>().c_str());
    EXPECT_EQ(b["dominant"].get<std::string>(), c.dominant);
    if (std::string(c.file).find("850") != std::string::npos) {
      EXPECT_GT(b["solar_pressure"]["max_N_m"].get<double>(), b["aerodynamic"]["max_N_m"].get<double>());
    }
  }
}

TEST(OrbitScenario, TorqueFreeRunConservesInvariantsThroughSimulate) {
  const std::string text = std::string(kMinimal) +
                           "orbit: {semi_major_axis: 7500 km, eccentricity: 0.1, inclination: 1, j2: false}\n"
                           "attitude: {reference: inertial, rate: [0.1, -0.05, 0.2]}\n"
                           "disturbances: {gravity_gradient: false}\n"
                           "integrator: {method: dop853, rtol: 1e-12, atol: 1e-12}\n";
  // Replace the first orbit line (keys may appear once).
  std::string t = text;
  t.erase(t.find("orbit: {altitude"), std::string("orbit: {altitude: 500 km, inclination: 51.6 deg}\n").size());
  t.replace(t.find("t_final: 10 s"), 13, "t_final: 6000 s");
  const scenario::Registry reg = scenario::builtin_registry();
  scenario::LoadedScenario ls = scenario::load_scenario_text(t, "free.yaml", reg);
  ASSERT_TRUE(ls.job->system().has_invariants());
  sim::InvariantAudit audit(ls.job->system());
  std::vector<sim::Observer*> obs = ls.job->observers();
  obs.push_back(&audit);
  const sim::RunResult r = sim::simulate(ls.job->system(), ls.job->initial_state(), ls.job->run_options(), obs);
  ASSERT_TRUE(r.ok) << r.failure;
  std::printf("[measured] torque-free scenario (dop853, rtol 1e-12): dE/E %.2e, dH/H %.2e\n",
              audit.report().max_energy_drift_relative, audit.report().max_H_vector_drift_relative);
  EXPECT_LT(audit.report().max_energy_drift_relative, 1e-9);
  EXPECT_LT(audit.report().max_H_vector_drift_relative, 1e-9);
}

TEST(OrbitScenario, BadKeysAreReportedWithPathAndLine) {
  EXPECT_EQ(load_error(kMinimal), "");
  std::string e = load_error(std::string(kMinimal) + "disturbances: {gravity_gradiant: true}\n");
  EXPECT_NE(e.find("test.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("gravity_gradient"), std::string::npos) << e;  // the suggestion
  e = load_error("name: t\nkind: orbit_attitude\nrun: {t_final: 10 s, output_interval: 1 s}\n"
                 "orbit: {altitude: 500 km, semi_major_axis: 7000 km, inclination: 1}\n"
                 "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30]}\n");
  EXPECT_NE(e.find("exactly one of"), std::string::npos) << e;
  e = load_error("name: t\nkind: orbit_attitude\nrun: {t_final: 10 s, output_interval: 1 s}\n"
                 "orbit: {altitude: 500 km, inclination: 200 deg}\n"
                 "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30]}\n");
  EXPECT_NE(e.find("orbit.inclination"), std::string::npos) << e;
  e = load_error(std::string(kMinimal) + "epoch: 2026-13-01T00:00:00Z\n");
  EXPECT_NE(e.find("epoch"), std::string::npos) << e;
  e = load_error("name: t\nkind: orbit_attitude\nrun: {t_final: 10 s, output_interval: 1 s}\n"
                 "orbit: {altitude: 500 km, inclination: 1}\n"
                 "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 50]}\n");
  EXPECT_NE(e.find("spacecraft.moments_of_inertia"), std::string::npos) << e;  // triangle inequality
  e = load_error(std::string(kMinimal) + "disturbances: {aerodynamic: true}\n");
  EXPECT_NE(e.find("plates"), std::string::npos) << e;
  e = load_error("name: t\nkind: orbit_attitude\nrun: {t_final: 10 s, output_interval: 1 s}\n"
                 "orbit: {semi_major_axis: 7000 km, eccentricity: 0.2, inclination: 1}\n"
                 "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30]}\n");
  EXPECT_NE(e.find("perigee"), std::string::npos) << e;
}

TEST(OrbitScenario, RunStopsAtTheGround) {
  // An orbit whose perigee is below the surface cannot be loaded; a spacecraft dropped from
  // 200 km with no horizontal speed reaches the ground and the run stops there (event
  // "sc.ground"), with a warning in the results.
  const scenario::Registry reg = scenario::builtin_registry();
  // Aerodynamic torque on (the air model must not refuse the trial steps around the event).
  scenario::LoadedScenario ls = scenario::load_scenario_text(
      "name: t\nkind: orbit_attitude\nrun: {t_final: 10 s, output_interval: 1 s}\n"
      "orbit: {altitude: 500 km, inclination: 51.6 deg}\n"
      "spacecraft: {mass: 100 kg, moments_of_inertia: [10, 20, 30], box: {edges: [1, 1, 1]}}\n"
      "disturbances: {aerodynamic: true}\n",
      "drop.yaml", reg);
  sim::spacecraft::SpacecraftSystem& sys = dynamic_cast<sim::spacecraft::SpacecraftSystem&>(ls.job->system());
  const double R = sys.model().base.environment.body.radius_m;
  sim::Vector x0 = sys.initial_state({Vec3(0, R + 200e3, 0), Vec3(0, 0, 1.0)}, math::quat_identity(), Vec3::Zero());
  sim::RunOptions opt = ls.job->run_options();
  opt.t_final_s = 1000.0;
  const sim::RunResult r = sim::simulate(sys, x0, opt, {});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].name, "sc.ground");
  // Free fall from rest at r0 = R + 200 km to R (radial Kepler orbit): t = sqrt(r0^3 / (2 mu))
  // (acos(sqrt(R/r0)) + sqrt(R/r0 (1 - R/r0))); equatorial start, J2 (on here) shortens it by ~0.1 %.
  const double mu = sys.model().base.environment.body.mu_m3_s2, r0 = R + 200e3, k = R / r0;
  const double t_fall = std::sqrt(r0 * r0 * r0 / (2 * mu)) * (std::acos(std::sqrt(k)) + std::sqrt(k * (1 - k)));
  EXPECT_NEAR(r.t_end_s, t_fall, 2e-3 * t_fall);
  std::printf("[measured] drop from 200 km: ground at %.3f s (radial Kepler %.3f s)\n", r.t_end_s, t_fall);
}

TEST(OrbitScenario, SurveyOfAScenarioFilePrintsTheBreakdown) {
  // The survey (no integration, attitude held) of the 300 km book file: aerodynamic dominant,
  // and the printed table names every torque.
  const scenario::DisturbanceSurveyReport r = scenario::survey_scenario_file(kBook + "disturbance_breakdown_300km.yaml", 180);
  std::printf("%s", r.text.c_str());
  EXPECT_EQ(r.breakdown.dominant(), models::disturbances::Component::Aerodynamic);
  EXPECT_NEAR(r.altitude_m, 300e3, 100.0);
  for (const char* k : {"gravity_gradient", "aerodynamic", "solar_pressure", "magnetic", "total", "dominant: aerodynamic"})
    EXPECT_NE(r.text.find(k), std::string::npos) << k;
  EXPECT_THROW(scenario::survey_scenario_file(kBook + "no_such_file.yaml"), scenario::ScenarioError);
}

// That the kind orbit_attitude, a preset of the spacecraft assembly, gave the same trajectory as
// the hand-written OrbitAttitudeSystem (every shipped scenario bit for bit, and a held-attitude
// case) was shown at commit 898a482; the old system was then retired (docs/validation.md).

TEST(OrbitAttitudePreset, TheKindRunsThroughTheAssembly) {
  const scenario::LoadedScenario ls = scenario::load_scenario_file(kBook + "pitch_libration.yaml", scenario::builtin_registry());
  EXPECT_NE(dynamic_cast<const sim::spacecraft::SpacecraftSystem*>(&ls.job->system()), nullptr);
  EXPECT_EQ(ls.job->system().state_name(0), "sc.r_I[0]");
}
