#include "kosmodyn/models/environment/spherical_harmonic_field.hpp"

#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "kosmodyn/models/environment/wmm_data.hpp"

namespace kosmodyn::models::environment {

namespace {

constexpr int kMaxDegree = 30;

/// S_n^m = sqrt((2 - delta_m0) (n - m)! / (n + m)!) by k = n (n + 1) / 2 + m, up to kMaxDegree.
const std::vector<double>& schmidt_factors() {
  static const std::vector<double> S = [] {
    std::vector<double> v(GaussCoefficients::index(kMaxDegree, kMaxDegree) + 1);
    for (int n = 0; n <= kMaxDegree; ++n) {
      double ratio = 1.0;  // (n - m)! / (n + m)!
      for (int m = 0; m <= n; ++m) {
        if (m > 0) ratio /= (n - m + 1.0) * (n + m);
        v[GaussCoefficients::index(n, m)] = std::sqrt((m == 0 ? 1.0 : 2.0) * ratio);
      }
    }
    return v;
  }();
  return S;
}

/// "2024-11-13T03:00:00.000Z" -> decimal year (the WMM's convention: day of year / days in year).
double decimal_year_of_iso(const std::string& iso, const std::string& source, const char* key) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0.0;
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &s) != 6 || mo < 1 || mo > 12 || d < 1 ||
      d > 31)
    throw std::invalid_argument(source + ": " + key + ": expected an ISO 8601 UTC time, got '" + iso + "'");
  static constexpr int kCum[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int doy = kCum[mo - 1] + d + (leap && mo > 2 ? 1 : 0);  // 1-based
  const double day = (doy - 1) + (h + (mi + s / 60.0) / 60.0) / 24.0;
  return y + day / (leap ? 366.0 : 365.0);
}

std::vector<double> coefficient_array(const nlohmann::json& j, const char* key, std::size_t size, const std::string& source) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != size)
    throw std::invalid_argument(source + ": " + key + ": expected an array of " + std::to_string(size) + " numbers");
  std::vector<double> v;
  v.reserve(size);
  for (const auto& x : j[key]) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      throw std::invalid_argument(source + ": " + key + ": expected finite numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

}  // namespace

GaussCoefficients parse_wmm_json(std::string_view text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(source + ": not JSON (" + std::string(e.what()) + ")");
  }
  GaussCoefficients c;
  auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw std::invalid_argument(source + ": " + key + ": expected a number");
    return j[key].get<double>();
  };
  auto string = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) throw std::invalid_argument(source + ": " + key + ": expected a string");
    return j[key].get<std::string>();
  };
  c.name = string("name");
  c.epoch_year = number("epoch");
  const double n_max = number("n_max");
  if (!(n_max >= 1 && n_max <= kMaxDegree) || n_max != std::floor(n_max))
    throw std::invalid_argument(source + ": n_max: expected an integer from 1 to 30");
  c.n_max = static_cast<int>(n_max);
  const std::size_t size = GaussCoefficients::index(c.n_max, c.n_max) + 1;
  c.g_nT = coefficient_array(j, "main_field_coeff_g", size, source);
  c.h_nT = coefficient_array(j, "main_field_coeff_h", size, source);
  c.g_dot_nTpy = coefficient_array(j, "secular_var_coeff_g", size, source);
  c.h_dot_nTpy = coefficient_array(j, "secular_var_coeff_h", size, source);
  c.valid_from_year = decimal_year_of_iso(string("start_date"), source, "start_date");
  c.valid_to_year = decimal_year_of_iso(string("end_date"), source, "end_date");
  return c;
}

const GaussCoefficients& world_magnetic_model_for(double decimal_year) {
  // Parsed once, on first use (the embedded text is constant).
  static std::once_flag once;
  static std::vector<GaussCoefficients> models;
  static std::string load_error;
  std::call_once(once, [] {
    try {
      for (const auto& [text, name] : {std::pair{wmm_data::wmm_2025_json(), "embedded WMM-2025"},
                                       std::pair{wmm_data::wmm_2020_json(), "embedded WMM-2020"}}) {
        if (text.empty()) throw std::invalid_argument(std::string(name) + " is missing");
        models.push_back(parse_wmm_json(text, name));
      }
    } catch (const std::invalid_argument& e) {
      models.clear();
      load_error = e.what();
    }
  });
  if (models.empty())
    throw std::invalid_argument("field model wmm: this build has no World Magnetic Model coefficients (" + load_error +
                                "); run scripts/install-deps.sh (npm ci in data/geomag/) and build again");
  for (const auto& m : models)  // newest first
    if (decimal_year >= m.valid_from_year && decimal_year <= m.valid_to_year) return m;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "field model wmm: the date %.4f (decimal year) is outside the embedded models (WMM-2020 from %.4f, "
                "WMM-2025 to %.4f); the WMM is not extrapolated",
                decimal_year, models.back().valid_from_year, models.front().valid_to_year);
  throw std::invalid_argument(buf);
}

Eigen::Vector3d spherical_harmonic_field_E(const GaussCoefficients& c, const Eigen::Vector3d& r_E, double decimal_year) {
  const double r = r_E.norm();
  if (!(r > 0.0)) throw std::domain_error("spherical harmonic field at the Earth's centre");
  const double rho = std::hypot(r_E.x(), r_E.y());
  const double cos_t = r_E.z() / r, sin_t = rho / r;
  const double phi = std::atan2(r_E.y(), r_E.x());
  const double dt = decimal_year - c.epoch_year;
  const int N = c.n_max;
  if (N > kMaxDegree) throw std::invalid_argument("spherical harmonic field: degree above 30");

  // Unnormalised P_n^m(cos theta) (no Condon-Shortley phase) and dP_n^m/dtheta by the standard
  // recursions; the Schmidt factors S_n^m = sqrt((2 - delta_m0) (n - m)! / (n + m)!) are applied
  // in the sum. P and dP are (N + 2) x (N + 2): dP_n^m needs P_n^{m+1}. Fixed-size arrays and
  // cos/sin(m phi) by the angle-addition recurrence keep one evaluation allocation-free with two
  // trigonometric calls (docs/benchmarks.md, BM_WmmField).
  constexpr int kMax = kMaxDegree + 2;
  double P[kMax][kMax], dP[kMax][kMax];  // every entry read below is written first
  P[0][0] = 1.0;
  for (int m = 1; m <= N + 1; ++m) P[m][m] = (2.0 * m - 1.0) * sin_t * P[m - 1][m - 1];
  for (int m = 0; m <= N; ++m) {
    P[m + 1][m] = (2.0 * m + 1.0) * cos_t * P[m][m];
    for (int n = m + 2; n <= N; ++n) P[n][m] = ((2.0 * n - 1.0) * cos_t * P[n - 1][m] - (n + m - 1.0) * P[n - 2][m]) / (n - m);
  }
  // dP_n^m/dtheta = ((n + m)(n - m + 1) P_n^{m-1} - P_n^{m+1}) / 2, and -P_n^1 for m = 0.
  for (int n = 1; n <= N; ++n) {
    dP[n][0] = -P[n][1];
    for (int m = 1; m <= n; ++m) dP[n][m] = 0.5 * ((n + m) * (n - m + 1.0) * P[n][m - 1] - (m + 1 <= n ? P[n][m + 1] : 0.0));
  }
  double cos_m[kMax], sin_m[kMax];
  cos_m[0] = 1.0;
  sin_m[0] = 0.0;
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  for (int m = 1; m <= N; ++m) {
    cos_m[m] = cos_m[m - 1] * c1 - sin_m[m - 1] * s1;
    sin_m[m] = sin_m[m - 1] * c1 + cos_m[m - 1] * s1;
  }
  const std::vector<double>& S = schmidt_factors();

  double B_r = 0.0, B_t = 0.0, B_p = 0.0;
  const double ar = c.reference_radius_m / r;
  double ar_n2 = ar * ar;  // (a/r)^(n+2), from n = 1
  for (int n = 1; n <= N; ++n) {
    ar_n2 *= ar;
    for (int m = 0; m <= n; ++m) {
      const std::size_t k = GaussCoefficients::index(n, m);
      const double g = c.g_nT[k] + dt * c.g_dot_nTpy[k], h = c.h_nT[k] + dt * c.h_dot_nTpy[k];
      const double gc = g * cos_m[m] + h * sin_m[m];
      const double Pn = S[k] * P[n][m], dPn = S[k] * dP[n][m];
      B_r += ar_n2 * (n + 1.0) * gc * Pn;
      B_t -= ar_n2 * gc * dPn;
      // m P_n^m / sin(theta): P_n^m carries sin^m(theta), so at the pole only m = 1 stays, with
      // the limit dP_n^1/dtheta / cos(theta).
      const double P_over_sin = sin_t > 1e-12 ? Pn / sin_t : (m == 1 ? dPn / cos_t : 0.0);
      B_p -= ar_n2 * m * (-g * sin_m[m] + h * cos_m[m]) * P_over_sin;
    }
  }
  // Spherical components (r, theta, phi) to Earth-fixed Cartesian; nT to T.
  const Eigen::Vector3d e_r(sin_t * c1, sin_t * s1, cos_t), e_t(cos_t * c1, cos_t * s1, -sin_t), e_p(-s1, c1, 0.0);
  return 1e-9 * (B_r * e_r + B_t * e_t + B_p * e_p);
}

}  // namespace kosmodyn::models::environment
