#include "kosmodyn/sim/steppers/stepper_common.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace kosmodyn::sim::detail {

std::string format(const char* fmt, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

std::string describe_component(const HybridSystem& system, std::size_t i) {
  return "state " + std::to_string(i) + " (" + system.state_name(i) + ")";
}

std::size_t first_non_finite(const Vector& v) {
  // The common case, all finite, by one vectorised sum of magnitudes (NaN and inf propagate into
  // it); only when it is not finite (a non-finite entry, or an overflow of the sum) is the index
  // searched.
  if (std::isfinite(v.cwiseAbs().sum())) return static_cast<std::size_t>(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return static_cast<std::size_t>(i);
  }
  return static_cast<std::size_t>(v.size());
}

void require_finite(const HybridSystem& system, double t, const Vector& v, const char* what) {
  const std::size_t i = first_non_finite(v);
  if (i == static_cast<std::size_t>(v.size())) return;
  const double value = v[static_cast<Eigen::Index>(i)];
  throw IntegrationError(t, std::string(what) + " of " + describe_component(system, i) + " is " +
                                (std::isnan(value) ? "NaN" : "infinite"));
}

Vector absolute_tolerances(const HybridSystem& system, const IntegratorOptions& options) {
  Vector scale;
  system.absolute_tolerance_scale(scale);
  const auto n = static_cast<Eigen::Index>(system.state_size());
  if (scale.size() != n) {
    throw std::invalid_argument(format(
        "absolute_tolerance_scale returned %ld entries, expected state_size() = %ld",
        static_cast<long>(scale.size()), static_cast<long>(n)));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(scale[i] > 0.0) || !std::isfinite(scale[i])) {
      throw std::invalid_argument("absolute_tolerance_scale of " +
                                  describe_component(system, static_cast<std::size_t>(i)) +
                                  " must be finite and > 0");
    }
  }
  return options.atol * scale;
}

void validate_options(const IntegratorOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(o.rtol)) throw std::invalid_argument("integrator rtol must be finite and > 0");
  if (!(std::isfinite(o.atol) && o.atol >= 0.0))
    throw std::invalid_argument("integrator atol must be finite and >= 0");
  if (o.atol == 0.0 && o.rtol <= 0.0)
    throw std::invalid_argument("integrator atol and rtol cannot both be 0");
  if (!positive(o.fixed_step_s))
    throw std::invalid_argument("integrator fixed_step_s must be finite and > 0");
  if (!(std::isfinite(o.initial_step_s) && o.initial_step_s >= 0.0))
    throw std::invalid_argument("integrator initial_step_s must be finite and >= 0 (0: automatic)");
  if (!(std::isfinite(o.min_step_s) && o.min_step_s >= 0.0))
    throw std::invalid_argument("integrator min_step_s must be finite and >= 0");
  if (!(o.max_step_s > 0.0)) throw std::invalid_argument("integrator max_step_s must be > 0");
  if (o.max_step_s < o.min_step_s)
    throw std::invalid_argument("integrator max_step_s must be >= min_step_s");
  if (o.max_steps <= 0) throw std::invalid_argument("integrator max_steps must be > 0");
  if (o.cvode_max_order < 1 || o.cvode_max_order > 5)
    throw std::invalid_argument("integrator cvode_max_order must be in 1..5");
}

void require_valid_start(const char* stepper, const HybridSystem& system, double t, const Vector& x) {
  const auto n = static_cast<Eigen::Index>(system.state_size());
  if (x.size() != n) {
    throw std::invalid_argument(format("%s reset: state has %ld entries, the system has %ld", stepper,
                                       static_cast<long>(x.size()), static_cast<long>(n)));
  }
  if (!std::isfinite(t)) throw std::invalid_argument(std::string(stepper) + " reset: t is not finite");
}

bool interpolation_at_step_ends(const char* stepper, double t, double t_prev, double t_now, const Vector& x_prev,
                                const Vector& x_now, Vector& x_out) {
  if (t == t_now) {
    x_out = x_now;
    return true;
  }
  if (t == t_prev) {
    x_out = x_prev;
    return true;
  }
  const double h = t_now - t_prev;
  const double fuzz = 1e-12 * std::abs(h);
  if (!(h > 0.0) || t < t_prev - fuzz || t > t_now + fuzz) {
    throw std::invalid_argument(format("%s interpolate: t = %.17g s outside the last step [%.17g, %.17g] s", stepper,
                                       t, t_prev, t_now));
  }
  return false;
}

void cubic_hermite(double s, double h, const Vector& x0, const Vector& f0, const Vector& x1, const Vector& f1,
                   Vector& out) {
  const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
  const double h10 = s * (1.0 - s) * (1.0 - s);
  const double h01 = s * s * (3.0 - 2.0 * s);
  const double h11 = s * s * (s - 1.0);
  out = h00 * x0 + (h10 * h) * f0 + h01 * x1 + (h11 * h) * f1;
}

}  // namespace kosmodyn::sim::detail
