// The planar deployment right-hand side, event functions and outputs allocate nothing
// (design.md, convention 10): counted by a global operator new armed only around the calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "kosmodyn/sim/planar_deployment_system.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed.load()) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
