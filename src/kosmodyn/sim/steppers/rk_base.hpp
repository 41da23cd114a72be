#pragma once
// The loop shared by the one-step Runge-Kutta steppers (explicit_rk.cpp, imex_ark.cpp): state,
// statistics, the fixed-step and the adaptive (Hairer PI controller) step loops, the starting
// step, restart, failure messages. A method supplies its stages, error norm and dense output.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/steppers/stepper_common.hpp"

namespace kosmodyn::sim::detail {

inline constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

/// Step-size controller constants (Hairer's defaults for each code).
struct ControllerConstants {
  double error_exponent;  ///< 1 / (order of the error estimate + 1) ... the "expo1" of Hairer
  double beta;            ///< PI stabilisation (Gustafsson); 0 = plain I controller
  double fac_min;         ///< smallest h_new / h
  double fac_max;         ///< largest h_new / h
  double safety;
  int order_for_initial_step;
};

/// Shared machinery: state, statistics, fixed and adaptive step loops, failure messages.
/// A concrete method supplies the stages (attempt), the error norm and the dense output.
class ExplicitRkBase : public Stepper {
 public:
  ExplicitRkBase(const IntegratorOptions& options, std::size_t stage_buffers, bool adaptive,
                 ControllerConstants controller, const char* name)
      : opt_(options), adaptive_(adaptive), ctl_(controller), name_(name),
        k_(stage_buffers) {}

  void reset(const HybridSystem& system, double t, const Vector& x) override { start(system, t, x, false, true); }
  void restart(const HybridSystem& system, double t, const Vector& x) override {
    // Keep the step size the error control had reached: a fresh estimate costs an RHS
    // evaluation and, for a 100 Hz controller, usually a second step per tick interval.
    // The hybrid loop restarts with a state it has just checked (after a tick or an event
    // handler), so the check is not repeated.
    start(system, t, x, sys_ == &system && stats_.steps > 0 && h_ > 0.0, false);
  }

  void start(const HybridSystem& system, double t, const Vector& x, bool keep_step_size, bool check_state = true) {
    require_valid_start(name_, system, t, x);
    const auto n = static_cast<Eigen::Index>(system.state_size());
    // A restart of the same system (every sample tick) keeps the tolerances: recomputing them
    // would allocate at every tick.
    const bool same_system = sys_ == &system && x_.size() == n && atol_.size() == n;
    sys_ = &system;
    if (x_.size() != n) allocate(n);
    if (!same_system) atol_ = absolute_tolerances(system, opt_);
    t_ = t_prev_ = t;
    x_ = x;
    x_prev_ = x;
    if (check_state) require_finite(system, t, x_, "initial value");
    if (eval(t, x_, f_) == RhsStatus::Retry) {
      throw IntegrationError(t, "the right-hand side refuses the state at the (re)start "
                                "(RhsStatus::Retry)");
    }
    require_finite(system, t, f_, "derivative");
    f_prev_ = f_;
    f_pending_ = false;
    fixed_base_t_ = t;
    fixed_count_ = 0;
    facold_ = 1e-4;
    last_rejected_ = false;
    dense_valid_ = false;
    if (adaptive_ && !keep_step_size) {
      h_ = opt_.initial_step_s > 0.0 ? opt_.initial_step_s : initial_step();
      h_ = std::max(std::min(h_, opt_.max_step_s), opt_.min_step_s);
    }
  }

  void step(double t_limit) override {
    if (sys_ == nullptr) throw std::logic_error(std::string(name_) + ": step() before reset()");
    if (!(t_limit > t_)) {
      throw std::invalid_argument(
          format("%s step: t_limit = %.17g s must be after t = %.17g s", name_, t_limit, t_));
    }
    if (stats_.steps >= opt_.max_steps) {
      throw IntegrationError(t_, format("too many steps (max_steps = %ld), h = %.3g s", opt_.max_steps,
                                        adaptive_ ? h_ : opt_.fixed_step_s) +
                                     largest_error_text());
    }
    if (adaptive_) {
      adaptive_step(t_limit);
    } else {
      fixed_step(t_limit);
    }
  }

  double t() const override { return t_; }
  double t_prev() const override { return t_prev_; }
  const Vector& x() const override { return x_; }

  void interpolate(double t, Vector& x_out) const override {
    if (interpolation_at_step_ends(name_, t, t_prev_, t_, x_prev_, x_, x_out)) return;
    const double h = t_ - t_prev_;
    if (!dense_valid_) {
      prepare_dense(h);
      dense_valid_ = true;
    }
    x_out.resize(x_.size());
    evaluate_dense((t - t_prev_) / h, h, x_out);
  }

  StepperStats stats() const override { return stats_; }
  std::string name() const override { return name_; }

 protected:
  /// One trial step of size h from (t_, x_, f_) ending at t_new: fills x_new_ and f_new()
  /// (and whatever the error norm needs). Returns Retry when the system refuses a stage.
  virtual RhsStatus attempt(double h, double t_new) = 0;
  /// Weighted RMS error of the last attempt (<= 1: accept); NaN when not finite. Also fills
  /// err_ with the per-component error estimate (for messages).
  virtual double error_norm(double h) = 0;
  /// Builds the dense output of the last accepted step (may evaluate the RHS: mutable).
  virtual void prepare_dense(double h) const = 0;
  virtual void evaluate_dense(double theta, double h, Vector& x_out) const = 0;
  /// Buffer holding the derivative at x_new_ after attempt().
  virtual Vector& f_new() = 0;

  RhsStatus eval(double t, const Vector& x, Vector& f) const {
    ++stats_.rhs_evaluations;
    return sys_->derivatives(t, x, f);
  }

  /// Stage derivative j of the current attempt (j = 0 is f_ at the step start).
  const Vector& K(std::size_t j) const { return j == 0 ? f_ : k_[j]; }

  /// sk_i = atol_i + rtol * max(|x_i|, |x_new_i|) (Hairer's weights).
  double weight(Eigen::Index i) const {
    return atol_[i] + opt_.rtol * std::max(std::abs(x_[i]), std::abs(x_new_[i]));
  }

  const HybridSystem* sys_ = nullptr;
  IntegratorOptions opt_;
  bool adaptive_;
  ControllerConstants ctl_;
  const char* name_;
  Vector atol_;
  double t_ = 0.0, t_prev_ = 0.0;
  Vector x_, x_prev_, x_new_, f_prev_, err_, tmp_;
  /// Derivative at (t_, x_). Mutable: a stepper that computes it lazily (rk4) fills it on demand.
  mutable Vector f_;
  /// rk4: the derivative at the end of a step is not computed with the step, because the hybrid
  /// loop restarts the stepper at every sample tick (which recomputes it from the new discrete
  /// state anyway); it is computed when the next step or the dense output needs it.
  bool lazy_end_derivative_ = false;
  bool skip_end_ = false;  ///< this attempt need not compute the end derivative
  mutable bool f_pending_ = false;
  void ensure_end_derivative() const {
    if (!f_pending_) return;
    f_pending_ = false;
    if (eval(t_, x_, f_) == RhsStatus::Retry)
      throw IntegrationError(t_, std::string(name_) + ": the right-hand side refuses the state at the end of a step (RhsStatus::Retry)");
    require_finite(*sys_, t_, f_, "derivative");
  }
  std::vector<Vector> k_;  // stage derivatives 1..S-1 of the current attempt
  mutable StepperStats stats_;
  mutable bool dense_valid_ = false;

 private:
  void allocate(Eigen::Index n) {
    for (Vector* v : {&x_, &x_prev_, &x_new_, &f_, &f_prev_, &err_, &tmp_}) v->setZero(n);
    for (Vector& k : k_) k.setZero(n);
    allocate_method(n);
  }

 protected:
  virtual void allocate_method(Eigen::Index /*n*/) {}

 private:
  // Hairer's starting step (dopri5.f, HINIT; Solving ODEs I, II.4).
  double initial_step() {
    const Eigen::Index n = x_.size();
    double dnf = 0.0, dny = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sk = atol_[i] + opt_.rtol * std::abs(x_[i]);
      dnf += (f_[i] / sk) * (f_[i] / sk);
      dny += (x_[i] / sk) * (x_[i] / sk);
    }
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
    h = std::min(h, opt_.max_step_s);
    tmp_ = x_ + h * f_;
    Vector& f1 = err_;  // scratch
    if (eval(t_ + h, tmp_, f1) == RhsStatus::Retry || first_non_finite(f1) != static_cast<std::size_t>(n)) {
      return h;
    }
    double der2 = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sk = atol_[i] + opt_.rtol * std::abs(x_[i]);
      der2 += ((f1[i] - f_[i]) / sk) * ((f1[i] - f_[i]) / sk);
    }
    der2 = std::sqrt(der2) / h;
    const double der12 = std::max(der2, std::sqrt(dnf));
    const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3)
                                     : std::pow(0.01 / der12, 1.0 / ctl_.order_for_initial_step);
    // Hairer caps the guess at 100 h0, with h0 = 0.01 |y0| / |f0|; for a state that starts at
    // ~0 (a switching surface) that is ~1e-16 s. Never start more than 1e3 below the
    // curvature estimate h1 (the error control rejects a guess that is too large).
    const double h_cap = std::min(h1, opt_.max_step_s);
    return std::max(std::min(100.0 * h, h_cap), 1e-3 * h_cap);
  }

  void accept(double t_new) {
    t_prev_ = t_;
    t_ = t_new;
    x_prev_.swap(x_);
    x_.swap(x_new_);
    f_prev_.swap(f_);
    f_.swap(f_new());
    ++stats_.steps;
    dense_valid_ = false;
  }

  void fixed_step(double t_limit) {
    const double h0 = opt_.fixed_step_s;
    double t_new = fixed_base_t_ + static_cast<double>(fixed_count_ + 1) * h0;
    const bool land = t_new + kLandingSlack * h0 >= t_limit;
    if (land) t_new = t_limit;
    const double h = t_new - t_;
    // rk4 skips the end derivative only on a step that lands on t_limit (a sample tick or the
    // end), where the loop restarts and evaluates it anyway from the new discrete state; inside
    // the interval it is computed and checked with the step, as before.
    skip_end_ = lazy_end_derivative_ && land;
    if (attempt(h, t_new) == RhsStatus::Retry) {
      throw IntegrationError(t_, format("the right-hand side asked for a smaller step "
                                        "(RhsStatus::Retry) at h = %.3g s, but %s runs at a fixed step",
                                        h, name_));
    }
    require_finite(*sys_, t_new, x_new_, "value");
    if (!skip_end_) require_finite(*sys_, t_new, f_new(), "derivative");
    accept(t_new);
    f_pending_ = skip_end_;
    if (land) {
      fixed_base_t_ = t_limit;
      fixed_count_ = 0;
    } else {
      ++fixed_count_;
    }
  }

  void adaptive_step(double t_limit) {
    double h = std::min(h_, opt_.max_step_s);
    nonfinite_ = kNone;
    retries_ = 0;
    for (;;) {
      const bool land = t_ + h * (1.0 + kLandingSlack) >= t_limit;
      const double h_try = land ? t_limit - t_ : h;
      if (!land && (h < opt_.min_step_s || t_ + h == t_)) {
        throw IntegrationError(t_, format("step size underflow: h = %.3g s < min_step_s = %.3g s", h,
                                          opt_.min_step_s) +
                                       largest_error_text());
      }
      const double t_new = land ? t_limit : t_ + h_try;
      double err = std::numeric_limits<double>::quiet_NaN();
      if (attempt(h_try, t_new) == RhsStatus::Retry) {
        ++retries_;
      } else {
        err = error_norm(h_try);
        // dop853's error estimate does not see the FSAL derivative; a NaN there must not
        // slip into the next step.
        if (first_non_finite(f_new()) != static_cast<std::size_t>(f_new().size())) {
          err = std::numeric_limits<double>::quiet_NaN();
        }
        if (!std::isfinite(err)) {
          std::size_t i = first_non_finite(x_new_);
          nonfinite_ = i < static_cast<std::size_t>(x_new_.size()) ? i : first_non_finite(f_new());
        }
      }
      if (!std::isfinite(err)) {  // refused or NaN/inf: shrink hard and try again
        ++stats_.rejected_steps;
        last_rejected_ = true;
        h = 0.25 * h_try;
        continue;
      }
      const double fac11 = std::pow(err, ctl_.error_exponent);
      if (err <= 1.0) {
        double fac = fac11 / std::pow(facold_, ctl_.beta);
        fac = std::clamp(fac / ctl_.safety, 1.0 / ctl_.fac_max, 1.0 / ctl_.fac_min);
        double h_new = h_try / fac;
        facold_ = std::max(err, 1e-4);
        if (last_rejected_) h_new = std::min(h_new, h_try);
        last_rejected_ = false;
        accept(t_new);
        // A step clipped to land on t_limit says little about the step accuracy allows.
        h_ = std::min(land ? std::max(h_new, h) : h_new, opt_.max_step_s);
        return;
      }
      ++stats_.rejected_steps;
      last_rejected_ = true;
      h = h_try / std::min(1.0 / ctl_.fac_min, fac11 / ctl_.safety);
    }
  }

  std::string largest_error_text() const {
    std::string text;
    if (nonfinite_ != kNone && nonfinite_ < static_cast<std::size_t>(x_.size())) {
      text += "; trial steps make " + describe_component(*sys_, nonfinite_) + " NaN or infinite";
    } else if (err_.size() > 0 && x_new_.size() == err_.size()) {
      Eigen::Index worst = -1;
      double worst_value = -1.0;
      for (Eigen::Index i = 0; i < err_.size(); ++i) {
        const double v = std::abs(err_[i]) / weight(i);
        if (std::isfinite(v) && v > worst_value) {
          worst_value = v;
          worst = i;
        }
      }
      if (worst >= 0 && worst_value > 0.0) {
        text += "; largest error estimate in " + describe_component(*sys_, static_cast<std::size_t>(worst));
      }
    }
    if (retries_ > 0) text += format("; the right-hand side refused %ld trial steps (Retry)", retries_);
    return text;
  }

  double h_ = 0.0;  // proposed next step
  double facold_ = 1e-4;
  bool last_rejected_ = false;
  double fixed_base_t_ = 0.0;
  long fixed_count_ = 0;
  std::size_t nonfinite_ = kNone;
  long retries_ = 0;
};

}  // namespace kosmodyn::sim::detail
