#include "kosmodyn/models/disturbances/aerodynamic.hpp"

#include <cmath>

namespace kosmodyn::models::disturbances {

ForceTorque aerodynamic_force_torque_B(const SurfaceModel& s, const Vec3& v_rel_B, double rho, double c) {
  ForceTorque out;
  const double V = v_rel_B.norm();
  if (!(V > 0.0) || !(rho > 0.0)) return out;
  const Vec3 V_hat = v_rel_B / V;
  const double q = 0.5 * rho * V * V;  // book §2.8.2: q = rho V^2 / 2
  for (const Plate& p : s.plates) {
    const double cos_gamma = p.normal_B.dot(V_hat);
    if (cos_gamma <= 0.0) continue;  // leeward plate
    const Vec3 dF = (-c * q * cos_gamma * p.area_m2) * V_hat;  // book §2.8.2: dF_a = -c q cos(gamma) dS V/V
    out.force_B += dF;
    out.torque_B += (p.centre_B - s.cm_B).cross(dF);
  }
  return out;
}

double aerodynamic_torque_small_angle(double c, double x_cp, double S, double q, double alpha) {
  return c * x_cp * S * q * alpha;  // book §2.8.2: M_a = M_a^alpha alpha, M_a^alpha = c x_cp S q
}

}  // namespace kosmodyn::models::disturbances
