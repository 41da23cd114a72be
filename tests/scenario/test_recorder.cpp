// The CSV recorder, summary.json and the runner, on the test-only oscillator kind.
// Expected trajectory: x(t) = cos(omega t), v = -omega sin(omega t) (analytic solution).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kosmodyn/scenario/runner.hpp"
#include "kosmodyn/sim/progress.hpp"
#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/sim/summary.hpp"
#include "kosmodyn/version.hpp"
#include "oscillator_kind.hpp"

namespace ks = kosmodyn::scenario;
namespace sim = kosmodyn::sim;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path p = fs::temp_directory_path() /
                     ("kosmodyn_test_recorder_" + std::to_string(::getpid()) + "_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
  return v;
}

std::string scenario_text(const std::string& extra) {
  return "name: osc\n"
         "kind: oscillator\n"
         "integrator: {method: rk4, fixed_step: 1 ms}\n"
         "run: {t_final: 2 s, output_interval: 0.1 s}\n"
         "omega: 1 rad/s\n" +
         extra;
}

}  // namespace

TEST(Recorder, HeaderFromSignals) {
  const fs::path dir = temp_dir();
  kosmodyn::test::OscillatorSystem system(1.0, 1e300);
  { sim::CsvRecorder rec(system, (dir / "t.csv").string()); }
  const auto lines = read_lines(dir / "t.csv");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "t [s],x [m],v [m/s],probe [1]");
  fs::remove_all(dir);
}

TEST(Recorder, ValuesRoundTripExactly) {
  const fs::path dir = temp_dir();
  kosmodyn::test::OscillatorSystem system(1.0, 1e300);
  const std::vector<std::pair<double, double>> states{
      {0.1, 1.0 / 3.0}, {1e-300, -2.5e17}, {3.141592653589793, 4.9406564584124654e-324}, {-0.0, 123456789.123456789}};
  {
    sim::CsvRecorder rec(system, (dir / "t.csv").string());
    double t = 0.0;
    for (const auto& [a, b] : states) {
      rec.observe(t, (sim::Vector(2) << a, b).finished(), sim::OutputReason::Grid);
      t += 0.7;
    }
    EXPECT_EQ(rec.rows(), states.size());
    rec.close();
  }
  const auto lines = read_lines(dir / "t.csv");
  ASSERT_EQ(lines.size(), states.size() + 1);
  double t = 0.0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto row = parse_row(lines[i + 1]);
    ASSERT_EQ(row.size(), 4u);
    EXPECT_EQ(row[0], t);  // bitwise: shortest round-trip text
    EXPECT_EQ(row[1], states[i].first);
    EXPECT_EQ(row[2], states[i].second);
    EXPECT_EQ(row[3], 1.0);
    t += 0.7;
  }
  fs::remove_all(dir);
}

TEST(Recorder, EventRowsBeforeAndAfterDuplicateGridRowsDropped) {
  const fs::path dir = temp_dir();
  kosmodyn::test::OscillatorSystem system(1.0, 1e300);
  const sim::Vector x = (sim::Vector(2) << 1.0, 2.0).finished();
  {
    sim::CsvRecorder rec(system, (dir / "t.csv").string());
    rec.observe(0.0, x, sim::OutputReason::Initial);
    rec.observe(0.0, x, sim::OutputReason::Grid);         // same instant, same values: dropped
    rec.observe(0.5, x, sim::OutputReason::EventBefore);  // both event rows kept
    rec.observe(0.5, x, sim::OutputReason::EventAfter);
    rec.observe(0.6, x, sim::OutputReason::Sample);       // sample ticks are not rows
    rec.observe(1.0, x, sim::OutputReason::Grid);
    rec.observe(1.0, x, sim::OutputReason::Final);        // dropped
    EXPECT_EQ(rec.rows(), 4u);
  }
  const auto lines = read_lines(dir / "t.csv");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[1], "0,1,2,1");
  EXPECT_EQ(lines[2], "0.5,1,2,1");
  EXPECT_EQ(lines[3], "0.5,1,2,1");
  EXPECT_EQ(lines[4], "1,1,2,1");
  fs::remove_all(dir);
}

TEST(Recorder, NonFiniteOutputIsRefusedNamingSignalAndTime) {
  const fs::path dir = temp_dir();
  kosmodyn::test::OscillatorSystem system(1.0, 0.5);
  {
    sim::CsvRecorder rec(system, (dir / "t.csv").string());
    const sim::Vector x = (sim::Vector(2) << 1.0, 2.0).finished();
    rec.observe(0.25, x, sim::OutputReason::Grid);
    try {
      rec.observe(0.75, x, sim::OutputReason::Grid);
      ADD_FAILURE() << "no exception";
    } catch (const sim::IntegrationError& e) {
      EXPECT_EQ(std::string(e.what()), "output 'probe [1]' is NaN");
      EXPECT_EQ(e.time(), 0.75);
    }
    EXPECT_EQ(rec.rows(), 1u);
  }
  const auto lines = read_lines(dir / "t.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "0.25,1,2,1");
  fs::remove_all(dir);
}

TEST(Runner, WritesCsvAndSummary) {
  const fs::path dir = temp_dir();
  const std::string text = scenario_text("");
  auto scenario = ks::load_scenario_text(text, "osc.yaml", kosmodyn::test::test_registry());
  const auto out = ks::run_scenario(scenario, {(dir / "out").string(), false});
  ASSERT_TRUE(out.ok) << out.failure;
  EXPECT_EQ(out.t_end_s, 2.0);

  // CSV: 21 rows on the grid t = k * 0.1 s, matching the analytic solution. RK4 with
  // h = 1 ms has a global error ~ h^4 t / 120 ~ 2e-14 here; 1e-10 leaves room for any
  // correct fixed-step RK4 implementation.
  const auto lines = read_lines(dir / "out" / "timeseries.csv");
  ASSERT_EQ(lines.size(), 22u);
  EXPECT_EQ(lines[0], "t [s],x [m],v [m/s],probe [1]");
  for (std::size_t k = 0; k <= 20; ++k) {
    const auto row = parse_row(lines[k + 1]);
    ASSERT_EQ(row.size(), 4u);
    EXPECT_NEAR(row[0], 0.1 * static_cast<double>(k), 1e-15);
    EXPECT_NEAR(row[1], std::cos(row[0]), 1e-10);
    EXPECT_NEAR(row[2], -std::sin(row[0]), 1e-10);
  }

  std::ifstream in(dir / "out" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["kosmodyn_version"], kosmodyn::kVersion);
  EXPECT_EQ(s["scenario"]["file"], "osc.yaml");
  EXPECT_EQ(s["scenario"]["sha256"], ks::sha256_hex(text));
  EXPECT_EQ(s["scenario"]["name"], "osc");
  EXPECT_EQ(s["scenario"]["kind"], "oscillator");
  EXPECT_EQ(s["integrator"]["method"], "rk4");
  EXPECT_EQ(s["integrator"]["rtol"], 1e-9);
  EXPECT_EQ(s["integrator"]["atol"], 1e-12);
  EXPECT_EQ(s["integrator"]["fixed_step_s"], 1e-3);
  EXPECT_TRUE(s["integrator"]["max_step_s"].is_null());
  EXPECT_EQ(s["run"]["ok"], true);
  EXPECT_FALSE(s["run"].contains("failure"));
  EXPECT_EQ(s["run"]["t_final_s"], 2.0);
  EXPECT_EQ(s["run"]["t_end_s"], 2.0);
  EXPECT_EQ(s["run"]["output_interval_s"], 0.1);
  EXPECT_EQ(s["run"]["output_rows"], 21);
  EXPECT_GE(s["run"]["steps"].get<long>(), 2000);  // at most 1 ms per step over 2 s
  EXPECT_GE(s["run"]["rhs_evaluations"].get<long>(), 4 * 2000);
  EXPECT_GE(s["run"]["wall_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(s["run"].contains("rejected_steps"));
  EXPECT_TRUE(s["events"].is_array());
  EXPECT_NEAR(s["final"]["x"]["value"].get<double>(), std::cos(2.0), 1e-10);
  EXPECT_EQ(s["final"]["x"]["unit"], "m");
  EXPECT_NEAR(s["final"]["v"]["value"].get<double>(), -std::sin(2.0), 1e-10);
  EXPECT_EQ(s["final"]["probe"]["value"], 1.0);
  // E = 1/2 exactly at the start; RK4's energy error over 2 s at h = 1 ms is ~1e-14.
  EXPECT_EQ(s["invariants"]["energy_initial_J"], 0.5);
  EXPECT_LT(std::abs(s["invariants"]["energy_drift"].get<double>()), 1e-10);
  EXPECT_NEAR(s["results"]["periods"].get<double>(), 2.0 / (2.0 * 3.14159265358979323846), 1e-15);
  EXPECT_TRUE(s["warnings"].empty());
  fs::remove_all(dir);
}

TEST(Runner, KindWarningsReachTheSummary) {
  const fs::path dir = temp_dir();
  auto scenario = ks::load_scenario_text(scenario_text("x0: 0\n"), "osc.yaml", kosmodyn::test::test_registry());
  const auto out = ks::run_scenario(scenario, {dir.string(), false});
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.summary["warnings"], nlohmann::json::array({"oscillator at rest: nothing moves"}));
  fs::remove_all(dir);
}

TEST(Runner, NonFiniteOutputFailsTheRunAndNeverReachesTheFiles) {
  const fs::path dir = temp_dir();
  auto scenario = ks::load_scenario_text(scenario_text("nan_after: 0.55 s\n"), "osc.yaml", kosmodyn::test::test_registry());
  const auto out = ks::run_scenario(scenario, {dir.string(), false});
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.failure.rfind("run failed: t = 0.6", 0), 0u) << out.failure;
  EXPECT_NE(out.failure.find("output 'probe [1]' is NaN"), std::string::npos) << out.failure;
  EXPECT_EQ(out.failure.find('\n'), std::string::npos);

  const auto lines = read_lines(dir / "timeseries.csv");
  EXPECT_EQ(lines.size(), 7u);  // header + t = 0, 0.1, ..., 0.5
  for (const auto& l : lines) {
    EXPECT_EQ(l.find("nan"), std::string::npos) << l;
    EXPECT_EQ(l.find("inf"), std::string::npos) << l;
  }
  std::ifstream in(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json s = nlohmann::json::parse(text);
  // nlohmann writes a non-finite double as null; the only null allowed is "unlimited max_step".
  EXPECT_TRUE(s["integrator"]["max_step_s"].is_null());
  s["integrator"].erase("max_step_s");
  EXPECT_EQ(s.dump().find("null"), std::string::npos) << s.dump();
  EXPECT_EQ(s["run"]["ok"], false);
  EXPECT_NE(s["run"]["failure"].get<std::string>().find("probe"), std::string::npos);
  EXPECT_FALSE(s.contains("final"));
  EXPECT_EQ(s["run"]["output_rows"], 6);
  fs::remove_all(dir);
}

TEST(Summary, RefusesNonFiniteNumbers) {
  EXPECT_TRUE(sim::all_numbers_finite(nlohmann::json{{"a", 1.0}, {"b", {1, 2.5}}}));
  EXPECT_FALSE(sim::all_numbers_finite(nlohmann::json{{"a", {{"b", std::nan("")}}}}));
  const fs::path dir = temp_dir();
  EXPECT_THROW(sim::write_summary(nlohmann::json{{"a", HUGE_VAL}}, (dir / "s.json").string()), std::domain_error);
  fs::remove_all(dir);
}

TEST(Progress, RenderAndSilenceWhenDisabled) {
  EXPECT_EQ(sim::ProgressBar::render(0.5, 10.0, 10), "[#####     ]  50.0%  10 s elapsed, ~10 s left");
  EXPECT_EQ(sim::ProgressBar::render(1.0, 3.0, 4), "[####] 100.0%  3 s elapsed");
  EXPECT_EQ(sim::ProgressBar::render(-1.0, 0.0, 2), "[  ]   0.0%  0 s elapsed");
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    sim::ProgressBar off(0.0, 1.0, false, f, 0.0);
    off.observe(0.5, sim::Vector(), sim::OutputReason::Grid);
  }
  EXPECT_EQ(std::ftell(f), 0L);
  {
    sim::ProgressBar on(0.0, 1.0, true, f, 0.0);
    on.observe(0.5, sim::Vector(), sim::OutputReason::Grid);
  }
  EXPECT_GT(std::ftell(f), 0L);
  std::fclose(f);
}
