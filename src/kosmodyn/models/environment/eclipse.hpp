#pragma once
// Earth shadow.
//  * illumination_cylindrical: the book's model (§2.8.3, Ex. 2.9): a shadow cylinder of the
//    Earth's radius behind the Earth; returns 0 (shadow) or 1 (light).
//  * illumination_conical: umbra and penumbra of a spherical Sun and Earth; returns the visible
//    fraction of the solar disc, in [0, 1] (Montenbruck & Gill, Satellite Orbits, 2000, §3.4.2).
//  * eclipse_duration_book: the book's closed-form shadow time for a circular orbit (Ex. 2.9),
//    in the consistent reading of digest book_ch2 §5 item 33:
//    T_T = (T/pi) arccos( sqrt(1 - R^2/r^2) / sin i ), and no shadow if i < arccos(R/r), with i the
//    angle between the Sun line and the orbit binormal.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kosmodyn::models::environment {

using Vec3 = Eigen::Vector3d;

double illumination_cylindrical(const Vec3& r_I, const Vec3& r_sun_I, double earth_radius_m);
double illumination_conical(const Vec3& r_I, const Vec3& r_sun_I, double earth_radius_m, double sun_radius_m);
double eclipse_duration_book(double period_s, double earth_radius_m, double orbit_radius_m, double i_sun_binormal_rad);

}  // namespace kosmodyn::models::environment
