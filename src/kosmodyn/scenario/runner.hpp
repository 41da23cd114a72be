#pragma once
// Runs a loaded scenario and writes its results: OUT_DIR/timeseries.csv and
// OUT_DIR/summary.json. Used by `kosmodyn run` and by tests; no CLI parsing here.
#include <nlohmann/json.hpp>
#include <string>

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

/// Simulates the job and writes the files. Integration failures (including a non-finite
/// output) are reported in the outcome, not thrown; summary.json is written in both cases
/// (with run.ok and run.failure). Throws std::runtime_error for an I/O error.
RunOutcome run_scenario(LoadedScenario& scenario, const RunSettings& settings);

/// Default output directory for a scenario: results/<name>.
std::string default_out_dir(const CommonSpec& common);

}  // namespace kosmodyn::scenario
