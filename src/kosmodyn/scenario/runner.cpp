#include "kosmodyn/scenario/runner.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "kosmodyn/sim/progress.hpp"
#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/sim/summary.hpp"

namespace kosmodyn::scenario {

namespace fs = std::filesystem;

std::string default_out_dir(const CommonSpec& common) { return (fs::path("results") / common.name).string(); }

const std::vector<std::string>& result_file_names() {
  static const std::vector<std::string> names{"summary.json", "timeseries.csv", "report.html"};
  return names;
}

namespace {

// The loop's own failures already read "t = ... s: what"; ours are made to read the same.
std::string timed(double t, const std::string& what) { return "t = " + sim::format_double(t) + " s: " + what; }

constexpr const char* kInterrupted = "interrupted (SIGINT or SIGTERM)";

// Stops the run after the row just written (it comes after the recorder in the observer list):
// it throws the loop's own failure once, and the loop then writes its Final row and returns.
class StopCheck final : public sim::Observer {
 public:
  explicit StopCheck(const std::atomic<bool>& flag) : flag_(flag) {}
  void observe(double t, const sim::Vector&, sim::OutputReason) override {
    if (!fired_ && flag_.load(std::memory_order_relaxed)) {
      fired_ = true;
      throw sim::IntegrationError(t, kInterrupted);
    }
  }
  bool fired() const { return fired_; }

 private:
  const std::atomic<bool>& flag_;
  bool fired_ = false;
};

}  // namespace

JobRun run_job(LoadedScenario& scenario, const std::vector<sim::Observer*>& caller_observers,
               const std::function<void()>& after_run, const std::function<std::size_t()>& rows_written) {
  Job& job = *scenario.job;
  sim::HybridSystem& system = job.system();
  const sim::RunOptions& options = job.run_options();

  const sim::Vector x0 = job.initial_state();
  JobRun run;
  sim::RunResult& result = run.result;
  result.x_end = x0;
  result.t_end_s = options.t0_s;
  std::vector<sim::Observer*> observers = caller_observers;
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
  if (after_run) after_run();

  sim::SummaryInputs in;
  in.system = &system;
  in.options = &options;
  in.result = &result;
  in.x0 = &x0;
  in.metadata = {scenario.file, scenario.sha256, scenario.common.name, scenario.common.kind, scenario.common.description};
  in.output_rows = rows_written ? rows_written() : 0;
  job.add_results(result, in.results, in.warnings);
  try {
    run.summary = sim::make_summary(in);
  } catch (const sim::IntegrationError& e) {
    // The end state gave a non-finite output: the run failed there.
    result.ok = false;
    result.failure = timed(e.time(), e.what());
    result.t_end_s = e.time();
    result.x_end.resize(0);
    run.summary = sim::make_summary(in);
  }
  return run;
}

RunOutcome run_scenario(LoadedScenario& scenario, const RunSettings& settings) {
  const sim::RunOptions& options = scenario.job->run_options();

  std::error_code ec;
  fs::create_directories(settings.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + settings.out_dir + ": " + ec.message());
  // The folder must never show an earlier run's verdict beside this run's partial files.
  for (const std::string& name : result_file_names()) {
    const fs::path p = fs::path(settings.out_dir) / name;
    for (const fs::path& q : {p, fs::path(p.string() + ".tmp")}) {
      fs::remove(q, ec);
      if (ec) throw std::runtime_error("cannot remove the earlier result " + q.string() + ": " + ec.message());
    }
  }

  RunOutcome out;
  out.csv_path = (fs::path(settings.out_dir) / "timeseries.csv").string();
  out.summary_path = (fs::path(settings.out_dir) / "summary.json").string();

  sim::CsvRecorder recorder(scenario.job->system(), out.csv_path);
  sim::ProgressBar progress(options.t0_s, options.t_final_s, settings.progress);
  std::vector<sim::Observer*> observers{&recorder};
  if (settings.progress) observers.push_back(&progress);
  std::optional<StopCheck> stop;
  if (settings.stop) observers.push_back(&stop.emplace(*settings.stop));
  JobRun run = run_job(
      scenario, observers,
      [&] {
        progress.finish();
        recorder.close();
      },
      [&] { return recorder.rows(); });
  out.summary = std::move(run.summary);
  out.interrupted = stop && stop->fired();
  if (out.interrupted) out.summary["run"]["interrupted"] = true;
  sim::write_summary(out.summary, out.summary_path);
  out.ok = run.result.ok;
  out.t_end_s = run.result.t_end_s;
  if (!out.ok) out.failure = "run failed: " + run.result.failure;
  return out;
}

}  // namespace kosmodyn::scenario
