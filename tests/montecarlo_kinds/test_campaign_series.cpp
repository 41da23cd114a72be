// Per-run time series of a campaign (montecarlo.series; issue 17 "Results at scale"): each run
// records the named signals on the grid k * interval into its row, which the HDF5 store writes as
// /series/<signal> (sim/campaign_hdf5.hpp). Checked against the same run replayed alone with every
// output row recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/memory_recorder.hpp"

namespace kosmodyn {
namespace {

std::string slurp_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string with_series(const std::string& series_yaml) {
  std::string text = slurp_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/mc_wheel_hold.yaml");
  // the file's own series line is replaced by the one under test
  const std::size_t own = text.find("  series: ");
  if (own == std::string::npos) return "";
  text.erase(own, text.find('\n', own) + 1 - own);
  const std::size_t at = text.find("  success:\n");
  if (at == std::string::npos) return "";
  text.insert(at, series_yaml);
  return text;
}

std::string load_error(const std::string& text) {
  try {
    scenario::load_campaign_text(text, "mc.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CampaignSeries, ARunsSeriesIsItsTimeSeriesOnTheGrid) {
  const std::string text = with_series("  series: {signals: [truth.w_B.x, rw2.Omega], interval: 10 s}\n");
  ASSERT_FALSE(text.empty());
  const scenario::Campaign c = scenario::load_campaign_text(text, "mc.yaml");
  ASSERT_TRUE(c.series.has_value());
  const nlohmann::json row = scenario::run_campaign_once(c, 3);
  ASSERT_TRUE(row.contains("series")) << row.dump();
  const nlohmann::json& s = row["series"];
  ASSERT_EQ(s["grid"].size(), 31u);  // 0, 10, ..., 300 s
  EXPECT_EQ(s["grid"][0].get<double>(), 0.0);
  EXPECT_EQ(s["grid"][30].get<double>(), 300.0);
  EXPECT_EQ(s["signals"]["rw2.Omega"]["unit"], "rad/s");
  // the replayed run, every output row kept: the series is exactly its values at 0, 10, ... s
  std::unique_ptr<sim::MemoryRecorder> rec;
  scenario::replay_campaign_run(c, 3, [&](const sim::HybridSystem& sys) {
    rec = std::make_unique<sim::MemoryRecorder>(sys);
    return std::vector<sim::Observer*>{rec.get()};
  });
  std::size_t wx = 0, speed = 0;
  for (std::size_t i = 0; i < rec->signals().size(); ++i) {
    if (rec->signals()[i].name == "truth.w_B.x") wx = i;
    if (rec->signals()[i].name == "rw2.Omega") speed = i;
  }
  const auto& t = rec->time();
  const auto col_w = rec->column(wx), col_s = rec->column(speed);
  std::size_t matched = 0;
  for (std::size_t k = 0; k < 31; ++k) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] != 10.0 * static_cast<double>(k)) continue;
      EXPECT_EQ(s["signals"]["truth.w_B.x"]["values"][k].get<double>(), col_w[i]) << "t = " << t[i];
      EXPECT_EQ(s["signals"]["rw2.Omega"]["values"][k].get<double>(), col_s[i]) << "t = " << t[i];
      ++matched;
      break;
    }
  }
  EXPECT_EQ(matched, 31u);
  // the HDF5 store's reader takes them as one runs x grid table
  const std::vector<nlohmann::json> rows = {[&] {
                                              nlohmann::json r = row;
                                              r["index"] = 3;
                                              return r;
                                            }()};
  const sim::CampaignSeries cs = sim::campaign_series(rows);
  ASSERT_EQ(cs.grid.size(), 31u);
  ASSERT_EQ(cs.signals.size(), 2u);
  EXPECT_EQ(cs.signals[1].name, "truth.w_B.x");
  EXPECT_EQ(cs.signals[1].values[30], s["signals"]["truth.w_B.x"]["values"][30].get<double>());
}

TEST(CampaignSeries, BadSeriesKeysAreNamed) {
  EXPECT_NE(load_error(with_series("  series: {signals: [truth.w_B.q], interval: 10 s}\n")).find("did you mean 'truth.w_B.x'"), std::string::npos);
  EXPECT_NE(load_error(with_series("  series: {signals: [truth.w_B.x], interval: 2.5 s}\n"))
                .find("montecarlo.series.interval: expected a whole multiple of run.output_interval = 1 s, got 2.5 s"),
            std::string::npos);
  EXPECT_NE(load_error(with_series("  series: {signals: [], interval: 10 s}\n")).find("at least one signal name"), std::string::npos);
  EXPECT_NE(load_error(with_series("  series: {signal: [truth.w_B.x], interval: 10 s}\n")).find("series"), std::string::npos);
}

}  // namespace
}  // namespace kosmodyn
