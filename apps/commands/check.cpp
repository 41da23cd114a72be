// kosmodyn check SCENARIO.yaml: validate only (the whole model is built, nothing is run).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::cli {

void add_check_command(CLI::App& app, Action& action) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("check", "Check a scenario file without running it");
  cmd->add_option("scenario", *file, "Scenario file (YAML)")->required();
  cmd->callback([file, &action] {
    action = [file] {
      const scenario::LoadedScenario s = scenario::load_scenario_file(*file, scenario::builtin_registry());
      std::cout << "ok: " << *file << " (" << s.common.kind << ")\n";
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
