#include "kosmodyn/models/disturbances/disturbance_torques.hpp"

#include <stdexcept>

#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/disturbances/magnetic.hpp"
#include "kosmodyn/models/disturbances/solar_pressure.hpp"

namespace kosmodyn::models::disturbances {

environment::EnvironmentNeeds needs_of(const DisturbanceSwitches& on) {
  environment::EnvironmentNeeds n;
  n.atmosphere = on.aerodynamic;
  n.sun = on.solar_pressure;
  n.field = on.magnetic;
  return n;
}

void validate(const DisturbanceBody& b) {
  if (!b.I_B.allFinite() || (b.I_B - b.I_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * b.I_B.cwiseAbs().maxCoeff())
    throw std::invalid_argument("inertia tensor must be finite and symmetric");
  validate(b.surface);
  if (!(b.aero_coefficient >= 0.0)) throw std::invalid_argument("aerodynamic coefficient c must be >= 0");
  if (!b.residual_dipole_B.allFinite()) throw std::invalid_argument("residual dipole must be finite");
}

DisturbanceBreakdown disturbance_torques(const DisturbanceBody& body, const DisturbanceSwitches& on,
                                         const environment::EnvironmentModel& m,
                                         const environment::EnvironmentSample& env, const Vec3& r_I,
                                         const Mat3& C_BI) {
  DisturbanceBreakdown d;
  if (on.gravity_gradient) d.gravity_gradient_B = gravity_gradient_torque_B(m.body.mu_m3_s2, C_BI * r_I, body.I_B);
  if (on.aerodynamic) {
    const ForceTorque ft = aerodynamic_force_torque_B(body.surface, C_BI * env.v_rel_I, env.density_kg_m3, body.aero_coefficient);
    d.aerodynamic_B = ft.torque_B;
    d.aerodynamic_force_B = ft.force_B;
  }
  if (on.solar_pressure) {
    const ForceTorque ft = solar_pressure_force_torque_B(body.surface, C_BI * env.s_I, env.solar_pressure_Pa);
    d.solar_pressure_B = ft.torque_B;
    d.solar_pressure_force_B = ft.force_B;
  }
  if (on.magnetic) d.magnetic_B = magnetic_torque_B(body.residual_dipole_B, C_BI * env.B_I);
  d.total_B = d.gravity_gradient_B + d.aerodynamic_B + d.solar_pressure_B + d.magnetic_B;
  return d;
}

}  // namespace kosmodyn::models::disturbances
