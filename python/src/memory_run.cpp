#include "memory_run.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/scenario/runner.hpp"

namespace kosmodyn::python {

MemoryRun run_loaded(scenario::LoadedScenario& scenario) {
  const sim::RunOptions& options = scenario.job->run_options();
  sim::MemoryRecorder recorder(scenario.job->system());
  recorder.reserve_for(options);
  scenario::JobRun run = scenario::run_job(scenario, {&recorder}, {}, [&] { return recorder.rows(); });
  MemoryRun out;
  out.summary = std::move(run.summary);
  out.ok = run.result.ok;
  out.t_end_s = run.result.t_end_s;
  if (!out.ok) out.failure = "run failed: " + run.result.failure;
  out.events = run.result.events;
  out.signals = recorder.signals();
  out.t_s = recorder.time();
  out.reasons = recorder.reasons();
  out.columns.reserve(out.signals.size());
  for (std::size_t i = 0; i < out.signals.size(); ++i) out.columns.push_back(recorder.column(i));
  return out;
}

MemoryRun run_in_memory(const std::string& text, const std::string& file_name, const scenario::Registry& registry) {
  scenario::LoadedScenario loaded = scenario::load_scenario_text(text, file_name, registry);
  return run_loaded(loaded);
}

}  // namespace kosmodyn::python
