#pragma once
// Sun position and direction.
//  * sun_position_low_precision_I: the Astronomical Almanac's low-precision solar coordinates
//    (The Astronomical Almanac, section C "Low precision formulas for the Sun"; the same as
//    Vallado, Fundamentals of Astrodynamics, 4th ed., Algorithm 29): mean of date, about 0.01 deg
//    in 1950-2050; rotated to the GCRS by the IAU 2006 precession matrix held at the epoch.
//    Cheap: the one used inside right-hand sides.
//  * sun_position_erfa_I: ERFA's eraEpv00 (VSOP2000-fitted series, ~ 5e-9 AU in position),
//    geometric (no aberration, no light time), GCRS axes. The accurate reference for tests and
//    for one-off evaluations.
//  * The book's cone model (§7.2, eq. (2.26), frame F_orb-B): s = (sin i cos u, cos i, sin i sin u),
//    i the angle between the Sun line and the orbit binormal, u = omega0 t with t = 0 at sunrise
//    over the local horizon plane Ox0y0.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kosmodyn/models/environment/time.hpp"

namespace kosmodyn::models::environment {

inline constexpr double kAstronomicalUnit_m = 149597870700.0;  // IAU 2012 Resolution B2
inline constexpr double kSolarRadius_m = 695700.0e3;           // IAU 2015 Resolution B3 nominal
inline constexpr double kSpeedOfLight_m_s = 299792458.0;

/// Held for a scenario: the epoch and the precession matrix there.
struct SunEphemeris {
  Epoch epoch;
  Mat3 C_IM = Mat3::Identity();  ///< mean equator and equinox of date -> GCRS (transpose of eraPmat06 at the epoch)
};
SunEphemeris make_sun_ephemeris(const Epoch& epoch);

/// Geocentric Sun position, GCRS axes [m].
Vec3 sun_position_low_precision_I(const SunEphemeris& eph, double t_s);
Vec3 sun_position_erfa_I(const Epoch& epoch, double t_s);

/// Book eq. (2.26): unit vector to the Sun in the book's orbital frame F_orb-B.
Vec3 sun_direction_cone_book_b(double i_sun_binormal_rad, double u_rad);
/// The cone parameters (i, u) of the book model for a given Sun direction and orbit state:
/// i = angle between s and the orbit binormal (+h), u = atan2(s_z0, s_x0) in F_orb-B.
struct SunConeAngles {
  double i_rad = 0.0;
  double u_rad = 0.0;
};
SunConeAngles sun_cone_angles(const Vec3& s_I, const Vec3& r_I, const Vec3& v_I);

}  // namespace kosmodyn::models::environment
