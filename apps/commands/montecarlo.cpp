// `kosmodyn montecarlo SCENARIO.yaml --runs N [--threads K] [--seed S] [--out DIR] [--resume]
//  [--rerun I]`: a thin face over scenario::run_campaign_once (any scenario kind,
// scenario/campaign.hpp) and sim::run_campaign (docs/montecarlo.md). No physics here.
#include <CLI/CLI.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/scenario/dispersion.hpp"
#include "interrupt.hpp"
#include "montecarlo_cluster.hpp"
#include "options.hpp"
#include "kosmodyn/sim/montecarlo.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"

namespace kosmodyn::cli {

namespace {

struct MonteCarloArgs {
  std::string scenario;
  long long runs = -1;
  unsigned threads = 1;
  long long seed = -1;
  std::string out;
  bool resume = false;
  long long rerun = -1;
  std::string format = "csv";  // csv | hdf5 (sim/campaign_hdf5.hpp)
};

int run_montecarlo(const MonteCarloArgs& a, const EngineArgs& engine) {
  try {
    scenario::Campaign c = scenario::load_campaign(a.scenario);
    if (a.runs > 0) c.mc.runs = a.runs;
    if (a.seed >= 0) c.mc.seed = a.seed;
    const std::string out = a.out.empty() ? "results/" + c.name + "_montecarlo" : a.out;
    if (a.rerun >= c.mc.runs) {
      std::cerr << "kosmodyn montecarlo: --rerun: expected a run index in [0, " << c.mc.runs - 1 << "] (the campaign has "
                << c.mc.runs << " runs), got " << a.rerun << "\n";
      return 2;
    }
    if (a.rerun >= 0) {
      // One run with its full time series, the same draws as in the campaign.
      const auto i = static_cast<std::size_t>(a.rerun);
      const std::filesystem::path dir = std::filesystem::path(out) / ("rerun_" + std::to_string(i));
      const nlohmann::json row = scenario::rerun_campaign_run(c, i, dir.string());
      std::cout << "run " << i << ": " << (row["success"].get<bool>() ? "success" : "FAILED") << " ("
                << row["reason"].get<std::string>() << "); time series in " << (dir / "timeseries.csv").string() << "\n";
      return 0;
    }
    sim::CampaignOptions o;
    o.runs = static_cast<std::size_t>(c.mc.runs);
    o.threads = a.threads;
    o.out_dir = out;
    o.resume = a.resume;
    o.identity = scenario::campaign_identity(c);
    std::atomic<bool>* stop = stop_on_interrupt();
    const auto res = run_campaign_on_engine(o, [&](std::size_t i) { return scenario::run_campaign_once(c, i); }, stop, engine);
    if (res.worker_rank) return 0;  // an MPI worker: rank 0 reports
    const auto& ag = res.aggregate;
    std::cout << "runs done: " << res.total_done << " of " << o.runs << " (" << res.completed_now << " now, "
              << res.already_done << " before) in " << res.wall_time_s << " s on " << o.threads << " thread(s)\n";
    if (res.interrupted) {
      std::cout << "interrupted: continue with --resume\n";
      return 130;
    }
    if (a.format == "hdf5") {
      const auto store = sim::export_campaign_hdf5(out);  // before "wrote": it may fail (no plugin)
      std::cout << "wrote " << store.string() << "\n";
    }
    std::cout << "success rate " << ag["success_rate"].get<double>() << ", Wilson 95 % ["
              << ag["success_rate_wilson95"][0].get<double>() << ", " << ag["success_rate_wilson95"][1].get<double>()
              << "]; results in " << out << "\n";
    return 0;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kosmodyn montecarlo: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

/// Adds the `montecarlo` subcommand to the CLI (called from apps/kosmodyn.cpp).
void add_montecarlo_command(CLI::App& app) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* cmd = app.add_subcommand("montecarlo", "Monte Carlo campaign of a scenario of any kind (docs/montecarlo.md)");
  // optional here: `montecarlo plan|shard|merge` take their own arguments (checked in the callback)
  cmd->add_option("scenario", args->scenario, "Scenario file with a montecarlo section");
  cmd->add_option("--runs", args->runs, "Number of runs (default: the file's montecarlo.runs)")->check(integer_in(1, scenario::kMaxCampaignRuns));
  cmd->add_option("--threads", args->threads, "Worker threads")->check(integer_in(1, 256));
  cmd->add_option("--seed", args->seed, "Campaign seed (default: the file's montecarlo.seed)")
      ->check(integer_in(0, std::numeric_limits<long long>::max()));
  cmd->add_option("--out", args->out, "Output directory (default: results/<name>_montecarlo)");
  cmd->add_flag("--resume", args->resume, "Continue an interrupted campaign in --out");
  cmd->add_option("--format", args->format, "csv (default: runs.jsonl, summary.csv, campaign.csv, aggregate.json) or hdf5 (the same, and campaign.h5)")
      ->check(CLI::IsMember({"csv", "hdf5"}) & CLI::Validator([](std::string& f) {
        return f == "hdf5" && !sim::hdf5_built_in() ? "hdf5: " + sim::hdf5_missing_message() : std::string();
      }, "", ""));
  cmd->add_option("--rerun", args->rerun, "Reproduce run I with its full time series")
      ->check(integer_in(0, scenario::kMaxCampaignRuns - 1));
  auto engine = add_montecarlo_cluster(cmd);  // plan | shard | merge, --retries, --run-timeout
  cmd->callback([args, engine, cmd]() {
    if (montecarlo_cluster_subcommand_used(cmd)) return;
    if (args->scenario.empty()) throw CLI::RequiredError("montecarlo: a SCENARIO file (or plan | shard | merge)");
    const int rc = run_montecarlo(*args, *engine);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace kosmodyn::cli
