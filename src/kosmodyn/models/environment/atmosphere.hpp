#pragma once
// Atmospheric density with altitude.
//
// Model: the piecewise-exponential table of Vallado, Fundamentals of Astrodynamics and
// Applications (4th ed., 2013), Table 8-4 (after CIRA-72 / Wertz), rho(h) = rho0_k exp(-(h - h0_k)/H_k)
// in the band h0_k <= h < h0_{k+1}.
// Validity: 0 - 1000 km, a static mean atmosphere (no solar activity, no day/night bulge; the book
// §2.8.2 notes that above 140 km day and night differ "by tens of times", so expect errors of
// that order at a given time). Above 1000 km the last band is extrapolated (the density is then
// below 3e-15 kg/m^3 and aerodynamic torques are negligible, book §2.8.4); from 0 down to -100 km
// the sea-level value is returned (integrator trial steps near a ground event), deeper is an error.
// A scale factor lets a scenario bracket solar activity.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kosmodyn::models::environment {

using Vec3 = Eigen::Vector3d;

struct ExponentialAtmosphere {
  double scale = 1.0;  ///< multiplies the table density (e.g. 0.3 .. 3 to bracket solar activity)
};

/// Density [kg/m^3] at altitude [m] above the reference ellipsoid. Throws std::domain_error for
/// altitude < -100 km or non-finite.
double density_exponential(const ExponentialAtmosphere& model, double altitude_m);

/// Altitude above an ellipsoid of equatorial radius R and flattening f, to first order in f:
/// h = r - R (1 - f sin^2(phi)), with sin(phi) = r . pole / r (error O(f^2 R) ~ 70 m).
double altitude_above_ellipsoid(const Vec3& r_I, const Vec3& pole_I, double equatorial_radius_m, double flattening);

}  // namespace kosmodyn::models::environment
