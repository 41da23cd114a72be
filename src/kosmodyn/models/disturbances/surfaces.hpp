#pragma once
// Flat plates of the spacecraft surface, shared by the aerodynamic and the solar-pressure models
// (book §2.8.2 and §2.8.3 integrate over surface elements dS with outer normal n; a plate is
// one such element of finite area, its force acting at its centre).
// Assumptions: single-sided plates (a closed body is a set of outward plates, e.g. a box = 6);
// no shadowing of one plate by another (exact for convex bodies).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace kosmodyn::models::disturbances {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Plate {
  std::string name;
  Vec3 normal_B = Vec3::UnitX();   ///< outer unit normal, body axes
  double area_m2 = 0.0;
  Vec3 centre_B = Vec3::Zero();    ///< centre of the plate (its centre of pressure), body axes [m],
                                   ///< measured from the same origin as SurfaceModel::cm_B
  double specular_reflectivity = 0.0;  ///< book's epsilon (§2.8.3): 0 absorbing, 1 mirror
};

struct SurfaceModel {
  std::vector<Plate> plates;
  Vec3 cm_B = Vec3::Zero();  ///< centre of mass in the same geometry axes [m]: torques are about it
};
/// Throws std::invalid_argument naming the plate (non-unit normal, negative area, epsilon outside [0, 1]).
void validate(const SurfaceModel& s);

/// Rectangular box of edge lengths (along x, y, z) centred on `centre_B`: six outward plates.
SurfaceModel box_surface(const Vec3& edges_m, const Vec3& centre_B, double specular_reflectivity);

struct ForceTorque {
  Vec3 force_B = Vec3::Zero();   ///< [N]
  Vec3 torque_B = Vec3::Zero();  ///< about the centre of mass [N m]
};

}  // namespace kosmodyn::models::disturbances
