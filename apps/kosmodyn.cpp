// kosmodyn command-line interface (a thin face: no physics here).
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands/report.hpp"
#include "kosmodyn/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kosmodyn: spacecraft attitude-control and tethered-formation simulator"};
  app.set_version_flag("--version", std::string("kosmodyn ") + kosmodyn::kVersion);
  app.require_subcommand(0, 1);
  add_report_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
