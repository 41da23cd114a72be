// Steppers against closed-form solutions: order of convergence at fixed steps, tolerance
// proportionality for adaptive methods, a stiff problem, dense output, failures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/integrator.hpp"
#include "test_systems.hpp"

namespace kosmodyn::sim {
namespace {

using testing::Kepler;

/// Integrates with `options` from 0 to t_end with a stepper directly; returns the state.
Vector integrate(const HybridSystem& sys, const Vector& x0, double t_end, const IntegratorOptions& options,
                 StepperStats* stats = nullptr) {
  auto stepper = make_stepper(options);
  stepper->reset(sys, 0.0, x0);
  while (stepper->t() < t_end) stepper->step(t_end);
  if (stats != nullptr) *stats = stepper->stats();
  return stepper->x();
}

/// Harmonic oscillator x'' = -x from (1, 0): x = cos t, v = -sin t.
class UnitOscillator final : public testing::QuietSystem {
 public:
  std::size_t state_size() const override { return 2; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -x[0];
    return RhsStatus::Ok;
  }
};

/// y' = -y + sin t, y(0) = 0: y = (sin t - cos t + e^-t) / 2. Contractive, non-stiff.
class ForcedDecay final : public testing::QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override {
    xdot[0] = -x[0] + std::sin(t);
    return RhsStatus::Ok;
  }
  static double exact(double t) { return 0.5 * (std::sin(t) - std::cos(t) + std::exp(-t)); }
};

enum class Problem { Kepler05, Kepler01, Oscillator };

struct OrderCase {
  const char* method;
  Problem problem;
  int n_coarse;  ///< steps over the interval on the coarsest of four levels
  double expected_order;
  double tolerance;  ///< |observed - expected| allowed on the two finest halvings
  const char* label;
};

/// Global error at the end of [0, T] with n fixed steps.
double fixed_step_error(const OrderCase& c, int n, long* steps) {
  IntegratorOptions o;
  o.method = c.method;
  o.adaptive = false;
  StepperStats stats;
  double error = 0.0;
  if (c.problem == Problem::Oscillator) {
    const double T = 20.0;
    o.fixed_step_s = T / n;
    const UnitOscillator sys;
    Vector x0(2);
    x0 << 1.0, 0.0;
    const Vector x = integrate(sys, x0, T, o, &stats);
    error = std::hypot(x[0] - std::cos(T), x[1] + std::sin(T));
  } else {
    const Kepler sys(c.problem == Problem::Kepler05 ? 0.5 : 0.1);
    const double T = 2.0 * M_PI;
    o.fixed_step_s = T / n;
    error = (integrate(sys, sys.initial(), T, o, &stats) - sys.exact(T)).norm();
  }
  *steps = stats.steps;
  return error;
}

class FixedStepOrder : public ::testing::TestWithParam<OrderCase> {};

// Fixed steps halved three times; the observed order log2(e_h / e_h/2) of the two finest
// halvings must be within `tolerance` of the tableau's order. Closed forms: Kepler's equation
// (nonlinear, all order conditions) and cos t (linear: the stability polynomial). DOP853 on
// Kepler runs into roundoff (errors ~1e-14) before its pre-asymptotic error terms fade, so it
// gets the oscillator for the +-0.3 check and, separately, a one-sided check on Kepler.
TEST_P(FixedStepOrder, ObservedOrderMatchesTableau) {
  const OrderCase c = GetParam();
  double previous_error = 0.0;
  int n = c.n_coarse;
  for (int level = 0; level < 4; ++level, n *= 2) {
    long steps = 0;
    const double error = fixed_step_error(c, n, &steps);
    EXPECT_EQ(steps, n) << c.method;
    if (level >= 2) {
      const double order = std::log2(previous_error / error);
      std::printf("  %s (%s): steps %d -> %d, error %.3e -> %.3e, observed order %.3f\n", c.method,
                  c.label, n / 2, n, previous_error, error, order);
      EXPECT_NEAR(order, c.expected_order, c.tolerance) << c.method << " at n = " << n;
    }
    previous_error = error;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Tableaus, FixedStepOrder,
    ::testing::Values(OrderCase{"rk4", Problem::Kepler05, 400, 4.0, 0.3, "rk4_kepler"},
                      OrderCase{"dopri5", Problem::Kepler05, 200, 5.0, 0.3, "dopri5_kepler"},
                      OrderCase{"arkode-erk", Problem::Kepler05, 200, 5.0, 0.3, "arkode_erk_kepler"},
                      OrderCase{"dop853", Problem::Oscillator, 16, 8.0, 0.3, "dop853_oscillator"},
                      // one-sided in effect: observed 7.6..7.9 below the roundoff floor
                      OrderCase{"dop853", Problem::Kepler01, 8, 7.7, 0.35, "dop853_kepler"}),
    [](const auto& info) { return std::string(info.param.label); });

struct AccuracyCase {
  const char* method;
  double kepler_factor;  ///< allowed global error / (rtol |x|) on the orbit
};

class AdaptiveAccuracy : public ::testing::TestWithParam<AccuracyCase> {};

std::string method_label(const char* m) {
  std::string s = m;
  for (char& ch : s) if (ch == '-') ch = '_';
  return s;
}

// y' = -y + sin t on [0, 10] (closed form): for every adaptive method the global error falls
// with rtol and stays within 100 rtol (contractive problem: global ~ local error).
TEST_P(AdaptiveAccuracy, ContractiveProblemErrorWithinHundredTimesTolerance) {
  const ForcedDecay sys;
  const double t_end = 10.0;
  double first = 0.0, last = 0.0;
  for (double rtol : {1e-5, 1e-7, 1e-9, 1e-11}) {
    IntegratorOptions o;
    o.method = GetParam().method;
    o.rtol = rtol;
    o.atol = rtol;
    Vector x0(1);
    x0 << 0.0;
    const double error = std::abs(integrate(sys, x0, t_end, o)[0] - ForcedDecay::exact(t_end));
    std::printf("  %s forced decay rtol %.0e: error %.3e\n", o.method.c_str(), rtol, error);
    EXPECT_LT(error, 100.0 * rtol) << o.method << " rtol " << rtol;
    if (rtol == 1e-5) first = error;
    last = error;
  }
  // A coarse run can be lucky (dop853 at 1e-5 lands 1.5e-9 off), so the decrease is checked
  // over the whole range of six decades.
  EXPECT_LT(last, 1e-3 * first) << GetParam().method;
}

// Kepler e = 0.2, one period: the orbit's phase error accumulates, so the global error grows
// past the local tolerance. The explicit RK methods stay within 100 rtol |x|;
// CVODE's BDF (order <= 5, variable step) was measured at 800..3200 rtol |x| and is held to
// 1e4 rtol |x| (docs/integrators.md: prefer an RK method for orbits); imex-ark (no implicit part
// here: its explicit 4(3) table) was measured at 380..940 and is held to 2e3.
TEST_P(AdaptiveAccuracy, KeplerErrorFollowsTolerance) {
  const Kepler sys(0.2);
  const double t_end = 2.0 * M_PI;
  const Vector exact = sys.exact(t_end);
  double previous = std::numeric_limits<double>::infinity();
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    IntegratorOptions o;
    o.method = GetParam().method;
    o.rtol = rtol;
    o.atol = rtol;
    const double error = (integrate(sys, sys.initial(), t_end, o) - exact).norm();
    std::printf("  %s kepler rtol %.0e: error %.3e (%.0f rtol |x|)\n", o.method.c_str(), rtol, error,
                error / (rtol * exact.norm()));
    EXPECT_LT(error, GetParam().kepler_factor * rtol * exact.norm()) << o.method << " rtol " << rtol;
    EXPECT_LT(error, previous) << o.method << " rtol " << rtol;
    previous = error;
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, AdaptiveAccuracy,
                         ::testing::Values(AccuracyCase{"dopri5", 100.0}, AccuracyCase{"dop853", 100.0},
                                           AccuracyCase{"cvode", 1e4}, AccuracyCase{"arkode-erk", 100.0},
                                           // ARK4(3)7L's explicit table, order 4 with a 3rd-order
                                           // estimate: measured 380..940 rtol |x| on the orbit
                                           AccuracyCase{"imex-ark", 2e3}),
                         [](const auto& info) { return method_label(info.param.method); });

}  // namespace
}  // namespace kosmodyn::sim
