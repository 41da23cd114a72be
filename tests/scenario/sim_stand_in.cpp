// TEMPORARY, test-only: a minimal stand-in for the sim helper's integrators and hybrid loop
// (sim/integrator.cpp, sim/simulate.cpp), so that the recorder and runner tests link before
// that work is on main. Fixed-step RK4 landing on every grid point, no events, no sample
// clocks. Deleted when the real loop is merged (its symbols would clash with these).
#include <chrono>
#include <cmath>

#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/simulate.hpp"

namespace kosmodyn::sim {

std::vector<std::string> integrator_methods() { return {"rk4", "dopri5", "dop853", "cvode", "arkode-erk", "arkode-dirk"}; }

std::unique_ptr<Stepper> make_stepper(const IntegratorOptions&) { throw std::logic_error("stand-in: no steppers"); }

RunResult simulate(HybridSystem& system, const Vector& x0, const RunOptions& options, const std::vector<Observer*>& observers) {
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  Vector x = x0, k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size()), tmp(x.size());
  auto notify = [&](double t, OutputReason why) {
    for (Observer* o : observers) o->observe(t, x, why);
  };
  double t = options.t0_s;
  try {
    notify(t, OutputReason::Initial);
    const double h_max = options.integrator.fixed_step_s;
    for (long k = 1;; ++k) {
      const double t_grid = std::min(options.t0_s + static_cast<double>(k) * options.output_interval_s, options.t_final_s);
      while (t < t_grid) {
        const double h = std::min(h_max, t_grid - t);
        system.derivatives(t, x, k1);
        tmp = x + 0.5 * h * k1;
        system.derivatives(t + 0.5 * h, tmp, k2);
        tmp = x + 0.5 * h * k2;
        system.derivatives(t + 0.5 * h, tmp, k3);
        tmp = x + h * k3;
        system.derivatives(t + h, tmp, k4);
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t = (t_grid - t - h <= 0.0) ? t_grid : t + h;
        ++r.stats.steps;
        r.stats.rhs_evaluations += 4;
        if (!x.allFinite()) throw IntegrationError(t, "state is not finite");
      }
      notify(t, t >= options.t_final_s ? OutputReason::Final : OutputReason::Grid);
      if (t >= options.t_final_s) break;
    }
  } catch (const IntegrationError& e) {
    r.ok = false;
    r.failure = "t = " + std::to_string(e.time()) + " s: " + e.what();
    r.t_end_s = e.time();
    r.x_end = x;
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  r.t_end_s = t;
  r.x_end = x;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace kosmodyn::sim
