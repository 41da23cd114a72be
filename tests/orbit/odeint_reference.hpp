#pragma once
// An independent integrator for the orbit tests: Boost.Odeint's controlled Runge-Kutta-Fehlberg
// 7(8). It is not kosmodyn's integrator, so a test that uses it checks the models alone.
// (std::vector state: odeint's std::array path trips GCC's -Wmaybe-uninitialized.)
#include <array>
#include <boost/numeric/odeint.hpp>
#include <functional>
#include <vector>

namespace kosmodyn_test {

using State6 = std::array<double, 6>;

/// Integrates dx/dt = f(x, t) from t0 to t1 with relative and absolute tolerances.
inline std::vector<double> integrate_rkf78_vec(const std::function<void(const std::vector<double>&, std::vector<double>&, double)>& f,
                                               std::vector<double> x, double t0, double t1, double rtol, double atol,
                                               double dt0 = 1.0) {
  namespace ode = boost::numeric::odeint;
  using Vecd = std::vector<double>;
  auto stepper = ode::make_controlled(atol, rtol, ode::runge_kutta_fehlberg78<Vecd>());
  ode::integrate_adaptive(stepper, f, x, t0, t1, dt0);
  return x;
}

inline State6 integrate_rkf78(const std::function<void(const State6&, State6&, double)>& f, State6 x, double t0,
                              double t1, double rtol, double atol, double dt0 = 1.0) {
  auto g = [&f](const std::vector<double>& xv, std::vector<double>& dxv, double t) {
    State6 a, da;
    std::copy(xv.begin(), xv.end(), a.begin());
    f(a, da, t);
    dxv.assign(da.begin(), da.end());
  };
  const std::vector<double> out = integrate_rkf78_vec(g, std::vector<double>(x.begin(), x.end()), t0, t1, rtol, atol, dt0);
  std::copy(out.begin(), out.end(), x.begin());
  return x;
}

}  // namespace kosmodyn_test
