#pragma once
// Bracketed root location for event functions on a step's dense output.
#include <functional>

namespace kosmodyn::sim {

/// For g continuous on [a, b] with g(a) != 0 and g(b) of the other sign or zero: a time t_c
/// with |t_c - t_root| <= max(tol, 4 ulp(t)) such that g(t_c) has the sign of g(b) or is zero,
/// i.e. t_c is on the far side of the crossing (a restart there does not see it again).
/// Uses Boost.Math's TOMS 748 (Alefeld, Potra, Shi) with a bisection fallback.
/// Throws std::invalid_argument if the bracket is not valid.
double locate_crossing(const std::function<double(double)>& g, double a, double b, double g_a,
                       double g_b, double tol);

}  // namespace kosmodyn::sim
