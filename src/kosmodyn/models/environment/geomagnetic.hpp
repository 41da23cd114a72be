#pragma once
// Geomagnetic field: the tilted dipole of book §6.2.2 and the book's closed form (6.1).
//
// Dipole (book [6.2-a]..[6.2-f], vector form in digest book_ch6_8 §1.5):
//   B(r) = (P3 / r^3) [ m_hat - 3 (m_hat . r_hat) r_hat ],
// with m_hat the unit vector of the book's axis Oy_m (towards the NORTH geomagnetic pole; the
// physical dipole moment points the other way, so in the northern hemisphere B points down and
// north), and P3 = mu0 m / (4 pi) in T m^3.
// Defaults: P3 from the book's equatorial surface field B0 = 0.31e-4 T at r = 6370 km (§6.2.2),
// tilt 11.5 deg (§6.2.2). The book gives no longitude of the pole; the default -72.68 deg is the
// IGRF-13 (2020) geomagnetic north pole (80.65 N, 72.68 W).
// The dipole is fixed in the Earth-fixed frame E (time.hpp) and turns with the Earth.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kosmodyn::models::environment {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct DipoleField {
  double P3_T_m3 = 0.31e-4 * 6370.0e3 * 6370.0e3 * 6370.0e3;  ///< book §6.2.2: B0 r^3 = 8.0127e15 T m^3
  double tilt_rad = 11.5 * 3.14159265358979323846 / 180.0;    ///< book §6.2.2: about 11.5 deg
  double pole_longitude_rad = -72.68 * 3.14159265358979323846 / 180.0;  ///< IGRF-13 2020 (not in the book)
};
void validate(const DipoleField& f);

/// m_hat (book axis Oy_m) in Earth-fixed components.
Vec3 dipole_axis_E(const DipoleField& f);
/// The book's geomagnetic frame Ox_m y_m z_m (§6.2.2): y_m = m_hat, z_m along the intersection of
/// the geomagnetic and geographic equators (z_m = k x m_hat normalised, k the Earth's axis;
/// for zero tilt z_m = E's y axis rotated to the pole longitude + 90 deg), x_m = y_m x z_m.
/// Returns C_ME (E components -> geomagnetic components).
Mat3 geomagnetic_from_earth_fixed(const DipoleField& f);

/// Field at r (any frame, with the dipole axis given in the same frame) [T].
Vec3 dipole_field(const Vec3& r, const Vec3& m_hat, double P3_T_m3);
/// Field at r_I in inertial components, given C_EI at the current time [T].
Vec3 dipole_field_I(const DipoleField& f, const Mat3& C_EI, const Vec3& r_I);
/// Geomagnetic latitude theta: sin(theta) = m_hat . r_hat (book [6.2-a]).
double geomagnetic_latitude(const Vec3& r, const Vec3& m_hat);

/// Book eq. (6.1): the aligned dipole's field in the orbital frame F_orb-A (y0 radial,
/// z0 = -orbit normal) on a circular orbit, with B0 the equatorial field at the orbit radius,
/// i the inclination and u = omega0 t - alpha the argument of latitude:
///   B_x0 = B0 sin i cos u,  B_y0 = -2 B0 sin i sin u,  B_z0 = -B0 cos i.
Vec3 aligned_dipole_field_book_a(double B0_at_orbit_T, double i_rad, double u_rad);

}  // namespace kosmodyn::models::environment
