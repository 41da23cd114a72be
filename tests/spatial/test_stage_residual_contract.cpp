// The tether stage solver's contract (sim/tether_stage.hpp, docs/validation.md): every accepted
// stage solve leaves a residual of at most 1e-12 of its scale. Measured over a whole Fig. 5
// deployment with imex-dop853 at the benchmark's tolerances (rtol 1e-8, atol 1e-9), through the
// solver's residual function evaluated afresh at each returned solution (so that a shortcut that
// accepts a step without evaluating its residual shows its remainder) and through the system's
// split_derivatives (docs/benchmarks.md, "Issue 18 §5, the IMEX phase (session 10, imex10)").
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
  std::printf("  %zu stage solves; largest relative residual: the solver's %.6g, through the right-hand side %.6g\n",
              check.solves, check.max_relative_residual, check.max_rhs_relative_residual);
  // Every stage of every attempted IMEX step until t2 (~935 steps of 6 implicit stages, and the
  // rejected attempts): the check must have seen the whole IMEX phase, not a few solves.
  EXPECT_GT(check.solves, 5000u);
  // The solver's contract (sim/tether_stage.hpp): 1e-12 of the scale, evaluated afresh at each
  // returned solution. Session 8's shortcut (a last Newton step without its residual) gave 2.1e-12.
  EXPECT_LE(check.max_relative_residual, 1e-12);
  // The same equation through the right-hand side, which forms the tether's vector in its own
  // order of operations: at 1 cm, C / L = 7e5 N/m turns one ulp of d (4e-16 m at the 2 m
  // attachment) into 3e-10 N, i.e. ~1.5e-12 of R_V's scale (ShortTetherAtOneCentimetre), so this
  // one is held to 1e-11: the rounding of two evaluations, far below what a skipped residual left
  // in session 8 (up to 5e-7 with a 1e-5 threshold).
  EXPECT_LE(check.max_rhs_relative_residual, 1e-11);
}
