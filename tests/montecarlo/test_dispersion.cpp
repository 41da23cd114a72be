// Dispersions of a tether_spatial campaign: reproducible per run index, in bounds, applied to
// the right parameters; an invalid dispersed case is an "error" row, not a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kosmodyn/scenario/dispersion.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

using namespace kosmodyn;

namespace {
scenario::TetherSpatialCampaign campaign() {
  return scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5_montecarlo.yaml");
}
}  // namespace

TEST(Dispersion, SameIndexSameDrawsOtherIndexOtherDraws) {
  const auto c = campaign();
  ASSERT_EQ(c.mc.dispersions.size(), 8u);
  auto s1 = c.spec, s2 = c.spec, s3 = c.spec;
  const auto d1 = scenario::apply_dispersions(c.mc, 3, s1);
  const auto d2 = scenario::apply_dispersions(c.mc, 3, s2);
  const auto d3 = scenario::apply_dispersions(c.mc, 4, s3);
  EXPECT_EQ(d1.dump(), d2.dump());
  EXPECT_NE(d1.dump(), d3.dump());
  // Per-satellite draws are recorded per satellite; the truncated scale stays in [0.7, 1.3] x 0.1 m/s.
  for (int k = 1; k <= 3; ++k) {
    const double v = d1["separation.speed#" + std::to_string(k)].get<double>();
    EXPECT_GE(v, 0.07);
    EXPECT_LE(v, 0.13);
  }
  // The drawn omega0 is the nominal plus the draw, and it is what the compiled case uses.
  const auto w = d1["separation.omega0"];
  const auto cs = scenario::compile_tether_spatial(s1);
  EXPECT_DOUBLE_EQ(cs.ic.w0_B.x(), w[0].get<double>());
  EXPECT_NEAR(cs.ic.w0_B.z(), 0.1, 0.05);  // sigma 0.005: 10 sigma
  // The uniform CM offset stays inside its box and moves the attachments.
  const auto off = d1["hub.cm_offset"];
  EXPECT_GT(off[0].get<double>(), 0.2 - 0.05);
  EXPECT_LT(off[0].get<double>(), 0.2 + 0.05);
  EXPECT_NEAR(cs.model.satellites[0].hub_attach_B.x(), 2.0 - off[0].get<double>(), 1e-15);
}

TEST(Dispersion, MomentsOverManyRuns) {
  // satellites.thrust: normal, scale, sigma 0.03 per satellite: over 2000 runs x 3 satellites
  // the mean factor is 1 within 5 sigma / sqrt(n) = 0.0019 and the sd is 0.03 within 5 %.
  const auto c = campaign();
  double s = 0, s2 = 0;
  int n = 0;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    auto spec = c.spec;
    const auto d = scenario::apply_dispersions(c.mc, i, spec);
    for (int k = 1; k <= 3; ++k) {
      const double f = d["satellites.thrust#" + std::to_string(k)].get<double>() / 2.0;
      s += f;
      s2 += f * f;
      ++n;
    }
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.0019);
  EXPECT_NEAR(sd, 0.03, 0.0015);
}

TEST(Dispersion, InvalidDispersedCaseIsAnErrorRow) {
  auto c = campaign();
  scenario::DispersionSpec d;
  d.parameter = "satellites.mass";
  d.distribution = "uniform";
  d.mode = "set";
  d.width = 1;
  d.low = {-2.0};
  d.high = {-1.0};  // a negative mass: the compiled case is refused
  c.mc.dispersions = {d};
  const auto row = scenario::run_tether_spatial_once(c, 0);
  EXPECT_EQ(row["status"], "error");
  EXPECT_FALSE(row["success"].get<bool>());
  EXPECT_NE(row["reason"].get<std::string>().find("mass"), std::string::npos) << row.dump();
}

// The deployers track the program planned from the design values, whatever a run disperses:
// fig5_montecarlo disperses the hub inertia (from which the planar program is computed), and a
// dispersed run's program is still the undispersed one. Built from the dispersed spec instead,
// the program would differ (the check that the dispersion matters).
TEST(Dispersion, RunsTrackTheUndispersedProgram) {
  const auto c = campaign();
  ASSERT_TRUE(c.nominal_program);
  auto p = scenario::prepare_tether_spatial_run(c, 3);
  const auto& sys = dynamic_cast<const sim::SpatialFormationSystem&>(p.job->system());
  const auto& planned = *c.nominal_program;
  // Shared, not copied: the run's system reads the campaign's program itself.
  EXPECT_EQ(&sys.program(), c.nominal_program.get());
  EXPECT_EQ(sys.program().schedule().t2_s, planned.schedule().t2_s);
  EXPECT_EQ(sys.program().schedule().t_end_s, planned.schedule().t_end_s);
  for (double t : {10.0, 300.0, 1000.0}) EXPECT_EQ(sys.program().at(t).l_m, planned.at(t).l_m) << t;
  auto spec = c.spec;
  (void)scenario::apply_dispersions(c.mc, 3, spec);
  EXPECT_NE(spec.hub.inertia_kgm2.z(), c.spec.hub.inertia_kgm2.z());
  // fig5_montecarlo plans with the design hub (nominal.hub_inertia: 320, issue 18 §2): even a
  // program compiled from the dispersed spec is the planned one ...
  ASSERT_TRUE(spec.nominal.hub_inertia_kgm2.has_value());
  EXPECT_EQ(scenario::compile_tether_spatial(spec).program->schedule().t_end_s, planned.schedule().t_end_s);
  // ... while one planned from the dispersed hub itself would differ (the dispersion matters)
  spec.nominal.hub_inertia_kgm2.reset();
  const auto from_dispersed = *scenario::compile_tether_spatial(spec).program;
  EXPECT_NE(from_dispersed.schedule().t_end_s, planned.schedule().t_end_s);
}

TEST(Dispersion, RunCountHasAnUpperBound) {
  // 2e9 runs would allocate one row each until bad_alloc: refused at load with the key.
  const auto node = scenario::Node::load_string("montecarlo:\n  runs: 2000000000\n", "m.yaml").child("montecarlo");
  try {
    scenario::read_montecarlo(node, {});
    ADD_FAILURE() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "m.yaml:2: montecarlo.runs: expected an integer in [1, 1e+06], got \"2000000000\"");
  }
  const auto ok = scenario::Node::load_string("montecarlo:\n  runs: 1000000\n", "m.yaml").child("montecarlo");
  EXPECT_EQ(scenario::read_montecarlo(ok, {}).runs, scenario::kMaxCampaignRuns);
}
