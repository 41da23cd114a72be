// `kosmodyn envelope cmg:PRESET`: the built binary on CMG cluster presets, its envelope.json and
// its refusals (exit 2, one line). Expected numbers: digest reference/book_ch5.md V1 (square system
// 4G, 2G; dodecahedron 2 sqrt5 G) and the closed forms of docs/cmg.md.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/cli_runner.hpp"

namespace {

using kosmodyn::testing::CliResult;
using kosmodyn::testing::slurp;

class CmgEnvelopeCli : public kosmodyn::testing::CliFixture {
 protected:
  nlohmann::json read_json(const std::string& rel) const { return nlohmann::json::parse(slurp(dir_ / rel)); }
};

TEST_F(CmgEnvelopeCli, TwoPairPresetReportsTheBooksCapacitiesAndWritesJson) {
  const CliResult r = run("envelope cmg:two_pair --cmg-momentum 1000 --beta 45,135,-45,-135 --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("width along body x         4000"), std::string::npos) << r.out;
  const nlohmann::json j = read_json("out/envelope.json");
  EXPECT_EQ(j["cluster"]["cmgs"], 4);
  EXPECT_NEAR(j["momentum"]["body_axes"]["x"]["width"].get<double>(), 4000.0, 1e-9);  // V1: 4G
  EXPECT_NEAR(j["momentum"]["body_axes"]["y"]["width"].get<double>(), 2000.0, 1e-9);  // V1: 2G
  EXPECT_NEAR(j["momentum"]["body_axes"]["z"]["chi"].get<double>(), 0.5, 1e-12);      // chi_min 0,5
  // beta = 45, 135, -45, -135 deg: g1 + g2 = (0, sqrt2, 0), g3 + g4 = (0, 0, -sqrt2).
  EXPECT_NEAR(j["state"]["momentum_Nms"][1].get<double>(), 1000 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j["state"]["momentum_Nms"][2].get<double>(), -1000 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["state"]["singularity"], "none");
  // Gram determinant (5.33): sin^2(b1 - b2)(x3^2 + x4^2) + sin^2(b3 - b4)(x1^2 + x2^2) = 1 + 1 = 2.
  EXPECT_NEAR(j["state"]["gram_determinant"].get<double>(), 2.0, 1e-12);
  // W at beta: volume (G lambda*)^3 * 8 * sum |det| = (1000 * 12 pi/180)^3 * 8 * 2 sqrt2 (here sum |det| = 2 sqrt2).
  const double Gl = 1000 * 12 * 3.14159265358979323846 / 180;
  EXPECT_NEAR(j["torque"]["volume"].get<double>() / std::pow(Gl, 3), 16 * std::sqrt(2.0), 1e-9);
  // singular surfaces: 2^3 sign patterns, pattern 0 is the envelope S (on the closed-form surface).
  ASSERT_EQ(j["singular_surfaces"].size(), 8u);
  EXPECT_TRUE(j["singular_surfaces"][0]["external"].get<bool>());
  for (const auto& p : j["singular_surfaces"][0]["points_Nms"]) {
    const double x = p[0].get<double>() / 1000, y = p[1].get<double>() / 1000, z = p[2].get<double>() / 1000;
    EXPECT_NEAR(std::abs(x), std::sqrt(4 - y * y) + std::sqrt(4 - z * z), 1e-9);
  }
}

TEST_F(CmgEnvelopeCli, DodecahedronAndPairAndRefusals) {
  CliResult r = run("envelope cmg:dodecahedron --cmg-momentum 1 --json --singular-directions 10 --out d");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["momentum"]["body_axes"]["x"]["width"].get<double>(), 2 * std::sqrt(5.0), 1e-12);  // V1: 4,47G
  r = run("envelope cmg:pair --cmg-momentum 1000 --beta 90,-90 --out p");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("singular (in the plane of the rotors)"), std::string::npos) << r.out;  // H = 0: g1 = -g2
  for (const std::string& bad : {"envelope cmg:cube --cmg-momentum 1", "envelope cmg:pyramid",
                                 "envelope cmg:pyramid --cmg-momentum 1 --beta 1,2", "envelope pyramid4 --h-max 1 --beta 3",
                                 "envelope cmg:pyramid --cmg-momentum 1 --h-max 2"}) {
    const CliResult b = run(bad);
    EXPECT_EQ(b.code, 2) << bad << ": " << b.out;
    EXPECT_NE(b.err.find("kosmodyn envelope"), std::string::npos) << bad << ": " << b.err;
  }
}

}  // namespace
