// nominal.source = planar (the default): the spatial deployers track the planar Lagrangian
// model's run of part 1 (sim::build_nominal_trajectory) on the same Table 1 data, and the
// spatial model without gravity follows it (issue 4: "the nominal program from part 1").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/planar_deployment_system.hpp"

using namespace kosmodyn;

namespace {

scenario::TetherSpatialSpec read_file(const std::string& name) {
  const auto root = scenario::Node::load_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/" + name)
                        .with_known_keys({"name", "description", "kind", "integrator", "run"});
  return scenario::tether_spatial_table().read(root);
}

// Largest |L - l|, |d - l| and stretch T L / C over [0, t2] (tether 1; the free case is
// 3-fold symmetric), with l the planar program evaluated independently of the system.
class Tracking final : public sim::Observer {
 public:
  Tracking(const sim::SpatialFormationSystem& s, const control::NominalTrajectory& planar, double t2, double C)
      : sys_(s), planar_(planar), t2_(t2), C_(C) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason) override {
    if (t > t2_) return;
    const auto ts = sys_.tether_state(x, 0);
    const double l = planar_.at(t).l_m;
    max_L = std::max(max_L, std::abs(ts.L - l));
    max_d = std::max(max_d, std::abs(ts.d - l));
    max_stretch = std::max(max_stretch, ts.tension * ts.L / C_);
  }
  double max_L = 0, max_d = 0, max_stretch = 0;

 private:
  const sim::SpatialFormationSystem& sys_;
  const control::NominalTrajectory& planar_;
  double t2_, C_;
};

sim::PlanarDeploymentConfig table1(double l0) {
  sim::PlanarDeploymentConfig c;  // defaults: paper Table 1 (k_theta = -100)
  c.initial.l0_m = l0;
  return c;
}

}  // namespace

TEST(NominalSource, DefaultIsThePlanarModelAndAlignedClosedFormStaysAvailable) {
  auto spec = read_file("spatial_nominal_free.yaml");
  EXPECT_EQ(spec.nominal.source, "planar");
  const auto planar = scenario::compile_tether_spatial(spec);
  EXPECT_NE(planar.program->source().find("planar"), std::string::npos);
  spec.nominal.source = "aligned_closed_form";
  const auto aligned = scenario::compile_tether_spatial(spec);
  EXPECT_NE(aligned.program->source().find("aligned"), std::string::npos);
  // The two programs differ only by the hub misalignment the planar run keeps (k_theta = -100:
  // l(t2) 1000.08 m planar vs 992.50 + (l0 = 0.01 m) aligned, docs/tether_planar.md) and t_end
  // (1713 vs 1703.5 s).
  EXPECT_NEAR(planar.program->at(600.0).l_m - aligned.program->at(600.0).l_m, 7.6, 0.5);
}

TEST(NominalSource, PlanarProgramIsThePlanarRunAtTheEndOfBraking) {
  // l(0) = 0.2 m as in fig3_nominal.yaml: the planar run ends braking at 1000.298 m
  // (docs/tether_planar.md, test_tether). The spatial program must be that run exactly.
  auto spec = read_file("spatial_nominal_free.yaml");
  spec.nominal.l0_m = 0.2;
  const auto c = scenario::compile_tether_spatial(spec);
  const auto r = sim::run_planar_deployment(table1(0.2), sim::default_planar_run_options(2500.0));
  ASSERT_TRUE(r.completed) << r.failure;
  const auto& sch = c.program->schedule();
  EXPECT_EQ(sch.t1_s, 200.0);
  EXPECT_NEAR(sch.t2_s, r.end_of_braking_time_s, 1e-9);
  EXPECT_NEAR(sch.t_end_s, r.t_end_s, 1e-6);
  EXPECT_NEAR(c.program->at(sch.t2_s).l_m, r.end_of_braking_length_m, 1e-6);
  EXPECT_NEAR(c.program->at(sch.t2_s).l_m, 1000.298, 1e-3);
  // Right-continuous at the arrest: l_dot jumps from the residual ~0.077 m/s to 0.
  EXPECT_EQ(c.program->at(sch.t2_s).l_dot_mps, 0.0);
  EXPECT_NEAR(c.program->at(sch.t2_s - 1e-9).l_dot_mps, r.end_of_braking_speed_mps, 1e-6);
  EXPECT_NEAR(c.program->spin_rate(sch.t_end_s + 100.0), 0.1, 1e-6);
}

TEST(NominalSource, FreeSpatialModelTracksThePlanarProgram) {
  const auto camp = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) +
                                                           "/scenarios/paper/spatial_nominal_free.yaml");
  ASSERT_EQ(camp.spec.nominal.source, "planar");
  // The reference: an independent planar run with the file's data (l0 = 0.01 m, Table 1).
  auto o = sim::default_planar_run_options(2500.0);
  const auto nr = sim::build_nominal_trajectory(table1(camp.spec.nominal.l0_m), o);
  auto p = scenario::prepare_tether_spatial_run(camp, 0);
  const double t2 = nr.result.end_of_braking_time_s;
  Tracking tr(p.job->formation(), nr.trajectory, t2, camp.spec.satellites.stiffness_N);
  const auto row = scenario::run_prepared(p, {&tr});
  EXPECT_TRUE(row["success"].get<bool>()) << row.dump();
  // Bounds (measured: max|L - l| 0.027 m, max|d - l| 0.188 m, max T L / C 0.197 m). The
  // largest tension up to t2 is the locked-reel reaction at t2, m (l + r) w^2 + F cos(phi) =
  // 20 * 1002 * 0.0042^2 + 1 = 1.35 N, i.e. a stretch T L / C = 1.35 * 1000 / 7070 = 0.19 m: the
  // distance d (the planar model's inextensible l) follows l within that stretch plus the reel
  // tracking error; the reel length L follows l to the deployer's tracking error alone.
  EXPECT_LT(tr.max_stretch, 0.25);
  EXPECT_LT(tr.max_L, 0.05);
  EXPECT_LT(tr.max_d, 0.25);
  EXPECT_LE(tr.max_d, tr.max_L + tr.max_stretch + 1e-9);
  std::printf("planar tracking: max|L-l| %.6f m, max|d-l| %.6f m, max TL/C %.6f m (t <= t2)\n", tr.max_L, tr.max_d,
              tr.max_stretch);
}
