// `kosmodyn design` and `kosmodyn run` on the tether scenarios through the built binary: exit
// codes, the one-line messages, the files written, and the designed file runs and meets the targets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "../common/cli_runner.hpp"

namespace fs = std::filesystem;

namespace {
using Result = kosmodyn::testing::CliResult;
using kosmodyn::testing::slurp;

class TetherCli : public kosmodyn::testing::CliFixture {
 protected:
  static std::string paper(const std::string& f) { return source("scenarios/paper/" + f); }
};
}  // namespace

TEST_F(TetherCli, DesignWritesARunnableScenarioThatMeetsTheTargets) {
  const Result d = run("design '" + paper("fig3_design.yaml") + "' --out des");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("feasible program"), std::string::npos) << d.out;
  ASSERT_TRUE(fs::exists(dir_ / "des" / "fig3_design_designed.yaml"));
  const auto report = nlohmann::json::parse(slurp(dir_ / "des" / "design_report.json"));
  EXPECT_TRUE(report["feasible"].get<bool>());
  EXPECT_EQ(report["changes"].size(), 2u);
  const Result r = run("run des/fig3_design_designed.yaml --out run");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "run" / "summary.json"));
  EXPECT_NEAR(s["results"]["end_of_braking"]["length_m"].get<double>(), 1000.0, 0.01);
  EXPECT_LE(s["results"]["end_of_braking"]["speed_mps"].get<double>(), 0.0758);
  EXPECT_NEAR(s["results"]["at_t_end"]["theta_t_dot_radps"].get<double>(), 0.1, 1e-9);
}

TEST_F(TetherCli, DesignWithoutAFeasibleProgramNamesTheBindingConstraint) {
  std::string text = slurp(paper("fig3_design.yaml"));
  text.replace(text.find("tension_min: 0.2 N"), 18, "tension_min: 5 N");
  std::ofstream(dir_ / "hard.yaml") << text;
  const Result d = run("design hard.yaml --out des");
  EXPECT_EQ(d.code, 3);
  EXPECT_NE(d.err.find("tension >= F_min"), std::string::npos) << d.err;
  EXPECT_EQ(d.err.find('\n'), d.err.size() - 1) << "one line: " << d.err;
  EXPECT_TRUE(fs::exists(dir_ / "des" / "design_report.json"));
}

TEST_F(TetherCli, DesignRefusesAScenarioWithoutADesignSection) {
  const Result d = run("design '" + paper("fig3_nominal.yaml") + "' --out des");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("design"), std::string::npos) << d.err;
  EXPECT_EQ(d.err.find('\n'), d.err.size() - 1) << "one line: " << d.err;
}

TEST_F(TetherCli, RunFig3NominalWritesTheSignals) {
  const Result r = run("run '" + paper("fig3_nominal.yaml") + "' --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream csv(dir_ / "out" / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"t [s]", "l [m]", "l_dot [m/s]", "F_c [N]", "thrust [N]", "M_theta [N m]", "phase"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
}
