// The cmg_steering module for double-gimbal and variable-speed CMGs (issue 15):
//  * double-gimbal CMGs (every listed CMG has an inner gimbal): control/dgcmg_steering.hpp, the
//    pseudo-inverse or SR inverse over the stacked 3 x 2n Jacobian with the inner-gimbal lock guard
//    (null motion toward inner = 0, and the hard limit over the module's period);
//  * law vscmg: control/cmg_steering.hpp vscmg_velocity_steering, the weighted minimum-norm gimbal rates
//    and rotor accelerations (Schaub & Junkins' velocity steering, the form Basilisk's
//    vscmgVelocitySteering uses), the wheel weight W_s = W_s0 exp(-mu delta) growing near a gimbal
//    singularity; the rotors take the accelerations through their `acceleration_command`; with null_gain > 0
//    the null motion Omega'_p = -k (Omega - Omega_ref) projected so that the body torque is unchanged, and a
//    failed CMG's columns dropped (VSCMG null motion and failures, review; docs/cmg.md).
// As the single-gimbal laws do (spacecraft_cmgs.cpp run_cmg_steering), the module realises -dh/dt = u,
// or with `rate` wired -dh/dt - w x h = u; with scale_to_limit every output is scaled by one factor so
// that each rate (and each rotor acceleration) is inside its limit, which keeps the torque's direction.
#include <algorithm>
#include <cmath>

#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

// With a failed gimbal in the module (DGCMG drives and failures, review; spacecraft_dgcmg_drive.cpp) its column
// is out of the solve (control/dgcmg_steering.hpp failed_columns), its rate 0, so a unit with a locked inner
// gimbal steers as a single-gimbal CMG about its outer axis, and one with a locked outer gimbal as one about
// its (now fixed) inner axis; gram and torque_error use the Jacobian without the failed columns, as
// run_cmg_steering's single-gimbal laws do. With none failed (failed = 0) nothing of this applies.
void SpacecraftSystem::run_dgcmg_steering(std::size_t k, double t) {
  const CmgSteeringModule& s = model_.cmg_steerings[k];
  const control::DgcmgCluster& c = s.dg_cluster;
  const int n = c.size();
  control::DgcmgVector a(n), gm(n);
  for (int i = 0; i < n; ++i) {
    a[i] = read(s.angles, s.cmgs[static_cast<std::size_t>(i)]);
    gm[i] = read(s.inner_angles, s.cmgs[static_cast<std::size_t>(i)]);
  }
  const unsigned failed = dgcmg_failed_columns(k);
  const Vec3 u = read3(s.torque);
  const Vec3 w = s.rate.wired() ? read3(s.rate) : Vec3::Zero();
  const Vec3 m = s.rate.wired() ? control::dgcmg_required_fixed_base_torque(c, a, gm, u, w) : Vec3(u / c.momentum_Nms);
  const control::DgcmgInverse inv = s.law == CmgSteeringLaw::PseudoInverse ? control::DgcmgInverse::PseudoInverse : control::DgcmgInverse::SrInverse;
  const control::DgcmgSteeringResult r = control::dgcmg_cluster_steering(c, a, gm, m, inv, s.sr, t, s.lock_guard, s.det_min, failed);
  const double peak = std::max(r.outer_rates_rad_s.cwiseAbs().maxCoeff(), r.inner_rates_rad_s.cwiseAbs().maxCoeff());
  cmg_steer_peak_[k] = peak;
  // one factor for both gimbals of every unit (the torque direction kept; |gamma| only shrinks, so the
  // lock limit still holds)
  const double scale = s.scale_to_limit && peak > c.gimbal_rate_limit_rad_s ? c.gimbal_rate_limit_rad_s / peak : 1.0;
  control::CmgVector lam(2 * n);
  for (int i = 0; i < n; ++i) {
    lam[2 * i] = scale * r.outer_rates_rad_s[i];
    lam[2 * i + 1] = scale * r.inner_rates_rad_s[i];
    bus_[s.out_rates + static_cast<std::size_t>(i)] = lam[2 * i];
    bus_[s.out_inner_rates + static_cast<std::size_t>(i)] = lam[2 * i + 1];
  }
  control::CmgMatrix A = control::dgcmg_torque_jacobian(c, a, gm);
  for (int j = 0; j < 2 * n; ++j)
    if (failed & (1u << j)) A.col(j).setZero();
  bus_[s.out_gram] = (A * A.transpose()).determinant();
  bus_[s.out_determinant] = r.determinant;
  bus_[s.out_singular] = r.singular ? 1.0 : 0.0;
  bus_[s.out_scale] = scale;
  bus_[s.out_lock_limited] = r.lock_limited ? 1.0 : 0.0;
  bus_[s.out_lock_measure] = r.min_lock_measure;
  bus_[s.out_torque_error] = c.momentum_Nms * (A * lam - m).norm();  // what the held rates leave of the request [N m]
}

void SpacecraftSystem::run_vscmg_steering(std::size_t k) {
  const CmgSteeringModule& s = model_.cmg_steerings[k];
  const control::CmgCluster& c = s.cluster;
  const int n = c.size();
  control::CmgVector beta(n), Om(n);
  for (int i = 0; i < n; ++i) {
    beta[i] = read(s.angles, s.cmgs[static_cast<std::size_t>(i)]);
    Om[i] = read(s.rotor_speeds, s.cmgs[static_cast<std::size_t>(i)]);
  }
  const Vec3 u = read3(s.torque);
  const Vec3 w = s.rate.wired() ? read3(s.rate) : Vec3::Zero();
  // ---- VSCMG null motion and failures (review): the null motion of the rotor speeds, and a failed CMG (any
  // mode: a stopped or free gimbal, a lost rotor) leaves the law with both its columns from its failure on
  // (its rate and acceleration outputs are 0; the others realise u where they span 3-D)
  control::VscmgSteeringOptions o;
  o.null_gain_1_s = s.null_gain_1_s;
  o.speed_reference_rad_s = s.speed_reference_rad_s;
  for (int i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(i);
    o.gimbal_out[j] = o.wheel_out[j] = cmg_failed_[s.cmgs[j]] != 0;
  }
  const control::VscmgSteeringResult r = control::vscmg_velocity_steering(c, beta, Om, u, w, s.vscmg, o);
  const double peak_rate = r.gimbal_rates_rad_s.cwiseAbs().maxCoeff(), peak_accel = r.wheel_accel_rad_s2.cwiseAbs().maxCoeff();
  cmg_steer_peak_[k] = peak_rate;
  const CmgComponent::Rotor& rt = model_.cmgs[s.cmgs[0]].rotor;
  const double accel_limit = rt.max_torque_Nm / rt.inertia_kgm2;
  double scale = 1.0;
  if (s.scale_to_limit) {
    if (peak_rate > c.gimbal_rate_limit_rad_s) scale = c.gimbal_rate_limit_rad_s / peak_rate;
    if (peak_accel * scale > accel_limit) scale = accel_limit / peak_accel;
  }
  for (int i = 0; i < n; ++i) {
    bus_[s.out_rates + static_cast<std::size_t>(i)] = scale * r.gimbal_rates_rad_s[i];
    bus_[s.out_wheel_accels + static_cast<std::size_t>(i)] = scale * r.wheel_accel_rad_s2[i];
  }
  const control::CmgMatrix A = control::torque_jacobian(c, beta);
  bus_[s.out_gram] = (A * A.transpose()).determinant();
  bus_[s.out_determinant] = r.delta;
  bus_[s.out_singular] = r.singular ? 1.0 : 0.0;
  bus_[s.out_scale] = scale;
  bus_[s.out_wheel_weight] = r.wheel_weight;
}

}  // namespace kosmodyn::sim::spacecraft
