// The kind rigid_body is a preset of the spacecraft assembly (scenario/rigid_body_scenario.cpp).
// (That the preset gave the same trajectory and signals as the hand-written RigidBodySystem for
// every feature of it was shown at commit 898a482; the old system was then retired. The physics
// tests of the kind run on the preset: test_rigid_body_dynamics.cpp, test_torque_free.cpp.)
#include <gtest/gtest.h>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn {
namespace {

TEST(RigidBodyPreset, TheKindRunsThroughTheAssembly) {
  const scenario::LoadedScenario ls = scenario::load_scenario_text(
      "name: t\nkind: rigid_body\nrun: {t_final: 1 s, output_interval: 0.1 s}\nbody: {principal_moments: [1, 2, 3]}\n"
      "rotors: [{name: w, axis: [0, 0, 1], axial_inertia: 0.01, speed: 10 rad/s}]\n",
      "t.yaml", scenario::builtin_registry());
  EXPECT_NE(dynamic_cast<const sim::spacecraft::SpacecraftSystem*>(&ls.job->system()), nullptr);
  EXPECT_EQ(ls.job->system().state_name(0), "body.q_BI[0]");
}

}  // namespace
}  // namespace kosmodyn
