#pragma once
// One rigid spacecraft on its orbit, as the model the spacecraft assembly (sim/spacecraft/) and
// the orbit_attitude preset (scenario/orbit_scenario.cpp) take: the centre of mass (r_I, v_I,
// two-body + optional J2, and optionally the aerodynamic and solar-pressure forces) and the
// attitude (q_BI, w_B, full inertia tensor), with the switchable disturbance torques of book
// §2.8 (gravity gradient, aerodynamic, solar pressure, magnetic).
//
// State blocks (StateLayout): "sc.r_I" [m], "sc.v_I" [m/s], "sc.q_BI" (or "sc.C_BI"), "sc.w_B" [rad/s].
// (The hand-written OrbitAttitudeSystem that first integrated this model was retired once the
// assembly's preset was shown equal to it; docs/validation.md.)
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/models/disturbances/disturbance_torques.hpp"
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"
#include "kosmodyn/models/environment/environment.hpp"
#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/rigid_body.hpp"
#include "kosmodyn/sim/state_layout.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct OrbitAttitudeModel {
  models::environment::EnvironmentModel environment;  ///< constants, epoch, Sun, air, field
  bool j2 = true;                                     ///< J2 in the orbit (environment.body.j2)
  models::RigidBodyModel rigid;                       ///< inertia J_B about the centre of mass
  models::disturbances::DisturbanceBody disturbance;  ///< I_B must equal rigid.J_B (checked)
  models::disturbances::DisturbanceSwitches torques;  ///< which torques act
  double mass_kg = 1000.0;                            ///< for the surface forces and the energy
  bool surface_forces_on_orbit = false;               ///< aerodynamic + solar-pressure forces move the orbit
  models::AttitudeRepresentation attitude = models::AttitudeRepresentation::Quaternion;
  /// Ideal stabilisation: when set, the body is held at this attitude C_BA relative to the
  /// book's orbital frame F_orb-A (turning with it) and only the orbit is integrated; the
  /// torques are those an attitude controller must reject (book §2.8: disturbances size the
  /// actuators). The state then has only the blocks "sc.r_I" and "sc.v_I".
  std::optional<math::Mat3> held_C_BA;
};
/// Throws std::invalid_argument for an inconsistent model.
void validate(const OrbitAttitudeModel& m);

/// Where the blocks of one spacecraft are in the state vector (from its StateLayout).
struct OrbitAttitudeBlocks {
  FixedBlock<3> r_I, v_I, w_B;  ///< w_B unused when the attitude is held
  Block attitude;               ///< size 0 when the attitude is held
};

/// Steps 2-4 of the pipeline for a body at (t, r_I, v_I) with attitude C_BI: the environment
/// sample (only what the switched-on torques and forces need, and none at all when nothing needs
/// one: env keeps its defaults, altitude 0), the disturbance torques and the acceleration of the
/// centre of mass. Used by the spacecraft assembly (sim/spacecraft/) and the orbit_attitude
/// scenario's monitor.
// inline: it sits in the right-hand side
inline void orbit_environment_and_forces(const OrbitAttitudeModel& m, double t, const math::Vec3& r_I, const math::Vec3& v_I, const math::Mat3& C_BI,
                                  models::environment::EnvironmentSample& sample, models::disturbances::DisturbanceBreakdown& torque, math::Vec3& a_I) {
  const models::disturbances::DisturbanceSwitches& on = m.torques;
  const models::orbit::CentralBody& b = m.environment.body;
  if (on.gravity_gradient && !on.aerodynamic && !on.solar_pressure && !on.magnetic && !m.surface_forces_on_orbit) {
    // The gravity gradient alone, without the general sum and with no environment sample (it sits
    // in every right-hand side): |r| once for the torque and the two-body pull (|C_BI r_I| = |r_I|
    // for the orthonormal C_BI of a quaternion state). The other fields of `torque` and `sample`
    // are left as they are (zero and the defaults for a caller that never set them); the ground
    // is watched by the "sc.ground" event, not by the sample's altitude.
    const double r2 = r_I.squaredNorm();
    const double mu_over_r3 = b.mu_m3_s2 / (r2 * std::sqrt(r2));
    const math::Vec3 r_B = C_BI * r_I;
    torque.gravity_gradient_B = (3.0 * mu_over_r3 / r2) * r_B.cross(m.disturbance.I_B * r_B);  // book §2.8.1
    torque.total_B = torque.gravity_gradient_B;
    a_I = -mu_over_r3 * r_I;  // book §8.1 [8.1-c]
    if (m.j2) a_I += models::orbit::j2_acceleration(r_I, b, m.environment.earth.pole_I);
    return;
  }
  models::environment::EnvironmentNeeds needs = models::disturbances::needs_of(m.torques);
  if (m.surface_forces_on_orbit) {
    needs.atmosphere = needs.atmosphere || m.torques.aerodynamic;
    needs.sun = needs.sun || m.torques.solar_pressure;
  }
  // With nothing to sample the sample, and its altitude, is skipped.
  if (needs.atmosphere || needs.sun || needs.field) sample = models::environment::sample_environment(m.environment, needs, t, r_I, v_I);
  torque = models::disturbances::disturbance_torques(m.disturbance, m.torques, m.environment, sample, r_I, C_BI);
  a_I = models::orbit::two_body_acceleration(r_I, b.mu_m3_s2);
  if (m.j2) a_I += models::orbit::j2_acceleration(r_I, b, m.environment.earth.pole_I);
  if (m.surface_forces_on_orbit) a_I += C_BI.transpose() * (torque.aerodynamic_force_B + torque.solar_pressure_force_B) / m.mass_kg;
}

}  // namespace kosmodyn::sim
