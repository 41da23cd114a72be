#pragma once
// Monte Carlo campaigns: many independent runs of one scenario with dispersed parameters.
//
//  * Reproducible whatever the thread count: run i draws its random numbers from a
//    counter-based stream (Philox4x32-10, Random123) keyed by the campaign seed, with the run
//    index and the draw number as the counter. No state is shared between runs.
//  * Robust: a run that throws or fails to integrate is recorded with its reason and the
//    campaign goes on.
//  * Resumable: every finished run is appended as ONE line of JSON to runs.jsonl with a single
//    write(2) and flushed; --resume reads the file, drops a torn last line, and runs only the
//    missing indices, so no run is lost or duplicated after Ctrl-C or a kill.
//  * At the end: summary.csv (one row per run, by index), aggregate.json (success rate with a
//    Wilson interval, percentiles of every metric) and manifest.json.
#include <atomic>
#include <cstdio>
#include <cstdint>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"

namespace kosmodyn::sim {

/// Writes a system's signals to a CSV file at every observed instant (the full time series of
/// a --rerun): header "t [s],name [unit],...", one row per observation, 10 significant digits.
class SignalCsvWriter final : public Observer {
 public:
  /// Throws std::runtime_error if the file cannot be opened.
  SignalCsvWriter(const HybridSystem& system, const std::string& path);
  ~SignalCsvWriter() override;
  void observe(double t, const Vector& x, OutputReason reason) override;

 private:
  const HybridSystem* sys_;
  std::FILE* f_ = nullptr;
  Vector y_;
};

/// Counter-based random stream: (seed, stream) -> draws 0, 1, 2, ... (Philox4x32-10).
/// Each call to the generator consumes one counter value and yields two doubles.
class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::uint64_t stream);
  /// Uniform in the open interval (0, 1), 53 random bits.
  double uniform01();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Standard normal (Box-Muller on two uniforms).
  double normal();
  std::uint64_t counter() const { return counter_; }

 private:
  void refill();
  std::uint64_t seed_, stream_, counter_ = 0;
  double buf_[2] = {0, 0};
  int avail_ = 0;
};

/// Wilson score interval for k successes in n trials at normal quantile z (1.96: 95 %).
struct Interval {
  double lo = 0, hi = 0;
};
Interval wilson_interval(std::size_t k, std::size_t n, double z = 1.959963984540054);
/// Percentile p in [0, 100] with linear interpolation between order statistics (the "type 7"
/// definition of R and NumPy's default). Throws std::invalid_argument for an empty sample.
double percentile(std::vector<double> values, double p);

/// One run's row: {"index", "status" (ok | failed | error), "success", "reason",
/// "parameters": {...}, "metrics": {...}, "timing": {...}}. The run function fills everything
/// but "index". summary.csv and aggregate.json use parameters and metrics only, so they are
/// identical whatever the thread count; timing stays in runs.jsonl.
using RunFunction = std::function<nlohmann::json(std::size_t index)>;

struct CampaignOptions {
  std::size_t runs = 0;
  /// The campaign covers run indices [first_index, first_index + runs): 0 for a whole campaign,
  /// the start of its range for a shard (sim/campaign_shards.hpp).
  std::size_t first_index = 0;
  unsigned threads = 1;
  std::string out_dir;
  bool resume = false;
  /// Written into manifest.json and checked on --resume (seed, scenario hash, runs, ...): a
  /// resume with different identity is refused.
  nlohmann::json identity;
  bool quiet = true;
};

struct CampaignResult {
  std::size_t completed_now = 0;      ///< runs done in this invocation
  std::size_t already_done = 0;       ///< found in runs.jsonl on --resume
  std::size_t total_done = 0;
  bool interrupted = false;
  double wall_time_s = 0;
  nlohmann::json aggregate;
  /// True on an MPI worker rank (sim/campaign_mpi.hpp): rank 0 holds the files and the result.
  bool worker_rank = false;
};

/// The files of a campaign directory, shared by every engine (threads here, MPI ranks in
/// sim/campaign_mpi.hpp, shards in sim/campaign_shards.hpp), so that every engine writes the
/// same runs.jsonl, summary.csv, campaign.csv, aggregate.json and manifest.json.
class CampaignJournal {
 public:
  /// Creates out_dir; with files already there, refuses unless resume is set and the manifest's
  /// identity, runs and first_index match; then reads runs.jsonl (cutting a torn last line).
  /// Throws std::invalid_argument for bad options, std::runtime_error for I/O or a bad resume.
  explicit CampaignJournal(const CampaignOptions& options);
  ~CampaignJournal();
  CampaignJournal(const CampaignJournal&) = delete;
  CampaignJournal& operator=(const CampaignJournal&) = delete;

  /// Run indices of the campaign not yet in runs.jsonl, ascending.
  const std::vector<std::size_t>& pending() const { return pending_; }
  std::size_t already_done() const { return already_done_; }
  /// Appends one finished row (its "index" set) to runs.jsonl with ONE write(2) of a whole line
  /// (O_APPEND: a kill leaves at most a torn last line). Thread-safe. Throws std::runtime_error
  /// when the write fails.
  void append(nlohmann::json row);
  /// Extra keys for manifest.json (engine, worker failures, ...).
  void note(const std::string& key, nlohmann::json value);
  /// fsync and close runs.jsonl; when every run is done, write summary.csv, campaign.csv and
  /// aggregate.json; always write manifest.json (status complete | interrupted).
  CampaignResult finish(unsigned workers, double wall_time_s);

 private:
  CampaignOptions opt_;
  std::string dir_;
  nlohmann::json manifest_;
  std::vector<nlohmann::json> rows_;
  std::vector<std::size_t> pending_;
  std::size_t already_done_ = 0, appended_ = 0;
  int fd_ = -1;
  std::mutex mu_;
};

/// run(i) with its exceptions turned into an "error" row, and "index" set: what every engine
/// records for run i.
nlohmann::json run_guarded(const RunFunction& run, std::size_t index);

/// Writes summary.csv, campaign.csv and aggregate.json of complete rows into dir (the rows are
/// sorted by index here) and returns the aggregate. Used by CampaignJournal::finish and by the
/// merge of shards.
nlohmann::json write_campaign_outputs(const std::string& dir, std::vector<nlohmann::json> rows);

/// Runs the campaign. `stop` (may be null) is polled between runs: when it becomes true, the
/// workers finish the run in hand and the campaign returns with interrupted = true (no
/// aggregate files are written until every run is done). Throws std::runtime_error for I/O
/// problems or a resume that does not match.
CampaignResult run_campaign(const CampaignOptions& options, const RunFunction& run, std::atomic<bool>* stop);

/// Aggregate statistics of finished rows (success rate, Wilson 95 % interval, count by status
/// and reason class, percentiles 5/50/95, min, max, mean of every numeric metric, and the
/// success sensitivity below).
nlohmann::json aggregate_rows(const std::vector<nlohmann::json>& rows);

/// Each drawn parameter (vector components apart) against success (math/statistics.hpp): the
/// Kolmogorov-Smirnov distance between its distributions over the successful and the failed
/// runs with its p-value, the point-biserial correlation and the two means, ranked by the KS
/// distance. An empty array when every run succeeded or every run failed.
nlohmann::json success_sensitivity(const std::vector<nlohmann::json>& rows);

/// Reads runs.jsonl; a torn last line (no newline, or not JSON) is dropped and, when
/// `truncate` is set, cut from the file. Rows are returned in file order.
std::vector<nlohmann::json> read_run_rows(const std::string& path, bool truncate);

}  // namespace kosmodyn::sim
