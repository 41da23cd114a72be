// "imex-ark": additive (IMEX) Runge-Kutta for a system that splits its right-hand side into a
// stiff part f_I and the rest, f = f_E + f_I (HybridSystem::split_derivatives). Kennedy &
// Carpenter's pairs: an explicit table for f_E and an L-stable, stiffly accurate ESDIRK table
// for f_I with the same b, c and embedding (Kennedy & Carpenter, Appl. Numer. Math. 44 (2003)
// 139-181; ARK4(3)7L[2]SA: Kennedy & Carpenter, Appl. Numer. Math. 136 (2019) 183-205).
// Default ARK4(3)7L[2]SA, the fastest of the four on the Fig. 5 tether run (docs/benchmarks.md).
// "imex-dop853": imex-ark while the system says its stiff part is active, dop853 otherwise.
//
// The coefficients are not typed here: they are loaded from SUNDIALS' ARKODE library of Butcher
// tables (ARKodeButcherTable_Load*ByName), the ones the SUNDIALS team maintains; tests/sim
// check the orders they give on problems with closed-form solutions.
//
// Why a hand-written loop and not ARKODE's ARKStep: ARKStep solves each implicit stage as one
// Newton system over the whole state with a SUNDIALS linear solver, and its per-step overhead
// is already 5x that of our explicit loop for the ERK methods on the 42-state Fig. 5 system
// (docs/benchmarks.md). Here the implicit stage equation z = a + gamma f_I(t, z) is solved by
// the system itself (HybridSystem::solve_implicit), which knows its structure: for the tether
// model each tether decouples into 4 unknowns with a closed-form Newton step.
//
// Dense output: the cubic Hermite interpolant through (x, f) at both ends of the step (3rd
// order; the tables have no continuous extension in ARKODE's library).
// arkode_butcher.h uses FILE without including <cstdio> (SUNDIALS 6.4).
#include <cstdio>

#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/sim/steppers/factories.hpp"
#include "kosmodyn/sim/steppers/rk_base.hpp"
#include "kosmodyn/sim/steppers/stepper_common.hpp"

namespace kosmodyn::sim::detail {
namespace {

/// One ARK pair, row-major s x s matrices.
struct ArkPair {
  int stages = 0, order = 0, embedded_order = 0;
  std::vector<double> c, b, d, AE, AI;
  double ae(int i, int j) const { return AE[static_cast<std::size_t>(i * stages + j)]; }
  double ai(int i, int j) const { return AI[static_cast<std::size_t>(i * stages + j)]; }
};

struct PairNames {
  const char* short_name;
  const char* erk;
  const char* dirk;
};
constexpr PairNames kPairs[] = {
    {"ARK548L2SA", "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_ARK548L2SA_DIRK_8_4_5"},
    {"ARK548L2SAb", "ARKODE_ARK548L2SAb_ERK_8_4_5", "ARKODE_ARK548L2SAb_DIRK_8_4_5"},
    {"ARK436L2SA", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_ARK436L2SA_DIRK_6_3_4"},
    {"ARK437L2SA", "ARKODE_ARK437L2SA_ERK_7_3_4", "ARKODE_ARK437L2SA_DIRK_7_3_4"},
};

/// Frees an ARKODE table on every path.
struct TableDeleter {
  void operator()(ARKodeButcherTableMem* t) const { ARKodeButcherTable_Free(t); }
};
using TablePtr = std::unique_ptr<ARKodeButcherTableMem, TableDeleter>;

ArkPair load_pair(const std::string& name) {
  const PairNames* p = nullptr;
  std::string known;
  for (const auto& q : kPairs) {
    known += (known.empty() ? "" : ", ") + std::string(q.short_name);
    if (name == q.short_name) p = &q;
  }
  if (p == nullptr) throw std::invalid_argument("imex-ark: unknown table pair '" + name + "'; expected one of: " + known);
  TablePtr E(ARKodeButcherTable_LoadERKByName(p->erk));
  TablePtr I(ARKodeButcherTable_LoadDIRKByName(p->dirk));
  if (!E || !I) throw std::runtime_error("imex-ark: SUNDIALS did not provide the tables of " + name);
  ArkPair t;
  t.stages = E->stages;
  t.order = E->q;
  t.embedded_order = E->p;
  const int s = t.stages;
  if (I->stages != s || E->d == nullptr || I->d == nullptr)
    throw std::runtime_error("imex-ark: the tables of " + name + " are not an embedded pair of equal size");
  for (int i = 0; i < s; ++i) {
    // The loop below relies on what Kennedy & Carpenter's pairs guarantee: one c, b and d for
    // both tables, an explicit first stage, and an implicit table that is lower triangular.
    if (E->c[i] != I->c[i] || E->b[i] != I->b[i] || E->d[i] != I->d[i])
      throw std::runtime_error("imex-ark: " + name + " has different c, b or d in its two tables");
    t.c.push_back(E->c[i]);
    t.b.push_back(E->b[i]);
    t.d.push_back(E->d[i]);
    for (int j = 0; j < s; ++j) {
      if ((j >= i && E->A[i][j] != 0.0) || (j > i && I->A[i][j] != 0.0))
        throw std::runtime_error("imex-ark: " + name + " is not explicit + diagonally implicit");
      t.AE.push_back(E->A[i][j]);
      t.AI.push_back(I->A[i][j]);
    }
  }
  if (t.ai(0, 0) != 0.0) throw std::runtime_error("imex-ark: " + name + " has an implicit first stage");
  return t;
}

class ImexArkStepper final : public ExplicitRkBase {
 public:
  ImexArkStepper(const IntegratorOptions& o, ArkPair pair)
      : ExplicitRkBase(o, 1, o.adaptive,
                       // dopri5.f's PI controller with the exponent of this pair's embedded order
                       ControllerConstants{1.0 / (pair.embedded_order + 1.0) - 0.04 * 0.75, 0.04, 0.2, 10.0, 0.9,
                                           pair.order},
                       "imex-ark"),
        tab_(std::move(pair)) {}

  void reset(const HybridSystem& system, double t, const Vector& x) override {
    split0_valid_ = false;
    ExplicitRkBase::reset(system, t, x);
  }
  void restart(const HybridSystem& system, double t, const Vector& x) override {
    split0_valid_ = false;
    ExplicitRkBase::restart(system, t, x);
  }

 protected:
  RhsStatus attempt(double h, double t_new) override {
    refresh_rows();
    const int s = tab_.stages;
    // Stage 0 is f(x_) split into its explicit and implicit parts: from the last accepted
    // step's end, or evaluated after a (re)start (an event handler may have changed x).
    if (!split0_valid_) {
      if (split(t_, x_, tmp_, I_[0]) == RhsStatus::Retry)
        throw IntegrationError(t_, "the right-hand side refuses the state at the (re)start (RhsStatus::Retry)");
      E_[0] = tmp_ - I_[0];
      split0_valid_ = true;
      split0_t_ = t_;
    } else if (t_ != split0_t_) {  // the previous attempt was accepted: its end is our start
      E_[0].swap(E_new_);
      I_[0].swap(I_new_);
      split0_t_ = t_;
    }
    for (int i = 1; i < s; ++i) {
      Vector& a = tmp_;
      a = x_;
      for (int j = 0; j < i; ++j) {
        const double ae = tab_.ae(i, j), ai = tab_.ai(i, j);
        if (ae != 0.0) a.noalias() += (h * ae) * E_[static_cast<std::size_t>(j)];
        if (ai != 0.0) a.noalias() += (h * ai) * I_[static_cast<std::size_t>(j)];
      }
      const double ti = t_ + tab_.c[static_cast<std::size_t>(i)] * h;
      const double gamma = h * tab_.ai(i, i);
      predict_stage(i, a, gamma);
      if (sys_->solve_implicit(ti, gamma, a, z_) == RhsStatus::Retry) return RhsStatus::Retry;
      Vector& Ei = E_[static_cast<std::size_t>(i)];
      Vector& Ii = I_[static_cast<std::size_t>(i)];
      if (split(ti, z_, Ei, Ii) == RhsStatus::Retry) return RhsStatus::Retry;
      Ei -= Ii;
      // The implicit part from the stage equation itself, (z - a)/gamma: the same value up to
      // the solver's tolerance, without amplifying its residual by the stiffness (Hairer &
      // Wanner, Solving ODEs II, IV.8).
      if (gamma > 0.0)
        for (const Eigen::Index r : rows_) Ii[r] = (z_[r] - a[r]) / gamma;
    }
    x_new_ = x_;
    for (int j = 0; j < s; ++j) {
      const double b = tab_.b[static_cast<std::size_t>(j)];
      if (b != 0.0) {
        x_new_.noalias() += (h * b) * E_[static_cast<std::size_t>(j)];
        x_new_.noalias() += (h * b) * I_[static_cast<std::size_t>(j)];
      }
    }
    if (split(t_new, x_new_, f_new(), I_new_) == RhsStatus::Retry) return RhsStatus::Retry;
    E_new_ = f_new() - I_new_;
    return RhsStatus::Ok;
  }

  double error_norm(double h) override {
    err_.setZero();
    for (int j = 0; j < tab_.stages; ++j) {
      const double e = tab_.b[static_cast<std::size_t>(j)] - tab_.d[static_cast<std::size_t>(j)];
      if (e != 0.0) {
        err_.noalias() += (h * e) * E_[static_cast<std::size_t>(j)];
        err_.noalias() += (h * e) * I_[static_cast<std::size_t>(j)];
      }
    }
    filter_stiff_error(h);
    double sum = 0.0;
    for (Eigen::Index i = 0; i < err_.size(); ++i) {
      const double r = err_[i] / weight(i);
      sum += r * r;
    }
    return std::sqrt(sum / static_cast<double>(err_.size()));
  }

  void prepare_dense(double /*h*/) const override {}
  void evaluate_dense(double s, double h, Vector& out) const override {
    cubic_hermite(s, h, x_prev_, f_prev_, x_, f_, out);
  }
  Vector& f_new() override { return k_[0]; }
  void allocate_method(Eigen::Index n) override {
    for (Vector* v : {&z_, &z2_, &E_new_, &I_new_}) v->setZero(n);
    E_.assign(static_cast<std::size_t>(tab_.stages), Vector::Zero(n));
    I_.assign(static_cast<std::size_t>(tab_.stages), Vector::Zero(n));
  }

 private:
  RhsStatus split(double t, const Vector& x, Vector& f, Vector& f_I) const {
    ++stats_.rhs_evaluations;
    return sys_->split_derivatives(t, x, f, f_I);
  }

  /// Starting value of stage i's solve, z = a + gamma I_pred (Hairer & Wanner, Solving ODEs II,
  /// IV.8, "starting values"): the implicit derivative extrapolated linearly in time from the
  /// two previous stages (c_{i-1}, c_{i-2} at least 0.05 apart), else the previous stage's own.
  /// On Fig. 5 this cuts the Newton steps per tether solve from 1.96 to 1.35 (the residual
  /// evaluations stay at 2: docs/benchmarks.md).
  void predict_stage(int i, const Vector& a, double gamma) {
    const auto j1 = static_cast<std::size_t>(i - 1);
    const double c1 = tab_.c[j1];
    if (i >= 2) {
      const auto j2 = static_cast<std::size_t>(i - 2);
      const double c2 = tab_.c[j2];
      if (std::abs(c1 - c2) > 0.05) {
        const double q = (tab_.c[static_cast<std::size_t>(i)] - c1) / (c1 - c2);
        z_ = a + gamma * ((1.0 + q) * I_[j1] - q * I_[j2]);
        return;
      }
    }
    z_ = a + gamma * I_[j1];
  }

  /// The embedded implicit method is not L-stable (|R_hat(-inf)| = 0.20 for ARK548L2SA, 0.15
  /// for ARK436L2SA), so on a stiff component the raw estimate b - d is dominated by a term
  /// that the method itself damps, and the controller would cut the step to the stiffness
  /// scale. Shampine's filter e <- (I - h gamma J_I)^-1 e (Hairer & Wanner, Solving ODEs II,
  /// IV.8) removes it; the map a -> z of the stage equation z = a + h gamma f_I(z) has exactly
  /// that derivative, so the filter is the difference of two stage solves.
  void filter_stiff_error(double h) {
    const double gamma = h * tab_.ai(tab_.stages - 1, tab_.stages - 1);
    if (rows_.empty() || !(gamma > 0.0)) return;
    const double t_new = t_ + h;
    if (sys_->filter_implicit_error(t_new, gamma, x_new_, err_)) return;  // the system's closed form
    z_ = x_new_ + gamma * I_new_;
    if (sys_->solve_implicit(t_new, gamma, x_new_, z_) == RhsStatus::Retry) return;
    tmp_ = x_new_ + err_;
    z2_ = z_ + err_;
    if (sys_->solve_implicit(t_new, gamma, tmp_, z2_) == RhsStatus::Retry) return;
    for (const Eigen::Index r : rows_) err_[r] = z2_[r] - z_[r];
  }

  /// The system's implicit rows, read once per system (checked against the state size).
  void refresh_rows() {
    if (rows_sys_ == sys_) return;
    rows_.clear();
    const std::size_t n = sys_->state_size();
    for (const std::size_t r : sys_->implicit_components()) {
      if (r >= n) throw std::invalid_argument(format("imex-ark: implicit component %zu outside the state (%zu)", r, n));
      rows_.push_back(static_cast<Eigen::Index>(r));
    }
    rows_sys_ = sys_;
  }

  ArkPair tab_;
  std::vector<Eigen::Index> rows_;
  const HybridSystem* rows_sys_ = nullptr;
  std::vector<Vector> E_, I_;  // explicit and implicit parts of each stage derivative
  Vector z_, z2_, E_new_, I_new_;
  bool split0_valid_ = false;
  double split0_t_ = 0.0;
};

/// imex-ark while the system's implicit part is active (HybridSystem::implicit_part_active,
/// re-read at every restart, i.e. after every event), dop853 otherwise: the spatial model is
/// stiff only while its reels pay out, and after that dop853's order 8 takes fewer, larger steps
/// than any IMEX pair (docs/benchmarks.md).
class SwitchingStepper final : public Stepper {
 public:
  explicit SwitchingStepper(const IntegratorOptions& o)
      : imex_(make_imex_ark_stepper(o)), explicit_(make_dop853_stepper(o)) {}

  void reset(const HybridSystem& system, double t, const Vector& x) override {
    active_ = pick(system);
    active_->reset(system, t, x);
  }
  void restart(const HybridSystem& system, double t, const Vector& x) override {
    active_ = pick(system);
    active_->restart(system, t, x);  // a stepper that has not run yet starts afresh
  }
  void step(double t_limit) override { started().step(t_limit); }
  double t() const override { return started().t(); }
  double t_prev() const override { return started().t_prev(); }
  const Vector& x() const override { return started().x(); }
  void interpolate(double t, Vector& x_out) const override { started().interpolate(t, x_out); }
  StepperStats stats() const override {
    const StepperStats a = imex_->stats(), b = explicit_->stats();
    return {a.steps + b.steps, a.rejected_steps + b.rejected_steps, a.rhs_evaluations + b.rhs_evaluations,
            a.jacobian_evaluations + b.jacobian_evaluations};
  }
  std::string name() const override { return "imex-dop853"; }

 private:
  Stepper* pick(const HybridSystem& system) const {
    return system.implicit_part_active() ? imex_.get() : explicit_.get();
  }
  Stepper& started() const {
    if (active_ == nullptr) throw std::logic_error("imex-dop853: used before reset()");
    return *active_;
  }
  std::unique_ptr<Stepper> imex_, explicit_;
  Stepper* active_ = nullptr;
};

}  // namespace

std::unique_ptr<Stepper> make_imex_dop853_stepper(const IntegratorOptions& o) {
  return std::make_unique<SwitchingStepper>(o);
}

std::unique_ptr<Stepper> make_imex_ark_stepper(const IntegratorOptions& o) {
  return std::make_unique<ImexArkStepper>(o, load_pair(o.imex_table.empty() ? "ARK437L2SA" : o.imex_table));
}

}  // namespace kosmodyn::sim::detail
