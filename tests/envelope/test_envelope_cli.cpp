// `kosmodyn envelope`: the built binary on named sets and on spacecraft scenarios, its files
// (envelope.json, envelope.svg), and its refusals (exit 2, one line naming what was wrong).
// Expected numbers are the digest's closed forms (reference/book_ch3_4.md §2.9, V6, V7) and
// the wheels' data in the scenario files; tolerance 1e-12 relative (JSON keeps 17 digits).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/cli_runner.hpp"

namespace fs = std::filesystem;

namespace {

using kosmodyn::testing::CliResult;
using kosmodyn::testing::slurp;

constexpr double kPi = 3.14159265358979323846;

class EnvelopeCli : public kosmodyn::testing::CliFixture {
 protected:
  nlohmann::json read_json(const std::string& rel) const { return nlohmann::json::parse(slurp(dir_ / rel)); }
  static bool one_line(const std::string& s) { return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1; }
  void expect_bad(const std::string& args, std::initializer_list<std::string> parts) const {
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out << r.err;
    EXPECT_TRUE(one_line(r.err)) << args << ": [" << r.err << "]";
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << args << ": [" << r.err << "] lacks [" << p << "]";
  }
};

void expect_rel(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-12 * std::abs(want)) << what;
}

TEST_F(EnvelopeCli, NamedPyramidPrintsTheTableAndWritesJsonAndSvg) {
  const CliResult r = run("envelope pyramid4 --h-max 2 --m-max 0.1 --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("faces 12, vertices 14, edges 24"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("torque envelope [N m]"), std::string::npos) << r.out;
  const nlohmann::json j = read_json("out/envelope.json");
  const double H = 2.0, M = 0.1;
  const auto& h = j["momentum"];
  EXPECT_EQ(h["unit"], "N m s");
  EXPECT_EQ(h["face_count"], 12);
  EXPECT_EQ(h["faces"].size(), 12u);
  EXPECT_EQ(h["vertices"].size(), 14u);
  EXPECT_EQ(h["edges"].size(), 24u);
  // digest §2.9, §7 item 16: V = 128 sqrt3/9 H*^3, r = 2 sqrt(2/3) H*, R = 4 sqrt3/3 H*.
  expect_rel(h["volume"].get<double>(), 128 * std::sqrt(3.0) / 9 * H * H * H, "volume");
  expect_rel(h["inscribed_radius"].get<double>(), 2 * std::sqrt(2.0 / 3.0) * H, "r");
  expect_rel(h["circumscribed_radius"].get<double>(), 4 * std::sqrt(3.0) / 3 * H, "R");
  expect_rel(h["body_axes"]["z"]["capacity"].get<double>(), 4 * std::sqrt(3.0) / 3 * H, "H_z");
  for (const auto& f : h["faces"]) {
    expect_rel(f["support"].get<double>(), 2 * std::sqrt(2.0 / 3.0) * H, "face support");
    EXPECT_EQ(f["vertices"].size(), 4u);
    EXPECT_EQ(f["saturated_wheels"].size(), 2u);  // digest A4 item 7: a face has 2 saturated
    EXPECT_EQ(f["free_wheels"].size(), 2u);
  }
  const auto& t = j["torque"];
  EXPECT_EQ(t["unit"], "N m");
  expect_rel(t["body_axes"]["x"]["capacity"].get<double>(), 4 * std::sqrt(3.0) / 3 * M, "torque H_x");
  for (const char* svg : {"out/envelope.svg", "out/envelope_torque.svg"}) {
    ASSERT_TRUE(fs::exists(dir_ / svg)) << svg;
    const std::string s = slurp(dir_ / svg);
    EXPECT_EQ(s.rfind("<?xml", 0), 0u) << svg;
    EXPECT_NE(s.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_NE(s.find("</svg>"), std::string::npos);
    EXPECT_NE(s.find("<polygon"), std::string::npos);
  }
}

TEST_F(EnvelopeCli, JsonFlagPrintsTheDocumentForSixWheelsAndFailures) {
  CliResult r = run("envelope cone6 --h-max 1 --json --out o");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["momentum"]["face_count"], 30);
  expect_rel(j["momentum"]["inscribed_radius"].get<double>(), 8.0 / 3.0, "6-wheel r (digest §7 item 18)");
  expect_rel(j["momentum"]["volume"].get<double>(), 96.0, "6-wheel V");
  EXPECT_TRUE(j["torque"].is_null());
  EXPECT_EQ(j["torque_note"], "no --m-max given");
  // digest §2.9: one failure turns the 30-face envelope into a 20-face one, three into a parallelepiped.
  r = run("envelope cone6 --h-max 1 --failed 3 --json --out o");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["momentum"]["face_count"], 20);
  r = run("envelope cone6 --h-max 1 --failed 1,3,5 --json --out o");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["momentum"]["face_count"], 6);
}

TEST_F(EnvelopeCli, SpacecraftScenarioWheelsGiveTheirEnvelopes) {
  // scenarios/acs/adcs_day.yaml: the pyramid, J = 0.02 kg m^2, 6000 rpm, 0.1 N m per wheel.
  CliResult r = run("envelope '" + source("scenarios/acs/adcs_day.yaml") + "' --out day");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = read_json("day/envelope.json");
  const double H = 0.02 * 6000 * 2 * kPi / 60;
  expect_rel(j["momentum"]["volume"].get<double>(), 128 * std::sqrt(3.0) / 9 * H * H * H, "adcs_day volume");
  expect_rel(j["momentum"]["inscribed_radius"].get<double>(), 2 * std::sqrt(2.0 / 3.0) * H, "adcs_day r");
  expect_rel(j["torque"]["inscribed_radius"].get<double>(), 2 * std::sqrt(2.0 / 3.0) * 0.1, "adcs_day torque r");
  EXPECT_EQ(j["momentum"]["wheels"][2]["name"], "rw3");
  // scenarios/acs/slew.yaml: three DM20-250 wheels on the body axes, 20 N m s and 0.25 N m each
  // (book §4.2, digest V9): the cube of side 40 N m s.
  r = run("envelope '" + source("scenarios/acs/slew.yaml") + "' --failed rwy --json --out slew");
  EXPECT_EQ(r.code, 2) << "two working wheels cannot make an envelope";
  EXPECT_NE(r.err.find("at least 3 wheels with a limit > 0"), std::string::npos) << r.err;
  r = run("envelope '" + source("scenarios/acs/slew.yaml") + "' --json --out slew");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["momentum"]["face_count"], 6);
  EXPECT_NEAR(j["momentum"]["volume"].get<double>(), 8 * 20.0 * 20.0 * 20.0, 1e-9 * 64000);
  EXPECT_NEAR(j["torque"]["body_axes"]["y"]["capacity"].get<double>(), 0.25, 1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "slew/envelope.svg"));
}

TEST_F(EnvelopeCli, BadInputIsExit2WithOneLineNamingTheProblem) {
  expect_bad("envelope tetra --h-max 1", {"tetra", "pyramid4", "standby3+1", "no such file"});
  expect_bad("envelope pyramid4", {"--h-max"});
  expect_bad("envelope pyramid4 --h-max=-1", {"wheel 1", "-1", ">= 0"});
  expect_bad("envelope pyramid4 --h-max 1,2", {"--h-max", "one per wheel (4)"});
  expect_bad("envelope pyramid4 --h-max 1 --m-max 0.1,0.1,0.1", {"--m-max"});
  expect_bad("envelope orthogonal3 --h-max 1 --alpha 30", {"--alpha", "orthogonal3"});
  expect_bad("envelope pyramid4 --h-max 1 --cone-axis w", {"--cone-axis", "w"});
  expect_bad("envelope pyramid4 --h-max 1 --failed 9", {"--failed", "9"});
  expect_bad("envelope pyramid4 --h-max 1 --alpha 90", {"--alpha", "(0, 90) deg", "90"});
  expect_bad("envelope '" + source("scenarios/acs/pd_step.yaml") + "'", {"1 reaction wheel", "at least 3"});
  expect_bad("envelope '" + source("scenarios/examples/constant_torque.yaml") + "'", {"kind", "spacecraft"});
  expect_bad("envelope '" + source("scenarios/acs/adcs_day.yaml") + "' --h-max 1", {"--h-max", "named sets"});
}

}  // namespace
