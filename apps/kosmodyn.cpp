// kosmodyn command-line interface (a thin face: no physics here).
//
// Exit codes: 0 ok, 2 bad input (command line or scenario file), 3 failed run, 1 anything
// else (I/O, internal). Every failure is ONE line on stderr.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "commands/commands.hpp"
#include "commands/design.hpp"
#include "commands/report.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/sim/system.hpp"
#include "kosmodyn/version.hpp"

namespace kosmodyn::cli {
void add_montecarlo_command(CLI::App& app);  // apps/commands/montecarlo.cpp (works in its callback)
}

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace kosmodyn::cli;
  CLI::App app{"kosmodyn: spacecraft attitude-control and tethered-formation simulator"};
  app.set_version_flag("--version", std::string("kosmodyn ") + kosmodyn::kVersion);
  app.require_subcommand(1, 1);
  Action action;
  add_run_command(app, action);
  add_check_command(app, action);
  add_schema_command(app, action);
  add_disturbances_command(app, action);
  add_envelope_command(app, action);
  add_design_command(app, action);
  add_size_command(app, action);
  add_phase_plane_command(app, action);
  add_report_command(app);
  add_montecarlo_command(app);
  // Subcommands either store an Action (run, check, schema) or (report) do their work in their CLI11
  // callback and report a failure, already printed, by throwing CLI::RuntimeError(exit code).
  // Every exception ends here, as one line on stderr and an exit code; none escapes main().
  try {
    app.parse(argc, argv);
    return action ? action() : static_cast<int>(kExitOk);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::cerr << "kosmodyn: " << one_line(e.what()) << " (see kosmodyn --help)\n";
    return kExitBadInput;
  } catch (const kosmodyn::scenario::ScenarioError& e) {
    std::cerr << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const kosmodyn::sim::IntegrationError& e) {
    std::cerr << "kosmodyn: run failed: t = " << e.time() << " s: " << one_line(e.what()) << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "kosmodyn: " << one_line(e.what()) << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "kosmodyn: unknown internal error\n";
    return kExitInternal;
  }
}
