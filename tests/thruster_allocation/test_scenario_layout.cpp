// The Fig. 3.1 preset against the twelve thrusters that scenarios/acs/jet_three_axis_hold.yaml
// writes out by hand (L1 = 2 m, L2 = 1.6 m, L3 = 1.2 m, P = 0.5 N): same names, positions,
// directions and thrusts, and each scenario thruster fires on the relay sign of its pair.
#include <gtest/gtest.h>

#include <string>

#include "kosmodyn/control/thruster_allocation.hpp"
#include "kosmodyn/scenario/spacecraft_scenario.hpp"

namespace kosmodyn::control {
namespace {

TEST(Fig31Scenario, PresetEqualsTheHandWrittenThreeAxisHoldScenario) {
  const auto setup =
      scenario::load_spacecraft_file(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/jet_three_axis_hold.yaml");
  const auto& jets = setup.model.thrusters;
  const auto L = models::actuators::fig31_layout(0.5, 2.0, 1.6, 1.2);
  ASSERT_EQ(jets.size(), L.thrusters.size());
  for (std::size_t i = 0; i < jets.size(); ++i) {
    const auto& s = jets[i].params;
    const auto& p = L.thrusters[i];
    EXPECT_EQ(s.name, p.name);
    EXPECT_NEAR((s.position_B - p.position_B).norm(), 0.0, 1e-15) << p.name;
    EXPECT_NEAR((jets[i].nominal_direction_B - p.direction_B).norm(), 0.0, 1e-15) << p.name;
    EXPECT_NEAR(jets[i].nominal_thrust_N, p.thrust_N, 1e-15) << p.name;
  }
  // Each scenario thruster fires when its relay is of its pair's sign.
  for (const auto& pr : L.pairs) {
    EXPECT_EQ(jets[pr.first].fire_when, pr.sign) << L.thrusters[pr.first].name;
    EXPECT_EQ(jets[pr.second].fire_when, pr.sign) << L.thrusters[pr.second].name;
  }
}

}  // namespace
}  // namespace kosmodyn::control
