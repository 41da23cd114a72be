#pragma once
// Steering of double-gimbal CMGs (DGCMG, digest book_ch5 G29 / book_ch1 A13) with an inner-gimbal
// lock guard (issue 15). The book only mentions the DGCMG (Skylab's three "three-degree" CMGs of
// 2500 N m s, §1.12 and §5.1; it notes that unlike the gyrodyne it has no torque amplification,
// §5.3): it gives no steering law and says nothing of gimbal lock. Everything below is this
// library's, built on the single-gimbal inverses of cmg_steering.hpp (not written twice).
//
// One DGCMG k (models/actuators/cmg.hpp DgcmgParams): outer axis a_o,k fixed in the body (angle
// alpha_k), inner axis a_i,k = R(a_o, alpha) a_i0 carried by it (angle gamma_k),
//   g_k = R(a_o, alpha_k) R(a_i0, gamma_k) g_ref,k,
//   dg_k/dt = alpha_k' a_o x g_k + gamma_k' a_i x g_k.
// So each unit is two single gimbals in series and its 3 x 2 Jacobian has the columns
//   m_o,k = -a_o x g_k  (|m_o| = |cos gamma_k|),   m_i,k = -a_i x g_k  (unit),
// the same sign convention as (5.30). A cluster of n DGCMGs stacks them into the 3 x 2n matrix
// A = [m_o,1 m_i,1 ... m_o,n m_i,n]; the body torque is M = G A lambda - w x H with
// lambda = (alpha_1', gamma_1', ..., alpha_n', gamma_n'), and the laws solve A lambda = m,
// m = u/G + w x sum g_k (cmg_cluster.hpp required_fixed_base_torque, digest A1).
//
// Inner-gimbal lock: at gamma_k = +-90 deg, g_k lies along a_o,k, m_o,k = 0 and the unit keeps one
// torque direction (m_i,k) only. The guard (this library's):
//  * a null motion d (inner entries -gain gamma_k, outer 0) projected into the null space of A,
//    lambda = inv(m - A d) + d, drives the inner angles toward 0 without changing the torque
//    (n >= 2: the null space has dimension 2n - 3);
//  * a hard limit: an inner rate that would carry |gamma_k| past `limit_rad` within the hold time
//    (the module's period; the held rate then moves gamma linearly) is clipped to land on the limit,
//    its column is taken out of the solve (zeroed, as run_cmg_steering does for a failed CMG) and the
//    others re-solve m - m_i,k gamma_k' alone; `lock_limited` reports it, torque_error what is lost.
//
// A single DGCMG (n = 1) can give no torque along g (A A^T has rank 2): its rotor direction is
// appended as a virtual column, so the 3 x 3 solve is regular away from lock and the virtual entry
// g.m is the part of the request that is dropped (reported in torque_error). The columns m_o, m_i, g
// are mutually orthogonal, so the real rates are then the least-squares ones, and
// det(A' A'^T) = cos^2 gamma = dgcmg_lock_measure^2.
//
// Nothing allocates (fixed maximum sizes); malformed arguments throw std::invalid_argument; a
// singular state is a result (zero rates, `singular`), never NaN.
#include <Eigen/Core>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_steering.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"

namespace kosmodyn::control {

inline constexpr int kMaxDgcmgs = kMaxCmgs / 2;  ///< 2 columns each in a CmgMatrix
using DgcmgAxes = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxDgcmgs>;
using DgcmgVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDgcmgs, 1>;

/// n identical DGCMGs (equal G and rate limit, both gimbals limited to the same rate).
struct DgcmgCluster {
  DgcmgAxes outer_axes_B;    ///< a_o,k, unit
  DgcmgAxes inner_axes0_B;   ///< a_i0,k, unit, perpendicular to a_o,k
  DgcmgAxes spin_refs_B;     ///< g_ref,k, unit, perpendicular to both
  double momentum_Nms = 1.0;
  double gimbal_rate_limit_rad_s = 0.20943951023931956;
  int size() const { return static_cast<int>(outer_axes_B.cols()); }
};
/// Builds and checks a cluster: 1 <= n <= kMaxDgcmgs, each unit as models::actuators::validate(DgcmgParams).
DgcmgCluster make_dgcmg_cluster(const Eigen::Matrix3Xd& outer_axes_B, const Eigen::Matrix3Xd& inner_axes0_B,
                                const Eigen::Matrix3Xd& spin_refs_B, double momentum_Nms, double gimbal_rate_limit_rad_s);
/// Unit k as the model's DgcmgParams.
models::actuators::DgcmgParams dgcmg_unit(const DgcmgCluster& c, int k);

/// g_k (columns) and H = G sum g_k.
DgcmgAxes dgcmg_spin_directions(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad);
Vec3 dgcmg_cluster_momentum_B(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad);
/// The stacked 3 x 2n Jacobian, columns 2k = m_o,k = -a_o x g_k and 2k + 1 = m_i,k = -a_i x g_k.
CmgMatrix dgcmg_torque_jacobian(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad);
/// m = u/G + w x sum g_k [1/s], so that G A lambda - w x H = u (digest A1).
Vec3 dgcmg_required_fixed_base_torque(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad,
                                      const Vec3& u_B, const Vec3& w_B);
/// The body torque G A lambda - w x H of rates (outer, inner) [N m] (sum of dgcmg_body_torque_B).
Vec3 dgcmg_cluster_body_torque_B(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad,
                                 const DgcmgVector& outer_rates_rad_s, const DgcmgVector& inner_rates_rad_s, const Vec3& w_B);

enum class DgcmgInverse { PseudoInverse, SrInverse };

/// The inner-gimbal lock guard. limit_rad = 0 turns the hard limit off; gain = 0 the null motion.
struct DgcmgLockGuard {
  double limit_rad = 0.0;     ///< |gamma_k| is kept <= this (0 < limit < pi/2), 0: no hard limit
  double gain_1_s = 0.0;      ///< null motion gamma_k' = -gain gamma_k (projected), 0: none
  double hold_time_s = 0.0;   ///< how long the rates are held (the module's period); 0: clip only outward motion at the limit
};

struct DgcmgSteeringResult {
  DgcmgVector outer_rates_rad_s;
  DgcmgVector inner_rates_rad_s;
  double determinant = 0.0;       ///< det(A A^T) (n = 1: det(A' A'^T) with the virtual column, = cos^2 gamma)
  double min_lock_measure = 0.0;  ///< min_k |cos gamma_k| (dgcmg_lock_measure; 0 at lock)
  double torque_error = 0.0;      ///< |A lambda - m| (1/s; times G: N m): the dropped part of the request
  bool singular = false;          ///< the inverse found the system singular (rates zero)
  bool lock_limited = false;      ///< the hard limit clipped at least one inner rate
  int limited_mask = 0;           ///< bit k: unit k's inner rate was clipped
};

/// The rates for the normalised fixed-base torque m (1/s) at the angles (outer, inner), by the
/// pseudo-inverse (det_min as pseudo_inverse_steering) or the SR inverse (sr, time t_s), with the guard.
/// ---- DGCMG drives and failures (review): failed_columns, bit 2k (unit k's outer gimbal) and bit 2k + 1
/// (its inner gimbal), marks locked gimbals: each is held at zero rate and its column is out of the solve,
/// as the guard's clipped columns are (so a unit with a locked inner gimbal is a single-gimbal CMG about its
/// outer axis). With n = 1 the remaining column(s) and the virtual g column solve, the locked column kept as an
/// absorber, so the live rate is the least-squares one. Bits at or above 2n throw.
DgcmgSteeringResult dgcmg_cluster_steering(const DgcmgCluster& c, const DgcmgVector& outer_rad, const DgcmgVector& inner_rad,
                                           const Vec3& m, DgcmgInverse inverse, const SrInverseParams& sr, double t_s,
                                           const DgcmgLockGuard& guard, double det_min = 1e-14, unsigned failed_columns = 0);

}  // namespace kosmodyn::control
