// `kosmodyn size wheels`: the built binary on good input (the report's numbers against the
// book's formulas, worked by hand here) and on bad input (exit 2, one line naming the option).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/cli_runner.hpp"

namespace {

using Result = kosmodyn::testing::CliResult;
constexpr double kPi = 3.14159265358979323846;

class SizeCli : public kosmodyn::testing::CliFixture {
 protected:
  static bool one_line(const std::string& s) { return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1; }
};

TEST_F(SizeCli, TextReportOfAllThreeModes) {
  const Result r = run("size wheels --inertia 600 --slew-angle-deg 60 --slew-time-s 300 --wheel-inertia 0.2 --nu 0.2 --phi-lin-deg 5"
                       " --torque-ratio 100 --orbit-altitude-km 500 --ixy 20 --ixz 15 --iyz 10 --period-count 4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* needle : {"Slew (§4.7, §4.8.1)", "bang_bang", "minimum_peak_power", "<- sized", "Stabilisation (§4.8.2)",
                             "Orbital-frame hold (§4.8.3)", "Requirement: H >="})
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle << "\n" << r.out;
  // minimum peak power (the default): H >= 1.5 I phi/t_n = 1.5 * 600 * (pi/3) / 300 = 3.142 N m s,
  // M >= 4.5 I phi/t_n^2 = 0.03142 N m (book §4.8.1, by hand)
  EXPECT_NE(r.out.find("requirement: H >= I w_n = 3.142 N m s, M >= I w_n / t1 = 0.03142 N m"), std::string::npos) << r.out;
  // stabilisation M_max = I nu^2 phi_lin = 600 * 0.04 * 0.08727 = 2.094 N m
  EXPECT_NE(r.out.find("M_max = I nu^2 phi_lin = 2.094 N m"), std::string::npos) << r.out;
}

TEST_F(SizeCli, JsonOutput) {
  const Result r = run("size wheels --inertia 400 --slew-angle-deg 30 --slew-time-s 120 --accel-time-s 20 --wheel-inertia 0.1"
                       " --orbit-altitude-km 700 --ixy 2 --period-count 1 --constants book --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double phi = 30.0 * kPi / 180.0;
  // the trapezoid is chosen with --accel-time-s: H = I phi/(t_n - t1), M = H / t1 (book §4.8.1)
  EXPECT_EQ(j["slew"]["profile"], "trapezoid");
  EXPECT_NEAR(j["slew"]["required_momentum_Nms"].get<double>(), 400.0 * phi / 100.0, 1e-12);
  EXPECT_NEAR(j["slew"]["required_torque_Nm"].get<double>(), 400.0 * phi / (100.0 * 20.0), 1e-12);
  ASSERT_EQ(j["slew"]["cases"].size(), 3u);
  // T_m = H^2/(2 I_M) for the trapezoid
  const double H = 400.0 * phi / 100.0;
  EXPECT_NEAR(j["slew"]["cases"][2]["wheel_energy_J"].get<double>(), H * H / 0.2, 1e-9);
  // the book's Earth: omega0 = sqrt(398602e9 / (7070e3)^3); H_z over one orbit = 3 w0^2 I_xy 2 pi/w0 = 6 pi w0 I_xy
  const double w0 = std::sqrt(398602.0e9 / std::pow(7070.0e3, 3));
  EXPECT_NEAR(j["orbital"]["orbital_rate_rad_s"].get<double>(), w0, 1e-15);
  EXPECT_NEAR(j["orbital"]["z_growth_Nms"].get<double>(), 6.0 * kPi * w0 * 2.0, 1e-12);
  EXPECT_FALSE(j.contains("stabilisation"));
}

TEST_F(SizeCli, BadInputIsExit2WithOneLineNamingTheOption) {
  const std::string base = "size wheels --inertia 600 --slew-angle-deg 60 --slew-time-s 300";
  struct Bad {
    std::string args, needle;
  };
  for (const Bad& b : {Bad{"size wheels --slew-angle-deg 60 --slew-time-s 300", "--inertia"},
                       Bad{"size wheels --inertia -5 --slew-angle-deg 60 --slew-time-s 300", "--inertia"},
                       Bad{"size wheels --inertia abc --slew-angle-deg 60 --slew-time-s 300", "--inertia"},
                       Bad{"size wheels --inertia 600 --slew-angle-deg 0 --slew-time-s 300", "--slew-angle-deg"},
                       Bad{"size wheels --inertia 600 --slew-angle-deg 400 --slew-time-s 300", "--slew-angle-deg"},
                       Bad{"size wheels --inertia 600 --slew-angle-deg 60 --slew-time-s 0", "--slew-time-s"},
                       Bad{base + " --accel-time-s 200", "--accel-time-s"},
                       Bad{base + " --profile trapezoid", "--accel-time-s"},
                       Bad{base + " --profile bang-bang", "--profile"},
                       Bad{base + " --wheel-inertia 0", "--wheel-inertia"},
                       Bad{base + " --nu 0.1", "--phi-lin-deg"},
                       Bad{base + " --nu 0.1 --phi-lin-deg 120", "--phi-lin-deg"},
                       Bad{base + " --nu -0.1 --phi-lin-deg 5", "--nu"},
                       Bad{base + " --nu 0.1 --phi-lin-deg 5 --torque-ratio 0.5", "--torque-ratio"},
                       Bad{base + " --torque-ratio 100", "--nu"},
                       Bad{base + " --orbit-altitude-km 500", "--period-count"},
                       Bad{base + " --orbit-altitude-km -1 --period-count 1", "--orbit-altitude-km"},
                       Bad{base + " --orbit-altitude-km 500 --period-count 0", "--period-count"},
                       Bad{base + " --ixy 2", "--orbit-altitude-km"},
                       Bad{base + " --orbit-altitude-km 500 --period-count 1 --ixy nan", "--ixy"},
                       Bad{base + " --orbit-altitude-km 500 --period-count 1 --constants old", "--constants"},
                       Bad{"size", "wheels"}}) {
    const Result r = run(b.args);
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.out;
    EXPECT_TRUE(one_line(r.err)) << b.args << ": [" << r.err << "]";
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.args << ": " << r.err;
    EXPECT_EQ(r.out, "") << b.args;
  }
}

TEST_F(SizeCli, Help) {
  const Result r = run("size wheels --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--slew-angle-deg"), std::string::npos);
}

}  // namespace
