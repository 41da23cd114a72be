// kosmodyn run SCENARIO.yaml [--out DIR]
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kosmodyn/scenario/runner.hpp"
#include "kosmodyn/sim/progress.hpp"

namespace kosmodyn::cli {

namespace {
struct RunArgs {
  std::string scenario;
  std::string out_dir;
};
}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario; writes timeseries.csv and summary.json");
  cmd->add_option("scenario", args->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("--out", args->out_dir, "Output directory (default: results/<scenario name>)");
  cmd->callback([args, &action] {
    action = [args] {
      scenario::LoadedScenario s = scenario::load_scenario_file(args->scenario, scenario::builtin_registry());
      scenario::RunSettings settings;
      settings.out_dir = args->out_dir.empty() ? scenario::default_out_dir(s.common) : args->out_dir;
      settings.progress = sim::stderr_is_terminal();
      const scenario::RunOutcome out = scenario::run_scenario(s, settings);
      if (!out.ok) {
        std::cerr << args->scenario << ": " << out.failure << " (partial results in " << settings.out_dir << ")\n";
        return static_cast<int>(kExitRunFailed);
      }
      std::cout << "ok: " << args->scenario << " -> " << out.csv_path << ", " << out.summary_path << "\n";
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
