// The tether stage solver's contract (sim/tether_stage.hpp, docs/validation.md): every accepted
// stage solve leaves a residual of at most 1e-12 of its scale. Measured over a whole Fig. 5
// deployment with imex-dop853 at the benchmark's tolerances (rtol 1e-8, atol 1e-9), through the
// system's split_derivatives (the right-hand side itself, not the solver's own residual), so that
// a shortcut in the solver that skips a residual evaluation cannot hide its remainder
// (docs/benchmarks.md, "Issue 18 §5, the IMEX phase (session 10, imex10)").
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/spatial_formation_system.hpp"

using namespace kosmodyn;

namespace {
std::string repo_dir() {
  std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}
}  // namespace

TEST(TetherStageContract, EveryAcceptedStageSolveOfFig5MeetsTheResidualBound) {
  auto c = scenario::load_tether_spatial_campaign(repo_dir() + "/scenarios/paper/fig5.yaml");
  c.common.integrator.method = "imex-dop853";
  c.common.integrator.rtol = 1e-8;
  c.common.integrator.atol = 1e-9;
  c.common.run.output_interval_s = 10.0;
  auto run = scenario::prepare_tether_spatial_run(c, 0);
  run.job->formation().enable_stage_residual_check();
  const nlohmann::json row = scenario::run_prepared(run);
  ASSERT_TRUE(row["success"].get<bool>()) << row["reason"].get<std::string>();
  const auto& check = run.job->formation().stage_residual_check();
  std::printf("  %zu stage solves, largest relative residual %.3g\n", check.solves, check.max_relative_residual);
  // Every stage of every attempted IMEX step until t2 (~935 steps of 6 implicit stages, and the
  // rejected attempts): the check must have seen the whole IMEX phase, not a few solves.
  EXPECT_GT(check.solves, 5000u);
  // The solver's contract: a relative residual of 1e-12 (sim/tether_stage.hpp).
  EXPECT_LE(check.max_relative_residual, 1e-12);
}
