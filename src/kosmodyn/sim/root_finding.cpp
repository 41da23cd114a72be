#include "kosmodyn/sim/root_finding.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace kosmodyn::sim {

double locate_crossing(const std::function<double(double)>& g, double a, double b, double g_a,
                       double g_b, double tol) {
  if (!(a <= b) || !(tol > 0.0)) throw std::invalid_argument("locate_crossing: need a <= b and tol > 0");
  if (g_b == 0.0) {
    // g reaches zero exactly at b; b is the crossing (an earlier touch would not be a sign change).
    return b;
  }
  if (!(g_a != 0.0) || std::signbit(g_a) == std::signbit(g_b)) {
    throw std::invalid_argument("locate_crossing: g(a) and g(b) do not bracket a crossing");
  }
  const double eps = std::numeric_limits<double>::epsilon();
  const double tol_eff = std::max(tol, 4.0 * eps * std::max(std::abs(a), std::abs(b)));
  if (b - a <= tol_eff) return b;
  std::uintmax_t max_iter = 100;
  auto close_enough = [tol_eff](double lo, double hi) { return hi - lo <= tol_eff; };
  std::pair<double, double> bracket{a, b};
  try {
    bracket = boost::math::tools::toms748_solve(g, a, b, g_a, g_b, close_enough, max_iter);
  } catch (const std::exception&) {
    bracket = {a, b};  // fall back to plain bisection below
  }
  double lo = bracket.first, hi = bracket.second;
  if (lo == hi) return hi;  // an exact zero
  // TOMS 748 keeps g(lo) on g(a)'s side and g(hi) on g(b)'s side; bisect if it stopped early.
  while (hi - lo > tol_eff) {
    const double mid = 0.5 * (lo + hi);
    const double g_mid = g(mid);
    if (g_mid == 0.0) return mid;
    if (std::signbit(g_mid) == std::signbit(g_a)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

}  // namespace kosmodyn::sim
