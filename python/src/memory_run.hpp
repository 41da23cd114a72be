#pragma once
// A scenario run held in memory: scenario::run_job (runner.hpp), the same run as the CLI's,
// with a sim::MemoryRecorder in place of the CSV recorder and no files. Runs without Python
// (the bindings release the GIL around it).
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/memory_recorder.hpp"

namespace kosmodyn::python {

struct MemoryRun {
  bool ok = false;
  std::string failure;  ///< "run failed: t = ... s: ..." when !ok
  double t_end_s = 0.0;
  std::vector<sim::SignalDecl> signals;
  std::vector<double> t_s;
  std::vector<std::vector<double>> columns;  ///< one per signal
  std::vector<sim::OutputReason> reasons;
  std::vector<sim::EventRecord> events;
  nlohmann::json summary;
};

/// Loads `text` afresh (a new job, so discrete state never carries over between runs) and runs it.
/// Throws scenario::ScenarioError for bad input.
MemoryRun run_in_memory(const std::string& text, const std::string& file_name, const scenario::Registry& registry);

/// Runs an already loaded scenario (consumed: its system's discrete state changes).
MemoryRun run_loaded(scenario::LoadedScenario& scenario);

}  // namespace kosmodyn::python
