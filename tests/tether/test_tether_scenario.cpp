// Scenario kind `tether_planar`: the paper scenarios load, run and write the signals and
// summary entries the issue asks for; the designed-scenario writer round-trips; bad input is
// refused with the key path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/runner.hpp"
#include "kosmodyn/scenario/tether_planar_scenario.hpp"

namespace ks = kosmodyn::scenario;
namespace fs = std::filesystem;

namespace {
std::string paper(const std::string& f) { return std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/" + f; }

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

nlohmann::json run_file(const std::string& file, const std::string& tag) {
  ks::LoadedScenario s = ks::load_scenario_file(paper(file), ks::builtin_registry());
  ks::RunSettings settings;
  settings.out_dir = (fs::temp_directory_path() / ("kosmodyn_test_tether_" + tag)).string();
  const ks::RunOutcome out = ks::run_scenario(s, settings);
  EXPECT_TRUE(out.ok) << out.failure;
  const std::string header = first_line(out.csv_path);
  for (const char* col : {"t [s]", "l [m]", "l_dot [m/s]", "theta [rad]", "theta_t [rad]", "theta_dot [rad/s]",
                          "theta_t_dot [rad/s]", "F_c [N]", "thrust [N]", "M_theta [N m]", "phase"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col << " missing in " << header;
  }
  std::ifstream in(out.summary_path);
  return nlohmann::json::parse(in);
}

const nlohmann::json& constraint(const nlohmann::json& results, const std::string& prefix) {
  for (const auto& c : results["constraints"]) {
    if (c["constraint"].get<std::string>().rfind(prefix, 0) == 0) return c;
  }
  throw std::runtime_error("no constraint " + prefix);
}
}  // namespace

TEST(TetherScenario, Fig3NominalRunsAndReports) {
  const nlohmann::json s = run_file("fig3_nominal.yaml", "nominal");
  const auto& r = s["results"];
  ASSERT_TRUE(r["completed"].get<bool>());
  EXPECT_TRUE(r["all_constraints_met"].get<bool>());
  EXPECT_NEAR(r["end_of_braking"]["time_s"].get<double>(), 600.0, 1e-8);
  EXPECT_NEAR(r["end_of_braking"]["length_m"].get<double>(), 1000.0, 1.0);  // paper: 1 km tethers
  EXPECT_NEAR(r["t_end_s"].get<double>(), 1700.0, 34.0);                     // paper Table 1: tau_3 = 170
  EXPECT_NEAR(r["final"]["theta_t_dot_radps"].get<double>(), 0.1, 1e-6);
  for (const char* phase : {"thrust", "brake", "spin_up", "done"}) {
    EXPECT_GT(r["min_tension_N_by_phase"][phase].get<double>(), 0.2) << phase;
  }
  EXPECT_GT(r["min_l_dot_mps"].get<double>(), 0.0);
  EXPECT_EQ(r["constraints"].size(), 7u);
}

TEST(TetherScenario, Fig3NoHubControlShowsTheHubSwingWithoutViolations) {
  const nlohmann::json s = run_file("fig3_no_hub_control.yaml", "no_hub");
  const auto& r = s["results"];
  ASSERT_TRUE(r["completed"].get<bool>());
  EXPECT_EQ(r["reel_stalls"].get<int>(), 0);
  EXPECT_TRUE(constraint(r, "tension >= F_min")["satisfied"].get<bool>());
  EXPECT_TRUE(constraint(r, "l_dot >= 0")["satisfied"].get<bool>());
  // The hub rate at t_end differs from omega_end by the swing (the paper's picture), > 1e-4.
  EXPECT_GT(std::fabs(r["at_t_end"]["theta_dot_radps"].get<double>() - 0.1), 1e-4);
}

TEST(TetherScenario, DesignedScenarioRoundTripsAndMeetsTheTargets) {
  ks::LoadedScenario s = ks::load_scenario_file(paper("fig3_design.yaml"), ks::builtin_registry());
  const auto* job = dynamic_cast<const ks::TetherPlanarJob*>(s.job.get());
  ASSERT_NE(job, nullptr);
  const kosmodyn::sim::DesignResult d = kosmodyn::sim::design_program(ks::design_request(*job));
  ASSERT_TRUE(d.feasible) << d.message;
  const std::string yaml = ks::designed_scenario_yaml(*job, d);
  ks::LoadedScenario back = ks::load_scenario_text(yaml, "designed.yaml", ks::builtin_registry());
  const auto* job2 = dynamic_cast<const ks::TetherPlanarJob*>(back.job.get());
  ASSERT_NE(job2, nullptr);
  // Numbers are written so that they read back as the same doubles.
  EXPECT_EQ(job2->spec().config.program.t1_s, d.designed.program.t1_s);
  EXPECT_EQ(job2->spec().config.program.brake_gain_kgps, d.designed.program.brake_gain_kgps);
  EXPECT_EQ(job2->spec().config.program.thrust_angle_rad, d.designed.program.thrust_angle_rad);
  ASSERT_TRUE(job2->spec().design.has_value());
  EXPECT_EQ(job2->spec().design->free.size(), 2u);
  ks::RunSettings settings;
  settings.out_dir = (fs::temp_directory_path() / "kosmodyn_test_tether_designed").string();
  const ks::RunOutcome out = ks::run_scenario(back, settings);
  ASSERT_TRUE(out.ok) << out.failure;
  const auto& r = out.summary["results"];
  EXPECT_NEAR(r["end_of_braking"]["length_m"].get<double>(), 1000.0, 0.01);
  EXPECT_LE(r["end_of_braking"]["speed_mps"].get<double>(), 0.0758);
  EXPECT_TRUE(r["all_constraints_met"].get<bool>());
  const nlohmann::json report = ks::design_report_json(*job, d);
  EXPECT_EQ(report["changes"].size(), 2u);
  EXPECT_TRUE(report["feasible"].get<bool>());
}

TEST(TetherScenario, BadInputNamesTheKey) {
  const std::string base = "name: x\nkind: tether_planar\nrun: {t_final: 10 s, output_interval: 1 s}\n";
  auto message = [&](const std::string& extra) {
    try {
      ks::load_scenario_text(base + extra, "bad.yaml", ks::builtin_registry());
    } catch (const ks::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("program: {hub_gain: 5 N m s/rad}\n").find("program.hub_gain"), std::string::npos);
  EXPECT_NE(message("program: {t1: 700 s}\n").find("program.t2"), std::string::npos);
  EXPECT_NE(message("model: {satelites: 3}\n").find("did you mean 'satellites'"), std::string::npos);
  EXPECT_NE(message("initial: {length: 0 m}\n").find("initial.length"), std::string::npos);
  EXPECT_NE(message("design: {free: [{parameter: t1, lower: 5 m}]}\n").find("design.free[0].lower"), std::string::npos);
  EXPECT_NE(message("design: {free: [{parameter: tau1}]}\n").find("design.free[0].parameter"), std::string::npos);
  EXPECT_EQ(message(""), "(accepted)");
}
