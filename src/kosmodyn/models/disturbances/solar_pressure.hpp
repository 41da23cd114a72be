#pragma once
// Solar radiation pressure force and torque, book §2.8.3:
//   p = E0 (R0/R)^2 / c,
//   dF = p cos(gamma) [ (1 - eps) e - 2 eps cos(gamma) n ] dS,   M_c = sum r x dF,
// with e = -s the direction of the rays (s the unit vector to the Sun), n the outer normal,
// cos(gamma) = n . s (lit plates only; digest book_ch2 §5 item 31), eps the specular fraction
// (0 absorbing, 1 mirror). The pressure is multiplied by the illumination fraction (eclipse).
#include "kosmodyn/models/disturbances/surfaces.hpp"

namespace kosmodyn::models::disturbances {

/// Total solar irradiance at 1 au: 1361 W/m^2 (Kopp & Lean 2011); the book quotes only the
/// pressure P = 4.5e-6 N/m^2 (Ex. 2.9, [14]), which is 1361/c = 4.54e-6 N/m^2.
inline constexpr double kSolarIrradiance1AU_W_m2 = 1361.0;

/// p = E0 (1 au / d)^2 / c [N/m^2] at distance d [m] from the Sun.
double solar_pressure_at(double sun_distance_m, double irradiance_1au_W_m2 = kSolarIrradiance1AU_W_m2);

/// s_B: unit vector from the spacecraft to the Sun, body axes. pressure_Pa already includes the
/// illumination fraction.
ForceTorque solar_pressure_force_torque_B(const SurfaceModel& surface, const Vec3& s_B, double pressure_Pa);

}  // namespace kosmodyn::models::disturbances
