#pragma once
// Gravity-gradient torque, exact vector form of book §2.8.1 eq. (2.19):
//   M = -3 (mu / r0^3) (I e_r) x e_r = 3 (mu / r0^3) e_r x (I e_r),
// with e_r the unit geocentric radius vector in body axes and I the full inertia tensor (products
// of inertia carried with the minus sign, book §2.1). For a circular orbit mu/r0^3 = omega0^2
// (eq. (2.20)); the actual r0 is used here, so eccentric orbits are exact too.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace kosmodyn::models::disturbances {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// r_B: position of the centre of mass relative to the Earth's centre, body axes [m]. Written as
/// 3 mu/r^5 r x (I r) (one square root, one division); inline: it sits in every attitude RHS.
inline Vec3 gravity_gradient_torque_B(double mu, const Vec3& r_B, const Mat3& I_B) {
  const double r2 = r_B.squaredNorm();
  return (3.0 * mu / (r2 * r2 * std::sqrt(r2))) * r_B.cross(I_B * r_B);
}

}  // namespace kosmodyn::models::disturbances
