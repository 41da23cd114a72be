// The implicit stage equation of one tether (sim/tether_stage.hpp), checked by substituting the
// solution back into its defining equations with the tension and the brake force computed
// independently (models::tether_tension_taut, control::deployer_brake_force).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/control/deployer_law.hpp"
#include "kosmodyn/models/tether_spatial.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/tether_stage.hpp"

#include <nlohmann/json.hpp>
#include <string>

using namespace kosmodyn;
using math::Vec3;

namespace {

// A 100 m tether of the paper's Table 2 (C = 7070 N, m_in = 0.2 kg, m = 20 kg, m_hub = 200 kg),
// 5 mm stretched, a stage of gamma = 0.03 s (h = 0.24 s with ARK4(3)7L's 0.1235).
sim::TetherStageProblem table2_problem() {
  sim::TetherStageProblem p;
  p.a_r = Vec3(101.0, 3.0, -0.2);
  p.a_v = Vec3(0.31, 0.05, 0.0);
  p.hub_attach_I = Vec3(2.0, 0.0, 0.0);
  p.sat_attach_I = Vec3::Zero();
  p.a_L = (p.a_r - p.hub_attach_I).norm() - 0.005;
  p.a_V = 0.30;
  p.gamma_s = 0.03;
  p.stiffness_N = 7070.0;
  p.reel_inertia_kg = 0.2;
  p.inv_reduced_mass_1pkg = 1.0 / 20.0 + 1.0 / 200.0;
  p.guess_r = p.a_r + p.gamma_s * p.a_v;
  p.guess_V = p.a_V;
  return p;
}

control::DeployerLawParams law() {
  control::DeployerLawParams d;  // feed-forward, K_l = 0.2, K_v = 7.8 (Table 2)
  return d;
}

control::NominalSample nominal() { return {99.0, 0.3, 1.2}; }

/// Max relative violation of the four stage equations by (r, v, L, V).
double violation(const sim::TetherStageProblem& p, const sim::TetherStageSolution& s) {
  const Vec3 dr = s.r + p.sat_attach_I - p.hub_attach_I;
  const double d = dr.norm();
  const double T = p.taut ? models::tether_tension_taut(p.stiffness_N, d, s.L) : 0.0;
  const Vec3 g = -p.inv_reduced_mass_1pkg * T * dr / d;
  double worst = (s.r - p.a_r - p.gamma_s * s.v).cwiseAbs().maxCoeff() / (1.0 + s.r.norm());
  worst = std::max(worst, (s.v - p.a_v - p.gamma_s * g).cwiseAbs().maxCoeff() / (1.0 + s.v.norm()));
  if (p.paying) {
    const double U = control::deployer_brake_force(law(), s.L, s.V, nominal());
    worst = std::max(worst, std::abs(s.L - p.a_L - p.gamma_s * s.V) / (1.0 + s.L));
    worst = std::max(worst, std::abs(s.V - p.a_V - p.gamma_s * (T - U) / p.reel_inertia_kg) / (1.0 + std::abs(s.V)));
  } else {
    worst = std::max(worst, std::abs(s.L - p.a_L) + std::abs(s.V - p.a_V));
  }
  return worst;
}

}  // namespace

TEST(TetherStage, TautPayingTetherSatisfiesTheStageEquations) {
  const auto p = table2_problem();
  const auto s = sim::solve_tether_stage(p, law(), nominal());
  ASSERT_TRUE(s.ok);
  EXPECT_LT(violation(p, s), 1e-12);
  // Quadratic convergence from the explicit predictor: a wrong Jacobian would need many more.
  EXPECT_LE(s.iterations, 4);
  // The reel is stiff here (m_in against K_v and C/L): the stage moves L_dot far from a_V.
  EXPECT_GT(std::abs(s.V - p.a_V), 1e-3);
}

TEST(TetherStage, ConvergesFromAPoorGuess) {
  auto p = table2_problem();
  p.guess_r = p.a_r + Vec3(0.3, -0.2, 0.1);
  p.guess_V = 2.0;
  const auto s = sim::solve_tether_stage(p, law(), nominal());
  ASSERT_TRUE(s.ok);
  EXPECT_LT(violation(p, s), 1e-12);
  const auto s0 = sim::solve_tether_stage(table2_problem(), law(), nominal());
  EXPECT_LT((s.r - s0.r).norm(), 1e-9);
  EXPECT_NEAR(s.V, s0.V, 1e-9);
}

TEST(TetherStage, ShortTetherAtOneCentimetre) {
  // Separation: 1 cm, C / L = 7e5 N/m, the stiffest case of the run.
  auto p = table2_problem();
  p.a_r = Vec3(2.011, 0.0, 0.0);
  p.a_v = Vec3(0.1, 0.02, 0.0);
  p.a_L = 0.0109;
  p.a_V = 0.1;
  p.guess_r = p.a_r + p.gamma_s * p.a_v;
  p.guess_V = p.a_V;
  const auto s = sim::solve_tether_stage(p, law(), nominal());
  ASSERT_TRUE(s.ok);
  // At C / L = 7e5 N/m one ulp of r moves T by 3e-10 N, i.e. R_V by ~1.5e-12 of its scale, and
  // full Newton steps alternate between two such neighbours; the solver then corrects V alone
  // (r fixed), which takes the violation to 6.2e-14 (session 8's solver took its last step
  // without evaluating it and left 1.6e-12, held to 1e-11 then). Held to the contract, 1e-12.
  EXPECT_LT(violation(p, s), 1e-12);
  EXPECT_GT(s.L, 0.0);
}

TEST(TetherStage, SlackTetherAndHeldReelAreExplicit) {
  auto p = table2_problem();
  p.taut = false;
  p.paying = false;
  const auto s = sim::solve_tether_stage(p, law(), nominal());
  ASSERT_TRUE(s.ok);
  // No tension, no reel motion: r = a_r + gamma a_v, v = a_v, L and V unchanged.
  EXPECT_LT((s.r - (p.a_r + p.gamma_s * p.a_v)).norm(), 1e-13);
  EXPECT_LT((s.v - p.a_v).norm(), 1e-15);
  EXPECT_EQ(s.L, p.a_L);
  EXPECT_EQ(s.V, p.a_V);
}

TEST(TetherStage, BrakeClampedAtItsMinimum) {
  // A brake commanding less than min_brake holds at min_brake (no slope): still solved.
  auto p = table2_problem();
  control::DeployerLawParams d = law();
  d.min_brake_N = 50.0;
  const auto s = sim::solve_tether_stage(p, d, nominal());
  ASSERT_TRUE(s.ok);
  const Vec3 dr = s.r - p.hub_attach_I;
  const double T = models::tether_tension_taut(p.stiffness_N, dr.norm(), s.L);
  EXPECT_NEAR(s.V, p.a_V + p.gamma_s * (T - 50.0) / p.reel_inertia_kg, 1e-12 * (1.0 + std::abs(s.V)));
}

namespace {
std::string source_dir() {
  std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

/// Satellite 1's relative position and tether 1's unstretched length at every 10 s grid time.
class GridSamples final : public sim::Observer {
 public:
  explicit GridSamples(models::SpatialLayout layout) : layout_(std::move(layout)) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason != sim::OutputReason::Grid) return;
    const auto& o = layout_.sat[0];
    rows.push_back({t, models::load3(x.data() + o.r), x[static_cast<Eigen::Index>(o.L)]});
  }
  struct Row {
    double t;
    Vec3 r_SH_I;
    double L;
  };
  std::vector<Row> rows;

 private:
  models::SpatialLayout layout_;
};

struct Fig5Run {
  nlohmann::json row;
  std::vector<GridSamples::Row> grid;
};

Fig5Run fig5(const std::string& method, double rtol) {
  auto c = scenario::load_tether_spatial_campaign(source_dir() + "/scenarios/paper/fig5.yaml");
  c.common.integrator.method = method;
  c.common.integrator.rtol = rtol;
  c.common.integrator.atol = rtol / 10.0;
  c.common.run.output_interval_s = 10.0;
  GridSamples samples(models::make_spatial_layout(scenario::compile_tether_spatial(c.spec).model));
  Fig5Run out;
  out.row = scenario::run_tether_spatial_once(c, 0, {&samples});
  out.grid = samples.rows;
  return out;
}
}  // namespace

// The whole Fig. 5 deployment with imex-dop853 and dop853 at rtol 1e-8 against dop853 at rtol
// 1e-11 (the reference), on the 10 s grid: the satellite's position and the tether length,
// i.e. the global error each integrator delivers at the scenario's tolerance.
TEST(TetherStage, ImexFig5AgreesWithTheExplicitReference) {
  const Fig5Run ref = fig5("dop853", 1e-11);
  const Fig5Run imex = fig5("imex-dop853", 1e-8);
  const Fig5Run expl = fig5("dop853", 1e-8);
  ASSERT_TRUE(ref.row["success"].get<bool>());
  ASSERT_TRUE(imex.row["success"].get<bool>());
  ASSERT_EQ(imex.grid.size(), ref.grid.size());
  ASSERT_EQ(expl.grid.size(), ref.grid.size());
  auto worst = [&](const Fig5Run& run, double& dr, double& dL) {
    dr = dL = 0.0;
    for (std::size_t i = 0; i < ref.grid.size(); ++i) {
      EXPECT_EQ(run.grid[i].t, ref.grid[i].t);
      dr = std::max(dr, (run.grid[i].r_SH_I - ref.grid[i].r_SH_I).norm());
      dL = std::max(dL, std::abs(run.grid[i].L - ref.grid[i].L));
    }
  };
  double dr_imex, dL_imex, dr_expl, dL_expl;
  worst(imex, dr_imex, dL_imex);
  worst(expl, dr_expl, dL_expl);
  std::printf("  global error on the 10 s grid: imex-dop853 |dr| %.2e m, |dL| %.2e m; dop853 %.2e m, %.2e m\n", dr_imex,
              dL_imex, dr_expl, dL_expl);
  // Measured: imex-dop853 3.3e-4 m and 2.5e-6 m (3e-7 of the 1 km formation; its order-4
  // pair with a 3rd-order estimate keeps the local, not the global, error at rtol), dop853
  // 1.1e-5 m and 1.7e-9 m. Held to 1e-3 m (1e-6 of the 1 km formation).
  EXPECT_LT(dr_imex, 1e-3);
  EXPECT_LT(dL_imex, 1e-5);
  EXPECT_LT(dr_expl, 1e-4);
  const auto& a = ref.row["metrics"];
  const auto& b = imex.row["metrics"];
  for (const char* key : {"final_length_error_m", "final_symmetry_error_rad", "final_spin_rate_radps"}) {
    std::printf("  %s: imex-dop853 %.12g, reference %.12g, difference %.2e\n", key, b[key].get<double>(),
                a[key].get<double>(), b[key].get<double>() - a[key].get<double>());
    EXPECT_NEAR(b[key].get<double>(), a[key].get<double>(), 1e-7) << key;
  }
  // and with far fewer right-hand sides than dop853 at the same rtol (docs/benchmarks.md)
  EXPECT_LT(b["rhs_evaluations"].get<double>(), 0.5 * expl.row["metrics"]["rhs_evaluations"].get<double>());
}

// The closed-form error filter equals the derivative of the stage solve: (I - gamma J_I)^-1 err
// against [z(a + eps err) - z(a)] / eps on the Table 2 tether (a paying reel, taut).
TEST(TetherStage, ClosedFormFilterIsTheStageSolvesDerivative) {
  const auto p = table2_problem();
  const auto z = sim::solve_tether_stage(p, law(), nominal());
  ASSERT_TRUE(z.ok);
  const sim::TetherRowsError err{Vec3(2e-9, -1e-9, 5e-10), Vec3(1e-8, 3e-9, -2e-9), 4e-9, 3e-8};
  // The filter at the solved point.
  auto at = p;
  at.a_r = z.r;
  at.a_L = z.L;
  at.a_V = z.V;
  const auto e = sim::filter_tether_error(at, law(), nominal(), err);
  // The stage solve's response to a = (a_r, a_v, a_L, a_V) + eps err.
  const double eps = 1e3;  // err ~1e-8: a perturbation of ~1e-5, well inside the linear range
  auto q = p;
  q.a_r += eps * err.r;
  q.a_v += eps * err.v;
  q.a_L += eps * err.L;
  q.a_V += eps * err.V;
  q.guess_r = z.r;
  q.guess_V = z.V;
  const auto z2 = sim::solve_tether_stage(q, law(), nominal());
  ASSERT_TRUE(z2.ok);
  const Vec3 dr = (z2.r - z.r) / eps, dv = (z2.v - z.v) / eps;
  const double dL = (z2.L - z.L) / eps, dV = (z2.V - z.V) / eps;
  EXPECT_LT((e.r - dr).norm(), 1e-3 * dr.norm());
  EXPECT_LT((e.v - dv).norm(), 1e-3 * dv.norm());
  EXPECT_NEAR(e.L, dL, 1e-3 * std::abs(dL));
  EXPECT_NEAR(e.V, dV, 1e-3 * std::abs(dV));
  // and the filter does change the stiff rows (the reel is stiff here)
  EXPECT_GT(std::abs(e.V - err.V), 0.1 * std::abs(err.V));
}
