#include "kosmodyn/models/disturbances/solar_pressure.hpp"

#include <cmath>

#include "kosmodyn/models/environment/sun.hpp"

namespace kosmodyn::models::disturbances {

double solar_pressure_at(double d, double E0) {
  const double k = environment::kAstronomicalUnit_m / d;
  return E0 * k * k / environment::kSpeedOfLight_m_s;  // book §2.8.3: p = E0 (R0/R)^2 / c
}

ForceTorque solar_pressure_force_torque_B(const SurfaceModel& s, const Vec3& s_B, double p) {
  ForceTorque out;
  if (!(p > 0.0)) return out;
  const Vec3 e = -s_B;  // direction of the rays
  for (const Plate& pl : s.plates) {
    const double cos_gamma = pl.normal_B.dot(s_B);
    if (cos_gamma <= 0.0) continue;  // plate faces away from the Sun
    const double eps = pl.specular_reflectivity;
    // book §2.8.3: dF_c = p cos(gamma) [(1 - eps) e - 2 eps cos(gamma) n] dS
    const Vec3 dF = (p * cos_gamma * pl.area_m2) * ((1.0 - eps) * e - 2.0 * eps * cos_gamma * pl.normal_B);
    out.force_B += dF;
    out.torque_B += (pl.centre_B - s.cm_B).cross(dF);
  }
  return out;
}

}  // namespace kosmodyn::models::disturbances
