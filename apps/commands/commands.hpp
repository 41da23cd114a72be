#pragma once
// The CLI's subcommands, one file each. Each add_* registers its subcommand on the app and,
// when that subcommand is parsed, stores in `action` what to do. main() runs the action and
// maps exceptions to exit codes (the only place, with the bindings, where they are caught).
// A subcommand may instead do its work in its CLI11 callback and signal a failure it has
// already printed with `throw CLI::RuntimeError(exit_code)`; main() returns that code.
#include <CLI/CLI.hpp>
#include <functional>

namespace kosmodyn::cli {

/// Exit codes of kosmodyn.
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,   ///< I/O error or a bug: the message says which
  kExitBadInput = 2,   ///< bad command line or scenario file
  kExitRunFailed = 3,  ///< the integration failed (time and component in the message)
};

using Action = std::function<int()>;

void add_run_command(CLI::App& app, Action& action);
void add_check_command(CLI::App& app, Action& action);
void add_schema_command(CLI::App& app, Action& action);
void add_disturbances_command(CLI::App& app, Action& action);
void add_size_command(CLI::App& app, Action& action);  // apps/commands/size.cpp
void add_envelope_command(CLI::App& app, Action& action);  // apps/commands/envelope.cpp
void add_phase_plane_command(CLI::App& app, Action& action);  // apps/commands/phase_plane.cpp

}  // namespace kosmodyn::cli
