// Monte Carlo machinery: counter-based streams, statistics, and campaigns that survive
// failures, interruption and torn files.
#include <gtest/gtest.h>

#include <Random123/philox.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "kosmodyn/math/statistics.hpp"
#include "kosmodyn/report/campaign.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

using namespace kosmodyn;
namespace fs = std::filesystem;

TEST(CounterRng, PhiloxKnownAnswer) {
  // Random123 known-answer vector (kat_vectors: philox4x32 10, zero counter and key).
  r123::Philox4x32 g;
  const r123::Philox4x32::ctr_type c = {{0, 0, 0, 0}};
  const r123::Philox4x32::key_type k = {{0, 0}};
  const auto r = g(c, k);
  EXPECT_EQ(r[0], 0x6627e8d5u);
  EXPECT_EQ(r[1], 0xe169c58du);
  EXPECT_EQ(r[2], 0xbc57ac4cu);
  EXPECT_EQ(r[3], 0x9b00dbd8u);
}

TEST(CounterRng, StreamsAreReproducibleAndIndependentOfOrder) {
  sim::CounterRng a(42, 7), b(42, 7), c(42, 8), d(43, 7);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform01();
    EXPECT_EQ(x, b.uniform01());
    EXPECT_NE(x, c.uniform01());
    EXPECT_NE(x, d.uniform01());
  }
  // Stream 7 drawn after stream 8 gives the same numbers (no hidden shared state).
  sim::CounterRng e(42, 8), f(42, 7);
  for (int i = 0; i < 10; ++i) e.uniform01();
  sim::CounterRng g(42, 7);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(f.uniform01(), g.uniform01());
}

TEST(CounterRng, MomentsOfUniformAndNormal) {
  // 2e5 draws: the sample mean of U(0,1) is within 5 sigma = 5 * sqrt(1/12 / n) = 3.2e-3 of 1/2;
  // the normal's mean within 5 / sqrt(n) = 0.011 of 0, its variance within 5 sqrt(2/n) = 0.016 of 1.
  sim::CounterRng r(2022, 0);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    su += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 3.2e-3);
  EXPECT_GT(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(sn / n, 0.0, 0.011);
  EXPECT_NEAR(sn2 / n - (sn / n) * (sn / n), 1.0, 0.016);
}

TEST(Statistics, WilsonIntervalMatchesNewcombe1998) {
  // Newcombe, Stat. Med. 17 (1998) 857, Table I, method 3 (Wilson score, no continuity
  // correction), 4 decimals.
  struct Case { std::size_t k, n; double lo, hi; };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const auto ci = sim::wilson_interval(c.k, c.n);
    EXPECT_NEAR(ci.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(ci.hi, c.hi, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(Statistics, PercentileType7) {
  // R quantile(type = 7) / NumPy default: h = (n - 1) p.
  EXPECT_DOUBLE_EQ(sim::percentile({1, 2, 3, 4}, 25), 1.75);
  EXPECT_DOUBLE_EQ(sim::percentile({3, 1, 4, 1, 5, 9, 2, 6}, 50), 3.5);
  EXPECT_DOUBLE_EQ(sim::percentile({3, 1, 4, 1, 5, 9, 2, 6}, 90), 6.0 + 0.3 * 3.0);
  EXPECT_DOUBLE_EQ(sim::percentile({7}, 95), 7.0);
  EXPECT_THROW(sim::percentile({}, 50), std::invalid_argument);
}

namespace {

// A stand-in run: success when the first draw of stream i is above 0.3; run 5 throws, run 9
// reports a failed integration. Deterministic in (seed, i) only.
nlohmann::json fake_run(std::size_t i) {
  sim::CounterRng r(99, i);
  const double u = r.uniform01(), v = r.normal();
  if (i == 5) throw std::runtime_error("boom");
  nlohmann::json row = {{"status", i == 9 ? "failed" : "ok"},
                        {"success", i != 9 && u > 0.3},
                        {"reason", i == 9 ? "integration failed: step size underflow" : (u > 0.3 ? "ok" : "final spin rate")},
                        {"parameters", {{"u", u}, {"w", {v, 2 * v, 3 * v}}}},
                        {"metrics", {{"err", std::abs(v)}}}};
  return row;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_test_mc_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Statistics, FailuresAreCountedByTheirKindNotTheirText) {
  // Two runs whose tether touched the hub at different times and through different tethers are
  // one reason for a campaign; a row without a class (older runs.jsonl) counts by its text.
  std::vector<nlohmann::json> rows = {
      {{"status", "ok"}, {"success", false}, {"reason", "tether2 touches the hub (...) at t = 946.7 s"},
       {"reason_class", "tether touches the hub"}},
      {{"status", "ok"}, {"success", false}, {"reason", "tether1 touches the hub (...) at t = 812.3 s"},
       {"reason_class", "tether touches the hub"}},
      {{"status", "ok"}, {"success", true}, {"reason", "ok"}, {"reason_class", "ok"}},
      {{"status", "failed"}, {"success", false}, {"reason", "integration failed: step size underflow"}}};
  const auto a = sim::aggregate_rows(rows);
  EXPECT_EQ(a["by_reason"].size(), 3u) << a["by_reason"].dump();
  EXPECT_EQ(a["by_reason"]["tether touches the hub"], 2);
  EXPECT_EQ(a["by_reason"]["ok"], 1);
  EXPECT_EQ(a["by_reason"]["integration failed: step size underflow"], 1);
}

TEST(Statistics, SensitivityRanksTheParameterThatDecidesSuccess) {
  // 8 runs, success exactly when a < 0.5 (a = 0.05, 0.15, ..., 0.75: 5 successes with mean 0.25,
  // 3 failures with mean 0.65).
  //   a, c[1] = 2 a: fully separated, KS distance D = 1; point-biserial r = Pearson's r of a
  //     and the 0/1 success = -0.8451543 (numpy.corrcoef of the same numbers).
  //   e: failures at both ends (-2, 0, 2), successes near 0: equal means, r = 0, but D = 1/3
  //     (the empirical distributions differ by 1/3 below -0.1 and above 0.05).
  //   b: the same mean (2) in both groups, D = 0.2 (at x = 0 and x = 3).
  //   c[0]: constant, D = 0, r = 0.
  // KS p-value of a: Q(sqrt(15/8) * 1) = 0.04703 (the series summed in Python; Smirnov's exact
  // two-sample value for 5 and 3 is 2/56 = 0.036: the asymptotic one is rough for such groups).
  const double b[8] = {0, 1, 2, 3, 4, 1, 2, 3};
  const double e[8] = {-0.1, 0.0, 0.1, 0.05, -0.05, -2.0, 0.0, 2.0};
  std::vector<nlohmann::json> rows;
  for (int i = 0; i < 8; ++i) {
    const double a = 0.05 + 0.1 * i;
    rows.push_back({{"status", "ok"},
                    {"success", a < 0.5},
                    {"parameters", {{"a", a}, {"b", b[i]}, {"c", {1.0, 2.0 * a}}, {"e", e[i]}}}});
  }
  const auto s = sim::success_sensitivity(rows);
  ASSERT_EQ(s.size(), 5u) << s.dump();
  const std::set<std::string> top = {s[0]["parameter"].get<std::string>(), s[1]["parameter"].get<std::string>()};
  EXPECT_EQ(top, (std::set<std::string>{"a", "c[1]"})) << s.dump();
  EXPECT_EQ(s[2]["parameter"], "e");
  EXPECT_EQ(s[3]["parameter"], "b");
  EXPECT_EQ(s[4]["parameter"], "c[0]");
  for (const auto& x : s) {
    const std::string name = x["parameter"];
    const double r = x["r_point_biserial"], D = x["ks_distance"];
    if (name == "a" || name == "c[1]") {
      EXPECT_NEAR(r, -0.8451543, 1e-7) << name;
      EXPECT_DOUBLE_EQ(D, 1.0) << name;
      EXPECT_NEAR(x["ks_p_value"].get<double>(), 0.04703, 1e-5) << name;
    }
    if (name == "e") {
      EXPECT_NEAR(r, 0.0, 1e-12);
      EXPECT_NEAR(D, 1.0 / 3.0, 1e-12);
    }
    if (name == "b") {
      EXPECT_NEAR(r, 0.0, 1e-12);
      EXPECT_NEAR(D, 0.2, 1e-12);
    }
    if (name == "c[0]") {
      EXPECT_NEAR(r, 0.0, 1e-12);
      EXPECT_NEAR(D, 0.0, 1e-12);
    }
    if (name == "a") {
      EXPECT_NEAR(x["mean_success"].get<double>(), 0.25, 1e-12);
      EXPECT_NEAR(x["mean_failure"].get<double>(), 0.65, 1e-12);
      EXPECT_EQ(x["n_success"], 5);
      EXPECT_EQ(x["n_failure"], 3);
    }
  }
  // All successful: nothing to compare.
  for (auto& r : rows) r["success"] = true;
  EXPECT_TRUE(sim::success_sensitivity(rows).empty());
}

TEST(Statistics, KolmogorovTailIsTheTabulatedDistribution) {
  // Kolmogorov's Q(lambda) = 1 - K(lambda): the familiar critical values 1.3581 (5 %) and
  // 1.6276 (1 %) (Smirnov 1948, Table 1 of "Table for estimating the goodness of fit").
  EXPECT_NEAR(math::kolmogorov_tail(1.3581), 0.05, 1e-4);
  EXPECT_NEAR(math::kolmogorov_tail(1.6276), 0.01, 1e-4);
  EXPECT_DOUBLE_EQ(math::kolmogorov_tail(0.0), 1.0);
  EXPECT_LT(math::kolmogorov_tail(5.0), 1e-20);
}

TEST(Campaign, SameRowsWhateverTheThreadCountAndFailuresRecorded) {
  const fs::path d1 = fresh_dir("t1"), d2 = fresh_dir("t2");
  sim::CampaignOptions o;
  o.runs = 40;
  o.identity = {{"seed", 99}};
  o.out_dir = d1.string();
  o.threads = 1;
  const auto r1 = sim::run_campaign(o, fake_run, nullptr);
  o.out_dir = d2.string();
  o.threads = 2;
  const auto r2 = sim::run_campaign(o, fake_run, nullptr);
  EXPECT_FALSE(r1.interrupted);
  EXPECT_EQ(r1.total_done, 40u);
  EXPECT_EQ(slurp(d1 / "summary.csv"), slurp(d2 / "summary.csv"));
  EXPECT_EQ(slurp(d1 / "aggregate.json"), slurp(d2 / "aggregate.json"));
  // The throwing run is an "error" row, the failed integration a "failed" row; both unsuccessful.
  EXPECT_EQ(r1.aggregate["by_status"]["error"], 1);
  EXPECT_EQ(r1.aggregate["by_status"]["failed"], 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    sim::CounterRng r(99, i);
    if (i != 5 && i != 9 && r.uniform01() > 0.3) ++k;
  }
  EXPECT_EQ(r1.aggregate["successes"].get<std::size_t>(), k);
  const auto ci = sim::wilson_interval(k, 40);
  EXPECT_DOUBLE_EQ(r1.aggregate["success_rate_wilson95"][0].get<double>(), ci.lo);
  const std::string csv = slurp(d1 / "summary.csv");
  EXPECT_NE(csv.find("param.w[2]"), std::string::npos);
  EXPECT_NE(csv.find("exception: boom"), std::string::npos);
  fs::remove_all(d1);
  fs::remove_all(d2);
}

// The campaign also writes campaign.csv, the numeric table the report draws: it parses with
// the report's own reader, keeps every run with its success flag, and carries the drawn values
// and metrics at full precision (compared with what the fake run drew from the same stream).
TEST(Campaign, WritesTheReportTableThatKosmodynReportReads) {
  const fs::path d = fresh_dir("report_table");
  sim::CampaignOptions o;
  o.runs = 12;
  o.identity = {{"seed", 7}};
  o.out_dir = d.string();
  o.threads = 2;
  const auto r = sim::run_campaign(o, fake_run, nullptr);
  ASSERT_FALSE(r.interrupted);
  const report::CampaignTable t = report::read_campaign_csv(d / "campaign.csv");
  ASSERT_EQ(t.table.row_count(), 12u);
  ASSERT_TRUE(t.run_column.has_value());
  const std::size_t cu = t.table.find("u"), cw2 = t.table.find("w[2]"), cerr = t.table.find("err");
  ASSERT_NE(cu, report::TimeSeries::npos);
  ASSERT_NE(cw2, report::TimeSeries::npos);
  ASSERT_NE(cerr, report::TimeSeries::npos);
  std::size_t successes = 0;
  for (std::size_t row = 0; row < 12; ++row) {
    const auto i = static_cast<std::size_t>(t.table.values[*t.run_column][row]);
    EXPECT_EQ(i, row);
    successes += t.table.values[t.success_column][row] == 1.0 ? 1 : 0;
    if (i == 5) continue;  // the throwing run has no parameters
    sim::CounterRng rng(99, i);  // fake_run draws from seed 99 whatever the campaign seed
    const double u = rng.uniform01();
    EXPECT_EQ(t.table.values[cu][row], u) << "run " << i;
  }
  EXPECT_EQ(successes, r.aggregate["successes"].get<std::size_t>());
  fs::remove_all(d);
}

TEST(Campaign, InterruptedAndTornCampaignResumesWithoutLossOrDuplicates) {
  const fs::path ref = fresh_dir("ref"), d = fresh_dir("resume");
  sim::CampaignOptions o;
  o.runs = 30;
  o.identity = {{"seed", 99}, {"scenario", "abc"}};
  o.out_dir = ref.string();
  sim::run_campaign(o, fake_run, nullptr);

  // Interrupt after about 7 runs (the flag is polled between runs).
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  auto stopping = [&](std::size_t i) {
    if (++calls >= 7) stop = true;
    return fake_run(i);
  };
  o.out_dir = d.string();
  o.threads = 2;
  const auto part = sim::run_campaign(o, stopping, &stop);
  EXPECT_TRUE(part.interrupted);
  EXPECT_LT(part.total_done, 30u);
  EXPECT_FALSE(fs::exists(d / "summary.csv"));
  // A kill in the middle of a write leaves a torn last line.
  {
    std::ofstream app(d / "runs.jsonl", std::ios::app);
    app << "{\"index\": 29, \"status\": \"ok\", \"succ";
  }
  // Without --resume the directory is refused; with another identity too.
  EXPECT_THROW(sim::run_campaign(o, fake_run, nullptr), std::runtime_error);
  auto other = o;
  other.resume = true;
  other.identity["seed"] = 100;
  EXPECT_THROW(sim::run_campaign(other, fake_run, nullptr), std::runtime_error);
  o.resume = true;
  const auto rest = sim::run_campaign(o, fake_run, nullptr);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(rest.already_done, part.total_done);
  EXPECT_EQ(rest.already_done + rest.completed_now, 30u);
  const auto rows = sim::read_run_rows((d / "runs.jsonl").string(), false);
  std::set<std::size_t> idx;
  for (const auto& r : rows) EXPECT_TRUE(idx.insert(r["index"].get<std::size_t>()).second) << "duplicate";
  EXPECT_EQ(idx.size(), 30u);
  EXPECT_EQ(slurp(ref / "summary.csv"), slurp(d / "summary.csv"));
  fs::remove_all(ref);
  fs::remove_all(d);
}
