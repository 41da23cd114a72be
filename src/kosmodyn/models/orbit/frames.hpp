#pragma once
// Orbital frames.
//
// Canonical orbital frame O of kosmodyn (the "RSW" / Hill frame of astrodynamics):
//   x_O = r_hat (radial, away from the Earth), z_O = h_hat = (r x v)/|r x v| (orbit normal),
//   y_O = z_O x x_O (transverse: in the orbit plane, in the direction of flight).
// Its angular velocity relative to the inertial frame is w_OI = (r x v)/r^2 along z_O for
// Keplerian motion (exact when the force is central; a perturbing force adds a small rotation
// about x_O that orbital_frame_rate_I accounts for when given the acceleration).
//
// The book uses the same name Ox0y0z0 for two different labellings of these directions
// (digest book_ch6_8 §0, book_ch2 §0); each has a named adapter:
//  * BookA ("F_orb-A", book ch. 1, 2 (§2.2-§2.8.1 up to Ex. 2.7), 4, 6): y0 radial (up),
//    x0 transverse (flight direction), z0 = -orbit normal, so omega0 is along -z0.
//  * BookB ("F_orb-B", book Ex. 2.8, Ex. 2.9, ch. 7): z0 radial, x0 transverse, y0 = +orbit
//    normal (binormal), so omega0 is along +y0.
// Matrices follow docs/conventions.md: C_XY takes Y components to X components.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kosmodyn::models::orbit {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// C_OI: rows are x_O, y_O, z_O in inertial components. Throws std::invalid_argument for r = 0
/// or r parallel to v.
Mat3 orbital_from_inertial(const Vec3& r_I, const Vec3& v_I);
/// Angular velocity of O relative to I, inertial components. With a_I (the total acceleration)
/// it is exact for any motion: w = h/r^2 along z_O plus (r (a . z_O)/|h|) along x_O.
Vec3 orbital_frame_rate_I(const Vec3& r_I, const Vec3& v_I);
Vec3 orbital_frame_rate_I(const Vec3& r_I, const Vec3& v_I, const Vec3& a_I);

/// Constant adapters from the canonical frame O to the book's frames.
Mat3 book_a_from_orbital();  ///< C_AO: (x0, y0, z0)_A = (y_O, x_O, -z_O)
Mat3 book_b_from_orbital();  ///< C_BO: (x0, y0, z0)_B = (y_O, z_O, x_O)
/// Convenience: C_AI = C_AO C_OI and C_BI = C_BO C_OI.
Mat3 book_a_from_inertial(const Vec3& r_I, const Vec3& v_I);
Mat3 book_b_from_inertial(const Vec3& r_I, const Vec3& v_I);

}  // namespace kosmodyn::models::orbit
