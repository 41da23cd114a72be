#pragma once
// The main geomagnetic field as a spherical-harmonic expansion of its potential (the form of the
// World Magnetic Model and of IGRF; Chulliat et al., "The US/UK World Magnetic Model for
// 2025-2030: Technical Report", NOAA NCEI, eq. (1)-(7)):
//   V(r, theta, phi, t) = a sum_{n=1}^{N} (a / r)^(n+1) sum_{m=0}^{n}
//                         [g_n^m(t) cos(m phi) + h_n^m(t) sin(m phi)] P_n^m(cos theta),
//   g(t) = g(t0) + (t - t0) g_dot,   B = -grad V,
// with theta the geocentric colatitude, phi the longitude, a = 6371.2 km, and P_n^m the Schmidt
// semi-normalised associated Legendre functions (no Condon-Shortley phase). The book's field is
// its n = 1 term (the tilted dipole of book §6.2.2, geomagnetic.hpp).
//
// Written here, not taken from a library: Debian packages no geomagnetic-model library for C++,
// and the sum is 30 lines; NOAA's test values check it (tests/environment/test_wmm.cpp).
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace kosmodyn::models::environment {

/// Gauss coefficients of one model, in nT and nT/year, stored by k = n (n + 1) / 2 + m.
struct GaussCoefficients {
  std::string name;               ///< "WMM-2025"
  double epoch_year = 0.0;        ///< t0, decimal year
  double valid_from_year = 0.0;   ///< validity of the model (decimal years)
  double valid_to_year = 0.0;
  int n_max = 0;
  double reference_radius_m = 6371200.0;  ///< a (WMM and IGRF)
  std::vector<double> g_nT, h_nT, g_dot_nTpy, h_dot_nTpy;

  static std::size_t index(int n, int m) { return static_cast<std::size_t>(n * (n + 1) / 2 + m); }
};

/// Parses a model in the JSON layout of the npm package geomagnetism (keys main_field_coeff_g,
/// main_field_coeff_h, secular_var_coeff_g, secular_var_coeff_h, n_max, epoch, name,
/// start_date, end_date). Throws std::invalid_argument naming `source` and the key.
GaussCoefficients parse_wmm_json(std::string_view text, const std::string& source);

/// The embedded WMM whose validity contains the decimal year (WMM-2025 from 2024-11-13, else
/// WMM-2020 from 2019-12-10). Throws std::invalid_argument outside 2019-12-10 .. 2029-11-13 (the
/// model is not extrapolated) or when the build had no WMM data.
const GaussCoefficients& world_magnetic_model_for(double decimal_year);

/// Field [T] at r_E (Earth-fixed Cartesian, m, from the Earth's centre) at a decimal year, in
/// Earth-fixed components. Valid at the poles (the limit of the phi component is taken).
Eigen::Vector3d spherical_harmonic_field_E(const GaussCoefficients& c, const Eigen::Vector3d& r_E, double decimal_year);

}  // namespace kosmodyn::models::environment
