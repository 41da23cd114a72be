#include "memory_run.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/sim/summary.hpp"

namespace kosmodyn::python {

namespace {
// As runner.cpp: failures read "t = ... s: what".
std::string timed(double t, const std::string& what) { return "t = " + sim::format_double(t) + " s: " + what; }
}  // namespace

MemoryRun run_loaded(scenario::LoadedScenario& scenario) {
  scenario::Job& job = *scenario.job;
  sim::HybridSystem& system = job.system();
  const sim::RunOptions& options = job.run_options();

  const sim::Vector x0 = job.initial_state();
  sim::RunResult result;
  result.x_end = x0;
  result.t_end_s = options.t0_s;
  sim::MemoryRecorder recorder(system);
  recorder.reserve_for(options);
  std::vector<sim::Observer*> observers{&recorder};
  for (sim::Observer* o : job.observers()) observers.push_back(o);
  try {
    if (static_cast<std::size_t>(x0.size()) != system.state_size())
      throw std::logic_error("initial state has " + std::to_string(x0.size()) + " components, system needs " +
                             std::to_string(system.state_size()));
    for (Eigen::Index i = 0; i < x0.size(); ++i)
      if (!std::isfinite(x0[i]))
        throw sim::IntegrationError(options.t0_s, "initial state " + std::to_string(i) + " (" +
                                                      system.state_name(static_cast<std::size_t>(i)) + ") is not finite");
    result = sim::simulate(system, x0, options, observers);
    if (!result.ok && result.failure.empty()) result.failure = "integration failed";
  } catch (const sim::IntegrationError& e) {
    result.ok = false;
    result.failure = timed(e.time(), e.what());
    result.t_end_s = e.time();
    result.x_end.resize(0);
  }

  sim::SummaryInputs in;
  in.system = &system;
  in.options = &options;
  in.result = &result;
  in.x0 = &x0;
  in.metadata = {scenario.file, scenario.sha256, scenario.common.name, scenario.common.kind, scenario.common.description};
  in.output_rows = recorder.rows();
  job.add_results(result, in.results, in.warnings);
  MemoryRun out;
  try {
    out.summary = sim::make_summary(in);
  } catch (const sim::IntegrationError& e) {
    result.ok = false;
    result.failure = timed(e.time(), e.what());
    result.t_end_s = e.time();
    result.x_end.resize(0);
    out.summary = sim::make_summary(in);
  }
  out.ok = result.ok;
  out.t_end_s = result.t_end_s;
  if (!result.ok) out.failure = "run failed: " + result.failure;
  out.events = result.events;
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
