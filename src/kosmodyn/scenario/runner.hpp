#pragma once
// Runs a loaded scenario and writes its results: OUT_DIR/timeseries.csv and
// OUT_DIR/summary.json. Used by `kosmodyn run` and by tests; no CLI parsing here.
#include <nlohmann/json.hpp>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::scenario {

struct RunSettings {
  std::string out_dir;       ///< created if missing
  bool progress = false;     ///< draw a progress bar on stderr (caller checks isatty)
};

struct RunOutcome {
  bool ok = false;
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

/// Simulates the job and writes the files. Integration failures (including a non-finite
/// output) are reported in the outcome, not thrown; summary.json is written in both cases
/// (with run.ok and run.failure). Throws std::runtime_error for an I/O error.
RunOutcome run_scenario(LoadedScenario& scenario, const RunSettings& settings);

/// Default output directory for a scenario: results/<name>.
std::string default_out_dir(const CommonSpec& common);

}  // namespace kosmodyn::scenario
