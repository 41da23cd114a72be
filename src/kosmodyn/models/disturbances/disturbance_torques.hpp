#pragma once
// The total disturbance torque of book §2.8.4, M = M_g + M_a + M_c + M_m, with each component
// switchable, and the breakdown that shows which one dominates.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kosmodyn/models/disturbances/aerodynamic.hpp"
#include "kosmodyn/models/disturbances/surfaces.hpp"
#include "kosmodyn/models/environment/environment.hpp"

namespace kosmodyn::models::disturbances {

struct DisturbanceSwitches {
  bool gravity_gradient = true;
  bool aerodynamic = false;
  bool solar_pressure = false;
  bool magnetic = false;
};
environment::EnvironmentNeeds needs_of(const DisturbanceSwitches& on);

/// The spacecraft properties the disturbances need.
struct DisturbanceBody {
  Mat3 I_B = Mat3::Identity();       ///< full inertia tensor about the centre of mass [kg m^2]
  SurfaceModel surface;              ///< plates for aerodynamics and solar pressure
  double aero_coefficient = kBookAeroCoefficient;  ///< c (book §2.8.2)
  Vec3 residual_dipole_B = Vec3::Zero();  ///< P [A m^2] (book §2.8.3)
};
void validate(const DisturbanceBody& b);

struct DisturbanceBreakdown {
  Vec3 gravity_gradient_B = Vec3::Zero();
  Vec3 aerodynamic_B = Vec3::Zero();
  Vec3 solar_pressure_B = Vec3::Zero();
  Vec3 magnetic_B = Vec3::Zero();
  Vec3 total_B = Vec3::Zero();
  Vec3 aerodynamic_force_B = Vec3::Zero();
  Vec3 solar_pressure_force_B = Vec3::Zero();
};

/// C_BI: attitude (inertial -> body). env: the environment sampled at the same (t, r_I, v_I).
DisturbanceBreakdown disturbance_torques(const DisturbanceBody& body, const DisturbanceSwitches& on,
                                         const environment::EnvironmentModel& m,
                                         const environment::EnvironmentSample& env, const Vec3& r_I,
                                         const Mat3& C_BI);

}  // namespace kosmodyn::models::disturbances
