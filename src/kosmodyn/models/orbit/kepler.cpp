#include "kosmodyn/models/orbit/kepler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::orbit {
namespace {

void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) {
    std::ostringstream os;
    os << what << " must be finite, got " << x;
    throw std::invalid_argument(os.str());
  }
}

/// Newton's method safeguarded by a bracket [lo, hi] on which f is increasing with
/// f(lo) <= 0 <= f(hi): a step that leaves the bracket is replaced by bisection, so the
/// iteration cannot diverge, whatever the eccentricity.
template <class F, class DF>
double safeguarded_newton(F f, DF df, double lo, double hi, double x) {
  for (int it = 0; it < 200; ++it) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    if (fx < 0.0) lo = x; else hi = x;
    const double d = df(x);
    double x_new = (d > 0.0) ? x - fx / d : 0.5 * (lo + hi);
    if (!(x_new > lo && x_new < hi)) x_new = 0.5 * (lo + hi);
    const double step = std::abs(x_new - x);
    x = x_new;
    if (step <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)) ||
        hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)))
      return x;
  }
  return x;
}

}  // namespace

double eccentric_from_mean_anomaly(double M, double e) {
  require_finite(M, "mean anomaly");
  if (!(e >= 0.0 && e < 1.0)) {
    std::ostringstream os;
    os << "elliptic Kepler equation needs 0 <= e < 1, got e = " << e;
    throw std::invalid_argument(os.str());
  }
  // Reduce to [0, pi] using periodicity and the odd symmetry of E - e sin E.
  const double k = std::round(M / math::kTwoPi);
  double m = M - k * math::kTwoPi;  // in [-pi, pi]
  const double sign = (m < 0.0) ? -1.0 : 1.0;
  m = std::abs(m);
  if (m == 0.0) return k * math::kTwoPi;
  auto f = [&](double E) { return E - e * std::sin(E) - m; };
  auto df = [&](double E) { return 1.0 - e * std::cos(E); };
  // The root lies in [m, min(m + e, pi)]; Danby's starter m + 0.85 e (clipped) is good for all e.
  const double lo = m, hi = std::min(m + e, math::kPi);
  const double E0 = std::min(m + 0.85 * e, hi);
  const double E = safeguarded_newton(f, df, lo, hi, E0);
  return sign * E + k * math::kTwoPi;
}

double hyperbolic_from_mean_anomaly(double M, double e) {
  require_finite(M, "mean anomaly");
  if (!(e > 1.0) || !std::isfinite(e)) {
    std::ostringstream os;
    os << "hyperbolic Kepler equation needs e > 1, got e = " << e;
    throw std::invalid_argument(os.str());
  }
  const double sign = (M < 0.0) ? -1.0 : 1.0;
  const double m = std::abs(M);
  if (m == 0.0) return 0.0;
  auto f = [&](double H) { return e * std::sinh(H) - H - m; };
  auto df = [&](double H) { return e * std::cosh(H) - 1.0; };
  // Lower bound: e sinh H >= m. Upper bound: grow until f >= 0.
  const double lo = std::asinh(m / e);
  double hi = lo + 1.0;
  while (f(hi) < 0.0) hi = 2.0 * hi + 1.0;
  // Danby's starter ln(2m/e + 1.8), clipped to the bracket.
  const double H0 = std::clamp(std::log(2.0 * m / e + 1.8), lo, hi);
  const double H = safeguarded_newton(f, df, lo, hi, H0);
  return sign * H;
}

double parabolic_from_mean_anomaly(double M) {
  require_finite(M, "mean anomaly");
  // D + D^3/3 = M has the single real root D = 2 sinh(asinh(3M/2) / 3) (Cardano, written with
  // hyperbolic functions so that it keeps full relative precision for small M).
  return 2.0 * std::sinh(std::asinh(1.5 * M) / 3.0);
}

double mean_from_eccentric_anomaly(double E, double e) { return E - e * std::sin(E); }
double mean_from_hyperbolic_anomaly(double H, double e) { return e * std::sinh(H) - H; }

double eccentric_from_true_anomaly(double nu, double e) {
  if (!(e >= 0.0 && e < 1.0)) throw std::invalid_argument("eccentric anomaly needs 0 <= e < 1");
  return std::atan2(std::sqrt(1.0 - e * e) * std::sin(nu), e + std::cos(nu));
}

double true_from_eccentric_anomaly(double E, double e) {
  if (!(e >= 0.0 && e < 1.0)) throw std::invalid_argument("eccentric anomaly needs 0 <= e < 1");
  return std::atan2(std::sqrt(1.0 - e * e) * std::sin(E), std::cos(E) - e);
}

double true_from_mean_anomaly(double M, double e) {
  require_finite(M, "mean anomaly");
  if (!(e >= 0.0) || !std::isfinite(e)) throw std::invalid_argument("eccentricity must be finite and >= 0");
  if (e < 1.0) {
    const double k = std::round(M / math::kTwoPi);
    const double E = eccentric_from_mean_anomaly(M - k * math::kTwoPi, e);
    return true_from_eccentric_anomaly(E, e) + k * math::kTwoPi;
  }
  if (e == 1.0) return 2.0 * std::atan(parabolic_from_mean_anomaly(M));
  const double H = hyperbolic_from_mean_anomaly(M, e);
  return std::atan2(std::sqrt(e * e - 1.0) * std::sinh(H), e - std::cosh(H));
}

double mean_from_true_anomaly(double nu, double e) {
  require_finite(nu, "true anomaly");
  if (!(e >= 0.0) || !std::isfinite(e)) throw std::invalid_argument("eccentricity must be finite and >= 0");
  if (e < 1.0) {
    const double k = std::round(nu / math::kTwoPi);
    const double E = eccentric_from_true_anomaly(nu - k * math::kTwoPi, e);
    return mean_from_eccentric_anomaly(E, e) + k * math::kTwoPi;
  }
  const double denom = 1.0 + e * std::cos(nu);
  if (!(denom > 0.0) || std::abs(math::wrap_pi(nu)) >= math::kPi) {
    std::ostringstream os;
    os << "true anomaly " << nu << " rad is not on the open orbit with e = " << e
       << " (needs 1 + e cos(nu) > 0)";
    throw std::domain_error(os.str());
  }
  const double w = math::wrap_pi(nu);
  if (e == 1.0) {
    const double D = std::tan(0.5 * w);
    return D + D * D * D / 3.0;  // Barker's equation
  }
  const double H = std::asinh(std::sqrt(e * e - 1.0) * std::sin(w) / denom);
  return mean_from_hyperbolic_anomaly(H, e);
}

}  // namespace kosmodyn::models::orbit
