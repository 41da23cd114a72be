// Campaigns beyond one machine (docs/montecarlo.md, "Beyond one machine"): the same bytes of
// summary.csv and aggregate.json from 1 thread, 2 threads, 4 MPI ranks and 3 merged shards;
// merge refusals; a killed rank; a timed-out run; a real Slurm job array (slurm_test.sh).
//
// The reference is always the 1-thread campaign of the same scenario and seed: the test checks
// that the engines agree with it byte for byte, not numbers copied from a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "kosmodyn/sim/campaign_mpi.hpp"
#include "kosmodyn/sim/campaign_shards.hpp"

namespace fs = std::filesystem;
using namespace kosmodyn;

namespace {

const std::string kBin = KOSMODYN_BINARY;
const std::string kScenario = std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5_montecarlo.yaml";
constexpr int kRuns = 12;  // 12 runs of fig5_montecarlo: about 0.5 s on one thread
// `timeout`: a hang (e.g. in MPI_Finalize) fails the test instead of blocking it.
const std::string kMpirun = "timeout 120 mpirun --oversubscribe --allow-run-as-root --enable-recovery";

fs::path scratch() {
  static const fs::path d = fs::temp_directory_path() / ("kosmodyn_mc_cluster_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

int sh(const std::string& cmd) {
  const int rc = std::system((cmd + " >>" + (scratch() / "commands.log").string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The scratch folder goes when every test of the process passed (kept for a look otherwise).
class RemoveScratchWhenPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(scratch());
  }
};
[[maybe_unused]] const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new RemoveScratchWhenPassed);

bool have_mpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

// The 1-thread campaign every engine is compared with (made once).
const fs::path& reference() {
  static const fs::path d = [] {
    const fs::path out = scratch() / "ref_1thread";
    fs::remove_all(out);
    const int rc = sh(kBin + " montecarlo " + kScenario + " --runs " + std::to_string(kRuns) + " --out " + out.string());
    EXPECT_EQ(rc, 0);
    return out;
  }();
  return d;
}

void expect_same_results(const fs::path& dir) {
  for (const char* f : {"summary.csv", "aggregate.json", "campaign.csv"}) {
    const std::string want = slurp(reference() / f), got = slurp(dir / f);
    ASSERT_FALSE(want.empty()) << f;
    EXPECT_EQ(got, want) << dir / f << " differs from the 1-thread campaign";
  }
}

std::size_t line_count(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(MonteCarloCluster, ShardRangesSplitTheRunsEvenly) {
  // 10 runs in 3 shards: 4 + 3 + 3, contiguous from 0 (the first 10 % 3 = 1 shard one longer).
  const auto r = sim::shard_ranges(10, 3);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].first, 0u);
  EXPECT_EQ(r[0].runs, 4u);
  EXPECT_EQ(r[1].first, 4u);
  EXPECT_EQ(r[1].runs, 3u);
  EXPECT_EQ(r[2].first, 7u);
  EXPECT_EQ(r[2].runs, 3u);
  EXPECT_THROW(sim::shard_ranges(3, 4), std::invalid_argument);
  EXPECT_THROW(sim::shard_ranges(3, 0), std::invalid_argument);
}

TEST(MonteCarloCluster, TwoThreadsGiveTheBytesOfOneThread) {
  const fs::path out = scratch() / "threads2";
  fs::remove_all(out);
  ASSERT_EQ(sh(kBin + " montecarlo " + kScenario + " --runs " + std::to_string(kRuns) + " --threads 2 --out " + out.string()), 0);
  expect_same_results(out);
}

TEST(MonteCarloCluster, FourMpiRanksGiveTheBytesOfOneThread) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  if (!sim::mpi_available()) GTEST_SKIP() << "kosmodyn built without MPI (KOSMODYN_MPI=OFF or no libopenmpi-dev)";
  const fs::path out = scratch() / "mpi4";
  fs::remove_all(out);
  ASSERT_EQ(sh(kMpirun + " -np 4 " + kBin + " montecarlo " + kScenario + " --runs " + std::to_string(kRuns) + " --out " +
               out.string()),
            0);
  expect_same_results(out);
  const auto m = nlohmann::json::parse(slurp(out / "manifest.json"));
  EXPECT_EQ(m["engine"]["name"], "mpi");
  EXPECT_EQ(m["engine"]["ranks"], 4);
  EXPECT_EQ(m["worker_failures"].size(), 0u);
  EXPECT_EQ(line_count(out / "runs.jsonl"), static_cast<std::size_t>(kRuns));
}

TEST(MonteCarloCluster, ThreeShardsInAnyOrderOneRunTwiceMergeToTheBytesOfOneThread) {
  const fs::path dir = scratch() / "shards3";
  fs::remove_all(dir);
  ASSERT_EQ(sh(kBin + " montecarlo plan " + kScenario + " --runs " + std::to_string(kRuns) + " --shards 3 --out " + dir.string()), 0);
  const auto plan = nlohmann::json::parse(slurp(dir / "plan.json"));
  ASSERT_EQ(plan["shards"].size(), 3u);
  // Shuffled order, shard 0 twice (the second time finds every run done and adds nothing),
  // shard 1 on two threads.
  for (const std::string j : {"2", "0", "1 --threads 2", "0"})
    ASSERT_EQ(sh(kBin + " montecarlo shard " + dir.string() + " --index " + j), 0) << j;
  EXPECT_EQ(line_count(dir / "shards/0/runs.jsonl"), 4u);
  ASSERT_EQ(sh(kBin + " montecarlo merge " + dir.string()), 0);
  expect_same_results(dir);
  EXPECT_EQ(line_count(dir / "runs.jsonl"), static_cast<std::size_t>(kRuns));
  // Planning the same campaign again is a no-op; another campaign in the folder is refused.
  EXPECT_EQ(sh(kBin + " montecarlo plan " + kScenario + " --runs " + std::to_string(kRuns) + " --shards 3 --out " + dir.string()), 0);
  EXPECT_NE(sh(kBin + " montecarlo plan " + kScenario + " --runs " + std::to_string(kRuns) + " --shards 4 --out " + dir.string()), 0);
}

TEST(MonteCarloCluster, MergeRefusesAMissingShardAMissingRunAndADoubledRun) {
  const fs::path dir = scratch() / "shards_bad";
  fs::remove_all(dir);
  ASSERT_EQ(sh(kBin + " montecarlo plan " + kScenario + " --runs 6 --shards 3 --out " + dir.string()), 0);
  ASSERT_EQ(sh(kBin + " montecarlo shard " + dir.string() + " --index 0"), 0);
  ASSERT_EQ(sh(kBin + " montecarlo shard " + dir.string() + " --index 2"), 0);
  auto merge_error = [&]() {
    const fs::path err = scratch() / "merge.err";
    const int rc = std::system((kBin + " montecarlo merge " + dir.string() + " >/dev/null 2>" + err.string()).c_str());
    EXPECT_NE(rc, 0);
    return slurp(err);
  };
  std::string e = merge_error();
  EXPECT_NE(e.find("shard 1 (runs 2 to 3) has not run"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  ASSERT_EQ(sh(kBin + " montecarlo shard " + dir.string() + " --index 1"), 0);
  // A doubled run: shard 2's last row appended again (two tasks running one shard at once).
  const fs::path j2 = dir / "shards/2/runs.jsonl";
  const std::string rows2 = slurp(j2);
  const std::string last = rows2.substr(rows2.rfind('\n', rows2.size() - 2) + 1);
  std::ofstream(j2, std::ios::app) << last;
  // A missing run: shard 0's last row cut.
  const fs::path j0 = dir / "shards/0/runs.jsonl";
  const std::string rows0 = slurp(j0);
  std::ofstream(j0, std::ios::trunc) << rows0.substr(0, rows0.rfind('\n', rows0.size() - 2) + 1);
  e = merge_error();
  EXPECT_NE(e.find("run 5 is recorded twice in shard 2"), std::string::npos) << e;
  EXPECT_NE(e.find("shard 0 misses 1 of its 2 runs (1)"), std::string::npos) << e;
  EXPECT_NE(e.find("2 problem(s)"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
}

TEST(MonteCarloCluster, AKilledRankLosesOnlyItsRunInHandWhichIsRetried) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  if (!sim::mpi_available()) GTEST_SKIP() << "kosmodyn built without MPI";
  // 120 runs (about 5 s on 3 oversubscribed workers): rank 2 is killed with SIGKILL once the
  // journal holds 10 rows; the master sees its process gone, hands its run out again, and the
  // campaign equals the undisturbed 1-thread one.
  const int runs = 120;
  const fs::path ref = scratch() / "ref_killed", out = scratch() / "mpi_killed";
  fs::remove_all(ref);
  fs::remove_all(out);
  ASSERT_EQ(sh(kBin + " montecarlo " + kScenario + " --runs " + std::to_string(runs) + " --out " + ref.string()), 0);
  const std::string log = (scratch() / "mpi_killed.log").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string cmd = kMpirun + " -np 4 " + kBin + " montecarlo " + kScenario + " --runs " + std::to_string(runs) +
                            " --out " + out.string() + " >" + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (line_count(out / "runs.jsonl") < 10 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Rank 2's pid: the kosmodyn process whose environment says OMPI_COMM_WORLD_RANK=2 and whose
  // journal is ours.
  pid_t victim = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string env = slurp(e.path() / "environ"), cmdline = slurp(e.path() / "cmdline");
    if (cmdline.find(out.string()) != std::string::npos && cmdline.rfind(kBin, 0) == 0 &&
        env.find(std::string("OMPI_COMM_WORLD_RANK=2") + '\0') != std::string::npos)
      victim = static_cast<pid_t>(std::stol(name));
  }
  ASSERT_GT(victim, 0) << "rank 2 not found";
  const std::size_t rows_at_kill = line_count(out / "runs.jsonl");
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(log);
  EXPECT_LT(rows_at_kill, static_cast<std::size_t>(runs)) << "the kill came after the campaign";
  const auto m = nlohmann::json::parse(slurp(out / "manifest.json"));
  ASSERT_EQ(m["worker_failures"].size(), 1u) << m.dump();
  EXPECT_EQ(m["worker_failures"][0]["rank"], 2);
  EXPECT_EQ(m["worker_failures"][0]["detected_by"], "process gone");
  EXPECT_EQ(m["status"], "complete");
  EXPECT_EQ(line_count(out / "runs.jsonl"), static_cast<std::size_t>(runs));  // the lost run once, retried
  for (const char* f : {"summary.csv", "aggregate.json"}) EXPECT_EQ(slurp(out / f), slurp(ref / f)) << f;
}

// ---- MPI runs of this test program with a run function of its own ---------------------------
// The parent tests below start `mpirun -np 4 <this program> --gtest_filter=MonteCarloClusterChild.X`
// with KOSMODYN_MC_CHILD_DIR set; without it (an ordinary test run) the child tests skip.

namespace {
const char* child_dir() { return std::getenv("KOSMODYN_MC_CHILD_DIR"); }

nlohmann::json trivial_row(std::size_t i) {
  return {{"status", "ok"}, {"success", true}, {"reason", "ok"}, {"reason_class", "ok"},
          {"parameters", {{"p", static_cast<double>(i) * 0.5}}}, {"metrics", {{"m", static_cast<double>(i) + 0.25}}}};
}

int run_child(const std::string& test, const fs::path& dir) {
  fs::remove_all(dir);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  return sh(kMpirun + " -np 4 -x KOSMODYN_MC_CHILD_DIR=" + dir.string() + " " + self +
            " --gtest_filter=MonteCarloClusterChild." + test);
}
}  // namespace

TEST(MonteCarloClusterChild, SlowRunTimesOut) {
  if (!child_dir()) GTEST_SKIP() << "runs only under mpirun, started by MonteCarloCluster.ARunOverTheTimeoutIsRecordedAsTimedOut";
  sim::CampaignOptions o;
  o.runs = 8;
  o.out_dir = child_dir();
  sim::MpiCampaignOptions mo;
  mo.run_timeout_s = 1.0;
  const auto res = sim::run_campaign_mpi(
      o,
      [](std::size_t i) {
        if (i == 3) std::this_thread::sleep_for(std::chrono::seconds(4));  // over the 1 s timeout
        return trivial_row(i);
      },
      nullptr, mo);
  if (!res.worker_rank) {
    EXPECT_FALSE(res.interrupted);
  }
}

TEST(MonteCarloClusterChild, RunThatKillsItsRank) {
  if (!child_dir()) GTEST_SKIP() << "runs only under mpirun, started by MonteCarloCluster.ARunThatKillsEveryRankItMeetsIsRecordedLost";
  sim::CampaignOptions o;
  o.runs = 8;
  o.out_dir = child_dir();
  sim::MpiCampaignOptions mo;
  mo.retries = 1;
  sim::run_campaign_mpi(
      o,
      [](std::size_t i) {
        if (i == 5) ::kill(::getpid(), SIGKILL);  // kill -9 of the rank in the middle of run 5
        return trivial_row(i);
      },
      nullptr, mo);
}

TEST(MonteCarloCluster, ARunOverTheTimeoutIsRecordedAsTimedOut) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  if (!sim::mpi_available()) GTEST_SKIP() << "kosmodyn built without MPI";
  const fs::path dir = scratch() / "child_timeout";
  ASSERT_EQ(run_child("SlowRunTimesOut", dir), 0);
  const auto rows = sim::read_run_rows((dir / "runs.jsonl").string(), false);
  ASSERT_EQ(rows.size(), 8u);  // the late row of run 3 is discarded, not doubled
  for (const auto& r : rows) {
    const std::size_t i = r["index"];
    EXPECT_EQ(r["status"], i == 3 ? "timeout" : "ok") << r.dump();
    if (i != 3) {
      EXPECT_EQ(r["metrics"]["m"].get<double>(), static_cast<double>(i) + 0.25);
    }
  }
  const auto a = nlohmann::json::parse(slurp(dir / "aggregate.json"));
  EXPECT_EQ(a["by_status"]["timeout"], 1);
  EXPECT_EQ(a["by_status"]["ok"], 7);
  EXPECT_EQ(a["by_reason"]["timeout"], 1);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "manifest.json"))["timeouts"], 1);
}

TEST(MonteCarloCluster, ARunThatKillsEveryRankItMeetsIsRecordedLost) {
  if (!have_mpirun()) GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin)";
  if (!sim::mpi_available()) GTEST_SKIP() << "kosmodyn built without MPI";
  // Run 5 kills its rank: handed out twice (--retries 1), two ranks die, it is recorded "lost";
  // the last rank does the rest.
  const fs::path dir = scratch() / "child_killer";
  ASSERT_EQ(run_child("RunThatKillsItsRank", dir), 0);
  const auto rows = sim::read_run_rows((dir / "runs.jsonl").string(), false);
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) EXPECT_EQ(r["status"], r["index"] == 5 ? "lost" : "ok") << r.dump();
  const auto m = nlohmann::json::parse(slurp(dir / "manifest.json"));
  ASSERT_EQ(m["worker_failures"].size(), 2u) << m.dump();
  EXPECT_EQ(m["worker_failures"][0]["index"], 5);
  EXPECT_EQ(m["worker_failures"][1]["index"], 5);
  EXPECT_EQ(m["worker_failures"][1]["attempt"], 2);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "aggregate.json"))["by_reason"]["worker died"], 1);
}

TEST(MonteCarloCluster, RunTimeoutOnThreadsAndAMissingScenarioAreRefused) {
  EXPECT_EQ(sh(kBin + " montecarlo " + kScenario + " --runs 2 --run-timeout 5 --out " + (scratch() / "t").string()), 2);
  EXPECT_FALSE(fs::exists(scratch() / "t" / "runs.jsonl"));
  EXPECT_NE(sh(kBin + " montecarlo --runs 2"), 0);
  EXPECT_NE(sh(kBin + " montecarlo shard " + (scratch() / "no_plan").string() + " --index 0"), 0);
}

TEST(MonteCarloCluster, SlurmJobArrayMatchesOneThread) {
  // tests/montecarlo_cluster/slurm_test.sh starts munged, slurmctld and slurmd for this host,
  // submits `sbatch --array=0-2` over the shards, merges, compares and stops the daemons; it exits
  // 77 with its reason where Slurm cannot start here.
  const std::string script = std::string(KOSMODYN_SOURCE_DIR) + "/tests/montecarlo_cluster/slurm_test.sh";
  const fs::path log = scratch() / "slurm.log";
  const int rc = std::system(("bash " + script + " " + kBin + " " + kScenario + " " + (scratch() / "slurm").string() +
                              " >" + log.string() + " 2>&1")
                                 .c_str());
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (code == 77) GTEST_SKIP() << slurp(log);
  EXPECT_EQ(code, 0) << slurp(log);
}
