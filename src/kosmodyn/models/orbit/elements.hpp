#pragma once
// Keplerian elements <-> inertial position and velocity, for every conic the book lists
// (book §8.1: circle, ellipse, parabola, hyperbola; §8.2: direct / retrograde, inclined, polar,
// equatorial), and the closed-form orbit quantities of book §8.1 ([8.1-e]..[8.1-i]).
//
// The elements are the book's set (§8.2): p (focal parameter, semi-latus rectum, so that the
// parabola is included), e, i, Omega (RAAN), omega (argument of perigee) and the true anomaly
// theta in place of the perigee time tau.
//
// Singular cases (the angles that are undefined there are fixed by convention, documented in
// docs/orbit_environment.md):
//  * circular (e < tol): omega = 0, the anomaly is the argument of latitude u (from the node);
//  * equatorial (sin i < tol): Omega = 0, the node line is the inertial x axis (vernal equinox),
//    so omega is the longitude of perigee (measured in the direction of motion);
//  * circular and equatorial: Omega = omega = 0, the anomaly is the true longitude.
// state_from_elements reads the same conventions, so round trips are exact in every case.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "kosmodyn/models/orbit/central_body.hpp"

namespace kosmodyn::models::orbit {

using Vec3 = Eigen::Vector3d;

struct KeplerianElements {
  double p_m = 0.0;        ///< focal parameter p = a (1 - e^2) [m], > 0 (book [8.1-h])
  double e = 0.0;          ///< eccentricity, >= 0
  double i_rad = 0.0;      ///< inclination in [0, pi]
  double raan_rad = 0.0;   ///< longitude of the ascending node Omega (arc vernal-equinox -> N)
  double argp_rad = 0.0;   ///< argument of perigee omega (arc N -> perigee)
  double nu_rad = 0.0;     ///< true anomaly theta (book [8.1-e]); see the singular cases above
};

struct CartesianState {
  Vec3 r_I = Vec3::Zero();  ///< position of the centre of mass, inertial axes [m]
  Vec3 v_I = Vec3::Zero();  ///< velocity, inertial axes [m/s]
};

enum class ConicType { Circular, Elliptic, Parabolic, Hyperbolic };
/// The book's classification by inclination (§8.2).
enum class InclinationClass { DirectEquatorial, DirectInclined, Polar, RetrogradeInclined, RetrogradeEquatorial };

struct ElementTolerances {
  double circular_e = 1e-11;     ///< e below this is treated as circular
  double equatorial_sin_i = 1e-11;  ///< sin i below this is treated as equatorial
  double parabolic_e = 1e-12;    ///< |e - 1| below this is treated as parabolic
};

/// Elements from the semi-major axis (a > 0 for e < 1, a < 0 for e > 1; the parabola needs p).
KeplerianElements elements_from_semi_major_axis(double a_m, double e, double i_rad, double raan_rad,
                                                double argp_rad, double nu_rad);
/// Circular orbit of radius r: e = 0, argument of latitude u.
KeplerianElements circular_elements(double radius_m, double i_rad, double raan_rad, double u_rad);

/// Throws std::invalid_argument with the offending element when the set is not a valid orbit
/// (p <= 0, e < 0, i outside [0, pi], non-finite, or a true anomaly off an open orbit).
void validate(const KeplerianElements& el);

CartesianState state_from_elements(const KeplerianElements& el, double mu_m3_s2);
/// Throws std::invalid_argument for r = 0, a zero or non-finite angular momentum (rectilinear
/// motion has no orbit plane).
KeplerianElements elements_from_state(const CartesianState& s, double mu_m3_s2,
                                      const ElementTolerances& tol = {});

ConicType conic_type(const KeplerianElements& el, const ElementTolerances& tol = {});
InclinationClass inclination_class(double i_rad, double tol_rad = 1e-9);
std::string to_string(ConicType t);
std::string to_string(InclinationClass c);

// ---- closed-form orbit quantities (book §8.1) --------------------------------------------
double semi_major_axis(const KeplerianElements& el);   ///< p / (1 - e^2); +inf for e = 1, < 0 for e > 1
double periapsis_radius(const KeplerianElements& el);  ///< r_P = p / (1 + e) = a (1 - e)  [8.1-h]
double apoapsis_radius(const KeplerianElements& el);   ///< r_a = p / (1 - e) = a (1 + e), e < 1  [8.1-h]
double radius_at(const KeplerianElements& el);         ///< r = p / (1 + e cos theta)  [8.1-e]
double period(const KeplerianElements& el, double mu_m3_s2);  ///< T = 2 pi sqrt(a^3/mu), e < 1  [8.1-i]
/// Mean motion: sqrt(mu/a^3) (ellipse), sqrt(mu/(-a)^3) (hyperbola), 2 sqrt(mu/p^3) (parabola,
/// for Barker's M = D + D^3/3).
double mean_motion(const KeplerianElements& el, double mu_m3_s2);
double specific_energy(const CartesianState& s, double mu_m3_s2);  ///< v^2/2 - mu/r [J/kg]
Vec3 specific_angular_momentum(const CartesianState& s);           ///< r x v [m^2/s] (book (8.5))
double circular_speed(double radius_m, double mu_m3_s2);           ///< V1 = sqrt(mu/r)  [8.1-f]
double escape_speed(double radius_m, double mu_m3_s2);             ///< V2 = sqrt(2 mu/r)  [8.1-f]
/// Orbital rate of a circular orbit, omega0 = sqrt(mu/r^3) (book eq. (2.20)).
double circular_orbit_rate(double radius_m, double mu_m3_s2);

/// Two-body propagation: the elements after dt (the anomaly advanced through Kepler's equation).
KeplerianElements propagate_two_body(const KeplerianElements& el, double mu_m3_s2, double dt_s);

// ---- J2 secular rates (first order in J2; e.g. Vallado, Fundamentals of Astrodynamics, 4th ed.,
// eqs. 9-41) and sun-synchronous inclination ------------------------------------------------
struct J2SecularRates {
  double raan_dot_rad_s = 0.0;  ///< nodal regression dOmega/dt
  double argp_dot_rad_s = 0.0;  ///< apsidal rotation domega/dt
  double mean_anomaly_dot_rad_s = 0.0;  ///< n + dM0/dt
};
/// Closed-form secular rates for an ellipse (e < 1).
J2SecularRates j2_secular_rates(const KeplerianElements& el, const CentralBody& body);
/// Rate of the mean Sun's right ascension: 2 pi per tropical year (365.2421897 d).
double sun_synchronous_nodal_rate_rad_s();
/// Inclination at which dOmega/dt equals sun_synchronous_nodal_rate_rad_s() for the given a, e.
/// Throws std::domain_error when no such inclination exists (orbit too high).
double sun_synchronous_inclination(double a_m, double e, const CentralBody& body);

}  // namespace kosmodyn::models::orbit
