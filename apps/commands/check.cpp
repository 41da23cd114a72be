// kosmodyn check SCENARIO.yaml: validate only (the whole model is built, nothing is run); a file
// with a `montecarlo:` section has its campaign checked too (dispersion paths, success bounds,
// series), as `kosmodyn montecarlo` would load it.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kosmodyn/scenario/campaign.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::cli {

void add_check_command(CLI::App& app, Action& action) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("check", "Check a scenario file without running it");
  cmd->add_option("scenario", *file, "Scenario file (YAML)")->required();
  cmd->callback([file, &action] {
    action = [file] {
      const scenario::LoadedScenario s = scenario::load_scenario_file(*file, scenario::builtin_registry());
      const scenario::Node root = scenario::Node::load_file(*file);
      if (root.is_map() && root.has("montecarlo")) {
        const scenario::Campaign c = scenario::load_campaign(*file);
        std::cout << "ok: " << *file << " (" << s.common.kind << "; montecarlo: " << c.mc.runs << " runs)\n";
        return static_cast<int>(kExitOk);
      }
      std::cout << "ok: " << *file << " (" << s.common.kind << ")\n";
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
