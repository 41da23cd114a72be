// The MEKF's steps do not allocate (design.md convention 10). The counter replaces the global
// operator new, so it is included in this one file of the executable only.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "kosmodyn/control/attitude_determination.hpp"

namespace {

using namespace kosmodyn;
using control::GyroNoiseModel;
using control::MekfState;
using math::Mat3;
using math::Vec3;

TEST(MekfAllocation, NoAllocationPerStep) {
  const GyroNoiseModel noise{3e-6, 3e-9};
  MekfState s = control::mekf_initialize(math::quat_identity(), Vec3::Zero(), 1e-3, 1e-5);
  const Mat3 C_SB = Mat3::Identity();
  g_allocations = 0;
  g_armed = true;
  for (int i = 0; i < 1000; ++i) {
    control::mekf_propagate(noise, s, Vec3(1e-3, 2e-3, -1e-3), 0.1);
    if (i % 10 == 0) {
      control::mekf_update_star_tracker(s, s.q_BI, C_SB, Vec3(1e-5, 1e-5, 1e-4));
      control::mekf_update_vector(s, Vec3(1, 0, 0), Vec3(0.9, 0.1, 0), 1e-3);
    }
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
