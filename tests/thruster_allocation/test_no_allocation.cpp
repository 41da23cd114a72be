// The per-call functions do not allocate (design.md convention 10): allocate_thrusts (both stages),
// allocate_pure_couples, relay_pair_thrusts and pwm_on_times, on the Fig. 3.1 layout and a projected command. The
// counter replaces malloc and operator new, so it is included in this one file only.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "kosmodyn/control/thruster_allocation.hpp"

namespace kosmodyn::control {
namespace {

TEST(ThrusterAllocationNoAlloc, PerCallFunctionsDoNotAllocate) {
  const auto L = models::actuators::fig31_layout(10.0, 2.0, 1.5, 1.0);
  const auto p6 = make_allocation_problem(L.thrusters, Vec3(0.1, -0.05, 0.2), AllocationAxes::TorqueAndForce);
  const auto p3 = make_allocation_problem(L.thrusters, Vec3(0.1, -0.05, 0.2), AllocationAxes::Torque);
  const auto table = make_pure_couple_table(L.thrusters, L.pairs);
  PwmParams prm;
  prm.period_s = 0.1;
  prm.min_on_time_s = 0.01;
  PwmCarry carry = pwm_initial_carry(12);
  double sink = 0.0;
  g_allocations = 0;
  g_armed = true;
  for (int k = 0; k < 200; ++k) {
    const Vec3 M(3.0 * std::sin(0.1 * k), 40.0 * std::cos(0.07 * k), 2.0);  // y saturates at times
    const auto a = allocate_thrusts(p6, M, Vec3::Zero());
    const auto b = allocate_thrusts(p3, M);
    const auto c = allocate_pure_couples(table, M);
    const ThrustVector relay = relay_pair_thrusts(table, Eigen::Vector3i(k % 3 - 1, 1, -1));
    sink += relay.sum();
    const auto pw = pwm_on_times(prm, a.thrust_N, p6.max_thrust_N, carry);
    carry = pw.carry;
    sink += a.thrust_N.sum() + b.thrust_N.sum() + c.thrust_N.sum() + pw.on_time_s.sum();
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace kosmodyn::control
