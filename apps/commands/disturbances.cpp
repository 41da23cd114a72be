// kosmodyn disturbances SCENARIO.yaml [--samples N]
// Prints the book §2.8.4 breakdown of the disturbance torques (gravity gradient, aerodynamic,
// solar pressure, magnetic) along one orbit of an `orbit_attitude` scenario, the body held at its
// initial attitude relative to the orbital frame (scenario::survey_scenario_file; no physics here).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "kosmodyn/scenario/orbit_scenario.hpp"

namespace kosmodyn::cli {

void add_disturbances_command(CLI::App& app, Action& action) {
  struct Args {
    std::string scenario;
    int samples = 360;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("disturbances", "Print the disturbance-torque breakdown along one orbit (book §2.8.4)");
  cmd->add_option("scenario", args->scenario, "Scenario file of kind orbit_attitude (YAML)")->required();
  cmd->add_option("--samples", args->samples, "Samples along the orbit")->check(integer_in(1, 1000000));
  cmd->callback([args, &action] {
    action = [args] {
      std::cout << scenario::survey_scenario_file(args->scenario, args->samples).text;
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
