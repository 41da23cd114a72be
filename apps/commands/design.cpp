// kosmodyn design SCENARIO.yaml [--out DIR]: solve the paper's parametric problem for a
// `tether_planar` scenario (sim/program_designer.hpp). Writes DIR/<name>_designed.yaml (a
// runnable scenario) and DIR/design_report.json. Exit 0 when a feasible program was found, 3
// when none exists (the binding constraint on stderr), 2 for bad input.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "design.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/runner.hpp"
#include "kosmodyn/scenario/tether_planar_scenario.hpp"

namespace kosmodyn::cli {

namespace {
struct DesignArgs {
  std::string scenario;
  std::string out_dir;
};

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}
}  // namespace

void add_design_command(CLI::App& app, std::function<int()>& action) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Design a tether deployment program: solve for the free parameters of a tether_planar scenario");
  cmd->add_option("scenario", args->scenario, "Scenario file (YAML, kind tether_planar, with a design section)")->required();
  cmd->add_option("--out", args->out_dir, "Output directory (default: results/<scenario name>)");
  cmd->callback([args, &action] {
    action = [args] {
      scenario::LoadedScenario s = scenario::load_scenario_file(args->scenario, scenario::builtin_registry());
      const auto* job = dynamic_cast<const scenario::TetherPlanarJob*>(s.job.get());
      if (!job) {
        throw scenario::ScenarioError(args->scenario + ": kind: expected tether_planar (the only kind `design` solves), got " +
                                      s.common.kind);
      }
      sim::DesignRequest request;
      try {
        request = scenario::design_request(*job);
      } catch (const std::invalid_argument& e) {
        throw scenario::ScenarioError(args->scenario + ": design: expected a design section, got none (" + e.what() + ")");
      }
      const sim::DesignResult result = sim::design_program(request);
      const std::filesystem::path dir = args->out_dir.empty() ? scenario::default_out_dir(s.common) : args->out_dir;
      std::filesystem::create_directories(dir);
      const std::filesystem::path yaml = dir / (s.common.name + "_designed.yaml");
      const std::filesystem::path report = dir / "design_report.json";
      write_text(yaml, scenario::designed_scenario_yaml(*job, result));
      write_text(report, scenario::design_report_json(*job, result).dump(2) + "\n");
      for (const auto& c : result.changes) {
        std::cout << "  " << c.name << ": " << c.before << " -> " << c.after << "\n";
      }
      std::cout << "  method: " << result.method << ", " << result.simulations << " runs\n";
      if (!result.feasible) {
        std::cerr << args->scenario << ": " << result.message << " (report in " << report.string() << ")\n";
        return 3;  // kExitRunFailed
      }
      std::cout << "ok: " << result.message << "\n  -> " << yaml.string() << ", " << report.string() << "\n";
      return 0;  // kExitOk
    };
  });
}

}  // namespace kosmodyn::cli
