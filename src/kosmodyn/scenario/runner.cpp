#include "kosmodyn/scenario/runner.hpp"

#include <filesystem>
#include <memory>

#include "kosmodyn/sim/progress.hpp"
#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/sim/summary.hpp"

namespace kosmodyn::scenario {

namespace fs = std::filesystem;

std::string default_out_dir(const CommonSpec& common) { return (fs::path("results") / common.name).string(); }

namespace {

// The loop's own failures already read "t = ... s: what"; ours are made to read the same.
std::string timed(double t, const std::string& what) { return "t = " + sim::format_double(t) + " s: " + what; }

}  // namespace

RunOutcome run_scenario(LoadedScenario& scenario, const RunSettings& settings) {
  Job& job = *scenario.job;
  sim::HybridSystem& system = job.system();
  const sim::RunOptions& options = job.run_options();

  std::error_code ec;
  fs::create_directories(settings.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + settings.out_dir + ": " + ec.message());

  RunOutcome out;
  out.csv_path = (fs::path(settings.out_dir) / "timeseries.csv").string();
  out.summary_path = (fs::path(settings.out_dir) / "summary.json").string();

  const sim::Vector x0 = job.initial_state();
  sim::RunResult result;
  result.x_end = x0;
  result.t_end_s = options.t0_s;
  std::size_t rows = 0;
  {
    sim::CsvRecorder recorder(system, out.csv_path);
    sim::ProgressBar progress(options.t0_s, options.t_final_s, settings.progress);
    std::vector<sim::Observer*> observers{&recorder};
    if (settings.progress) observers.push_back(&progress);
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
      // An observer (the recorder refusing a NaN output) or a system threw past the loop.
      result.ok = false;
      result.failure = timed(e.time(), e.what());
      result.t_end_s = e.time();
      result.x_end.resize(0);
    }
    progress.finish();
    recorder.close();
    rows = recorder.rows();
  }

  sim::SummaryInputs in;
  in.system = &system;
  in.options = &options;
  in.result = &result;
  in.x0 = &x0;
  in.metadata = {scenario.file, scenario.sha256, scenario.common.name, scenario.common.kind, scenario.common.description};
  in.output_rows = rows;
  job.add_results(result, in.results, in.warnings);
  try {
    out.summary = sim::make_summary(in);
  } catch (const sim::IntegrationError& e) {
    // The end state gave a non-finite output: the run failed there.
    result.ok = false;
    result.failure = timed(e.time(), e.what());
    result.t_end_s = e.time();
    result.x_end.resize(0);
    out.summary = sim::make_summary(in);
  }
  sim::write_summary(out.summary, out.summary_path);
  out.ok = result.ok;
  out.t_end_s = result.t_end_s;
  if (!result.ok) out.failure = "run failed: " + result.failure;
  return out;
}

}  // namespace kosmodyn::scenario
