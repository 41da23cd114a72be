// SUNDIALS 6.4 steppers: "cvode" (BDF, Newton, dense LU with a finite-difference Jacobian) and
// "arkode-erk" (ERKStep with a named Butcher table). Each owns its SUNContext and every SUNDIALS object (RAII), runs in one-step mode
// with tstop = t_limit, and gives dense output through the solvers' own interpolants.
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>

#include "kosmodyn/sim/steppers/factories.hpp"
#include "kosmodyn/sim/steppers/stepper_common.hpp"

namespace kosmodyn::sim::detail {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

/// The SUNDIALS context (profiler, logger) of one stepper; freed last.
class SunContextOwner {
 public:
  SunContextOwner() {
    if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) {
      throw std::runtime_error("SUNContext_Create failed");
    }
  }
  ~SunContextOwner() { SUNContext_Free(&ctx_); }
  SunContextOwner(const SunContextOwner&) = delete;
  SunContextOwner& operator=(const SunContextOwner&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

/// SUNDIALS' *GetReturnFlagName returns a malloc'ed string.
std::string take_flag_name(char* name) {
  std::string s = name != nullptr ? name : "unknown flag";
  std::free(name);
  return s;
}

struct Counters {
  long rejected = 0;
  long jacobians = 0;
};

/// Shared part of the SUNDIALS steppers. A derived class creates the solver memory and maps the
/// few calls whose names differ between CVODE, ERKStep and ARKStep.
class SundialsStepper : public Stepper {
 public:
  SundialsStepper(const IntegratorOptions& options, const char* name, void (*free_mem)(void**))
      : opt_(options), name_(name), free_mem_(free_mem) {}
  ~SundialsStepper() override { release(); }
  SundialsStepper(const SundialsStepper&) = delete;
  SundialsStepper& operator=(const SundialsStepper&) = delete;

  void reset(const HybridSystem& system, double t, const Vector& x) override { start(system, t, x, false); }
  void restart(const HybridSystem& system, double t, const Vector& x) override { start(system, t, x, true); }

  void start(const HybridSystem& system, double t, const Vector& x, bool keep_step_size) {
    require_valid_start(name_, system, t, x);
    const auto n = static_cast<Eigen::Index>(system.state_size());
    if (n == 0) throw std::invalid_argument(std::string(name_) + ": the system has no states");
    sys_ = &system;
    require_finite(system, t, x, "initial value");
    // Check the derivative at the (re)start ourselves: SUNDIALS would only say "first call
    // to the RHS failed", without naming the component.
    xbuf_ = x;
    fbuf_.setZero(n);
    ++rhs_calls_;
    if (system.derivatives(t, xbuf_, fbuf_) == RhsStatus::Retry) {
      throw IntegrationError(t, "the right-hand side refuses the state at the (re)start "
                                "(RhsStatus::Retry)");
    }
    require_finite(system, t, fbuf_, "derivative");

    if (mem_ != nullptr && n_ != n) release();
    const Vector atol = absolute_tolerances(system, opt_);
    if (mem_ == nullptr) {
      n_ = n;
      y_ = N_VNew_Serial(n, ctx_.get());
      atol_v_ = N_VNew_Serial(n, ctx_.get());
      dky_ = N_VNew_Serial(n, ctx_.get());
      ele_ = N_VNew_Serial(n, ctx_.get());
      ewt_ = N_VNew_Serial(n, ctx_.get());
      if (!y_ || !atol_v_ || !dky_ || !ele_ || !ewt_) throw std::runtime_error("N_VNew_Serial failed");
      copy_in(x, y_);
      copy_in(atol, atol_v_);
      mem_ = create(t);
      if (mem_ == nullptr) throw std::runtime_error(std::string(name_) + ": creating the solver failed");
      check(configure(), "configuring the solver");
    } else {
      const Counters before = counters();
      copy_in(x, y_);
      copy_in(atol, atol_v_);
      check(reinit(t, keep_step_size), "re-initialising the solver");
      const Counters after = counters();  // ReInit zeroes some counters, Reset keeps them
      base_.rejected += before.rejected - after.rejected;
      base_.jacobians += before.jacobians - after.jacobians;
    }
    check(set_tolerances(), "setting the tolerances");
    t_ = t_prev_ = t;
    x_ = x;
    x_prev_ = x;
  }

  void step(double t_limit) override {
    if (mem_ == nullptr) throw std::logic_error(std::string(name_) + ": step() before reset()");
    if (!(t_limit > t_)) {
      throw std::invalid_argument(
          format("%s step: t_limit = %.17g s must be after t = %.17g s", name_, t_limit, t_));
    }
    if (steps_ >= opt_.max_steps) {
      throw IntegrationError(t_, format("too many steps (max_steps = %ld), h = %.3g s",
                                        opt_.max_steps, current_step()) +
                                     largest_error_text());
    }
    check(set_stop_time(t_limit), "setting the stop time");
    pending_ = nullptr;
    nonfinite_ = kNone;
    retries_ = 0;
    last_error_.clear();
    double t_ret = t_;
    const int flag = evolve(t_limit, &t_ret);
    if (pending_) std::rethrow_exception(pending_);
    if (flag < 0) fail(flag);
    t_prev_ = t_;
    t_ = t_ret;
    x_prev_.swap(x_);
    x_.resize(n_);
    copy_out(y_, x_);
    require_finite(*sys_, t_, x_, "value");
    ++steps_;
  }

  double t() const override { return t_; }
  double t_prev() const override { return t_prev_; }
  const Vector& x() const override { return x_; }

  void interpolate(double t, Vector& x_out) const override {
    if (interpolation_at_step_ends(name_, t, t_prev_, t_, x_prev_, x_, x_out)) return;
    // The solver's own interpolant covers its last internal step [t_cur - h_last, t_cur];
    // keep t inside it (they differ from [t_prev, t] only by rounding).
    const double t_cur = current_time();
    const double t_lo = t_cur - std::abs(last_step());
    const double tq = std::clamp(t, std::min(t_lo, t_cur), t_cur);
    const int flag = get_dky(tq, dky_);
    if (flag < 0) {
      throw std::invalid_argument(format("%s interpolate at t = %.17g s failed: %s", name_, t,
                                         flag_name(flag).c_str()));
    }
    x_out.resize(n_);
    copy_out(dky_, x_out);
  }

  StepperStats stats() const override {
    StepperStats s;
    s.steps = steps_;
    s.rhs_evaluations = rhs_calls_;
    if (mem_ != nullptr) {
      const Counters c = counters();
      s.rejected_steps = base_.rejected + c.rejected;
      s.jacobian_evaluations = base_.jacobians + c.jacobians;
    }
    return s;
  }
  std::string name() const override { return name_; }

 protected:
  virtual void* create(double t) = 0;
  virtual int configure() = 0;  ///< options after creation (tables, linear solver, limits)
  /// keep_step_size: a restart of the same run (ARKODE's Reset keeps its step-size history).
  virtual int reinit(double t, bool keep_step_size) = 0;
  virtual int set_tolerances() = 0;
  virtual int set_stop_time(double t_stop) = 0;
  virtual int evolve(double t_limit, double* t_ret) = 0;
  virtual int get_dky(double t, N_Vector out) const = 0;
  virtual Counters counters() const = 0;
  virtual double current_time() const = 0;
  virtual double current_step() const = 0;
  virtual double last_step() const = 0;
  virtual int est_local_errors(N_Vector out) const = 0;
  virtual int err_weights(N_Vector out) const = 0;
  virtual std::string flag_name(int flag) const = 0;

  static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<SundialsStepper*>(user_data);
    try {
      copy_out(y, self->xbuf_);
      ++self->rhs_calls_;
      if (self->sys_->derivatives(t, self->xbuf_, self->fbuf_) == RhsStatus::Retry) {
        ++self->retries_;
        return 1;  // recoverable: the solver retries with a smaller step
      }
      const std::size_t bad = first_non_finite(self->fbuf_);
      if (bad != static_cast<std::size_t>(self->fbuf_.size())) {
        self->nonfinite_ = bad;
        return 1;
      }
      copy_in(self->fbuf_, ydot);
      return 0;
    } catch (...) {
      // Never let a C++ exception cross the C library; rethrown after the solver returns.
      self->pending_ = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int code, const char* /*module*/, const char* function, char* msg,
                            void* user_data) {
    if (code >= 0) return;  // warnings: not an error, and nothing is printed
    auto* self = static_cast<SundialsStepper*>(user_data);
    self->last_error_ = std::string(function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
  }

  int common_limits(int (*set_min)(void*, sunrealtype), int (*set_max)(void*, sunrealtype),
                    int (*set_init)(void*, sunrealtype)) {
    int flag = 0;
    if (opt_.min_step_s > 0.0) flag = std::min(flag, set_min(mem_, opt_.min_step_s));
    if (std::isfinite(opt_.max_step_s)) flag = std::min(flag, set_max(mem_, opt_.max_step_s));
    if (opt_.initial_step_s > 0.0) flag = std::min(flag, set_init(mem_, opt_.initial_step_s));
    return flag;
  }

  /// Dense LU linear solver for the Newton iterations (finite-difference Jacobian).
  void make_dense_linear_solver() {
    A_ = SUNDenseMatrix(n_, n_, ctx_.get());
    if (A_ == nullptr) throw std::runtime_error("SUNDenseMatrix failed");
    LS_ = SUNLinSol_Dense(y_, A_, ctx_.get());
    if (LS_ == nullptr) throw std::runtime_error("SUNLinSol_Dense failed");
  }

  IntegratorOptions opt_;
  const char* name_;
  SunContextOwner ctx_;
  void* mem_ = nullptr;
  N_Vector y_ = nullptr, atol_v_ = nullptr, dky_ = nullptr, ele_ = nullptr, ewt_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;

 private:
  static void copy_in(const Vector& v, N_Vector out) {
    std::copy(v.data(), v.data() + v.size(), N_VGetArrayPointer(out));
  }
  static void copy_out(N_Vector in, Vector& v) {
    const sunrealtype* p = N_VGetArrayPointer(in);
    std::copy(p, p + v.size(), v.data());
  }

  void check(int flag, const char* what) const {
    if (flag < 0) {
      throw std::runtime_error(std::string(name_) + ": " + what + " failed: " + flag_name(flag) +
                               (last_error_.empty() ? "" : " (" + last_error_ + ")"));
    }
  }

  [[noreturn]] void fail(int flag) {
    std::string msg = std::string(name_) + " failed (" + flag_name(flag) + ")";
    if (!last_error_.empty()) msg += ": " + last_error_;
    msg += format("; h = %.3g s", current_step());
    msg += largest_error_text();
    throw IntegrationError(current_time(), msg);
  }

  std::string largest_error_text() const {
    std::string text;
    if (nonfinite_ != kNone) {
      text += "; trial steps make the derivative of " + describe_component(*sys_, nonfinite_) +
              " NaN or infinite";
    } else if (est_local_errors(ele_) >= 0 && err_weights(ewt_) >= 0) {
      const sunrealtype* e = N_VGetArrayPointer(ele_);
      const sunrealtype* w = N_VGetArrayPointer(ewt_);
      Eigen::Index worst = -1;
      double worst_value = 0.0;
      for (Eigen::Index i = 0; i < n_; ++i) {
        const double v = std::abs(e[i] * w[i]);
        if (std::isfinite(v) && v > worst_value) {
          worst_value = v;
          worst = i;
        }
      }
      if (worst >= 0) {
        text += "; largest error estimate in " + describe_component(*sys_, static_cast<std::size_t>(worst));
      }
    }
    if (retries_ > 0) text += format("; the right-hand side refused %ld trial steps (Retry)", retries_);
    return text;
  }

  void release() {
    if (mem_ != nullptr) free_mem_(&mem_);
    mem_ = nullptr;
    if (LS_ != nullptr) SUNLinSolFree(LS_);
    if (A_ != nullptr) SUNMatDestroy(A_);
    LS_ = nullptr;
    A_ = nullptr;
    for (N_Vector* v : {&y_, &atol_v_, &dky_, &ele_, &ewt_}) {
      if (*v != nullptr) N_VDestroy(*v);
      *v = nullptr;
    }
    base_ = Counters{};
  }

  void (*free_mem_)(void**);
  const HybridSystem* sys_ = nullptr;
  Eigen::Index n_ = 0;
  double t_ = 0.0, t_prev_ = 0.0;
  Vector x_, x_prev_, xbuf_, fbuf_;
  long steps_ = 0;
  long rhs_calls_ = 0;
  Counters base_;
  std::exception_ptr pending_;
  std::size_t nonfinite_ = kNone;
  long retries_ = 0;
  std::string last_error_;
};

/// CVODE: variable-order BDF (1..5), Newton iteration, dense direct linear solver with a
/// difference-quotient Jacobian. The method for stiff systems (taut tethers, fast actuators).
class CvodeStepper final : public SundialsStepper {
 public:
  explicit CvodeStepper(const IntegratorOptions& o) : SundialsStepper(o, "cvode", &CVodeFree) {}

 protected:
  void* create(double t) override {
    void* mem = CVodeCreate(CV_BDF, ctx_.get());
    if (mem != nullptr && CVodeInit(mem, &rhs_callback, t, y_) < 0) CVodeFree(&mem);
    return mem;
  }
  int configure() override {
    int flag = CVodeSetUserData(mem_, this);
    flag = std::min(flag, CVodeSetErrHandlerFn(mem_, &error_handler, this));
    make_dense_linear_solver();
    flag = std::min(flag, CVodeSetLinearSolver(mem_, LS_, A_));
    flag = std::min(flag, CVodeSetMaxOrd(mem_, opt_.cvode_max_order));
    flag = std::min(flag, CVodeSetMaxNumSteps(mem_, std::numeric_limits<int>::max()));
    flag = std::min(flag, common_limits(&CVodeSetMinStep, &CVodeSetMaxStep, &CVodeSetInitStep));
    return flag;
  }
  // CVODE restarts at order 1 either way (its history is the Nordsieck array).
  int reinit(double t, bool /*keep_step_size*/) override { return CVodeReInit(mem_, t, y_); }
  int set_tolerances() override { return CVodeSVtolerances(mem_, opt_.rtol, atol_v_); }
  int set_stop_time(double t_stop) override { return CVodeSetStopTime(mem_, t_stop); }
  int evolve(double t_limit, double* t_ret) override {
    return CVode(mem_, t_limit, y_, t_ret, CV_ONE_STEP);
  }
  int get_dky(double t, N_Vector out) const override { return CVodeGetDky(mem_, t, 0, out); }
  Counters counters() const override {
    long etf = 0, ncf = 0, nje = 0;
    CVodeGetNumErrTestFails(mem_, &etf);
    CVodeGetNumNonlinSolvConvFails(mem_, &ncf);
    CVodeGetNumJacEvals(mem_, &nje);
    return {etf + ncf, nje};
  }
  double current_time() const override {
    sunrealtype t = 0.0;
    CVodeGetCurrentTime(mem_, &t);
    return t;
  }
  double current_step() const override {
    sunrealtype h = 0.0;
    CVodeGetCurrentStep(mem_, &h);
    return h;
  }
  double last_step() const override {
    sunrealtype h = 0.0;
    CVodeGetLastStep(mem_, &h);
    return h;
  }
  int est_local_errors(N_Vector out) const override { return CVodeGetEstLocalErrors(mem_, out); }
  int err_weights(N_Vector out) const override { return CVodeGetErrWeights(mem_, out); }
  std::string flag_name(int flag) const override { return take_flag_name(CVodeGetReturnFlagName(flag)); }
};

/// ARKODE ERKStep: explicit RK with a table from SUNDIALS' library of Butcher tables.
class ArkodeErkStepper final : public SundialsStepper {
 public:
  explicit ArkodeErkStepper(const IntegratorOptions& o)
      : SundialsStepper(o, "arkode-erk", &ERKStepFree),
        table_(o.arkode_table.empty() ? "ARKODE_DORMAND_PRINCE_7_4_5" : o.arkode_table) {}

 protected:
  void* create(double t) override { return ERKStepCreate(&rhs_callback, t, y_, ctx_.get()); }
  int configure() override {
    int flag = ERKStepSetUserData(mem_, this);
    flag = std::min(flag, ERKStepSetErrHandlerFn(mem_, &error_handler, this));
    if (ERKStepSetTableName(mem_, table_.c_str()) < 0) {
      throw std::invalid_argument("arkode-erk: unknown explicit Butcher table '" + table_ +
                                  "' (e.g. ARKODE_DORMAND_PRINCE_7_4_5, ARKODE_VERNER_8_5_6)");
    }
    if (!opt_.adaptive) flag = std::min(flag, ERKStepSetFixedStep(mem_, opt_.fixed_step_s));
    flag = std::min(flag, ERKStepSetMaxNumSteps(mem_, std::numeric_limits<int>::max()));
    flag = std::min(flag, common_limits(&ERKStepSetMinStep, &ERKStepSetMaxStep, &ERKStepSetInitStep));
    return flag;
  }
  int reinit(double t, bool keep_step_size) override {
    return keep_step_size ? ERKStepReset(mem_, t, y_) : ERKStepReInit(mem_, &rhs_callback, t, y_);
  }
  int set_tolerances() override { return ERKStepSVtolerances(mem_, opt_.rtol, atol_v_); }
  int set_stop_time(double t_stop) override { return ERKStepSetStopTime(mem_, t_stop); }
  int evolve(double t_limit, double* t_ret) override {
    return ERKStepEvolve(mem_, t_limit, y_, t_ret, ARK_ONE_STEP);
  }
  int get_dky(double t, N_Vector out) const override { return ERKStepGetDky(mem_, t, 0, out); }
  Counters counters() const override {
    long etf = 0;
    ERKStepGetNumErrTestFails(mem_, &etf);
    return {etf, 0};
  }
  double current_time() const override {
    sunrealtype t = 0.0;
    ERKStepGetCurrentTime(mem_, &t);
    return t;
  }
  double current_step() const override {
    sunrealtype h = 0.0;
    ERKStepGetCurrentStep(mem_, &h);
    return h;
  }
  double last_step() const override {
    sunrealtype h = 0.0;
    ERKStepGetLastStep(mem_, &h);
    return h;
  }
  int est_local_errors(N_Vector out) const override { return ERKStepGetEstLocalErrors(mem_, out); }
  int err_weights(N_Vector out) const override { return ERKStepGetErrWeights(mem_, out); }
  std::string flag_name(int flag) const override { return take_flag_name(ERKStepGetReturnFlagName(flag)); }

 private:
  std::string table_;
};

}  // namespace

std::unique_ptr<Stepper> make_cvode_stepper(const IntegratorOptions& o) { return std::make_unique<CvodeStepper>(o); }
std::unique_ptr<Stepper> make_arkode_erk_stepper(const IntegratorOptions& o) { return std::make_unique<ArkodeErkStepper>(o); }

}  // namespace kosmodyn::sim::detail
