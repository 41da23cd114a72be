// The orbit + attitude right-hand side (the orbit_attitude kind's preset of the spacecraft
// assembly) must not allocate (design.md, convention 10), with every disturbance and environment model on, both attitude representations and the held mode:
// counted with a replaced global operator new armed only around derivatives().
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/disturbances/surfaces.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "orbit_preset.hpp"


using namespace kosmodyn;
namespace env = kosmodyn::models::environment;
namespace orb = kosmodyn::models::orbit;

TEST(OrbitAttitudePreset, DerivativesDoNotAllocate) {
  for (int variant = 0; variant < 3; ++variant) {
    sim::OrbitAttitudeModel m;
    m.environment = env::make_environment(env::epoch_from_utc(2026, 3, 20, 0, 0, 0.0), orb::earth_modern());
    m.environment.eclipse = variant == 2 ? env::EclipseModel::Cylindrical : env::EclipseModel::Conical;
    const math::Mat3 J = models::InertiaTensor::from_moments_and_products(6000, 2000, 6500, 10, -20, 30).matrix();
    m.rigid = models::make_rigid_body_model(models::InertiaTensor(J));
    m.disturbance.I_B = J;
    m.disturbance.surface = models::disturbances::box_surface(math::Vec3(2, 2, 2), math::Vec3::Zero(), 0.1);
    m.disturbance.residual_dipole_B = math::Vec3(0.5, 0, 0);
    m.torques.gravity_gradient = m.torques.aerodynamic = m.torques.solar_pressure = m.torques.magnetic = true;
    m.surface_forces_on_orbit = true;
    if (variant == 1) m.attitude = models::AttitudeRepresentation::Dcm;
    if (variant == 2) m.held_C_BA = math::passive_rotation(3, 0.03);
    test::OrbitPreset sys(m);  // the orbit_attitude kind's preset of the spacecraft assembly
    const orb::CartesianState s = orb::state_from_elements(orb::circular_elements(6878e3, 0.9, 0.5, 0.3), m.environment.body.mu_m3_s2);
    const sim::Vector x = sys.initial_state_orbital(s, math::passive_rotation(3, 0.03), math::Vec3::Zero());
    sim::Vector xdot(x.size());
    g_allocations = 0;
    g_armed = true;
    for (int i = 0; i < 10; ++i) sys.derivatives(10.0 * i, x, xdot);
    g_armed = false;
    EXPECT_EQ(g_allocations.load(), 0) << "variant " << variant;
    EXPECT_TRUE(xdot.allFinite());
  }
  g_allocations = 0;
  g_armed = true;
  int* volatile p = new int(3);
  g_armed = false;
  delete p;
  EXPECT_EQ(g_allocations.load(), 1);  // the counter works
}
