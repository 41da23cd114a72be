#include "kosmodyn/models/disturbances/gravity_gradient.hpp"

#include <cmath>

namespace kosmodyn::models::disturbances {

Vec3 gravity_gradient_torque_B(double mu, const Vec3& r_B, const Mat3& I_B) {
  const double r = r_B.norm();
  const Vec3 e = r_B / r;
  return (3.0 * mu / (r * r * r)) * e.cross(I_B * e);  // book eq. (2.19)
}

}  // namespace kosmodyn::models::disturbances
