// The kind-generic campaign (scenario/campaign.hpp): the tether campaign's bytes kept, a verdict
// per run for every kind, draws that reach the loader, success bounds and their errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

namespace kosmodyn::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = KOSMODYN_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_mck_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A scenario file: `base` (a shipped scenario's text) plus a montecarlo section.
std::string write_scenario(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

sim::CampaignResult run_all(const Campaign& c, std::size_t runs, unsigned threads, const fs::path& out) {
  sim::CampaignOptions o;
  o.runs = runs;
  o.threads = threads;
  o.out_dir = out.string();
  o.identity = campaign_identity(c);
  return sim::run_campaign(o, [&](std::size_t i) { return run_campaign_once(c, i); }, nullptr);
}

std::string error_of(const std::string& file) {
  try {
    (void)load_campaign(file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

/// summary.csv as column -> cells (one per run, the text as written).
std::map<std::string, std::vector<std::string>> csv_columns(const std::string& text) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> names;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    return cells;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) out[names[i]].push_back(cells[i]);
  }
  return out;
}

// Golden outputs of the tether-only campaign before this engine (data/README.md), written with
// the tethers preloaded at the start, the only start then. Issue 18 then made reel_equilibrium the
// default (so the file runs with `deployer.initial_state: preloaded`, the old start), added metrics
// and redefined two: final_spin_rate_radps is now the spin about the angular momentum (the old,
// orbit-normal value is final_spin_rate_normal_radps) and final_spin_error_rel follows it.
// What must come back byte for byte, on 1 and 2 threads: every drawn parameter, the status, the
// verdict and its reason, the slack-event counts. What may not: the physics metrics are outputs of
// an rtol 1e-8 integration, and issue 18 §5 (session 9) changed the error weights of the reel-speed
// rows (atol x K_v / m_in, docs/benchmarks.md), which moves them within the integration's accuracy:
// by at most 3.1e-5 relative (final_speed_error_mps of run 0, 0.1307944 -> 0.1307903; the other
// metrics 3e-9 to 2.7e-5). They are held to 1e-4 relative (floor 1e-9 absolute): a 1 % change of K_v moves
// final_speed_error_mps of fig5.yaml by 1.6e-3 relative (0.14166 -> 0.14144 m/s), 16 times that. steps and rhs_evaluations measure the solver's work,
// not the formation, and are not compared.
bool is_solver_cost(const std::string& metric) { return metric == "steps" || metric == "rhs_evaluations"; }

bool is_exact_column(const std::string& name) {
  return name.rfind("metric.", 0) != 0 || name == "metric.slack_events";
}

void expect_metric_near(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, std::max(1e-9, 1e-4 * std::abs(want))) << what;
}

TEST(CampaignTether, Fig5MatchesTheTetherOnlyCampaign) {
  std::string text = slurp(kSrc + "/scenarios/paper/fig5_montecarlo.yaml");
  const std::size_t at = text.find("\nmontecarlo:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 1, "deployer: {initial_state: preloaded}\n");
  const fs::path dir = temp_dir("fig5_preloaded");
  const Campaign c = load_campaign(write_scenario(dir, "fig5_montecarlo", text));
  ASSERT_TRUE(c.tether) << "the parameter names must select the tether campaign";
  const auto want = csv_columns(slurp(kSrc + "/tests/montecarlo_kinds/data/fig5_montecarlo_4runs_summary.csv"));
  const nlohmann::json want_aggregate = nlohmann::json::parse(slurp(kSrc + "/tests/montecarlo_kinds/data/fig5_montecarlo_4runs_aggregate.json"));
  ASSERT_EQ(want.size(), 48u);
  for (unsigned threads : {1u, 2u}) {
    const fs::path out = temp_dir("fig5_" + std::to_string(threads));
    run_all(c, 4, threads, out);
    const auto got = csv_columns(slurp(out / "summary.csv"));
    for (const auto& [name, cells] : want) {
      if (name == "metric.final_spin_error_rel" || is_solver_cost(name.substr(name.find('.') + 1))) continue;
      const std::string now = name == "metric.final_spin_rate_radps" ? "metric.final_spin_rate_normal_radps" : name;
      ASSERT_TRUE(got.count(now)) << now;
      const std::string what = name + ", " + std::to_string(threads) + " thread(s)";
      if (is_exact_column(name)) {
        EXPECT_EQ(got.at(now), cells) << what;
        continue;
      }
      ASSERT_EQ(got.at(now).size(), cells.size()) << what;
      for (std::size_t i = 0; i < cells.size(); ++i) expect_metric_near(std::stod(got.at(now)[i]), std::stod(cells[i]), what + ", run " + std::to_string(i));
    }
    const nlohmann::json ag = nlohmann::json::parse(slurp(out / "aggregate.json"));
    for (const std::string key : {"by_reason", "by_status", "runs", "success_rate", "success_rate_wilson95", "successes"})
      EXPECT_EQ(ag.at(key), want_aggregate.at(key)) << key;
    for (const auto& [metric, stats] : want_aggregate.at("metrics").items()) {
      if (metric == "final_spin_error_rel" || is_solver_cost(metric)) continue;
      const nlohmann::json& now = ag.at("metrics").at(metric == "final_spin_rate_radps" ? "final_spin_rate_normal_radps" : metric);
      if (metric == "slack_events") {
        EXPECT_EQ(now, stats) << metric;
        continue;
      }
      for (const auto& [stat, value] : stats.items()) {
        if (stat == "n") EXPECT_EQ(now.at(stat), value) << metric;
        else expect_metric_near(now.at(stat).get<double>(), value.get<double>(), metric + "." + stat);
      }
    }
    fs::remove_all(out);
  }
  fs::remove_all(dir);
}

TEST(CampaignTether, ASeedChangedAfterLoadingReachesTheTetherEngine) {
  // `kosmodyn montecarlo --seed S` sets c.mc.seed after loading: the rows must be those of the
  // tether campaign loaded with seed S (scenario/tether_spatial_scenario.hpp), not of the file's seed.
  const std::string f = kSrc + "/scenarios/paper/fig5_montecarlo.yaml";
  Campaign c = load_campaign(f);
  const nlohmann::json file_seed = campaign_draws(c, 0);
  c.mc.seed = 5;
  TetherSpatialCampaign t = load_tether_spatial_campaign(f);
  t.mc.seed = 5;
  TetherSpatialSpec spec = t.spec;
  const nlohmann::json want = apply_dispersions(t.mc, 0, spec);
  EXPECT_EQ(campaign_draws(c, 0), want);
  EXPECT_NE(want, file_seed);
  EXPECT_EQ(run_campaign_once(c, 0)["parameters"], want);
}

TEST(CampaignTether, KeyPathsRunThroughTheGenericEngineWithDocumentedDefaults) {
  // satellites.size is not written in fig5.yaml: its documented default (0.2 m, paper Table 2) is the nominal
  const fs::path dir = temp_dir("tether_paths");
  const std::string f = write_scenario(dir, "t", slurp(kSrc + "/scenarios/paper/fig5.yaml") +
                                                     "montecarlo:\n  runs: 2\n  seed: 3\n  dispersions:\n"
                                                     "    - {path: deployer.K_l, distribution: uniform, mode: set, low: 0.19, high: 0.21}\n"
                                                     "    - {path: hub.inertia, distribution: normal, mode: scale, sigma: 0.01}\n"
                                                     "    - {path: satellites.size, distribution: uniform, mode: scale, low: 0.99, high: 1.01}\n"
                                                     "  success: {max_tracking_error: 5 m}\n");
  const Campaign c = load_campaign(f);
  EXPECT_FALSE(c.tether);
  ASSERT_EQ(c.dispersions.size(), 3u);
  EXPECT_DOUBLE_EQ(c.dispersions[0].targets[0].nominal[0], 0.2);  // written: K_l: 0.2 kg/s^2
  EXPECT_DOUBLE_EQ(c.dispersions[2].targets[0].nominal[0], 0.2);  // the default of satellites.size
  const double size = campaign_draws(c, 1)["satellites.size"].get<double>();
  EXPECT_TRUE(size >= 0.198 && size <= 0.202) << size;
  const nlohmann::json row = run_campaign_once(c, 0);
  EXPECT_EQ(row["status"], "ok") << row.dump();
  const double kl = row["parameters"]["deployer.K_l"].get<double>();
  EXPECT_TRUE(kl >= 0.19 && kl <= 0.21);
  EXPECT_TRUE(row["metrics"].contains("max_tracking_error_m"));
  EXPECT_EQ(row["success"].get<bool>(), row["reason"] == "ok");
  fs::remove_all(dir);
}

// Every kind: a verdict (success, reason, reason_class) and metrics on every run row.
TEST(CampaignKinds, EveryKindGivesAVerdictPerRun) {
  const fs::path dir = temp_dir("kinds");
  struct Case {
    std::string kind, base, section;
  };
  const std::vector<Case> cases = {
      {"rigid_body", "/scenarios/examples/intermediate_axis_flip.yaml",
       "montecarlo:\n  runs: 3\n  dispersions:\n    - {path: initial_rate, distribution: normal, sigma: 0.001 rad/s}\n"
       "  success: {max_energy_drift: 1e-6}\n"},
      {"orbit_attitude", "/scenarios/book/pitch_libration.yaml",
       "montecarlo:\n  runs: 3\n  dispersions:\n    - {path: attitude.angles, distribution: uniform_rotation, rotation: angles_123, sigma: 0.5 deg}\n"
       "  success: {max_book_a_angle: 2 deg}\n"},
      {"tether_planar", "/scenarios/paper/fig3_nominal.yaml",
       "montecarlo:\n  runs: 3\n  dispersions:\n    - {path: program.thrust, distribution: normal, mode: scale, sigma: 0.02}\n"
       "  success: {max_misalignment: 1 rad}\n"},
      {"spacecraft", "/scenarios/acs/mc_wheel_hold.yaml", ""},
      {"tether_spatial", "/scenarios/paper/fig5.yaml",
       "montecarlo:\n  runs: 3\n  dispersions:\n    - {path: separation.omega0, distribution: normal, sigma: 0.005 rad/s}\n"},
  };
  for (const Case& k : cases) {
    const std::string f = write_scenario(dir, k.kind, slurp(kSrc + k.base) + k.section);
    const Campaign c = load_campaign(f);
    EXPECT_EQ(c.kind, k.kind);
    for (std::size_t i = 0; i < 3; ++i) {
      const nlohmann::json row = run_campaign_once(c, i);
      SCOPED_TRACE(k.kind + " run " + std::to_string(i) + ": " + row.dump().substr(0, 400));
      ASSERT_TRUE(row["success"].is_boolean());
      ASSERT_TRUE(row["reason"].is_string());
      ASSERT_TRUE(row["reason_class"].is_string());
      EXPECT_EQ(row["status"], "ok");
      EXPECT_FALSE(row["parameters"].empty());
      EXPECT_TRUE(row["metrics"].contains("steps"));
      EXPECT_EQ(row["success"].get<bool>(), row["reason"] == "ok");
    }
  }
  fs::remove_all(dir);
}

TEST(CampaignKinds, TheDrawReachesTheLoader) {
  // A torque-free sphere (equal moments) keeps its rate: the run's largest |w_B| must be the
  // drawn initial rate exactly (set mode, uniform draws); an independent check that the value
  // written into the tree is the one the kind's loader reads, in SI.
  const fs::path dir = temp_dir("sphere");
  const std::string f = write_scenario(dir, "s",
                                       "name: sphere\nkind: rigid_body\nintegrator: {method: dop853, rtol: 1e-12, atol: 1e-14}\n"
                                       "run: {t_final: 10 s, output_interval: 1 s}\nbody: {principal_moments: [5, 5, 5]}\n"
                                       "initial_attitude: {quaternion: [1, 0, 0, 0]}\ninitial_rate: [1 deg/s, 0, 0]\n"
                                       "montecarlo:\n  runs: 4\n  seed: 9\n  dispersions:\n"
                                       "    - {path: initial_rate, distribution: uniform, mode: set, low: [1 deg/s, -2 deg/s, 0], high: [3 deg/s, 2 deg/s, 1 deg/s]}\n"
                                       "    - {path: initial_attitude.quaternion, distribution: uniform_rotation}\n");
  const Campaign c = load_campaign(f);
  EXPECT_NEAR(c.dispersions[0].targets[0].nominal[0], 3.14159265358979323846 / 180, 1e-15);
  for (std::size_t i = 0; i < 4; ++i) {
    const nlohmann::json row = run_campaign_once(c, i);
    const auto w = row["parameters"]["initial_rate"].get<std::vector<double>>();
    ASSERT_EQ(w.size(), 3u);
    EXPECT_TRUE(w[0] >= 1 * 3.14159265358979323846 / 180 && w[0] <= 3 * 3.14159265358979323846 / 180);
    const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    EXPECT_NEAR(row["metrics"]["max_body_rate_radps"].get<double>(), n, 1e-12 * n);
    // a uniformly drawn attitude: a unit quaternion, its angle in [0, pi]
    const auto q = row["parameters"]["initial_attitude.quaternion"].get<std::vector<double>>();
    ASSERT_EQ(q.size(), 4u);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
    const double angle = row["parameters"]["initial_attitude.quaternion.rotation_angle"].get<double>();
    EXPECT_NEAR(angle, 2 * std::acos(std::min(1.0, std::abs(q[0]))), 1e-9);  // the nominal is the identity
    // the same draws again (a pure function of seed and index)
    EXPECT_EQ(campaign_draws(c, i), row["parameters"]);
  }
  fs::remove_all(dir);
}

TEST(CampaignSpacecraft, VerdictsFollowTheBoundsAndRerunReproducesARow) {
  const Campaign c = load_campaign(kSrc + "/scenarios/acs/mc_wheel_hold.yaml");
  ASSERT_EQ(c.success.size(), 3u);
  EXPECT_NEAR(c.success[0].limit, 0.06 * 3.14159265358979323846 / 180, 1e-15);
  EXPECT_EQ(c.success[0].column, "max_pointing_error_after_200s_rad");
  ASSERT_TRUE(c.success[0].after_s);
  EXPECT_EQ(*c.success[0].after_s, 200.0);
  // the per-element draw: one friction value per wheel, each in [0.5, 2] x the nominal 2e-4 N m
  const nlohmann::json draws = campaign_draws(c, 0);
  for (const char* w : {"actuators(rw1).friction.coulomb", "actuators(rw2).friction.coulomb", "actuators(rw3).friction.coulomb"}) {
    ASSERT_TRUE(draws.contains(w)) << draws.dump();
    EXPECT_TRUE(draws[w].get<double>() >= 1e-4 && draws[w].get<double>() <= 4e-4);
  }
  EXPECT_NE(draws["actuators(rw1).friction.coulomb"], draws["actuators(rw2).friction.coulomb"]);
  const fs::path out = temp_dir("hold");
  const auto res = run_all(c, 20, 2, out);
  EXPECT_EQ(res.aggregate["runs"], 20);
  std::size_t ok = 0;
  const auto rows = sim::read_run_rows((out / "runs.jsonl").string(), false);
  ASSERT_EQ(rows.size(), 20u);
  for (const auto& r : rows) {
    const auto& m = r["metrics"];
    const bool want = m["max_pointing_error_after_200s_rad"].get<double>() <= c.success[0].limit &&
                      m["max_rate_error_after_200s_radps"].get<double>() <= c.success[1].limit &&
                      m["wheel_speed_fraction"].get<double>() <= 0.9;
    EXPECT_EQ(r["success"].get<bool>(), want) << r.dump().substr(0, 300);
    if (want) ++ok;
    // the window after 200 s can only be smaller than the whole run
    EXPECT_LE(m["max_pointing_error_after_200s_rad"].get<double>(), m["max_pointing_error_rad"].get<double>());
  }
  EXPECT_EQ(res.aggregate["successes"].get<std::size_t>(), ok);
  EXPECT_GT(ok, 0u);
  EXPECT_LT(ok, 20u);  // the example is made to have both outcomes
  // the same bytes on 1 thread as on 2
  const fs::path one = temp_dir("hold_1");
  run_all(c, 20, 1, one);
  EXPECT_EQ(slurp(one / "summary.csv"), slurp(out / "summary.csv"));
  EXPECT_EQ(slurp(one / "aggregate.json"), slurp(out / "aggregate.json"));
  fs::remove_all(one);
  // --rerun 3: the same row, and a time series of every output instant (0, 1, ..., 300 s)
  const nlohmann::json again = rerun_campaign_run(c, 3, (out / "rerun_3").string());
  nlohmann::json r3;
  for (const auto& r : rows)
    if (r["index"] == 3) r3 = r;
  EXPECT_EQ(again["metrics"], r3["metrics"]);
  EXPECT_EQ(again["parameters"], r3["parameters"]);
  std::ifstream ts(out / "rerun_3" / "timeseries.csv");
  std::string line;
  std::size_t lines = 0;
  while (std::getline(ts, line)) ++lines;
  EXPECT_GE(lines, 302u);  // header + 301 samples (events may add rows)
  fs::remove_all(out);
}

TEST(CampaignErrors, BadSuccessKeysAndPathsAreRefusedWithFileAndLine) {
  const fs::path dir = temp_dir("errors");
  const std::string base = slurp(kSrc + "/scenarios/acs/mc_wheel_hold.yaml");
  const std::string head = base.substr(0, base.find("montecarlo:"));
  const int mc_line = static_cast<int>(std::count(head.begin(), head.end(), '\n')) + 1;
  auto with = [&](const std::string& name, const std::string& section) { return write_scenario(dir, name, head + section); };
  const std::string l3 = std::to_string(mc_line + 2);  // the line of the bad key: montecarlo, success, key
  const std::string f1 = with("key", "montecarlo:\n  success:\n    max_pointing_eror: 0.1 deg\n");
  EXPECT_EQ(error_of(f1), f1 + ":" + l3 +
                              ": montecarlo.success.max_pointing_eror: expected a known key (did you mean 'max_pointing_error'?), got "
                              "'max_pointing_eror'");
  const std::string f2 = with("unit", "montecarlo:\n  success:\n    max_pointing_error: 0.1 m after 200 s\n");
  EXPECT_EQ(error_of(f2).rfind(f2 + ":" + l3 + ": montecarlo.success.max_pointing_error: expected an angle for pointing_error", 0), 0u)
      << error_of(f2);
  const std::string f3 = with("after", "montecarlo:\n  success:\n    max_wheel_speed_fraction: 0.9 after 10 s\n");
  EXPECT_EQ(error_of(f3).rfind(f3 + ":" + l3 + ": montecarlo.success.max_wheel_speed_fraction: expected a bound without `after`", 0), 0u)
      << error_of(f3);
  const std::string f4 = with("path", "montecarlo:\n  dispersions:\n    - {path: \"actuators[rw7].inertia\", distribution: normal, sigma: 0.1}\n");
  EXPECT_EQ(error_of(f4).rfind(f4 + ":", 0), 0u);
  EXPECT_NE(error_of(f4).find("actuators[rw7]: expected the name of an element of the list (rw1, rw2, rw3)"), std::string::npos)
      << error_of(f4);
  const std::string f5 = with("dim", "montecarlo:\n  dispersions:\n    - {path: spacecraft.mass, distribution: normal, sigma: 1 deg}\n");
  EXPECT_EQ(error_of(f5), f5 + ":" + l3 + ": montecarlo.dispersions[0].sigma: expected a mass like the value at spacecraft.mass, got \"1 deg\" (an angle)");
  const std::string f6 = with("rot", "montecarlo:\n  dispersions:\n    - {path: spacecraft.mass, distribution: uniform_rotation}\n");
  EXPECT_NE(error_of(f6).find("montecarlo.dispersions[0].path: expected a quaternion [q0, q1, q2, q3] or a rotation vector"),
            std::string::npos)
      << error_of(f6);
  // no attitude_pd: no pointing error to bound
  const std::string f7 = write_scenario(dir, "nopd", slurp(kSrc + "/scenarios/acs/bdot_detumble.yaml") +
                                                         "montecarlo:\n  success:\n    max_pointing_error: 1 deg\n");
  EXPECT_NE(error_of(f7).find("montecarlo.success.max_pointing_error: expected a metric this scenario records"), std::string::npos)
      << error_of(f7);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kosmodyn::scenario
