#pragma once
// Runs a loaded scenario and writes its results: OUT_DIR/timeseries.csv and
// OUT_DIR/summary.json. Used by `kosmodyn run` and by tests; no CLI parsing here.
#include <nlohmann/json.hpp>
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::scenario {

struct RunSettings {
  std::string out_dir;       ///< created if missing
  bool progress = false;     ///< draw a progress bar on stderr (caller checks isatty)
  /// When given and set (by the caller's signal handler), the run stops after the output row
  /// being written: the summary is written with run.ok false and run.interrupted true.
  const std::atomic<bool>* stop = nullptr;
};

struct RunOutcome {
  bool ok = false;
  bool interrupted = false;  ///< stopped through RunSettings::stop
  /// One line when !ok: "run failed: t = 12.5 s: <what failed>".
  std::string failure;
  double t_end_s = 0.0;
  std::string csv_path, summary_path;
  nlohmann::json summary;
};

/// The run itself, shared by every face (CLI files, Python in memory): checks the initial
/// state, simulates with `observers` (the caller's recorders) plus the job's own, lets the
/// caller close its recorders (`after_run`, then `rows_written` for the summary), adds the
/// kind's results and builds the summary. Integration failures are in `result`, not thrown.
struct JobRun {
  sim::RunResult result;
  nlohmann::json summary;
};
JobRun run_job(LoadedScenario& scenario, const std::vector<sim::Observer*>& observers,
               const std::function<void()>& after_run, const std::function<std::size_t()>& rows_written);

/// Simulates the job and writes the files. Before anything is written, the results of an
/// earlier run in the folder (summary.json, timeseries.csv, report.html and their temporary
/// files) are removed, so that the folder never mixes two runs, even after a SIGKILL.
/// Integration failures (including a non-finite output) are reported in the outcome, not
/// thrown; summary.json is written in both cases (with run.ok and run.failure), through a
/// temporary file. Throws std::runtime_error for an I/O error.
RunOutcome run_scenario(LoadedScenario& scenario, const RunSettings& settings);

/// The result files of a run folder that run_scenario removes before it writes anything.
const std::vector<std::string>& result_file_names();

/// Default output directory for a scenario: results/<name>.
std::string default_out_dir(const CommonSpec& common);

}  // namespace kosmodyn::scenario
