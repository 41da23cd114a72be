#pragma once
// Aerodynamic force and torque in free-molecular flow, book §2.8.2:
//   q = rho V^2 / 2,  dF_a = -c q cos(gamma) dS V_hat,  M_a = sum r x dF_a,
// with V the velocity of the surface relative to the atmosphere, gamma the angle between the outer
// normal n and V (only windward plates, cos(gamma) = n . V_hat > 0, contribute; digest book_ch2 §5
// item 30), and c = 2 for the absolutely inelastic impact the book adopts ([85]).
// The centre of pressure of each plate is its centre; the torque is about the centre of mass, so
// a centre-of-pressure offset is the plates' geometry relative to SurfaceModel::cm_B.
#include "kosmodyn/models/disturbances/surfaces.hpp"

namespace kosmodyn::models::disturbances {

inline constexpr double kBookAeroCoefficient = 2.0;  // book §2.8.2: c = 2, inelastic impact

/// v_rel_B: velocity of the spacecraft relative to the atmosphere, body axes [m/s].
ForceTorque aerodynamic_force_torque_B(const SurfaceModel& surface, const Vec3& v_rel_B, double density_kg_m3,
                                       double c = kBookAeroCoefficient);

/// The book's small-angle model of an axisymmetric body (§2.8.2): M = c x_cp S q alpha, x_cp the
/// distance from the centre of mass to the centre of pressure (> 0 ahead: unstable), S the
/// reference area, q the dynamic pressure, alpha the angle of attack [rad].
double aerodynamic_torque_small_angle(double c, double x_cp_m, double area_m2, double q_Pa, double alpha_rad);

}  // namespace kosmodyn::models::disturbances
