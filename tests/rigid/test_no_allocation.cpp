// The right-hand side must not allocate (design.md, conventions 10): counted with a replaced
// global operator new that is armed only around derivatives().
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"


namespace km = kosmodyn::models;
namespace ks = kosmodyn::sim;
namespace mth = kosmodyn::math;

// The counter sees every way of allocating (issue 19): an Eigen dynamic vector allocates with
// malloc, not operator new, and the operator-new-only counter missed it.
TEST(AllocationCounter, SeesMallocEigenAndNew) {
  const auto count = [](auto&& f) {
    g_allocations = 0;
    g_armed = true;
    f();
    g_armed = false;
    return g_allocations.load();
  };
  EXPECT_EQ(count([] {
              Eigen::VectorXd v(16);
              v.setZero();
              EXPECT_EQ(v.sum(), 0.0);
            }),
            1);
  // through a volatile pointer: a malloc/free pair with nothing between may be optimised away
  // (clang does so at -O1 where malloc is not replaced: the sanitizer build)
  EXPECT_EQ(count([] {
              void* volatile p = std::malloc(24);
              std::free(p);
            }),
            1);
  EXPECT_EQ(count([] {
              void* volatile p = std::calloc(3, 8);
              std::free(p);
            }),
            1);
  EXPECT_EQ(count([] { delete new int(3); }), 1);
  EXPECT_EQ(count([] { delete[] new double[5]; }), 1);
  EXPECT_EQ(count([] {
              Eigen::Vector3d a(1, 2, 3);
              EXPECT_EQ(a.sum(), 6.0);
            }),
            0);
}

TEST(RigidBodyPreset, DerivativesDoNotAllocate) {
  for (auto rep : {km::AttitudeRepresentation::Quaternion, km::AttitudeRepresentation::Dcm}) {
    for (auto drive : {km::RotorDrive::ConstantSpeed, km::RotorDrive::MotorTorque}) {
      ks::RigidBodySystemConfig c;
      c.J_B = km::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11);
      c.attitude = rep;
      c.rotors = {{"w1", km::Vec3::UnitX(), 0.05}, {"w2", km::Vec3(0, 1, 1), 0.05}};
      c.rotor_drive = drive;
      if (drive == km::RotorDrive::MotorTorque) c.motor_torque_Nm = {0.01, -0.02};
      c.torque_I_Nm = km::Vec3(1e-3, 0, 0);
      // the rigid_body kind's preset of the assembly (held-speed or fixed-command wheels, no orbit)
      c.renormalize_period_s = 0.5;
      ks::spacecraft::SpacecraftSystem preset(kosmodyn::scenario::rigid_body_preset_model(c, {10.0, -5.0}));
      ks::Vector xp = preset.initial_state({}, mth::quat_from_axis_angle(km::Vec3(1, 2, 3), 0.4), km::Vec3(0.1, 0.2, 0.3));
      ks::Vector xpdot(xp.size()), g(static_cast<Eigen::Index>(preset.event_count()) + 1);
      preset.on_sample(0, 0, 0.0, xp);
      g_allocations = 0;
      g_armed = true;
      for (int i = 1; i < 10; ++i) {
        preset.derivatives(0.0, xp, xpdot);
        preset.event_functions(0.0, xp, g);
        preset.on_sample(0, i, 0.5 * i, xp);
      }
      g_armed = false;
      EXPECT_EQ(g_allocations.load(), 0) << "preset " << km::to_string(rep);
      EXPECT_TRUE(xpdot.allFinite());
    }
  }
  // The counter works: an allocation while armed is seen.
  g_allocations = 0;
  g_armed = true;
  int* volatile p = new int(3);  // volatile: the new/delete pair must not be elided
  g_armed = false;
  delete p;
  EXPECT_EQ(g_allocations.load(), 1);
}
