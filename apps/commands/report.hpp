#pragma once
// `kosmodyn report RUN_DIR`: writes RUN_DIR/report.html (see docs/report.md).
#include <CLI/CLI.hpp>

/// Registers the `report` subcommand on the CLI's top-level app; main() calls it once before
/// parsing.
void add_report_command(CLI::App& app);
