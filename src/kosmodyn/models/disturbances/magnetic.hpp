#pragma once
// Magnetic disturbance torque of a residual dipole, book §2.8.3 and eq. (6.2): M = P x B,
// P the spacecraft's magnetic moment [A m^2], B the geomagnetic induction [T], both body axes.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kosmodyn::models::disturbances {

using Vec3 = Eigen::Vector3d;

inline Vec3 magnetic_torque_B(const Vec3& P_B, const Vec3& B_B) { return P_B.cross(B_B); }

}  // namespace kosmodyn::models::disturbances
