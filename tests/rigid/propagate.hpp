#pragma once
// Test support: run a HybridSystem and collect the state on an output grid.
//
// TEMPORARY (until the sim helper's integrators are on main): a local fixed-step classical RK4,
// `substeps` steps per output interval. It is replaced by sim::simulate with dop853 once
// make_stepper/simulate land; the tests call only propagate().
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::test {

struct Sample {
  double t;
  sim::Vector x;
};

struct PropagateOptions {
  std::string method = "dop853";
  double rtol = 1e-12;
  double atol = 1e-14;
  int rk4_substeps = 200;  ///< local RK4: steps per output interval
};

inline std::vector<Sample> propagate(sim::HybridSystem& system, const sim::Vector& x0, double t_final,
                                     double output_interval, const PropagateOptions& opt = {}) {
  const auto n_out = static_cast<long>(t_final / output_interval + 0.5);
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(n_out) + 1);
  sim::Vector x = x0, k1(x0.size()), k2(x0.size()), k3(x0.size()), k4(x0.size()), tmp(x0.size());
  out.push_back({0.0, x});
  const double h = output_interval / opt.rk4_substeps;
  for (long i = 0; i < n_out; ++i) {
    for (int s = 0; s < opt.rk4_substeps; ++s) {
      const double t = i * output_interval + s * h;
      system.derivatives(t, x, k1);
      tmp = x + 0.5 * h * k1;
      system.derivatives(t + 0.5 * h, tmp, k2);
      tmp = x + 0.5 * h * k2;
      system.derivatives(t + 0.5 * h, tmp, k3);
      tmp = x + h * k3;
      system.derivatives(t + h, tmp, k4);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    out.push_back({(i + 1) * output_interval, x});
  }
  return out;
}

}  // namespace kosmodyn::test
