#pragma once
// Integrators over the whole system state. One interface, several methods:
//   "rk4"     fixed-step classical Runge-Kutta (cubic Hermite dense output)
//   "dopri5"  adaptive Dormand-Prince 5(4) with 4th-order dense output
//   "dop853"  adaptive Dormand-Prince 8(5,3) with 7th-order dense output (tight tolerances)
//   "cvode"   SUNDIALS CVODE, BDF with Newton and a dense linear solver (stiff systems)
//   "arkode-erk" SUNDIALS ARKODE ERKStep, explicit RK with a named Butcher table
//   "imex-ark" additive IMEX Runge-Kutta (Kennedy-Carpenter ARK5(4)8L[2]SA, SUNDIALS' tables):
//             the system's stiff part f_I implicit (HybridSystem::split_derivatives), the rest explicit
// (An "arkode-dirk" was tried and left out: ARKODE 6.4.1's DIRK missed the closed form of
// y' = -y + sin t by up to 7000 x the tolerance; see docs/integrators.md.)
// Each is a Stepper: it takes one internal step at a time and can interpolate inside the last
// step, which is all the hybrid loop (simulate.hpp) needs for output and event location.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct IntegratorOptions {
  std::string method = "dopri5";
  double rtol = 1e-9;
  double atol = 1e-12;  ///< scaled per component by HybridSystem::absolute_tolerance_scale
  double fixed_step_s = 1e-2;  ///< rk4; also dopri5/dop853/arkode-erk when adaptive == false
  double initial_step_s = 0.0;  ///< 0: chosen automatically
  double min_step_s = 1e-14;    ///< below this an adaptive step fails ("step size underflow")
  double max_step_s = std::numeric_limits<double>::infinity();
  long max_steps = 100'000'000;  ///< accepted steps per stepper (over all resets)
  /// dopri5, dop853, arkode-erk: false = no error control, fixed steps of fixed_step_s (the last
  /// one before t_limit shortened). Used to measure the order of a tableau. Ignored by rk4
  /// (always fixed) and cvode (always adaptive).
  bool adaptive = true;
  /// arkode-erk: SUNDIALS Butcher table name, e.g. "ARKODE_DORMAND_PRINCE_7_4_5" (the
  /// default when empty), "ARKODE_VERNER_8_5_6".
  std::string arkode_table;
  int cvode_max_order = 5;  ///< BDF order limit, 1..5
  /// imex-ark: the Kennedy-Carpenter pair, "ARK548L2SA" (the default when empty), "ARK548L2SAb",
  /// "ARK436L2SA" or "ARK437L2SA".
  std::string imex_table;
};

/// Names accepted by make_stepper, for the scenario loader's error messages.
std::vector<std::string> integrator_methods();

struct StepperStats {
  long steps = 0;            ///< accepted steps
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Start (or restart after an event) at (t, x). Discards any history.
  virtual void reset(const HybridSystem& system, double t, const Vector& x) = 0;
  /// Continue the same run from (t, x) after a discontinuity (an event handler or a sample
  /// tick changed the state or the right-hand side): like reset(), but the stepper may keep
  /// the step size it had reached. simulate() uses reset() once and restart() afterwards.
  virtual void restart(const HybridSystem& system, double t, const Vector& x) { reset(system, t, x); }
  /// Take one accepted internal step, never past t_limit. Throws IntegrationError on failure
  /// (step size underflow, too many steps, a NaN in the state, an RHS that keeps refusing).
  virtual void step(double t_limit) = 0;
  virtual double t() const = 0;       ///< time at the end of the last step
  virtual double t_prev() const = 0;  ///< time at the start of the last step
  virtual const Vector& x() const = 0;
  /// Dense output inside [t_prev(), t()].
  virtual void interpolate(double t, Vector& x_out) const = 0;
  virtual StepperStats stats() const = 0;
  virtual std::string name() const = 0;
};

std::unique_ptr<Stepper> make_stepper(const IntegratorOptions& options);

}  // namespace kosmodyn::sim
