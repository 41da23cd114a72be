#pragma once
// `kosmodyn design SCENARIO.yaml [--out DIR]` (apps/commands/design.cpp).
#include <CLI/CLI.hpp>
#include <functional>

namespace kosmodyn::cli {

/// Registers the `design` subcommand. When it is parsed, `action` is set to the work to do; it
/// returns the exit code (0 feasible program found, 3 no feasible program, and it throws
/// scenario::ScenarioError for bad input, which main() maps to 2). The signature matches the
/// other subcommands' `Action` (std::function<int()>), so main() registers it with one line:
///   add_design_command(app, action);
void add_design_command(CLI::App& app, std::function<int()>& action);

}  // namespace kosmodyn::cli
