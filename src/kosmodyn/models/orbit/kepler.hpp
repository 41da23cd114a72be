#pragma once
// Kepler's equation and the conversions between true, eccentric (or hyperbolic) and mean anomaly,
// for every conic: ellipse (0 <= e < 1), parabola (e = 1, Barker's equation) and hyperbola (e > 1).
//
// Written here rather than taken from a library because none of the installed ones (Boost, ERFA,
// Eigen) has a Kepler solver; the algorithm is a safeguarded Newton iteration whose bracket makes
// convergence certain for every e in [0, 1) and every mean anomaly.
namespace kosmodyn::models::orbit {

/// Elliptic Kepler equation M = E - e sin E. Returns E for mean anomaly M (any real, the result
/// has the same number of revolutions as M). Requires 0 <= e < 1, else std::invalid_argument.
/// Accuracy: |E - e sin E - M| <= 4 ulp of pi for every e < 1 (tested down to 1 - e = 1e-12).
double eccentric_from_mean_anomaly(double M_rad, double e);
/// Hyperbolic Kepler equation M = e sinh H - H (e > 1).
double hyperbolic_from_mean_anomaly(double M_rad, double e);
/// Barker's equation for the parabola: M = D + D^3 / 3 with D = tan(nu / 2) (closed form).
double parabolic_from_mean_anomaly(double M_rad);

double mean_from_eccentric_anomaly(double E_rad, double e);
double mean_from_hyperbolic_anomaly(double H, double e);

/// True anomaly from mean anomaly for any e >= 0. For e < 1 the result is continuous in M
/// (revolution count kept); for e >= 1 the result lies in (-pi, pi) (open orbit).
double true_from_mean_anomaly(double M_rad, double e);
/// Mean anomaly from true anomaly for any e >= 0. For e >= 1 requires 1 + e cos nu > 0
/// (a point on the real branch), else std::domain_error.
double mean_from_true_anomaly(double nu_rad, double e);

double eccentric_from_true_anomaly(double nu_rad, double e);   ///< e < 1, result in (-pi, pi]
double true_from_eccentric_anomaly(double E_rad, double e);    ///< e < 1, result in (-pi, pi]

}  // namespace kosmodyn::models::orbit
