#pragma once
// Geometry shared by the optical sensors: the Earth's angular radius (book (1.1), G3), occultation
// of a line of sight by the Earth, and the book's roll and pitch relative to the local vertical
// (book §1.5 L418, Fig. 1.13; digest G1, G2).
//
// Roll and pitch (book §1.5): starting with the body axes on the orbital axes (y0 radial outward,
// so -y points to the Earth at ideal orientation, L420), roll phi about body x, then pitch theta
// about the new z1. With the book's passive elementary matrices (math::passive_rotation) the body
// then sees the nadir (the unit vector to the Earth's centre) at
//   n_B = R3(theta) R1(phi) (0, -1, 0) = (-sin(theta) cos(phi), -cos(theta) cos(phi), sin(phi)),
// hence phi = asin(n_z), theta = atan2(-n_x, -n_y). An Earth sensor sees only the nadir direction:
// these are the angles of the yaw-free attitude that puts the nadir where it is measured (with a
// yaw psi, the Krylov phi and theta differ from them at second order, by terms in psi phi).
#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::sensors {

using math::Mat3;
using math::Vec3;

/// Book (1.1): beta = arcsin(R / (R + H)), the half-angle under which the Earth is seen [rad].
double earth_angular_radius(double earth_radius_m, double altitude_m);

/// Does the ray from the origin along unit `direction` meet the sphere of `radius` centred at
/// `centre` (same axes) in front of the origin? (An origin inside the sphere: always.)
bool ray_hits_sphere(const Vec3& direction, const Vec3& centre, double radius);

/// The Sun is hidden by the Earth (the spacecraft in the umbra of a point Sun): the line of sight
/// to the Sun (unit, body axes) meets the Earth's sphere; earth_B = Earth centre minus spacecraft
/// position, body axes [m]. The Sun's own radius (16') is neglected: no penumbra.
inline bool sun_occulted_by_earth(const Vec3& sun_B, const Vec3& earth_B, double earth_radius_m) {
  return ray_hits_sphere(sun_B, earth_B, earth_radius_m);
}

/// Angle between two non-zero vectors [rad], accurate at small and large angles (atan2 form).
double angle_between(const Vec3& a, const Vec3& b);

struct RollPitch {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};
/// The book's roll and pitch from the nadir in body axes (any length), see above.
RollPitch roll_pitch_from_nadir_B(const Vec3& n_B);
/// The nadir in body axes of the attitude (phi, theta) with zero yaw (unit).
Vec3 nadir_B_from_roll_pitch(double roll_rad, double pitch_rad);

/// The unit direction (sensor axes) at angle rho = |(x, y)| off the boresight +z and azimuth
/// atan2(y, x) from +x: (sin rho cos psi, sin rho sin psi, cos rho), the inverse of the azimuthal
/// equidistant projection that the scanning sensors' offsets live in.
Vec3 direction_from_boresight_offset(double x_rad, double y_rad);

/// An Earth sensor's mounting with its boresight (sensor z) on body -y, the book's Earth-pointing
/// axis (L420), sensor x on body x and sensor y on body z (rows: the sensor axes in body axes).
Mat3 nadir_pointing_mounting();

}  // namespace kosmodyn::models::sensors
