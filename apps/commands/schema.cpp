// kosmodyn schema [--out FILE]: the scenario reference (docs/scenario-reference.md) generated
// from the loader's field tables.
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "kosmodyn/scenario/reference.hpp"

namespace kosmodyn::cli {

void add_schema_command(CLI::App& app, Action& action) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("schema", "Print the scenario file reference (Markdown) generated from the loader's tables");
  cmd->add_option("--out", *out, "Write to this file instead of standard output");
  cmd->callback([out, &action] {
    action = [out] {
      const std::string md = scenario::scenario_reference_markdown(scenario::builtin_registry());
      if (out->empty()) {
        std::cout << md;
      } else {
        std::ofstream f(*out, std::ios::trunc);
        f << md;
        f.close();
        if (!f) throw std::runtime_error("cannot write " + *out);
      }
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
