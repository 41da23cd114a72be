// The reel speed rows' absolute tolerance (issue 18 §5; docs/benchmarks.md, "Issue 18 §5, the
// deployment part"): atol(L_dot) = atol K_v / m_in, the length accuracy of the L rows carried
// over the brake's time constant m_in / K_v; every other row keeps its scale.
#include <gtest/gtest.h>

#include <string>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"
#include "kosmodyn/sim/spatial_formation_system.hpp"

using namespace kosmodyn;

namespace {

sim::Vector scale_of(scenario::TetherSpatialSpec spec) {
  const auto c = scenario::compile_tether_spatial(spec);
  sim::SpatialFormationSystem sys(c.model, c.program, c.deployers);
  sim::Vector s;
  sys.absolute_tolerance_scale(s);
  EXPECT_EQ(static_cast<std::size_t>(s.size()), sys.state_size());
  return s;
}

}  // namespace

TEST(ReelSpeedTolerance, Fig5ReelSpeedRowsCarryKvOverTheReelInertia) {
  const auto camp = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5.yaml");
  const auto c = scenario::compile_tether_spatial(camp.spec);
  const auto layout = models::make_spatial_layout(c.model);
  const sim::Vector s = scale_of(camp.spec);
  // Paper Table 2: K_v = 7.8 kg/s, m_in = 0.2 kg -> 39 (1/s, times 1 s).
  for (const auto& o : layout.sat) {
    EXPECT_NEAR(s[static_cast<Eigen::Index>(o.L_dot)], 7.8 / 0.2, 1e-12);
    EXPECT_EQ(s[static_cast<Eigen::Index>(o.L)], 1.0);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(s[static_cast<Eigen::Index>(o.r + j)], 1.0);
      EXPECT_EQ(s[static_cast<Eigen::Index>(o.v + j)], 1.0);
    }
  }
  // The hub's absolute position and velocity keep their 1e3 (tidal terms only); its rates keep 1
  // (docs/benchmarks.md: no physical case for a looser weight there), its attitude quaternion
  // 0.1 (a quaternion component carries half an attitude error, and fewer of them carry it:
  // SpatialFormationSystem::absolute_tolerance_scale).
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(s[static_cast<Eigen::Index>(layout.hub.r + j)], 1e3);
    EXPECT_EQ(s[static_cast<Eigen::Index>(layout.hub.v + j)], 1e3);
    EXPECT_EQ(s[static_cast<Eigen::Index>(layout.hub.w + j)], 1.0);
  }
  for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(s[static_cast<Eigen::Index>(layout.hub.q + j)], 0.1);
}

TEST(ReelSpeedTolerance, AWeakBrakeNeverTightensTheReelSpeedRows) {
  auto camp = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/fig5.yaml");
  const auto layout = models::make_spatial_layout(scenario::compile_tether_spatial(camp.spec).model);
  camp.spec.deployer.K_v = 0.1;  // K_v / m_in = 0.5 < 1: the common atol stays
  sim::Vector s = scale_of(camp.spec);
  for (const auto& o : layout.sat) EXPECT_EQ(s[static_cast<Eigen::Index>(o.L_dot)], 1.0);
  camp.spec.deployer.K_v = 0.0;  // no viscous term: nothing takes a speed error out
  s = scale_of(camp.spec);
  for (const auto& o : layout.sat) EXPECT_EQ(s[static_cast<Eigen::Index>(o.L_dot)], 1.0);
}
