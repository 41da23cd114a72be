// Monte Carlo campaign report: run table roles and errors, the Wilson interval, histograms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/campaign.hpp"

using namespace kosmodyn::report;
namespace fs = std::filesystem;

namespace {
CampaignTable parse(const std::string& text) {
  std::istringstream in(text);
  return parse_campaign_csv(in, "camp/campaign.csv");
}
std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ReportCampaign, ColumnsSplitIntoRunParametersSuccessMetrics) {
  const CampaignTable c = parse(
      "run,V_r [m/s],phi [rad],success,l_err [m]\n"
      "1,0.1,1.04,true,0.5\n"
      "2,0.12,1.05,0,7.5\n");
  ASSERT_TRUE(c.run_column.has_value());
  EXPECT_EQ(*c.run_column, 0u);
  EXPECT_EQ(c.parameters, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(c.success_column, 3u);
  EXPECT_EQ(c.metrics, (std::vector<std::size_t>{4}));
  EXPECT_EQ(c.table.values[3], (std::vector<double>{1.0, 0.0}));
  // Without a run column, every column before success is a parameter.
  const CampaignTable d = parse("V_r [m/s],success\n0.1,1\n");
  EXPECT_FALSE(d.run_column.has_value());
  EXPECT_EQ(d.parameters, (std::vector<std::size_t>{0}));
}

TEST(ReportCampaign, BadTablesNameFileAndLine) {
  std::string msg = parse_error("run,V_r [m/s],l [m]\n1,2,3\n");
  EXPECT_NE(msg.find("camp/campaign.csv:1: no 'success' column"), std::string::npos) << msg;
  msg = parse_error("run,success,l [m]\n1,1,3\n2,0.5,3\n");
  EXPECT_NE(msg.find("camp/campaign.csv:3: success is '0.5', expected 1 or 0"), std::string::npos) << msg;
  msg = parse_error("run,success,l [m]\n1,1,3\n2,1\n");
  EXPECT_NE(msg.find("camp/campaign.csv:3: expected 3 fields"), std::string::npos) << msg;
}

TEST(ReportCampaign, WilsonIntervalSolvesTheScoreEquation) {
  // Wilson (1927): the bounds are the roots p of (p̂ − p)² = z² p (1 − p) / n. Checked here from
  // that definition, independently of the closed form the code uses.
  const double z = 1.959963984540054;
  for (const auto& [k, n] : std::vector<std::pair<std::size_t, std::size_t>>{{8, 10}, {81, 263}, {1, 29}, {999, 1000}}) {
    const Proportion p = wilson_interval(k, n);
    const double ph = static_cast<double>(k) / static_cast<double>(n);
    for (const double bound : {p.low, p.high}) {
      const double lhs = (ph - bound) * (ph - bound);
      const double rhs = z * z * bound * (1.0 - bound) / static_cast<double>(n);
      EXPECT_NEAR(lhs, rhs, 1e-15) << k << "/" << n;
    }
    EXPECT_LT(p.low, ph);
    EXPECT_GT(p.high, ph);
  }
  // Newcombe (1998), Table I, example 81/263: Wilson interval 0.2553 to 0.3662 (4 decimals).
  const Proportion ex = wilson_interval(81, 263);
  EXPECT_NEAR(ex.low, 0.2553, 5e-5);
  EXPECT_NEAR(ex.high, 0.3662, 5e-5);
  // All or none: the interval touches 1 or 0 and keeps a width (3.84/(n+3.84) for n runs).
  const Proportion all = wilson_interval(20, 20);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 20.0 / (20.0 + z * z), 1e-15);
  const Proportion none = wilson_interval(0, 20);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, z * z / (20.0 + z * z), 1e-15);
}

TEST(ReportCampaign, HistogramCountsEveryFiniteValueOnce) {
  const std::vector<double> v{0.0, 1.0, 2.0, 3.0, 4.0, 10.0, NAN, 10.0};
  const std::vector<bool> ok{true, false, true, true, false, true, true, false};
  const Histogram h = histogram(v, ok, 5);
  ASSERT_EQ(h.edges.size(), 6u);
  EXPECT_EQ(h.edges.front(), 0.0);
  EXPECT_EQ(h.edges.back(), 10.0);
  EXPECT_EQ(h.edges[1], 2.0);
  // bins [0,2) [2,4) [4,6) [6,8) [8,10]: the maximum 10 falls in the last bin.
  EXPECT_EQ(h.success, (std::vector<std::size_t>{1, 2, 0, 0, 1}));
  EXPECT_EQ(h.failure, (std::vector<std::size_t>{1, 0, 1, 0, 1}));
  EXPECT_EQ(h.missing, 1u);
  const Histogram flat = histogram({3.0, 3.0}, {true, false}, 7);
  EXPECT_EQ(flat.edges, (std::vector<double>{2.5, 3.5}));
  EXPECT_EQ(flat.success, (std::vector<std::size_t>{1}));
  EXPECT_EQ(histogram_bins(1), 5u);
  EXPECT_EQ(histogram_bins(200), 15u);  // ⌈√200⌉ = 15
  EXPECT_EQ(histogram_bins(1000000), 40u);
}

TEST(ReportCampaign, FolderReportPicksTheCampaignPage) {
  if (assets::uplot_js().empty()) GTEST_SKIP() << "built without report/node_modules (run scripts/install-deps.sh)";
  const fs::path dir = fs::temp_directory_path() / "kosmodyn_test_report_campaign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "campaign.csv") << "run,V_r [m/s],success,l_err [m]\n1,0.1,1,0.5\n2,0.13,0,9\n3,0.1,1,0.2\n";
  const fs::path out = write_folder_report(dir, {});
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string page = ss.str();
  const std::string open = "<script type=\"application/json\" id=\"kosmodyn-data\">";
  const auto b = page.find(open);
  ASSERT_NE(b, std::string::npos);
  const auto data = nlohmann::ordered_json::parse(page.substr(b + open.size(), page.find("</script>", b) - b - open.size()));
  EXPECT_EQ(data["kind"], "campaign");
  EXPECT_EQ(data["success"]["successes"], 2);
  EXPECT_EQ(data["success"]["runs"], 3);
  EXPECT_EQ(data["ok"], nlohmann::ordered_json({true, false, true}));
  EXPECT_EQ(data["parameters"][0]["name"], "V_r");
  EXPECT_EQ(data["metrics"][0]["values"], nlohmann::ordered_json({0.5, 9.0, 0.2}));
}
