#include "kosmodyn/control/dgcmg_steering.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace act = models::actuators;

namespace {

void check_angles(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner, const char* fn) {
  if (outer.size() != c.size()) detail::fail(fn, "outer_rad.size()", "the cluster size " + std::to_string(c.size()), static_cast<double>(outer.size()));
  if (inner.size() != c.size()) detail::fail(fn, "inner_rad.size()", "the cluster size " + std::to_string(c.size()), static_cast<double>(inner.size()));
  if (!outer.allFinite()) detail::fail(fn, "outer_rad", "finite", outer.sum());
  if (!inner.allFinite()) detail::fail(fn, "inner_rad", "finite", inner.sum());
}

}  // namespace

DgcmgCluster make_dgcmg_cluster(const Eigen::Matrix3Xd& outer, const Eigen::Matrix3Xd& inner0, const Eigen::Matrix3Xd& refs, double G,
                                double rate_limit) {
  const char* fn = "make_dgcmg_cluster";
  const auto n = outer.cols();
  if (n < 1 || n > kMaxDgcmgs) detail::fail(fn, "outer_axes_B.cols()", "in [1, " + std::to_string(kMaxDgcmgs) + "]", static_cast<double>(n));
  if (inner0.cols() != n) detail::fail(fn, "inner_axes0_B.cols()", "outer_axes_B.cols()", static_cast<double>(inner0.cols()));
  if (refs.cols() != n) detail::fail(fn, "spin_refs_B.cols()", "outer_axes_B.cols()", static_cast<double>(refs.cols()));
  DgcmgCluster c;
  c.outer_axes_B = outer;
  c.inner_axes0_B = inner0;
  c.spin_refs_B = refs;
  c.momentum_Nms = G;
  c.gimbal_rate_limit_rad_s = rate_limit;
  for (int k = 0; k < c.size(); ++k) {
    try {
      act::validate(dgcmg_unit(c, k));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("control::make_dgcmg_cluster: unit ") + std::to_string(k) + ": " + e.what());
    }
  }
  return c;
}

act::DgcmgParams dgcmg_unit(const DgcmgCluster& c, int k) {
  act::DgcmgParams p;
  p.momentum_Nms = c.momentum_Nms;
  p.gimbal_rate_limit_rad_s = c.gimbal_rate_limit_rad_s;
  p.outer_axis_B = c.outer_axes_B.col(k);
  p.inner_axis0_B = c.inner_axes0_B.col(k);
  p.spin_ref_B = c.spin_refs_B.col(k);
  return p;
}

DgcmgAxes dgcmg_spin_directions(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner) {
  check_angles(c, outer, inner, "dgcmg_spin_directions");
  DgcmgAxes g(3, c.size());
  for (int k = 0; k < c.size(); ++k) g.col(k) = act::dgcmg_spin_direction_B(dgcmg_unit(c, k), outer[k], inner[k]);
  return g;
}

Vec3 dgcmg_cluster_momentum_B(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner) {
  return c.momentum_Nms * Vec3(dgcmg_spin_directions(c, outer, inner).rowwise().sum());
}

CmgMatrix dgcmg_torque_jacobian(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner) {
  check_angles(c, outer, inner, "dgcmg_torque_jacobian");
  CmgMatrix A(3, 2 * c.size());
  for (int k = 0; k < c.size(); ++k) {
    const act::DgcmgParams p = dgcmg_unit(c, k);
    const Vec3 g = act::dgcmg_spin_direction_B(p, outer[k], inner[k]);
    A.col(2 * k) = -p.outer_axis_B.cross(g);                             // m_o = -a_o x g, |m_o| = |cos gamma|
    A.col(2 * k + 1) = -act::dgcmg_inner_axis_B(p, outer[k]).cross(g);  // m_i = -a_i x g, unit
  }
  return A;
}

Vec3 dgcmg_required_fixed_base_torque(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner, const Vec3& u,
                                      const Vec3& w) {
  const char* fn = "dgcmg_required_fixed_base_torque";
  if (!u.allFinite()) detail::fail(fn, "u_B", "finite", u.sum());
  if (!w.allFinite()) detail::fail(fn, "w_B", "finite", w.sum());
  const Vec3 g = dgcmg_spin_directions(c, outer, inner).rowwise().sum();
  return u / c.momentum_Nms + w.cross(g);
}

Vec3 dgcmg_cluster_body_torque_B(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner, const DgcmgVector& outer_rates,
                                 const DgcmgVector& inner_rates, const Vec3& w) {
  check_angles(c, outer, inner, "dgcmg_cluster_body_torque_B");
  if (outer_rates.size() != c.size() || inner_rates.size() != c.size())
    detail::fail("dgcmg_cluster_body_torque_B", "rates.size()", "the cluster size", static_cast<double>(outer_rates.size()));
  Vec3 M = Vec3::Zero();
  for (int k = 0; k < c.size(); ++k) M += act::dgcmg_body_torque_B(dgcmg_unit(c, k), outer[k], inner[k], outer_rates[k], inner_rates[k], w);
  return M;
}

DgcmgSteeringResult dgcmg_cluster_steering(const DgcmgCluster& c, const DgcmgVector& outer, const DgcmgVector& inner, const Vec3& m,
                                           DgcmgInverse inverse, const SrInverseParams& sr, double t, const DgcmgLockGuard& guard,
                                           double det_min, unsigned failed_columns) {
  const char* fn = "dgcmg_cluster_steering";
  check_angles(c, outer, inner, fn);
  if (!m.allFinite()) detail::fail(fn, "m", "finite", m.sum());
  detail::require_finite(fn, "t_s", t);
  if (!std::isfinite(guard.limit_rad) || guard.limit_rad < 0.0 || guard.limit_rad >= 0.5 * 3.14159265358979323846)
    detail::fail(fn, "guard.limit_rad", "in [0, pi/2) (0: no hard limit)", guard.limit_rad);
  if (!std::isfinite(guard.gain_1_s) || guard.gain_1_s < 0.0) detail::fail(fn, "guard.gain_1_s", "finite and >= 0", guard.gain_1_s);
  if (!std::isfinite(guard.hold_time_s) || guard.hold_time_s < 0.0) detail::fail(fn, "guard.hold_time_s", "finite and >= 0", guard.hold_time_s);

  const int n = c.size();
  if ((failed_columns >> (2 * n)) != 0)  // ---- DGCMG drives and failures (review); 2n <= kMaxCmgs < 32
    detail::fail(fn, "failed_columns", "bits below 2n = " + std::to_string(2 * n), static_cast<double>(failed_columns));
  const CmgMatrix A = dgcmg_torque_jacobian(c, outer, inner);
  // n = 1: the rotor direction as a virtual third column (nothing along g is realisable).
  const int cols = n == 1 ? 3 : 2 * n;
  CmgMatrix Aw(3, cols);
  Aw.leftCols(2 * n) = A;
  if (n == 1) Aw.col(2) = act::dgcmg_spin_direction_B(dgcmg_unit(c, 0), outer[0], inner[0]);

  // The null motion's preferred rates: the inner angles toward 0 (the outer ones free).
  CmgVector d = CmgVector::Zero(cols);
  for (int k = 0; k < n; ++k) d[2 * k + 1] = -guard.gain_1_s * inner[k];

  DgcmgSteeringResult r;
  r.determinant = (Aw * Aw.transpose()).determinant();
  r.min_lock_measure = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) r.min_lock_measure = std::min(r.min_lock_measure, act::dgcmg_lock_measure(dgcmg_unit(c, k), outer[k], inner[k]));

  auto solve = [&](const CmgMatrix& M, const Vec3& rhs) {
    return inverse == DgcmgInverse::PseudoInverse ? pseudo_inverse_steering(M, rhs, det_min) : sr_inverse_steering(M, rhs, sr, t);
  };

  std::array<bool, kMaxCmgs> fixed{};
  CmgVector fixed_rate = CmgVector::Zero(cols);
  CmgVector lam = CmgVector::Zero(cols);
  // ---- DGCMG drives and failures (review): a locked gimbal is a column held at zero rate from the start
  for (int j = 0; j < 2 * n; ++j)
    if (failed_columns & (1u << j)) fixed[static_cast<std::size_t>(j)] = true;
  for (int iter = 0; iter <= n; ++iter) {
    // lambda = inv(r - A d) + d over the free columns, the clipped ones held at their rates.
    Vec3 rhs = m;
    CmgVector dfree = d;
    for (int j = 0; j < cols; ++j)
      if (fixed[static_cast<std::size_t>(j)]) {
        rhs -= Vec3(Aw.col(j)) * fixed_rate[j];
        dfree[j] = 0.0;
      }
    // First with the clipped columns out of the solve (zeroed, as for a failed CMG); where the others
    // then do not span 3-D (n = 1 always), the clipped columns stay in as absorbers of what the free ones
    // cannot give (their solved entries are replaced by the clipped rates: that part is dropped).
    CmgMatrix Af = Aw;
    for (int j = 0; j < cols; ++j)
      if (fixed[static_cast<std::size_t>(j)]) Af.col(j).setZero();
    SteeringResult s = solve(Af, rhs - Af * dfree);
    if (s.singular && n > 1) s = solve(Aw, rhs - Aw * dfree);
    if (n == 1 && (r.lock_limited || failed_columns != 0)) s = solve(Aw, rhs - Aw * dfree);
    r.singular = s.singular;
    lam = s.singular ? CmgVector(CmgVector::Zero(cols)) : CmgVector(s.rates_rad_s + dfree);
    for (int j = 0; j < cols; ++j)
      if (fixed[static_cast<std::size_t>(j)]) lam[j] = fixed_rate[j];
    if (guard.limit_rad <= 0.0) break;
    bool clipped = false;
    for (int k = 0; k < n; ++k) {
      const int j = 2 * k + 1;
      if (fixed[static_cast<std::size_t>(j)]) continue;
      const double L = guard.limit_rad, gk = inner[k];
      double lo, hi;
      if (guard.hold_time_s > 0.0) {  // the held rate moves gamma linearly: land on the limit at most
        hi = (L - gk) / guard.hold_time_s;
        lo = (-L - gk) / guard.hold_time_s;
      } else {
        hi = gk >= L ? 0.0 : std::numeric_limits<double>::infinity();
        lo = gk <= -L ? 0.0 : -std::numeric_limits<double>::infinity();
      }
      if (lam[j] > hi || lam[j] < lo) {
        fixed[static_cast<std::size_t>(j)] = true;
        fixed_rate[j] = lam[j] > hi ? hi : lo;
        r.lock_limited = true;
        r.limited_mask |= 1 << k;
        clipped = true;
      }
    }
    if (!clipped) break;
  }
  r.outer_rates_rad_s = DgcmgVector(n);
  r.inner_rates_rad_s = DgcmgVector(n);
  for (int k = 0; k < n; ++k) {
    r.outer_rates_rad_s[k] = lam[2 * k];
    r.inner_rates_rad_s[k] = lam[2 * k + 1];
  }
  r.torque_error = (A * lam.head(2 * n) - m).norm();
  return r;
}

}  // namespace kosmodyn::control
