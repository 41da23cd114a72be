#pragma once
// Pieces shared by every stepper: option checks, tolerance weights, failure messages.
#include <cstddef>
#include <string>

#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim::detail {

/// "state 3 (sat2.L)": how a message names a component.
std::string describe_component(const HybridSystem& system, std::size_t i);

/// Index of the first non-finite entry of v, or v.size() when all are finite.
std::size_t first_non_finite(const Vector& v);

/// Throws IntegrationError(t, "<what> of state i (name) is NaN/inf") if v has a non-finite entry.
void require_finite(const HybridSystem& system, double t, const Vector& v, const char* what);

/// Per-component absolute tolerance atol * system.absolute_tolerance_scale, checked.
Vector absolute_tolerances(const HybridSystem& system, const IntegratorOptions& options);

/// Throws std::invalid_argument for options no stepper can use.
void validate_options(const IntegratorOptions& options);

/// printf-style formatting into a std::string (for the one-line failure messages).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

/// The checks of Stepper::reset/restart: x has the system's size and t is finite (throws
/// std::invalid_argument naming the stepper).
void require_valid_start(const char* stepper, const HybridSystem& system, double t, const Vector& x);

/// The common part of Stepper::interpolate over the last step [t_prev, t_now]: at either end
/// x_out is that end's state and the function returns true; a t outside the step (beyond a
/// 1e-12 h rounding margin) throws std::invalid_argument naming the stepper; otherwise false
/// (the caller interpolates).
bool interpolation_at_step_ends(const char* stepper, double t, double t_prev, double t_now, const Vector& x_prev,
                                const Vector& x_now, Vector& x_out);

/// The cubic Hermite interpolant through (x0, f0) and (x1, f1) over a step h, at s in [0, 1]
/// (3rd order, C1): the dense output of rk4 and imex-ark.
void cubic_hermite(double s, double h, const Vector& x0, const Vector& f0, const Vector& x1, const Vector& f1,
                   Vector& out);

/// A step that would end within this fraction of h before t_limit is stretched to land on it
/// (no sliver steps); Hairer's codes use the same 1 % rule.
inline constexpr double kLandingSlack = 0.01;

}  // namespace kosmodyn::sim::detail
