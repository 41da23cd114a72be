// The planar deployment right-hand side, event functions and outputs allocate nothing
// (design.md, convention 10): counted by a global operator new armed only around the calls.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "kosmodyn/sim/planar_deployment_system.hpp"


TEST(TetherNoAllocation, DerivativesEventsAndOutputsInEveryMode) {
  kosmodyn::sim::PlanarDeploymentConfig c;
  kosmodyn::sim::PlanarDeploymentSystem sys(c);
  kosmodyn::sim::Vector x = sys.initial_state();
  x[0] = 500.0;
  x[1] = 0.01;
  kosmodyn::sim::Vector xdot(6), g(sys.event_count()), y(sys.signals().size());
  for (int pass = 0; pass < 2; ++pass) {
    g_allocations = 0;
    g_armed = true;
    for (int i = 0; i < 100; ++i) {
      sys.derivatives(1.0, x, xdot);
      sys.event_functions(1.0, x, g);
      sys.outputs(1.0, x, y);
    }
    g_armed = false;
    EXPECT_EQ(g_allocations.load(), 0) << (pass == 0 ? "free reel" : "locked reel");
    // Second pass: the reel locked at t2 (arc 3).
    sys.handle_event(kosmodyn::sim::PlanarDeploymentSystem::kEventT1, 200.0, x);
    sys.handle_event(kosmodyn::sim::PlanarDeploymentSystem::kEventT2, 600.0, x);
    ASSERT_TRUE(sys.reel_locked());
  }
}
