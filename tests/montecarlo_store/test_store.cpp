// The HDF5 campaign store (sim/campaign_hdf5.hpp; issue 17 "Results at scale"): the runs table
// and the per-run series, round trip, chunking and compression, the temporary name and the
// rename, a writer killed with SIGKILL, and h5py reading the file (check_h5py.py).
//
// The series are synthetic (closed-form curves): the run functions of the scenario kinds do not
// put series into their rows yet; the hook ("series" in a row) is tested here.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "kosmodyn/sim/atomic_file.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/montecarlo.hpp"

using namespace kosmodyn::sim;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_store_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Run i of a synthetic campaign: every 7th run fails at 3/4 of the grid (its series stop
// there, it has no final error); a vector parameter; a string and a bool metric; a signal name
// with a '/' (not a legal HDF5 link name).
json synthetic_row(std::size_t i, std::size_t grid_points) {
  const bool failed = i % 7 == 3;
  json r;
  r["index"] = i;
  r["status"] = failed ? "failed" : "ok";
  r["success"] = !failed;
  r["reason"] = failed ? "tether2 touches the hub at t = " + std::to_string(0.75 * grid_points) + " s" : "ok";
  r["reason_class"] = failed ? "tether touches the hub" : "ok";
  r["parameters"] = {{"hub.k_theta", 0.5 + 0.001 * static_cast<double>(i)},
                     {"separation.omega0", {1e-3 * std::sin(i), -2e-3 * std::cos(i), 0.1 / (1.0 + i)}}};
  r["metrics"] = {{"steps", 100 + i}, {"slack", i % 2 == 0}, {"phase", failed ? "deploy" : "spin"}};
  if (!failed) r["metrics"]["final_error_m"] = 0.01 * std::exp(-static_cast<double>(i % 11));
  if (grid_points > 0) {
    const std::size_t G = failed ? 3 * grid_points / 4 : grid_points;
    json t = json::array(), a = json::array(), b = json::array();
    for (std::size_t k = 0; k < G; ++k) {
      t.push_back(0.5 * static_cast<double>(k));
      a.push_back(std::sin(0.01 * static_cast<double>(k) + static_cast<double>(i)));
      b.push_back(k == 5 ? json() : json(1e-3 * static_cast<double>(k * (i + 1))));  // one null: a gap
    }
    r["series"] = {{"grid", t}, {"grid_name", "t"}, {"grid_unit", "s"},
                   {"signals", {{"w_B.x", {{"unit", "rad/s"}, {"values", a}}}, {"err/total", {{"unit", "deg"}, {"values", b}}}}}};
  }
  return r;
}

std::vector<json> synthetic_rows(std::size_t n, std::size_t grid_points) {
  std::vector<json> rows;
  for (std::size_t i = 0; i < n; ++i) rows.push_back(synthetic_row(i, grid_points));
  return rows;
}

void write_journal(const fs::path& dir, const std::vector<json>& rows) {
  std::ofstream out(dir / "runs.jsonl", std::ios::binary);
  for (const auto& r : rows) out << r.dump() << "\n";
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::vector<double>& column(const std::vector<std::pair<std::string, std::vector<double>>>& cols, const std::string& name) {
  for (const auto& [k, v] : cols)
    if (k == name) return v;
  throw std::out_of_range("no column " + name);
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

#define REQUIRE_HDF5() \
  if (!hdf5_built_in()) GTEST_SKIP() << hdf5_missing_message()

}  // namespace

TEST(MonteCarloStore, ColumnsFlattenVectorsAndKeepMissingValuesAsNaN) {
  // Rows out of order, as the threads append them; the columns come by index.
  std::vector<json> rows = synthetic_rows(10, 0);
  std::swap(rows[2], rows[8]);
  const CampaignColumns c = campaign_columns(rows);
  ASSERT_EQ(c.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(c.index[i], static_cast<std::int64_t>(i));
  std::vector<std::string> names;
  for (const auto& [k, v] : c.parameters) names.push_back(k);
  EXPECT_EQ(names, (std::vector<std::string>{"hub.k_theta", "separation.omega0[0]", "separation.omega0[1]", "separation.omega0[2]"}));
  EXPECT_EQ(column(c.parameters, "separation.omega0[1]")[4], -2e-3 * std::cos(4.0));
  EXPECT_EQ(c.status[3], "failed");
  EXPECT_EQ(c.success[3], 0);
  EXPECT_EQ(c.success[4], 1);
  EXPECT_EQ(c.reason_class[3], "tether touches the hub");
  // final_error_m: missing in the failed runs 3 and 10 -> NaN; a bool metric as 0/1; the
  // string metric in its own column.
  EXPECT_TRUE(std::isnan(column(c.metrics, "final_error_m")[3]));
  EXPECT_EQ(column(c.metrics, "final_error_m")[4], 0.01 * std::exp(-4.0));
  EXPECT_EQ(column(c.metrics, "slack")[4], 1.0);
  EXPECT_EQ(column(c.metrics, "slack")[5], 0.0);
  ASSERT_EQ(c.text_metrics.size(), 1u);
  EXPECT_EQ(c.text_metrics[0].first, "phase");
  EXPECT_EQ(c.text_metrics[0].second[3], "deploy");
  rows.push_back(synthetic_row(4, 0));
  EXPECT_THROW(campaign_columns(rows), std::invalid_argument);
}

TEST(MonteCarloStore, SeriesShareTheLongestGridAndShortRunsArePadded) {
  std::vector<json> rows = synthetic_rows(8, 40);
  rows[6].erase("series");                                  // a run without series: a NaN row
  rows[7]["series"]["grid"][1] = 0.6;                       // another grid: NaN row, listed
  const CampaignSeries s = campaign_series(rows);
  ASSERT_EQ(s.grid.size(), 40u);
  EXPECT_EQ(s.grid[39], 19.5);
  ASSERT_EQ(s.signals.size(), 2u);
  EXPECT_EQ(s.signals[0].name, "err/total");
  EXPECT_EQ(s.signals[1].name, "w_B.x");
  EXPECT_EQ(s.signals[1].unit, "rad/s");
  const auto& w = s.signals[1].values;
  EXPECT_EQ(w[2 * 40 + 10], std::sin(0.1 + 2.0));
  // Run 3 failed at point 30: its row stops there.
  EXPECT_EQ(w[3 * 40 + 29], std::sin(0.29 + 3.0));
  EXPECT_TRUE(std::isnan(w[3 * 40 + 30]));
  EXPECT_TRUE(std::isnan(s.signals[0].values[1 * 40 + 5]));  // the null
  for (std::size_t k = 0; k < 40; ++k) EXPECT_TRUE(std::isnan(w[6 * 40 + k]) && std::isnan(w[7 * 40 + k]));
  EXPECT_EQ(s.off_grid, (std::vector<std::int64_t>{7}));
  EXPECT_TRUE(campaign_series(synthetic_rows(3, 0)).empty());
}

TEST(MonteCarloStore, TableAndSeriesRoundTripExactly) {
  REQUIRE_HDF5();
  const fs::path dir = fresh_dir("roundtrip");
  const std::vector<json> rows = synthetic_rows(50, 120);
  write_campaign_hdf5(dir / "campaign.h5", rows, {{"seed", 42}, {"note", "synthetic"}, {"identity", {{"scenario_sha256", "ab"}}}});
  const CampaignStore st = read_campaign_hdf5(dir / "campaign.h5");
  const CampaignColumns want = campaign_columns(rows);
  const CampaignColumns& got = st.runs;
  EXPECT_EQ(got.index, want.index);
  EXPECT_EQ(got.status, want.status);
  EXPECT_EQ(got.success, want.success);
  EXPECT_EQ(got.reason, want.reason);
  EXPECT_EQ(got.reason_class, want.reason_class);
  ASSERT_EQ(got.parameters.size(), want.parameters.size());
  ASSERT_EQ(got.metrics.size(), want.metrics.size());
  for (std::size_t j = 0; j < want.parameters.size(); ++j) {
    EXPECT_EQ(got.parameters[j].first, want.parameters[j].first);
    EXPECT_EQ(got.parameters[j].second, want.parameters[j].second);  // bit for bit: float64 both ways
  }
  for (std::size_t j = 0; j < want.metrics.size(); ++j) {
    EXPECT_EQ(got.metrics[j].first, want.metrics[j].first);
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(same(got.metrics[j].second[i], want.metrics[j].second[i]));
  }
  EXPECT_EQ(got.text_metrics, want.text_metrics);
  const CampaignSeries ws = campaign_series(rows);
  EXPECT_EQ(st.series.grid, ws.grid);
  EXPECT_EQ(st.series.grid_unit, "s");
  ASSERT_EQ(st.series.signals.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(st.series.signals[j].name, ws.signals[j].name);  // "err/total" back from its attribute
    EXPECT_EQ(st.series.signals[j].unit, ws.signals[j].unit);
    ASSERT_EQ(st.series.signals[j].values.size(), 50u * 120u);
    for (std::size_t k = 0; k < ws.signals[j].values.size(); ++k)
      ASSERT_TRUE(same(st.series.signals[j].values[k], ws.signals[j].values[k])) << ws.signals[j].name << " at " << k;
  }
  EXPECT_EQ(st.attributes["format"], "kosmodyn campaign hdf5 1");
  EXPECT_EQ(st.attributes["runs"], 50);
  EXPECT_EQ(st.attributes["seed"], 42);
  EXPECT_EQ(st.attributes["identity"]["scenario_sha256"], "ab");
  fs::remove_all(dir);
}

TEST(MonteCarloStore, SeriesAreChunkedByRunsAndDeflateCompressed) {
  REQUIRE_HDF5();
  const fs::path dir = fresh_dir("layout");
  // 300 runs of 2000 points: one run is 16 000 bytes, so a 1 MiB chunk holds 65 whole runs.
  const std::vector<json> rows = synthetic_rows(300, 2000);
  write_campaign_hdf5(dir / "campaign.h5", rows, json::object());
  const Hdf5DatasetLayout w = hdf5_dataset_layout(dir / "campaign.h5", "/series/w_B.x");
  EXPECT_TRUE(w.chunked);
  EXPECT_EQ(w.dims, (std::vector<std::uint64_t>{300, 2000}));
  EXPECT_EQ(w.chunk, (std::vector<std::uint64_t>{(1u << 20) / 16000, 2000}));
  EXPECT_TRUE(w.shuffle);
  EXPECT_TRUE(w.deflate);
  EXPECT_EQ(w.deflate_level, 6u);
  EXPECT_TRUE(std::isnan(w.fill_value));
  const Hdf5DatasetLayout k = hdf5_dataset_layout(dir / "campaign.h5", "/runs/parameters/hub.k_theta");
  EXPECT_TRUE(k.chunked && k.deflate && k.shuffle);
  EXPECT_EQ(k.chunk, (std::vector<std::uint64_t>{300}));
  // 2 signals x 300 x 2000 float64 = 9.6 MB raw; smooth curves and a ramp compress well.
  const auto size = fs::file_size(dir / "campaign.h5");
  EXPECT_LT(size, 9'600'000u / 2) << size;
  // A series longer than a chunk is cut along the grid: chunk_bytes 8 KiB, 2000 points.
  Hdf5StoreOptions small;
  small.chunk_bytes = 8192;
  small.deflate_level = 1;
  write_campaign_hdf5(dir / "small.h5", synthetic_rows(4, 2000), json::object(), small);
  const Hdf5DatasetLayout s = hdf5_dataset_layout(dir / "small.h5", "/series/w_B.x");
  EXPECT_EQ(s.chunk, (std::vector<std::uint64_t>{1, 1024}));
  EXPECT_EQ(s.deflate_level, 1u);
  Hdf5StoreOptions bad;
  bad.deflate_level = 0;
  EXPECT_THROW(write_campaign_hdf5(dir / "bad.h5", rows, json::object(), bad), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(MonteCarloStore, TheFileIsWrittenUnderATemporaryNameAndRenamed) {
  REQUIRE_HDF5();
  const fs::path dir = fresh_dir("rename");
  const fs::path file = dir / "campaign.h5", tmp = temporary_path_for(file);
  EXPECT_EQ(tmp.filename(), "campaign.h5.tmp");
  write_journal(dir, synthetic_rows(5, 10));
  export_campaign_hdf5(dir);
  const std::string old_bytes = bytes_of(file);
  // While the writer works, only the temporary file exists; at the end only campaign.h5.
  write_journal(dir, synthetic_rows(12, 10));
  bool seen_tmp = false, file_was_old = true;
  Hdf5StoreOptions o;
  o.after_dataset = [&](const std::string&) {
    seen_tmp = seen_tmp || fs::exists(tmp);
    file_was_old = file_was_old && bytes_of(file) == old_bytes;
  };
  std::ofstream(tmp) << "a torn file of an earlier, killed writer";
  export_campaign_hdf5(dir, o);
  EXPECT_TRUE(seen_tmp);
  EXPECT_TRUE(file_was_old);
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_EQ(read_campaign_hdf5(file).runs.size(), 12u);
  // A writer that fails (bad rows) leaves the old file and no temporary one.
  std::vector<json> dup = synthetic_rows(3, 0);
  dup.push_back(dup[1]);
  const std::string before = bytes_of(file);
  EXPECT_THROW(write_campaign_hdf5(file, dup, json::object()), std::invalid_argument);
  EXPECT_EQ(bytes_of(file), before);
  EXPECT_FALSE(fs::exists(tmp));
  // No journal, or an empty one: a clear error.
  fs::remove(dir / "runs.jsonl");
  EXPECT_THROW(export_campaign_hdf5(dir), std::runtime_error);
  fs::remove_all(dir);
}

TEST(MonteCarloStore, ARerunOfTheExportGivesTheSameBytes) {
  REQUIRE_HDF5();
  // The journal is the source of truth; the export is a pure function of it (no times stored).
  const fs::path a = fresh_dir("same_a"), b = fresh_dir("same_b");
  const auto rows = synthetic_rows(40, 50);
  write_journal(a, rows);
  std::vector<json> shuffled = rows;  // the threads' order differs; the file does not
  std::reverse(shuffled.begin(), shuffled.end());
  write_journal(b, shuffled);
  {
    std::ofstream torn(b / "runs.jsonl", std::ios::app);
    torn << R"({"index": 40, "status": "ok", "succ)";  // a torn last line, dropped
  }
  export_campaign_hdf5(a);
  const std::string first = bytes_of(a / "campaign.h5");
  export_campaign_hdf5(a);
  EXPECT_EQ(bytes_of(a / "campaign.h5"), first);
  export_campaign_hdf5(b);
  EXPECT_EQ(bytes_of(b / "campaign.h5"), first);
  fs::remove_all(a);
  fs::remove_all(b);
}

namespace {

// Forks a child that writes `rows` to dir/campaign.h5 and kills itself with SIGKILL right after
// dataset `kill_after` (or, with an empty name, is killed by the parent once the temporary file
// has grown past `kill_at_bytes`). Returns the child's wait status.
int killed_writer(const fs::path& dir, const std::vector<json>& rows, const std::string& kill_after, std::uintmax_t kill_at_bytes) {
  const fs::path file = dir / "campaign.h5", tmp = temporary_path_for(file);
  const pid_t pid = ::fork();
  if (pid == 0) {
    Hdf5StoreOptions o;
    if (!kill_after.empty())
      o.after_dataset = [&](const std::string& d) {
        if (d == kill_after) ::raise(SIGKILL);
      };
    try {
      write_campaign_hdf5(file, rows, json::object(), o);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  if (kill_after.empty()) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::error_code ec;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto size = fs::file_size(tmp, ec);
      if (!ec && size > kill_at_bytes) break;
      int st = 0;
      if (::waitpid(pid, &st, WNOHANG) == pid) return st;  // finished before the kill: the caller fails
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, SIGKILL);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(MonteCarloStore, AWriterKilledWithSigkillLeavesTheOldFileOrNone) {
  REQUIRE_HDF5();
  const fs::path dir = fresh_dir("kill");
  const fs::path file = dir / "campaign.h5", tmp = temporary_path_for(file);
  const std::vector<json> rows = synthetic_rows(60, 400);

  // 1. No campaign.h5 yet; killed after the first series dataset: none is left.
  int st = killed_writer(dir, rows, "/series/err|total", 0);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << st;
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::exists(tmp));  // the torn temporary file, never read as the store
  EXPECT_THROW(read_campaign_hdf5(tmp), std::runtime_error);

  // 2. An old campaign.h5 (10 runs); a new writer killed half-way: the old one, byte for byte.
  write_journal(dir, synthetic_rows(10, 400));
  export_campaign_hdf5(dir);
  const std::string old_bytes = bytes_of(file);
  st = killed_writer(dir, rows, "/runs/metrics/steps", 0);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << st;
  EXPECT_EQ(bytes_of(file), old_bytes);
  EXPECT_EQ(read_campaign_hdf5(file).runs.size(), 10u);

  // 3. kill -9 from outside while a large file (1000 runs x 1500 points x 2 signals, 24 MB of
  //    float64 before compression) is being written, once it has passed 1 MB.
  const std::vector<json> big = synthetic_rows(1000, 1500);
  st = killed_writer(dir, big, "", 1u << 20);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << "the writer finished before the kill: status " << st;
  EXPECT_EQ(bytes_of(file), old_bytes);
  EXPECT_GT(fs::file_size(tmp), 1u << 20);

  // 4. A rerun of the export from the journal gives the file a clean export gives.
  write_journal(dir, rows);
  export_campaign_hdf5(dir);
  EXPECT_FALSE(fs::exists(tmp));
  const fs::path clean = fresh_dir("kill_clean");
  write_journal(clean, rows);
  export_campaign_hdf5(clean);
  EXPECT_EQ(bytes_of(file), bytes_of(clean / "campaign.h5"));
  EXPECT_EQ(read_campaign_hdf5(file).runs.size(), 60u);
  fs::remove_all(dir);
  fs::remove_all(clean);
}

TEST(MonteCarloStore, H5pyReadsTheStoreAndAgreesWithTheJournal) {
  REQUIRE_HDF5();
  const fs::path dir = fresh_dir("h5py");
  write_journal(dir, synthetic_rows(30, 64));
  {
    std::ofstream m(dir / "manifest.json");
    m << json({{"identity", {{"seed", 7}, {"scenario_file", "synthetic.yaml"}}}, {"runs", 30}}).dump();
  }
  export_campaign_hdf5(dir);
  const std::string script = std::string(KOSMODYN_SOURCE_DIR) + "/tests/montecarlo_store/check_h5py.py";
  // Debian's python3-h5py is for /usr/bin/python3; a python3 earlier on PATH may lack it.
  std::string python;
  for (const char* p : std::vector<const char*>{std::getenv("KOSMODYN_PYTHON"), "/usr/bin/python3", "python3"}) {
    if (!p) continue;
    if (std::system((std::string(p) + " -c 'import h5py' >/dev/null 2>&1").c_str()) == 0) {
      python = p;
      break;
    }
  }
  if (python.empty()) GTEST_SKIP() << "h5py is not installed (Debian: apt-get install python3-h5py); the h5py check is skipped";
  const fs::path log = dir / "h5py.log";
  const int rc = std::system((python + " " + script + " " + dir.string() + " >" + log.string() + " 2>&1").c_str());
  const std::string out = bytes_of(log);
  std::cout << out;
  ASSERT_TRUE(WIFEXITED(rc)) << out;
  EXPECT_EQ(WEXITSTATUS(rc), 0) << out;
  EXPECT_NE(out.find("h5py: 30 runs"), std::string::npos) << out;
  fs::remove_all(dir);
}
