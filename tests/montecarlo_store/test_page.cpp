// The campaign page at scale (report/campaign.hpp): base64, the 16-bit column store of a
// compact page, the run table from either store, and `kosmodyn montecarlo --format hdf5`
// killed and resumed.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "kosmodyn/report/campaign.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

using namespace kosmodyn;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_page_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A run of a synthetic campaign (no simulation): fails when |a - 1| > 0.3.
json synthetic_run(std::size_t i) {
  const double a = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i)), b = std::cos(0.3 * static_cast<double>(i));
  const bool ok = std::abs(a - 1.0) <= 0.3;
  json r = {{"status", ok ? "ok" : "failed"}, {"success", ok}, {"reason", ok ? "ok" : "a too far"},
            {"parameters", {{"a", a}, {"v", {b, -b}}}}, {"metrics", {{"err", std::abs(a - 1.0)}, {"steps", 10 * i}}}};
  if (ok) r["metrics"]["final"] = b * b;
  return r;
}

}  // namespace

TEST(ReportCampaignStore, Base64IsRfc4648) {
  // RFC 4648 §10 test vectors.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : cases) EXPECT_EQ(report::base64(in.data(), in.size()), out) << in;
  const unsigned char high[3] = {0xff, 0xfe, 0xfd};
  EXPECT_EQ(report::base64(high, 3), "//79");
}

TEST(ReportCampaignStore, SixteenBitCodesAreWithinHalfAStep) {
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(-3.0 + 7.0 * std::pow(std::sin(0.37 * i), 2));
  v.push_back(NAN);
  v.push_back(-3.0);
  v.push_back(4.0);
  double lo = 0, hi = 0;
  const auto q = report::quantise_column(v, lo, hi);
  EXPECT_EQ(lo, -3.0);
  EXPECT_EQ(hi, 4.0);
  EXPECT_EQ(q[1000], 65535);  // missing
  EXPECT_EQ(q[1001], 0);
  EXPECT_EQ(q[1002], 65534);
  // Decoded as the page does: lo + k (hi - lo) / 65534; error at most half a step.
  const double step = (hi - lo) / 65534.0;
  for (std::size_t i = 0; i < 1000; ++i) EXPECT_LE(std::abs(lo + q[i] * step - v[i]), 0.5 * step * (1 + 1e-9)) << i;
  // A constant column: every code 0, decoded exactly.
  const auto c = report::quantise_column({2.5, 2.5}, lo, hi);
  EXPECT_EQ(lo, 2.5);
  EXPECT_EQ(c, (std::vector<std::uint16_t>{0, 0}));
}

TEST(ReportCampaignStore, ACompactPageKeepsTheHistogramsAndTheFailedRowsExactly) {
  std::vector<json> rows;
  for (std::size_t i = 0; i < 300; ++i) {
    rows.push_back(synthetic_run(i));
    rows.back()["index"] = i;
  }
  const report::CampaignTable t = report::campaign_table_from_rows(rows, "runs.jsonl");
  const auto full = report::campaign_data(t, "x", std::nullopt);          // 300 runs: as always
  const auto compact = report::campaign_data(t, "x", std::nullopt, 100);  // forced compact
  EXPECT_FALSE(full.contains("compact"));
  EXPECT_TRUE(full["parameters"][0].contains("values"));
  ASSERT_TRUE(compact.value("compact", false));
  EXPECT_FALSE(compact["parameters"][0].contains("values"));
  EXPECT_FALSE(compact.contains("ok"));
  EXPECT_EQ(compact["success"], full["success"]);
  EXPECT_EQ(compact["sensitivity"], full["sensitivity"]);
  for (const char* role : {"parameters", "metrics"})
    for (std::size_t j = 0; j < full[role].size(); ++j) EXPECT_EQ(compact[role][j]["histogram"], full[role][j]["histogram"]);
  // The failed runs: count and the first 200 rows with the values of the full page.
  std::size_t failed = 0;
  for (const bool ok : full["ok"]) failed += ok ? 0 : 1;
  EXPECT_EQ(compact["failed"]["count"], failed);
  ASSERT_EQ(compact["failed"]["rows"].size(), std::min<std::size_t>(failed, 200));
  const auto& first = compact["failed"]["rows"][0];
  std::size_t i0 = 0;
  while (full["ok"][i0]) ++i0;
  EXPECT_EQ(first[0], full["run"][i0]);
  EXPECT_EQ(first[1], full["parameters"][0]["values"][i0]);
  EXPECT_EQ(first.back(), full["metrics"].back()["values"][i0]);
}

TEST(ReportCampaignStore, EitherStoreGivesTheTableOfCampaignCsv) {
  // A real run_campaign (synthetic run function): campaign.csv, runs.jsonl and campaign.h5
  // give the page the same table.
  const fs::path dir = fresh_dir("either");
  sim::CampaignOptions o;
  o.runs = 40;
  o.threads = 2;
  o.out_dir = dir.string();
  o.identity = {{"seed", 1}};
  sim::run_campaign(o, synthetic_run, nullptr);
  const report::CampaignTable csv = report::read_campaign_csv(dir / "campaign.csv");
  const report::CampaignTable jsonl = report::campaign_table_from_rows(sim::read_run_rows((dir / "runs.jsonl").string(), false), "runs.jsonl");
  auto same_table = [](const report::CampaignTable& a, const report::CampaignTable& b) {
    ASSERT_EQ(a.table.column_count(), b.table.column_count());
    for (std::size_t k = 0; k < a.table.column_count(); ++k) {
      EXPECT_EQ(a.table.columns[k].name, b.table.columns[k].name);
      for (std::size_t i = 0; i < a.table.row_count(); ++i) {
        const double x = a.table.values[k][i], y = b.table.values[k][i];
        EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << a.table.columns[k].name << " row " << i;
      }
    }
    EXPECT_EQ(a.parameters, b.parameters);
    EXPECT_EQ(a.metrics, b.metrics);
    EXPECT_EQ(a.success_column, b.success_column);
  };
  same_table(csv, jsonl);
  if (sim::hdf5_built_in()) {
    sim::export_campaign_hdf5(dir);
    same_table(csv, report::read_campaign_hdf5_table(dir / "campaign.h5"));
    // A folder with campaign.h5 alone is a campaign folder.
    const fs::path only = fresh_dir("either_h5");
    fs::copy_file(dir / "campaign.h5", only / "campaign.h5");
    EXPECT_EQ(report::write_folder_report(only, {}).filename(), "report.html");
    fs::remove_all(only);
  }
  fs::remove_all(dir);
}

namespace {

int run_cli(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = "'" + std::string(KOSMODYN_BINARY) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  return std::system((cmd + " >'" + log.string() + "' 2>&1").c_str());
}

}  // namespace

TEST(ReportCampaignStore, AKilledMonteCarloWithFormatHdf5LeavesNoStoreAndTheResumeWritesTheCleanOne) {
  if (!sim::hdf5_built_in()) GTEST_SKIP() << sim::hdf5_missing_message();
  if (!fs::exists(KOSMODYN_BINARY)) GTEST_SKIP() << KOSMODYN_BINARY << " is not built";
  const std::string scenario = std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5_montecarlo.yaml";
  const fs::path killed = fresh_dir("mc_killed"), clean = fresh_dir("mc_clean");
  fs::remove_all(killed);
  // kill -9 once at least 5 runs are in the journal (40 runs on one thread take ~2 s).
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string bin = KOSMODYN_BINARY;
    ::execl(bin.c_str(), bin.c_str(), "montecarlo", scenario.c_str(), "--runs", "40", "--threads", "1", "--format", "hdf5",
            "--out", killed.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(killed / "runs.jsonl");
    std::size_t lines = 0;
    for (std::string l; std::getline(in, l);) ++lines;
    if (lines >= 5) break;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the campaign ended before the kill";
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(killed / "campaign.h5"));
  EXPECT_FALSE(fs::exists(killed / "campaign.h5.tmp"));
  // --resume finishes the runs and writes campaign.h5: the bytes of an uninterrupted campaign.
  EXPECT_EQ(run_cli({"montecarlo", scenario, "--runs", "40", "--threads", "1", "--format", "hdf5", "--out", killed.string(), "--resume"},
                    killed / "resume.log"), 0) << bytes_of(killed / "resume.log");
  EXPECT_EQ(run_cli({"montecarlo", scenario, "--runs", "40", "--threads", "2", "--format", "hdf5", "--out", clean.string()},
                    clean / "run.log"), 0) << bytes_of(clean / "run.log");
  ASSERT_TRUE(fs::exists(killed / "campaign.h5"));
  EXPECT_EQ(bytes_of(killed / "campaign.h5"), bytes_of(clean / "campaign.h5"));
  EXPECT_EQ(sim::read_campaign_hdf5(clean / "campaign.h5").runs.size(), 40u);
  // `kosmodyn report DIR --format hdf5` exports the journal again: the same bytes.
  const std::string before = bytes_of(clean / "campaign.h5");
  fs::remove(clean / "campaign.h5");
  EXPECT_EQ(run_cli({"report", clean.string(), "--format", "hdf5"}, clean / "export.log"), 0) << bytes_of(clean / "export.log");
  EXPECT_EQ(bytes_of(clean / "campaign.h5"), before);
  fs::remove_all(killed);
  fs::remove_all(clean);
}
