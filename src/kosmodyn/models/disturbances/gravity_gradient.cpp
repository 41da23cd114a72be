#include "kosmodyn/models/disturbances/gravity_gradient.hpp"

#include <cmath>

namespace kosmodyn::models::disturbances {

Vec3 gravity_gradient_torque_B(double mu, const Vec3& r_B, const Mat3& I_B) {
  // book eq. (2.19), 3 mu/r^3 e x (I e) with e = r/|r|, written as 3 mu/r^5 r x (I r): one
  // square root and one division
  const double r2 = r_B.squaredNorm();
  return (3.0 * mu / (r2 * r2 * std::sqrt(r2))) * r_B.cross(I_B * r_B);
}

}  // namespace kosmodyn::models::disturbances
