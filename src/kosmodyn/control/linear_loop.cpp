#include "kosmodyn/control/linear_loop.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kosmodyn::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

[[noreturn]] void fail(const char* function, const char* argument, const char* expected, double value) {
  std::ostringstream os;
  os.precision(17);
  os << "control::" << function << ": " << argument << " must be " << expected << ", got " << value;
  throw std::invalid_argument(os.str());
}

void require_finite(const char* function, const char* argument, double value) {
  if (!std::isfinite(value)) fail(function, argument, "finite", value);
}
void require_positive(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) fail(function, argument, "finite and > 0", value);
}
void require_nonnegative(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) fail(function, argument, "finite and >= 0", value);
}
void require_nonzero(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || value == 0.0) fail(function, argument, "finite and non-zero", value);
}
void require_band(const char* function, double band) {
  if (!std::isfinite(band) || !(band > 0.0) || !(band < 1.0)) fail(function, "band", "in (0, 1)", band);
}

/// Root of a continuous f on [lo, hi] with f(lo), f(hi) of opposite signs (or zero), by bisection
/// down to adjacent doubles. Bisection is slow but cannot leave the bracket, and the brackets
/// below each contain exactly one crossing, so the answer is the crossing, not merely a crossing.
/// If rounding leaves no sign change (the crossing sits at an end to within rounding), the end
/// with the smaller |f| is returned.
template <class F>
double bisect(F f, double lo, double hi) {
  double f_lo = f(lo);
  const double f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  if ((f_lo > 0.0) == (f_hi > 0.0)) return std::abs(f_lo) <= std::abs(f_hi) ? lo : hi;
  for (int i = 0; i < 2200; ++i) {  // 2200 halvings cover the whole double range
    const double mid = lo + 0.5 * (hi - lo);
    if (!(mid > lo && mid < hi)) break;
    const double f_mid = f(mid);
    if (f_mid == 0.0) return mid;
    if ((f_mid > 0.0) == (f_lo > 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return lo + 0.5 * (hi - lo);
}

/// Balance a 3x3 matrix in place by a diagonal similarity of powers of 2 (exact, eigenvalues
/// unchanged) until its rows and columns have comparable 1-norms: the Parlett-Reinsch algorithm of
/// LAPACK dgebal / Numerical Recipes balanc. Eigen's EigenSolver does not balance, and a companion
/// matrix of a polynomial with widely spread roots (e.g. -3000 and -0.003) is far from balanced;
/// without this the small roots lose most of their digits (MATLAB's roots() balances too).
void balance(Eigen::Matrix3d& A) {
  constexpr double radix = 2.0, radix2 = radix * radix;
  for (bool done = false; !done;) {
    done = true;
    for (int i = 0; i < 3; ++i) {
      double c = 0.0, r = 0.0;  // off-diagonal column and row 1-norms
      for (int j = 0; j < 3; ++j) {
        if (j == i) continue;
        c += std::abs(A(j, i));
        r += std::abs(A(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      for (double g = r / radix; c < g; c *= radix2) f *= radix;
      for (double g = r * radix; c >= g; c /= radix2) f /= radix;
      if ((c + r) / f < 0.95 * s) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
}

/// First t >= 0 with phi(t) = level, 0 < level < 1 + overshoot, on the monotone rising part.
double first_crossing(double nu, double xi, double level) {
  const auto g = [&](double t) { return second_order_step(nu, xi, t) - level; };
  double hi;
  if (xi < 1.0) {
    hi = second_order_peak_time_s(nu, xi);  // phi rises monotonically on [0, t_peak]
  } else {
    // Slow root |s1| = nu/(xi + sqrt(xi^2 - 1)); double from its time constant until past level.
    hi = (xi + std::sqrt((xi - 1.0) * (xi + 1.0))) / nu;
    for (int i = 0; g(hi) < 0.0; ++i) {
      if (i > 2000) throw std::runtime_error("control::first_crossing: no bracket found (internal error)");
      hi *= 2.0;
    }
  }
  return bisect(g, 0.0, hi);
}

}  // namespace

// --- PD loop, book §4.5.1 -------------------------------------------------------------------

PdGains pd_gains_from_spec(double inertia_kgm2, double k_M_Nm_per_unit, double natural_frequency_rad_s,
                           double damping) {
  constexpr const char* fn = "pd_gains_from_spec";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "k_M_Nm_per_unit", k_M_Nm_per_unit);
  require_positive(fn, "natural_frequency_rad_s", natural_frequency_rad_s);
  require_positive(fn, "damping", damping);
  const double nu = natural_frequency_rad_s;
  PdGains g;
  g.k1_per_rad = inertia_kgm2 * nu * nu / k_M_Nm_per_unit;            // book §4.5.1: nu^2 = k1 k_M / I
  g.k2_s_per_rad = 2.0 * damping * inertia_kgm2 * nu / k_M_Nm_per_unit;  // book §4.5.1: xi = k2 k_M/(2 I nu)
  return g;
}

PdLoopCharacteristics pd_characteristics(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad,
                                         double k2_s_per_rad) {
  constexpr const char* fn = "pd_characteristics";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "k_M_Nm_per_unit", k_M_Nm_per_unit);
  require_positive(fn, "k1_per_rad", k1_per_rad);
  require_positive(fn, "k2_s_per_rad", k2_s_per_rad);
  PdLoopCharacteristics c;
  const double stiffness_Nm_per_rad = k1_per_rad * k_M_Nm_per_unit;
  c.natural_frequency_rad_s = std::sqrt(stiffness_Nm_per_rad / inertia_kgm2);                        // book §4.5.1
  c.damping = k2_s_per_rad * k_M_Nm_per_unit / (2.0 * inertia_kgm2 * c.natural_frequency_rad_s);  // book §4.5.1
  c.static_error_rad_per_Nm = 1.0 / stiffness_Nm_per_rad;                                           // book §4.5.1
  return c;
}

double pd_static_error_rad(double disturbance_torque_Nm, double k1_per_rad, double k_M_Nm_per_unit) {
  constexpr const char* fn = "pd_static_error_rad";
  require_finite(fn, "disturbance_torque_Nm", disturbance_torque_Nm);
  require_positive(fn, "k1_per_rad", k1_per_rad);
  require_positive(fn, "k_M_Nm_per_unit", k_M_Nm_per_unit);
  return disturbance_torque_Nm / (k1_per_rad * k_M_Nm_per_unit);  // book §4.5.1; Ex. 4.1 with M_T
}

// --- second-order step response -------------------------------------------------------------

namespace {
void check_step_args(const char* fn, double nu, double xi, double t) {
  require_positive(fn, "natural_frequency_rad_s", nu);
  require_nonnegative(fn, "damping", xi);
  require_nonnegative(fn, "t_s", t);
}
}  // namespace

double second_order_step(double natural_frequency_rad_s, double damping, double t_s) {
  check_step_args("second_order_step", natural_frequency_rad_s, damping, t_s);
  const double nu = natural_frequency_rad_s, xi = damping, t = t_s;
  if (xi < 1.0) {
    // Book §4.5.1: phi = 1 - (cos w t + (lambda/w) sin w t) e^{-lambda t}. (1 - xi)(1 + xi) keeps
    // w accurate near xi = 1; sin(w t)/w stays accurate as w -> 0.
    const double lambda = xi * nu;
    const double w = nu * std::sqrt((1.0 - xi) * (1.0 + xi));
    return 1.0 - std::exp(-lambda * t) * (std::cos(w * t) + lambda * (std::sin(w * t) / w));
  }
  if (xi == 1.0) return 1.0 - std::exp(-nu * t) * (1.0 + nu * t);
  // Overdamped: 1 - e^{-lambda t}(cosh m t + (lambda/m) sinh m t) = 1 - E1 - (lambda/m - 1) D / 2
  // with E1 = e^{s1 t}, D = e^{s1 t} - e^{s2 t} = -E1 expm1(-2 m t) (s1 - s2 = 2 m).
  const double r = std::sqrt((xi - 1.0) * (xi + 1.0));
  const double m = nu * r;
  const double s1 = -nu / (xi + r);  // = -nu (xi - r) without the cancellation
  const double e1 = std::exp(s1 * t);
  const double d = -e1 * std::expm1(-2.0 * m * t);
  const double lambda_over_m_minus_1 = 1.0 / ((xi + r) * r);  // (xi - r)/r
  return 1.0 - e1 - 0.5 * lambda_over_m_minus_1 * d;
}

double second_order_step_rate(double natural_frequency_rad_s, double damping, double t_s) {
  check_step_args("second_order_step_rate", natural_frequency_rad_s, damping, t_s);
  const double nu = natural_frequency_rad_s, xi = damping, t = t_s;
  if (xi < 1.0) {
    const double w = nu * std::sqrt((1.0 - xi) * (1.0 + xi));
    return nu * nu * std::exp(-xi * nu * t) * (std::sin(w * t) / w);
  }
  if (xi == 1.0) return nu * nu * t * std::exp(-nu * t);
  const double r = std::sqrt((xi - 1.0) * (xi + 1.0));
  const double m = nu * r;
  const double e1 = std::exp(-nu / (xi + r) * t);
  const double d = -e1 * std::expm1(-2.0 * m * t);
  return nu * nu * d / (2.0 * m);
}

double second_order_overshoot(double damping) {
  require_nonnegative("second_order_overshoot", "damping", damping);
  if (damping >= 1.0) return 0.0;
  return std::exp(-kPi * damping / std::sqrt((1.0 - damping) * (1.0 + damping)));
}

double second_order_peak_time_s(double natural_frequency_rad_s, double damping) {
  constexpr const char* fn = "second_order_peak_time_s";
  require_positive(fn, "natural_frequency_rad_s", natural_frequency_rad_s);
  require_nonnegative(fn, "damping", damping);
  if (damping >= 1.0) return kInf;
  return kPi / (natural_frequency_rad_s * std::sqrt((1.0 - damping) * (1.0 + damping)));
}

double second_order_book_transient_time_s(double natural_frequency_rad_s, double damping) {
  constexpr const char* fn = "second_order_book_transient_time_s";
  require_positive(fn, "natural_frequency_rad_s", natural_frequency_rad_s);
  if (!std::isfinite(damping) || !(damping >= 0.0) || !(damping < 1.0)) {
    fail(fn, "damping", "in [0, 1) (for xi >= 1 the response never reaches the set point)", damping);
  }
  // phi = 1 <=> cos w t + (lambda/w) sin w t = 0 <=> tan w t = -w/lambda; the first root is
  // w t = pi - arccos xi (book §4.5.1 at xi = sqrt2/2: lambda t_n = 3 pi/4).
  const double w = natural_frequency_rad_s * std::sqrt((1.0 - damping) * (1.0 + damping));
  return (kPi - std::acos(damping)) / w;
}

double second_order_settling_time_s(double natural_frequency_rad_s, double damping, double band) {
  constexpr const char* fn = "second_order_settling_time_s";
  require_positive(fn, "natural_frequency_rad_s", natural_frequency_rad_s);
  require_positive(fn, "damping", damping);  // xi = 0 oscillates forever
  require_band(fn, band);
  const double nu = natural_frequency_rad_s, xi = damping;
  if (xi >= 1.0) return first_crossing(nu, xi, 1.0 - band);  // monotone: the only exit

  // e(t) = phi - 1 has its extrema where phi' = 0, t_k = k pi / w, with e(t_k) = -(-M_p)^k
  // (e(0) = -1, e(t_1) = +M_p, ...). The last k with |e(t_k)| = exp(-k a) > band, a = -ln M_p,
  // is K = the largest integer below b/a, b = -ln band.
  const double w = nu * std::sqrt((1.0 - xi) * (1.0 + xi));
  const double a = kPi * xi / std::sqrt((1.0 - xi) * (1.0 + xi));
  const double b = -std::log(band);
  double K = std::floor(b / a);
  if (K > 0.0 && K * a >= b) K -= 1.0;  // equality touches the band edge: not an exit
  const double t_lo = K * kPi / w, t_hi = (K + 1.0) * kPi / w;
  // On [t_K, t_K+1] e is monotone, from e(t_K) outside the band to e(t_K+1) inside: exactly one
  // crossing of the band edge on e(t_K)'s side.
  const double edge = std::fmod(K, 2.0) == 0.0 ? -band : band;
  return bisect([&](double t) { return second_order_step(nu, xi, t) - 1.0 - edge; }, t_lo, t_hi);
}

double second_order_rise_time_10_90_s(double natural_frequency_rad_s, double damping) {
  constexpr const char* fn = "second_order_rise_time_10_90_s";
  require_positive(fn, "natural_frequency_rad_s", natural_frequency_rad_s);
  require_nonnegative(fn, "damping", damping);
  return first_crossing(natural_frequency_rad_s, damping, 0.9) - first_crossing(natural_frequency_rad_s, damping, 0.1);
}

StepMetrics second_order_step_metrics(double natural_frequency_rad_s, double damping, double band) {
  StepMetrics m;
  m.overshoot_fraction = second_order_overshoot(damping);
  m.peak_time_s = second_order_peak_time_s(natural_frequency_rad_s, damping);
  m.settling_time_s = second_order_settling_time_s(natural_frequency_rad_s, damping, band);
  m.rise_time_10_90_s = second_order_rise_time_10_90_s(natural_frequency_rad_s, damping);
  return m;
}

StepMetrics measure_step_response(const std::vector<double>& t_s, const std::vector<double>& y, double final_value,
                                  double band) {
  constexpr const char* fn = "measure_step_response";
  if (t_s.size() != y.size()) {
    throw std::invalid_argument("control::measure_step_response: t_s and y must have the same size, got " +
                                std::to_string(t_s.size()) + " and " + std::to_string(y.size()));
  }
  if (t_s.size() < 2) {
    throw std::invalid_argument("control::measure_step_response: need at least 2 samples, got " +
                                std::to_string(t_s.size()));
  }
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("control::measure_step_response: sample " + std::to_string(i) +
                                  " is not finite (t_s and y must be finite)");
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      throw std::invalid_argument("control::measure_step_response: t_s must be strictly increasing, but t_s[" +
                                  std::to_string(i) + "] <= t_s[" + std::to_string(i - 1) + "]");
    }
  }
  require_finite(fn, "final_value", final_value);
  require_band(fn, band);
  const double step = final_value - y.front();
  if (step == 0.0) {
    fail(fn, "final_value", "different from y[0] (the step size final_value - y[0] is zero)", final_value);
  }

  const std::size_t n = y.size();
  const auto z = [&](std::size_t i) { return (y[i] - y.front()) / step; };  // 0 -> 1
  const double t0 = t_s.front();
  StepMetrics m;

  std::size_t i_peak = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (z(i) > z(i_peak)) i_peak = i;
  m.overshoot_fraction = std::max(0.0, z(i_peak) - 1.0);
  m.peak_time_s = t_s[i_peak] - t0;

  std::size_t i_out = n;  // last sample outside the band
  for (std::size_t i = n; i-- > 0;) {
    if (std::abs(z(i) - 1.0) > band) {
      i_out = i;
      break;
    }
  }
  if (i_out == n - 1) {
    m.settling_time_s = kInf;  // still outside at the end of the record
  } else {
    // i_out exists (z(0) = 0 is outside every band < 1); the edge lies between it and the next sample.
    const double edge = z(i_out) > 1.0 ? 1.0 + band : 1.0 - band;
    const double frac = (edge - z(i_out)) / (z(i_out + 1) - z(i_out));
    m.settling_time_s = t_s[i_out] + frac * (t_s[i_out + 1] - t_s[i_out]) - t0;
  }

  const auto first_reach = [&](double level) {
    for (std::size_t i = 1; i < n; ++i) {
      if (z(i) >= level) {
        const double frac = (level - z(i - 1)) / (z(i) - z(i - 1));
        return t_s[i - 1] + frac * (t_s[i] - t_s[i - 1]);
      }
    }
    return kInf;
  };
  const double t10 = first_reach(0.1), t90 = first_reach(0.9);
  m.rise_time_10_90_s = std::isfinite(t90) ? t90 - t10 : kInf;
  return m;
}

// --- cubics -----------------------------------------------------------------------------------

bool hurwitz_stable_cubic(double a0, double a1, double a2, double a3) {
  constexpr const char* fn = "hurwitz_stable_cubic";
  require_nonzero(fn, "a0", a0);
  require_finite(fn, "a1", a1);
  require_finite(fn, "a2", a2);
  require_finite(fn, "a3", a3);
  if (a0 < 0.0) {
    a0 = -a0;
    a1 = -a1;
    a2 = -a2;
    a3 = -a3;
  }
  // Book §4.5.2, Example 4.2: all coefficients positive and a1 a2 > a0 a3.
  return a1 > 0.0 && a2 > 0.0 && a3 > 0.0 && a1 * a2 > a0 * a3;
}

bool hurwitz_stable_cubic(const CubicPolynomial& p) { return hurwitz_stable_cubic(p.a0, p.a1, p.a2, p.a3); }

std::array<std::complex<double>, 3> cubic_roots(double a0, double a1, double a2, double a3) {
  constexpr const char* fn = "cubic_roots";
  require_nonzero(fn, "a0", a0);
  require_finite(fn, "a1", a1);
  require_finite(fn, "a2", a2);
  require_finite(fn, "a3", a3);
  const double c1 = a1 / a0, c2 = a2 / a0, c3 = a3 / a0;
  // Scale s = rho z so that z^3 + (c1/rho) z^2 + (c2/rho^2) z + c3/rho^3 has coefficients <= 1.
  const double rho = std::max({std::abs(c1), std::sqrt(std::abs(c2)), std::cbrt(std::abs(c3))});
  std::array<std::complex<double>, 3> roots{};
  if (rho == 0.0) return roots;  // s^3 = 0
  Eigen::Matrix3d companion;
  companion << -c1 / rho, -c2 / (rho * rho), -c3 / (rho * rho * rho),  //
      1.0, 0.0, 0.0,                                                    //
      0.0, 1.0, 0.0;
  balance(companion);
  Eigen::EigenSolver<Eigen::Matrix3d> solver(companion, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) throw std::runtime_error("control::cubic_roots: eigenvalue iteration failed");
  for (int i = 0; i < 3; ++i) {
    // Up to two Newton steps on the original polynomial, each kept only if it lowers |p|: this
    // restores the last digits of a simple root that is tiny next to the others (roots 1e5 apart),
    // and leaves a multiple root where it is (there |p| is already at the rounding level).
    std::complex<double> s = rho * solver.eigenvalues()(i);
    const auto p = [&](std::complex<double> z) { return ((a0 * z + a1) * z + a2) * z + a3; };
    for (int step = 0; step < 2; ++step) {
      const std::complex<double> dp = (3.0 * a0 * s + 2.0 * a1) * s + a2;
      if (dp == 0.0) break;
      const std::complex<double> next = s - p(s) / dp;
      if (!(std::abs(p(next)) < std::abs(p(s)))) break;
      s = next;
    }
    roots[static_cast<std::size_t>(i)] = s;
  }
  std::sort(roots.begin(), roots.end(), [](const std::complex<double>& l, const std::complex<double>& r) {
    return l.real() != r.real() ? l.real() < r.real() : l.imag() < r.imag();
  });
  return roots;
}

std::array<std::complex<double>, 3> cubic_roots(const CubicPolynomial& p) {
  return cubic_roots(p.a0, p.a1, p.a2, p.a3);
}

CubicPolynomial pd_with_lag_characteristic(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad,
                                           double k2_s_per_rad, double wheel_lag_s) {
  constexpr const char* fn = "pd_with_lag_characteristic";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "k_M_Nm_per_unit", k_M_Nm_per_unit);
  require_finite(fn, "k1_per_rad", k1_per_rad);
  require_finite(fn, "k2_s_per_rad", k2_s_per_rad);
  require_nonnegative(fn, "wheel_lag_s", wheel_lag_s);
  // Book §4.5.2, Example 4.2: I tau s^3 + I s^2 + k2 k_m s + k1 k_m.
  return {inertia_kgm2 * wheel_lag_s, inertia_kgm2, k2_s_per_rad * k_M_Nm_per_unit, k1_per_rad * k_M_Nm_per_unit};
}

bool pd_with_lag_stable(double inertia_kgm2, double k_M_Nm_per_unit, double k1_per_rad, double k2_s_per_rad,
                        double wheel_lag_s) {
  const CubicPolynomial p =
      pd_with_lag_characteristic(inertia_kgm2, k_M_Nm_per_unit, k1_per_rad, k2_s_per_rad, wheel_lag_s);
  // tau = 0: the quadratic I s^2 + k2 k_M s + k1 k_M, stable iff k1, k2 > 0 (book §4.5.1).
  if (wheel_lag_s == 0.0) return p.a2 > 0.0 && p.a3 > 0.0;
  return hurwitz_stable_cubic(p);  // <=> k1 > 0, k2 > 0, k2 > tau k1 (Example 4.2)
}

// --- tachometric loop, book §4.5.3 --------------------------------------------------------------

TachoGains tacho_gains_triple_root(double inertia_kgm2, double wheel_inertia_kgm2, double root_rad_s) {
  constexpr const char* fn = "tacho_gains_triple_root";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  require_positive(fn, "root_rad_s", root_rad_s);
  const double v = root_rad_s;
  TachoGains g;
  g.k_Nm_per_rad = 3.0 * v * v * inertia_kgm2;         // k/I = 3 v^2
  g.T_s = 3.0 / v;                                     // k/(I T) = v^3 (corrected, digest §7 item 12)
  g.R_s = wheel_inertia_kgm2 / (inertia_kgm2 * v);     // k R / I_M = 3 v
  return g;
}

double tacho_static_error_rad(double T_s, double R_s, double disturbance_torque_Nm, double wheel_inertia_kgm2) {
  constexpr const char* fn = "tacho_static_error_rad";
  require_positive(fn, "T_s", T_s);
  require_positive(fn, "R_s", R_s);
  require_finite(fn, "disturbance_torque_Nm", disturbance_torque_Nm);
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  return T_s * R_s * disturbance_torque_Nm / wheel_inertia_kgm2;  // book §4.5.3
}

CubicPolynomial tacho_characteristic(double inertia_kgm2, double wheel_inertia_kgm2, const TachoGains& g) {
  constexpr const char* fn = "tacho_characteristic";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  require_finite(fn, "k_Nm_per_rad", g.k_Nm_per_rad);
  require_nonzero(fn, "T_s", g.T_s);
  require_finite(fn, "R_s", g.R_s);
  const double I = inertia_kgm2, I_M = wheel_inertia_kgm2, k = g.k_Nm_per_rad;
  // det [[I s^2, -1, 0], [k(1 + 1/(T s)), 1, -k R], [0, 1, I_M s]] (book §4.5.3, corrected):
  return {I * I_M, I * k * g.R_s, k * I_M, k * I_M / g.T_s};
}

double tacho_accuracy_max_RT_s2(double wheel_inertia_kgm2, double admissible_error_rad, double disturbance_torque_Nm) {
  constexpr const char* fn = "tacho_accuracy_max_RT_s2";
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  require_positive(fn, "admissible_error_rad", admissible_error_rad);
  require_nonzero(fn, "disturbance_torque_Nm", disturbance_torque_Nm);
  return wheel_inertia_kgm2 * admissible_error_rad / std::abs(disturbance_torque_Nm);  // book §4.5.3
}

double tacho_stability_min_RT_s2(double wheel_inertia_kgm2, double k_Nm_per_rad) {
  constexpr const char* fn = "tacho_stability_min_RT_s2";
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  require_positive(fn, "k_Nm_per_rad", k_Nm_per_rad);
  return wheel_inertia_kgm2 / k_Nm_per_rad;  // book §4.5.3 (Hurwitz, a1 a2 > a0 a3)
}

bool tacho_meets_accuracy(const TachoGains& g, double wheel_inertia_kgm2, double admissible_error_rad,
                          double disturbance_torque_Nm) {
  require_finite("tacho_meets_accuracy", "T_s", g.T_s);
  require_finite("tacho_meets_accuracy", "R_s", g.R_s);
  return g.R_s * g.T_s < tacho_accuracy_max_RT_s2(wheel_inertia_kgm2, admissible_error_rad, disturbance_torque_Nm);
}

bool tacho_stable(const TachoGains& g, double wheel_inertia_kgm2) {
  constexpr const char* fn = "tacho_stable";
  require_positive(fn, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  require_finite(fn, "k_Nm_per_rad", g.k_Nm_per_rad);
  require_nonzero(fn, "T_s", g.T_s);
  require_finite(fn, "R_s", g.R_s);
  // Hurwitz on Delta(s) (book §4.5.3): a0 = I I_M > 0, so all of I k R, k I_M, k I_M/T > 0
  // <=> k, R, T > 0; and a1 a2 > a0 a3 <=> I k R k I_M > I I_M k I_M/T <=> R T > I_M/k (I cancels).
  const double k = g.k_Nm_per_rad;
  return k > 0.0 && g.R_s > 0.0 && g.T_s > 0.0 && g.R_s * g.T_s > wheel_inertia_kgm2 / k;
}

// --- relay wheel, book §4.4 ---------------------------------------------------------------------

double relay_wheel_energy_coefficient_J_s(double inertia_kgm2, double wheel_power_W, double wheel_torque_Nm) {
  constexpr const char* fn = "relay_wheel_energy_coefficient_J_s";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "wheel_power_W", wheel_power_W);
  require_positive(fn, "wheel_torque_Nm", wheel_torque_Nm);
  return inertia_kgm2 * wheel_power_W / wheel_torque_Nm;  // book §4.4: U_E = J N / M
}

double relay_wheel_two_sided_cycle_energy_J(double U_E_J_s, double pulse_rate_change_rad_s) {
  constexpr const char* fn = "relay_wheel_two_sided_cycle_energy_J";
  require_positive(fn, "U_E_J_s", U_E_J_s);
  require_positive(fn, "pulse_rate_change_rad_s", pulse_rate_change_rad_s);
  return 2.0 * U_E_J_s * pulse_rate_change_rad_s;  // book §4.4: Delta E_sum = 2 U_E Delta phi'
}

double relay_wheel_two_sided_period_s(double phi0_rad, double coast_rate_1_rad_s, double coast_rate_2_rad_s) {
  constexpr const char* fn = "relay_wheel_two_sided_period_s";
  require_positive(fn, "phi0_rad", phi0_rad);
  require_nonzero(fn, "coast_rate_1_rad_s", coast_rate_1_rad_s);
  require_nonzero(fn, "coast_rate_2_rad_s", coast_rate_2_rad_s);
  const double r1 = std::abs(coast_rate_1_rad_s), r2 = std::abs(coast_rate_2_rad_s);
  return 2.0 * phi0_rad * (r1 + r2) / (r1 * r2);  // book §4.4, §3.3: T = 2 phi0 Delta phi'/|phi1' phi2'|
}

double relay_wheel_two_sided_mean_power_W(double U_E_J_s, double phi0_rad, double coast_rate_1_rad_s,
                                          double coast_rate_2_rad_s) {
  constexpr const char* fn = "relay_wheel_two_sided_mean_power_W";
  require_positive(fn, "U_E_J_s", U_E_J_s);
  require_positive(fn, "phi0_rad", phi0_rad);
  require_nonzero(fn, "coast_rate_1_rad_s", coast_rate_1_rad_s);
  require_nonzero(fn, "coast_rate_2_rad_s", coast_rate_2_rad_s);
  return U_E_J_s * std::abs(coast_rate_1_rad_s * coast_rate_2_rad_s) / phi0_rad;  // book §4.4
}

double relay_wheel_two_sided_max_mean_power_W(double U_E_J_s, double phi0_rad, double pulse_rate_change_rad_s) {
  constexpr const char* fn = "relay_wheel_two_sided_max_mean_power_W";
  require_positive(fn, "U_E_J_s", U_E_J_s);
  require_positive(fn, "phi0_rad", phi0_rad);
  require_positive(fn, "pulse_rate_change_rad_s", pulse_rate_change_rad_s);
  return 0.25 * U_E_J_s * pulse_rate_change_rad_s * pulse_rate_change_rad_s / phi0_rad;  // book §4.4
}

double relay_wheel_one_sided_threshold_Nm(double inertia_kgm2, double pulse_rate_change_rad_s, double phi0_rad) {
  constexpr const char* fn = "relay_wheel_one_sided_threshold_Nm";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "pulse_rate_change_rad_s", pulse_rate_change_rad_s);
  require_positive(fn, "phi0_rad", phi0_rad);
  // Book §4.4 (and §3.4): coasting from Delta phi' under eps_c covers Delta phi'^2/(2 eps_c), which
  // must stay below 2 phi0 for the point to return to the same switching line.
  return 0.25 * inertia_kgm2 * pulse_rate_change_rad_s * pulse_rate_change_rad_s / phi0_rad;
}

bool relay_wheel_is_one_sided(double drag_torque_Nm, double inertia_kgm2, double pulse_rate_change_rad_s,
                              double phi0_rad) {
  require_finite("relay_wheel_is_one_sided", "drag_torque_Nm", drag_torque_Nm);
  return std::abs(drag_torque_Nm) > relay_wheel_one_sided_threshold_Nm(inertia_kgm2, pulse_rate_change_rad_s, phi0_rad);
}

double relay_wheel_one_sided_mean_power_W(double U_E_J_s, double drag_torque_Nm, double inertia_kgm2) {
  constexpr const char* fn = "relay_wheel_one_sided_mean_power_W";
  require_positive(fn, "U_E_J_s", U_E_J_s);
  require_nonzero(fn, "drag_torque_Nm", drag_torque_Nm);
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  return U_E_J_s * std::abs(drag_torque_Nm) / inertia_kgm2;  // book §4.4: E_avg = U_E eps_c
}

double relay_wheel_one_sided_duty(double disturbance_torque_Nm, double wheel_torque_Nm) {
  constexpr const char* fn = "relay_wheel_one_sided_duty";
  require_positive(fn, "wheel_torque_Nm", wheel_torque_Nm);
  require_nonzero(fn, "disturbance_torque_Nm", disturbance_torque_Nm);
  if (std::abs(disturbance_torque_Nm) > wheel_torque_Nm) {
    fail(fn, "disturbance_torque_Nm", "at most wheel_torque_Nm in magnitude (else the wheel cannot hold it)",
         disturbance_torque_Nm);
  }
  return std::abs(disturbance_torque_Nm) / wheel_torque_Nm;  // book §4.4: tau = M_B / M
}

}  // namespace kosmodyn::control
