#include "kosmodyn/control/thruster_allocation.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {

using models::actuators::CouplePair;
using models::actuators::ThrusterGeometry;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The free-set sub-matrix of stage 1 and the basis of stage 2: fixed maximum sizes, no heap.
using SubMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxThrusters>;
using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxThrusters, 1>;
using Tableau = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 6, kMaxThrusters + 6>;
using BasisMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;

[[noreturn]] void fail_msg(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string("control::") + function + ": " + what);
}

void check_solver_inputs(const char* function, const InfluenceMatrix& A, const CommandVector& b,
                         const ThrustVector& upper, int max_iterations) {
  if (A.rows() < 1 || A.rows() > 6 || A.cols() < 1 || A.cols() > kMaxThrusters) {
    fail_msg(function, "A must be 1..6 x 1.." + std::to_string(kMaxThrusters) + ", got " + std::to_string(A.rows()) +
                           " x " + std::to_string(A.cols()));
  }
  if (b.size() != A.rows()) fail_msg(function, "b must have A.rows() entries, got " + std::to_string(b.size()));
  if (upper.size() != A.cols()) fail_msg(function, "upper must have A.cols() entries, got " + std::to_string(upper.size()));
  if (!A.allFinite()) fail_msg(function, "A must be finite");
  for (Eigen::Index i = 0; i < b.size(); ++i) detail::require_finite(function, "b", b(i));
  for (Eigen::Index j = 0; j < upper.size(); ++j) detail::require_positive(function, "upper", upper(j));
  if (max_iterations < 1) fail_msg(function, "max_iterations must be >= 1, got " + std::to_string(max_iterations));
}

}  // namespace

// ---- stage 1: bounded-variable least squares --------------------------------------------------------
//
// Active-set method of Lawson and Hanson (NNLS, 1974, ch. 23) with upper bounds (Stark and Parker,
// BVLS, 1995), on the scaled variables y = x / upper in [0, 1] and the scaled matrix
// A diag(upper) / s (s its largest entry), so one tolerance fits every layout. Each variable is at
// its lower bound, at its upper bound, or free. The outer loop frees the bound variable whose
// gradient points inward most strongly; the inner loop solves the unconstrained least squares over
// the free set with the others fixed and, if a free variable would leave [0, 1], moves to the
// boundary along the segment and fixes the variables that hit it. The KKT conditions (sufficient:
// the problem is convex) stop it: no bound variable with an inward gradient above the rounding
// level of the residual. If a freed variable would at once leave on the wrong side (rounding at a
// degenerate point), it is put back and skipped until the iterate moves (Lawson-Hanson's rule).
BoundedSolveResult bounded_least_squares(const InfluenceMatrix& A, const CommandVector& b, const ThrustVector& upper,
                                         int max_iterations) {
  check_solver_inputs("bounded_least_squares", A, b, upper, max_iterations);
  const Eigen::Index m = A.rows(), n = A.cols();
  BoundedSolveResult out;
  out.x = ThrustVector::Zero(n);

  InfluenceMatrix As = A * upper.asDiagonal();
  const double s = As.cwiseAbs().maxCoeff();
  if (!(s > 0.0)) {  // no thruster acts on these rows: x = 0 is a minimiser (and the cheapest)
    out.converged = true;
    return out;
  }
  As /= s;
  const CommandVector bs = b / s;
  const double As_norm = As.norm();
  // Column norms: the entering test and the sub-problems work on unit columns, so a thruster a
  // million times weaker than the strongest is still seen (its gradient w_j is a million times
  // smaller than the residual it could remove).
  std::array<double, kMaxThrusters> cn{};
  for (Eigen::Index j = 0; j < n; ++j) cn[j] = As.col(j).norm();

  enum class Bound : unsigned char { Lower, Upper, Free };
  std::array<Bound, kMaxThrusters> state;
  state.fill(Bound::Lower);
  std::array<bool, kMaxThrusters> skip{};
  std::array<int, kMaxThrusters> free_idx{};
  ThrustVector y = ThrustVector::Zero(n);

  SubMatrix AF(m, n);
  Eigen::ColPivHouseholderQR<SubMatrix> qr(m, n);
  CommandVector rhs(m);
  SubVector z(n);

  int it = 0;
  for (;;) {
    const CommandVector r = bs - As * y;
    const ThrustVector w = As.transpose() * r;  // minus the gradient of 0.5 |A y - b|^2
    // The rounding level of the residual, eps (|b| + |A| |y|), against which the residual's
    // component along each unit column, w_j / |a_j|, is tested.
    const double tol_r = 1e3 * kEps * (bs.norm() + As_norm * (y.norm() + 1e-3)) * std::sqrt(static_cast<double>(m));
    int t = -1;
    double best = tol_r;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (skip[j] || !(cn[j] > 0.0)) continue;  // a thruster with no effect on these rows stays off
      const double along = w(j) / cn[j];
      if (state[j] == Bound::Lower && along > best) { best = along; t = static_cast<int>(j); }
      if (state[j] == Bound::Upper && -along > best) { best = -along; t = static_cast<int>(j); }
    }
    if (t < 0) {
      out.converged = true;
      break;
    }
    const Bound from = state[t];
    state[t] = Bound::Free;
    bool first = true;
    for (;;) {
      if (++it > max_iterations) {
        out.iterations = it - 1;
        out.iteration_limit_hit = true;
        out.x = y.cwiseProduct(upper);
        return out;
      }
      // Least squares over the free set, the bound variables held.
      int k = 0;
      rhs = bs;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (state[j] == Bound::Free) {
          free_idx[k++] = static_cast<int>(j);
        } else if (state[j] == Bound::Upper) {
          rhs -= As.col(j);
        }
      }
      AF.resize(m, k);
      for (int q = 0; q < k; ++q) AF.col(q) = As.col(free_idx[q]) / cn[free_idx[q]];
      qr.compute(AF);
      z = qr.solve(rhs);
      for (int q = 0; q < k; ++q) z(q) /= cn[free_idx[q]];
      if (first) {
        first = false;
        int qt = 0;
        while (free_idx[qt] != t) ++qt;
        const bool inward = from == Bound::Lower ? z(qt) > 0.0 : z(qt) < 1.0;
        if (!inward) {  // rounding at a degenerate point: put it back, try another
          state[t] = from;
          skip[t] = true;
          break;
        }
      }
      bool interior = true;
      for (int q = 0; q < k; ++q) interior = interior && z(q) > 0.0 && z(q) < 1.0;
      if (interior) {
        for (int q = 0; q < k; ++q) y(free_idx[q]) = z(q);
        skip.fill(false);
        break;
      }
      // Step toward z until the first free variable reaches a bound.
      double alpha = 1.0;
      int hit = -1;
      for (int q = 0; q < k; ++q) {
        const double yq = y(free_idx[q]);
        double a = kInf;
        if (z(q) <= 0.0) a = yq > z(q) ? yq / (yq - z(q)) : 0.0;
        if (z(q) >= 1.0) a = z(q) > yq ? (1.0 - yq) / (z(q) - yq) : 0.0;
        if (a < alpha || (hit < 0 && a <= alpha)) { alpha = a; hit = q; }
      }
      alpha = std::clamp(alpha, 0.0, 1.0);
      for (int q = 0; q < k; ++q) {
        double& yq = y(free_idx[q]);
        yq += alpha * (z(q) - yq);
      }
      for (int q = 0; q < k; ++q) {
        const int j = free_idx[q];
        const bool low = (q == hit && z(q) <= 0.0) || y(j) <= 16.0 * kEps;
        const bool high = (q == hit && z(q) >= 1.0) || y(j) >= 1.0 - 16.0 * kEps;
        if (low) { y(j) = 0.0; state[j] = Bound::Lower; }
        else if (high) { y(j) = 1.0; state[j] = Bound::Upper; }
      }
      skip.fill(false);
      bool any_free = false;
      for (Eigen::Index j = 0; j < n; ++j) any_free = any_free || state[j] == Bound::Free;
      if (!any_free) break;
    }
  }
  out.iterations = it;
  out.x = y.cwiseProduct(upper);
  return out;
}

// ---- stage 2: minimum cost at an exact command -------------------------------------------------------
//
// Bounded-variable primal simplex on a dense tableau (m <= 6 rows, n + m columns), scaled like
// stage 1 (y = x / upper in [0, 1]). Phase 1 starts from y = 0 with one artificial per row
// (A y + D a = b, D = diag(sign b), a = |b| >= 0) and minimises sum a; phase 2 minimises the cost
// with the artificials held at 0 (their upper bound set to 0, never re-entering), so a redundant
// row (rank-deficient A) leaves its artificial in the basis at 0 harmlessly. Entering and leaving
// variables by Bland's smallest-index rule, which excludes cycling on degenerate vertices. A
// nonbasic variable sits at 0 or at 1; when the entering one reaches its other bound first, it
// flips without a pivot. At the end the basic values are recomputed from the original columns
// (an LU of the m x m basis), which removes the tableau's accumulated rounding.
BoundedSolveResult min_cost_exact(const InfluenceMatrix& A, const CommandVector& b, const ThrustVector& upper,
                                  const ThrustVector& cost, int max_iterations, double feasibility_tol) {
  check_solver_inputs("min_cost_exact", A, b, upper, max_iterations);
  if (cost.size() != A.cols()) fail_msg("min_cost_exact", "cost must have A.cols() entries, got " + std::to_string(cost.size()));
  for (Eigen::Index j = 0; j < cost.size(); ++j) {
    if (!std::isfinite(cost(j)) || cost(j) < 0.0) detail::fail("min_cost_exact", "cost", "finite and >= 0", cost(j));
  }
  detail::require_positive("min_cost_exact", "feasibility_tol", feasibility_tol);
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols()), N = n + m;
  BoundedSolveResult out;
  out.x = ThrustVector::Zero(n);

  InfluenceMatrix As = A * upper.asDiagonal();
  const double s = As.cwiseAbs().maxCoeff();
  if (!(s > 0.0)) {
    out.converged = b.norm() == 0.0;
    return out;
  }
  As /= s;
  const CommandVector bs = b / s;
  ThrustVector cs = cost.cwiseProduct(upper);
  double cmax = 0.0;
  for (int j = 0; j < n; ++j) cmax = std::max(cmax, cs(j));
  if (cmax > 0.0) cs /= cmax;

  constexpr double kPivotTol = 1e-11;
  constexpr double kCostTol = 1e-11;
  enum class St : unsigned char { Lower, Upper, Basic };
  std::array<St, kMaxThrusters + 6> status;
  std::array<double, kMaxThrusters + 6> val{}, ub{}, c{};
  std::array<int, 6> basis{};
  std::array<double, 6> sign{};

  Tableau T = Tableau::Zero(m, N);
  for (int i = 0; i < m; ++i) {
    sign[i] = bs(i) >= 0.0 ? 1.0 : -1.0;
    T.row(i).head(n) = sign[i] * As.row(i);
    T(i, n + i) = 1.0;
    basis[i] = n + i;
    val[n + i] = std::abs(bs(i));
    status[n + i] = St::Basic;
    ub[n + i] = kInf;
  }
  for (int j = 0; j < n; ++j) {
    status[j] = St::Lower;
    val[j] = 0.0;
    ub[j] = 1.0;
  }

  int it = 0;
  // One phase; returns false at the iteration cap.
  auto run = [&]() -> bool {
    for (;;) {
      int e = -1;
      for (int j = 0; j < n && e < 0; ++j) {  // artificials never (re-)enter
        if (status[j] == St::Basic) continue;
        double d = c[j];
        for (int i = 0; i < m; ++i) d -= c[basis[i]] * T(i, j);
        if ((status[j] == St::Lower && d < -kCostTol) || (status[j] == St::Upper && d > kCostTol)) {
          e = j;
        }
      }
      if (e < 0) return true;
      if (it >= max_iterations) return false;
      ++it;
      const double delta = status[e] == St::Lower ? 1.0 : -1.0;
      // Pivot tolerance relative to the entering column (a weak thruster's column is small
      // throughout, and still a valid pivot).
      double colmax = 0.0;
      for (int i = 0; i < m; ++i) colmax = std::max(colmax, std::abs(T(i, e)));
      const double piv_tol = kPivotTol * colmax;
      double theta = ub[e];  // the bound flip
      int leave = -1;
      bool leave_up = false;
      for (int i = 0; i < m; ++i) {
        const double rate = -delta * T(i, e);
        const int k = basis[i];
        double th;
        bool up;
        if (rate < -piv_tol) {
          th = std::max(0.0, val[k]) / -rate;
          up = false;
        } else if (rate > piv_tol && std::isfinite(ub[k])) {
          th = std::max(0.0, ub[k] - val[k]) / rate;
          up = true;
        } else {
          continue;
        }
        if (th < theta || (th == theta && leave >= 0 && k < basis[leave])) {
          theta = th;
          leave = i;
          leave_up = up;
        }
      }
      for (int i = 0; i < m; ++i) val[basis[i]] += -delta * T(i, e) * theta;
      val[e] += delta * theta;
      if (leave < 0) {
        status[e] = status[e] == St::Lower ? St::Upper : St::Lower;
        val[e] = status[e] == St::Upper ? ub[e] : 0.0;
        continue;
      }
      const int k = basis[leave];
      status[k] = leave_up ? St::Upper : St::Lower;
      val[k] = leave_up ? ub[k] : 0.0;
      status[e] = St::Basic;
      basis[leave] = e;
      T.row(leave) /= T(leave, e);
      for (int i = 0; i < m; ++i) {
        if (i != leave && T(i, e) != 0.0) T.row(i) -= T(i, e) * T.row(leave);
      }
    }
  };

  // Phase 1.
  for (int j = 0; j < N; ++j) c[j] = j < n ? 0.0 : 1.0;
  const bool phase1_done = run();
  double infeas = 0.0;
  for (int i = 0; i < m; ++i) infeas += std::max(0.0, val[n + i]);
  const double feas_scale = feasibility_tol * (1.0 + bs.lpNorm<1>());
  if (!phase1_done || infeas > feas_scale) {
    out.iterations = it;
    out.iteration_limit_hit = !phase1_done;
    for (int j = 0; j < n; ++j) out.x(j) = std::clamp(val[j], 0.0, 1.0) * upper(j);
    return out;
  }
  // Phase 2.
  for (int j = 0; j < N; ++j) c[j] = j < n ? cs(j) : 0.0;
  for (int i = 0; i < m; ++i) ub[n + i] = 0.0;
  const bool phase2_done = run();
  out.iterations = it;
  out.iteration_limit_hit = !phase2_done;

  // Polish: the basic values from the original columns.
  ThrustVector y(n);
  for (int j = 0; j < n; ++j) y(j) = std::clamp(val[j], 0.0, 1.0);
  BasisMatrix M(m, m);
  CommandVector rhs = bs;
  for (int j = 0; j < n; ++j) {
    if (status[j] == St::Upper) rhs -= As.col(j);
  }
  for (int i = 0; i < m; ++i) {
    const int k = basis[i];
    if (k < n) {
      M.col(i) = As.col(k);
    } else {
      M.col(i).setZero();
      M(k - n, i) = sign[k - n];
    }
  }
  Eigen::PartialPivLU<BasisMatrix> lu(M);
  const CommandVector zb = lu.solve(rhs);
  ThrustVector y_polished = y;
  for (int i = 0; i < m; ++i) {
    if (basis[i] < n) y_polished(basis[i]) = std::clamp(zb(i), 0.0, 1.0);
  }
  const double r_tab = (As * y - bs).norm();
  const double r_pol = (As * y_polished - bs).norm();
  if (zb.allFinite() && r_pol <= r_tab) y = y_polished;
  // A degenerate basic variable ends a rounding error away from its bound: put it on the bound
  // when that moves A y by less than 16 eps |b| (a weak thruster's y is known only to the rounding
  // of the strong ones divided by its column norm), so "off" is exactly 0 and "full" exactly P.
  const double snap = 16.0 * kEps * bs.norm();
  for (int j = 0; j < n; ++j) {
    const double cj = As.col(j).norm();
    if (y(j) < 64.0 * kEps || y(j) * cj <= snap) y(j) = 0.0;
    if (y(j) > 1.0 - 64.0 * kEps || (1.0 - y(j)) * cj <= snap) y(j) = 1.0;
  }
  out.x = y.cwiseProduct(upper);
  out.converged = phase2_done;
  return out;
}

// ---- the allocation -----------------------------------------------------------------------------------

void validate_allocation_problem(const AllocationProblem& p) {
  const char* f = "validate_allocation_problem";
  const Eigen::Index rows = p.axes == AllocationAxes::Torque ? 3 : 6;
  if (p.B.rows() != rows) fail_msg(f, "B must have " + std::to_string(rows) + " rows for these axes, got " + std::to_string(p.B.rows()));
  const Eigen::Index n = p.B.cols();
  if (n < 1 || n > kMaxThrusters) fail_msg(f, "B must have 1.." + std::to_string(kMaxThrusters) + " columns, got " + std::to_string(n));
  if (!p.B.allFinite()) fail_msg(f, "B must be finite");
  if (p.max_thrust_N.size() != n) fail_msg(f, "max_thrust_N must have one entry per thruster");
  if (p.fuel_weight.size() != n) fail_msg(f, "fuel_weight must have one entry per thruster");
  if (p.row_weight.size() != rows) fail_msg(f, "row_weight must have one entry per row");
  for (Eigen::Index j = 0; j < n; ++j) {
    detail::require_positive(f, "max_thrust_N", p.max_thrust_N(j));
    if (!std::isfinite(p.fuel_weight(j)) || p.fuel_weight(j) < 0.0) detail::fail(f, "fuel_weight", "finite and >= 0", p.fuel_weight(j));
  }
  for (Eigen::Index i = 0; i < rows; ++i) detail::require_positive(f, "row_weight", p.row_weight(i));
}

AllocationProblem make_allocation_problem(const std::vector<ThrusterGeometry>& set, const Vec3& com_B,
                                          AllocationAxes axes) {
  if (set.size() > static_cast<std::size_t>(kMaxThrusters)) {
    fail_msg("make_allocation_problem", "at most " + std::to_string(kMaxThrusters) + " thrusters, got " + std::to_string(set.size()));
  }
  AllocationProblem p;
  p.axes = axes;
  const auto n = static_cast<Eigen::Index>(set.size());
  if (axes == AllocationAxes::Torque) {
    p.B = models::actuators::torque_influence(set, com_B);  // validates the set and com_B
  } else {
    p.B = models::actuators::wrench_influence(set, com_B);
  }
  p.max_thrust_N.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) p.max_thrust_N(j) = set[static_cast<std::size_t>(j)].thrust_N;
  p.fuel_weight = ThrustVector::Ones(n);
  p.row_weight = CommandVector::Ones(p.B.rows());
  return p;
}

AllocationResult allocate_thrusts(const AllocationProblem& p, const Vec3& torque_B_Nm, const Vec3& force_B_N,
                                  const AllocationOptions& opt) {
  const char* f = "allocate_thrusts";
  validate_allocation_problem(p);
  for (int i = 0; i < 3; ++i) {
    detail::require_finite(f, "torque_B_Nm", torque_B_Nm(i));
    detail::require_finite(f, "force_B_N", force_B_N(i));
  }
  if (p.axes == AllocationAxes::Torque && force_B_N.squaredNorm() != 0.0) {
    fail_msg(f, "force_B_N must be zero for a torque-only problem (AllocationAxes::Torque); build the problem "
                "with AllocationAxes::TorqueAndForce to command a force");
  }
  detail::require_positive(f, "attainable_tol", opt.attainable_tol);
  if (opt.max_iterations < 0) fail_msg(f, "max_iterations must be >= 0, got " + std::to_string(opt.max_iterations));

  const Eigen::Index m = p.B.rows(), n = p.B.cols();
  CommandVector c(m);
  c.head<3>() = torque_B_Nm;
  if (m == 6) c.tail<3>() = force_B_N;
  const InfluenceMatrix WB = p.row_weight.asDiagonal() * p.B;
  const CommandVector Wc = p.row_weight.cwiseProduct(c);
  const int cap = opt.max_iterations > 0 ? opt.max_iterations : static_cast<int>(10 * (n + m) + 50);

  auto limit = [&](const char* stage) {
    if (opt.on_iteration_limit == IterationLimitPolicy::Throw) {
      std::ostringstream os;
      os << "control::allocate_thrusts: the " << stage << " reached its iteration cap of " << cap << " (" << n
         << " thrusters, " << m << " rows); the problem is degenerate or the cap too small";
      throw std::runtime_error(os.str());
    }
  };

  AllocationResult res;
  const BoundedSolveResult s1 = bounded_least_squares(WB, Wc, p.max_thrust_N, cap);
  res.ls_iterations = s1.iterations;
  if (s1.iteration_limit_hit) {
    limit("least-squares stage (bounded active set)");
    res.iteration_limit_hit = true;
  }
  res.thrust_N = s1.x;
  double err = (WB * res.thrust_N - Wc).norm();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) scale = std::max(scale, WB.col(j).norm() * p.max_thrust_N(j));
  const double tol = opt.attainable_tol * std::max(Wc.norm(), scale);
  res.exact = err <= tol;

  if (opt.minimise_fuel && !res.iteration_limit_hit) {
    const CommandVector target = res.exact ? Wc : CommandVector(WB * res.thrust_N);
    const BoundedSolveResult s2 = min_cost_exact(WB, target, p.max_thrust_N, p.fuel_weight, cap);
    res.lp_iterations = s2.iterations;
    if (s2.iteration_limit_hit) {
      limit("minimum-fuel stage (bounded simplex)");
      res.iteration_limit_hit = true;
    }
    if (s2.converged) {
      const double err2 = (WB * s2.x - Wc).norm();
      if (err2 <= err + tol) {
        res.thrust_N = s2.x;
        err = err2;
        res.fuel_minimised = true;
      }
    }
  }
  res.achieved = p.B * res.thrust_N;
  res.error_norm = err;
  return res;
}

// ---- pure couples -----------------------------------------------------------------------------------------

PureCoupleTable make_pure_couple_table(const std::vector<ThrusterGeometry>& set, const std::vector<CouplePair>& pairs) {
  const char* f = "make_pure_couple_table";
  models::actuators::validate_thruster_set(set);
  if (set.size() > static_cast<std::size_t>(kMaxThrusters)) fail_msg(f, "at most " + std::to_string(kMaxThrusters) + " thrusters");
  if (pairs.empty()) fail_msg(f, "pairs must not be empty");
  std::vector<int> used(set.size(), 0);
  PureCoupleTable table;
  table.n_thrusters = static_cast<int>(set.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const CouplePair& pr = pairs[k];
    const std::string where = "pair " + std::to_string(k);
    const int n = static_cast<int>(set.size());
    if (pr.first < 0 || pr.first >= n || pr.second < 0 || pr.second >= n || pr.first == pr.second) {
      fail_msg(f, where + ": first and second must be two different indices in 0.." + std::to_string(n - 1));
    }
    if (pr.axis < 0 || pr.axis > 2) fail_msg(f, where + ": axis must be 0, 1 or 2, got " + std::to_string(pr.axis));
    if (pr.sign != 1 && pr.sign != -1) fail_msg(f, where + ": sign must be +1 or -1, got " + std::to_string(pr.sign));
    detail::require_positive(f, "arm_m", pr.arm_m);
    if (used[pr.first]++ || used[pr.second]++) fail_msg(f, where + ": a thruster appears in two pairs");
    const auto& a = set[pr.first];
    const auto& b = set[pr.second];
    const auto chk = models::actuators::check_pure_couple(a, b, 1e-9);
    if (!chk.is_pure_couple) {
      fail_msg(f, where + " ('" + a.name + "', '" + b.name + "'): not a pure couple, net force " +
                      std::to_string(chk.net_force_N) + " N");
    }
    const double P = std::min(a.thrust_N, b.thrust_N);
    const Vec3 expected = pr.sign * P * pr.arm_m * Vec3::Unit(pr.axis);
    if ((chk.torque_B - expected).norm() > 1e-9 * P * pr.arm_m) {
      std::ostringstream os;
      os.precision(10);
      os << where << " ('" << a.name << "', '" << b.name << "'): its couple (" << chk.torque_B.transpose()
         << ") N m is not sign * P * arm along axis " << pr.axis << " (" << expected.transpose() << ")";
      fail_msg(f, os.str());
    }
    table.pairs.push_back(pr);
    table.max_level_N.push_back(P);
  }
  return table;
}

AllocationResult allocate_pure_couples(const PureCoupleTable& table, const Vec3& torque_B_Nm) {
  for (int i = 0; i < 3; ++i) detail::require_finite("allocate_pure_couples", "torque_B_Nm", torque_B_Nm(i));
  if (table.n_thrusters < 1 || table.n_thrusters > kMaxThrusters || table.pairs.size() != table.max_level_N.size()) {
    fail_msg("allocate_pure_couples", "table must come from make_pure_couple_table");
  }
  AllocationResult res;
  res.thrust_N = ThrustVector::Zero(table.n_thrusters);
  res.achieved = CommandVector::Zero(3);
  res.exact = true;
  res.fuel_minimised = false;  // no stage 2 ran (see the header)
  for (int axis = 0; axis < 3; ++axis) {
    const double M = torque_B_Nm(axis);
    if (M == 0.0) continue;
    const int sgn = M > 0.0 ? 1 : -1;
    double remaining = std::abs(M);
    for (std::size_t k = 0; k < table.pairs.size() && remaining > 0.0; ++k) {
      const CouplePair& pr = table.pairs[k];
      if (pr.axis != axis || pr.sign != sgn) continue;
      const double level = std::min(remaining / pr.arm_m, table.max_level_N[k]);  // each thruster of the pair
      res.thrust_N(pr.first) = level;
      res.thrust_N(pr.second) = level;
      remaining -= level * pr.arm_m;
      res.achieved(axis) += sgn * level * pr.arm_m;
    }
    if (remaining > 1e-12 * std::abs(M)) res.exact = false;
  }
  res.error_norm = (res.achieved - torque_B_Nm).norm();
  return res;
}

ThrustVector relay_pair_thrusts(const PureCoupleTable& table, const Eigen::Vector3i& relay_state) {
  for (int i = 0; i < 3; ++i) {
    if (relay_state(i) < -1 || relay_state(i) > 1) {
      detail::fail("relay_pair_thrusts", "relay_state", "-1, 0 or +1 per axis", relay_state(i));
    }
  }
  if (table.n_thrusters < 1 || table.n_thrusters > kMaxThrusters || table.pairs.size() != table.max_level_N.size()) {
    fail_msg("relay_pair_thrusts", "table must come from make_pure_couple_table");
  }
  ThrustVector f = ThrustVector::Zero(table.n_thrusters);
  for (std::size_t k = 0; k < table.pairs.size(); ++k) {
    const CouplePair& pr = table.pairs[k];
    if (relay_state(pr.axis) != 0 && relay_state(pr.axis) == pr.sign) {
      f(pr.first) = table.max_level_N[k];
      f(pr.second) = table.max_level_N[k];
    }
  }
  return f;
}

// ---- PWM --------------------------------------------------------------------------------------------------

PwmCarry pwm_initial_carry(int n_thrusters) {
  if (n_thrusters < 1 || n_thrusters > kMaxThrusters) {
    fail_msg("pwm_initial_carry", "n_thrusters must be 1.." + std::to_string(kMaxThrusters) + ", got " + std::to_string(n_thrusters));
  }
  return PwmCarry{ThrustVector::Zero(n_thrusters)};
}

PwmOutput pwm_on_times(const PwmParams& params, const ThrustVector& thrust_N, const ThrustVector& max_thrust_N,
                       const PwmCarry& carry) {
  const char* f = "pwm_on_times";
  const double T = params.period_s;
  detail::require_positive(f, "period_s", T);
  if (!std::isfinite(params.min_on_time_s) || params.min_on_time_s < 0.0) detail::fail(f, "min_on_time_s", "finite and >= 0", params.min_on_time_s);
  const double tmax = params.max_on_time_s == 0.0 ? T : params.max_on_time_s;
  if (!std::isfinite(tmax) || !(tmax > 0.0) || tmax > T) detail::fail(f, "max_on_time_s", "in (0, period_s] (or 0 for period_s)", params.max_on_time_s);
  const double tmin = params.min_on_time_s;
  if (tmin > tmax) detail::fail(f, "min_on_time_s", "<= max_on_time_s", tmin);
  const Eigen::Index n = thrust_N.size();
  if (n < 1 || max_thrust_N.size() != n || carry.owed_on_time_s.size() != n) {
    fail_msg(f, "thrust_N, max_thrust_N and carry.owed_on_time_s must have the same size >= 1");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    detail::require_positive(f, "max_thrust_N", max_thrust_N(i));
    if (!std::isfinite(thrust_N(i)) || thrust_N(i) < 0.0 || thrust_N(i) > max_thrust_N(i) * (1.0 + 1e-12)) {
      detail::fail(f, "thrust_N", "in [0, max_thrust_N]", thrust_N(i));
    }
    detail::require_finite(f, "carry.owed_on_time_s", carry.owed_on_time_s(i));
  }
  PwmOutput out;
  out.on_time_s.resize(n);
  out.impulse_Ns.resize(n);
  out.lost_on_time_s.resize(n);
  out.carry.owed_on_time_s.resize(n);
  const double zero_level = 1e-12 * T;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double demand = thrust_N(i) / max_thrust_N(i) * T + carry.owed_on_time_s(i);
    const double s = std::min(demand, tmax);
    out.lost_on_time_s(i) = demand - s;
    double t = s <= zero_level ? 0.0 : s;
    if (t > 0.0 && t < tmin) t = params.rule == MinimumImpulseRule::Drop ? 0.0 : tmin;
    out.on_time_s(i) = t;
    out.impulse_Ns(i) = max_thrust_N(i) * t;
    out.carry.owed_on_time_s(i) = params.carry_remainder ? s - t : 0.0;
  }
  return out;
}

}  // namespace kosmodyn::control
