#pragma once
// Accelerations of the centre of mass: the central field (book §8.1, eq. (8.3), g = -mu r / r^3)
// and the J2 zonal term of the Earth's oblateness (book §8.2 names the oblateness as the main
// perturbation; the formula is the standard gradient of the J2 potential, e.g. Vallado,
// Fundamentals of Astrodynamics, 4th ed., eq. 8-30), and the matching potentials so that the
// energy of a J2 orbit is an invariant that tests can check.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kosmodyn/models/orbit/central_body.hpp"

namespace kosmodyn::models::orbit {

using Vec3 = Eigen::Vector3d;

/// -mu r / r^3 [m/s^2]. r must be non-zero (the caller checks; see gravity_domain_ok).
Vec3 two_body_acceleration(const Vec3& r_I, double mu_m3_s2);
/// J2 perturbing acceleration; pole_I is the unit vector of the body's rotation axis in the
/// inertial frame (z of the inertial frame for an equatorial frame of date).
/// a = -(3/2) J2 mu R^2 / r^5 [ (1 - 5 z^2/r^2) r + 2 z k ],  z = r . k.
Vec3 j2_acceleration(const Vec3& r_I, const CentralBody& body, const Vec3& pole_I = Vec3::UnitZ());

/// Potential energy per unit mass of the central field, -mu / r [J/kg].
double two_body_potential(const Vec3& r_I, double mu_m3_s2);
/// J2 part of the potential energy per unit mass: mu J2 R^2 (3 z^2/r^2 - 1) / (2 r^3) [J/kg].
double j2_potential(const Vec3& r_I, const CentralBody& body, const Vec3& pole_I = Vec3::UnitZ());

}  // namespace kosmodyn::models::orbit
