// Drives and failures of the double-gimbal CMG in the spacecraft assembly (review; the model in
// spacecraft_dgcmg_drive.hpp, docs/cmg.md). The ideal DGCMG (no drive on either gimbal, no failure) keeps
// its code path in spacecraft_cmgs.cpp untouched; what is here runs only with a drive or a failure.
#include "kosmodyn/sim/spacecraft/spacecraft_dgcmg_drive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;

act::DgcmgParams dgcmg_params(const CmgComponent& c) {
  act::DgcmgParams d;
  d.momentum_Nms = c.params.momentum_Nms;
  d.gimbal_rate_limit_rad_s = c.params.gimbal_rate_limit_rad_s;
  d.outer_axis_B = c.params.gimbal_axis_B;
  d.inner_axis0_B = c.inner.axis0_B;
  d.spin_ref_B = c.params.spin_ref_B;
  return d;
}

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// The time of the DGCMG's next pending gimbal failure (kNever: none pending).
double next_failure_time(const CmgComponent& c, bool outer_failed, bool inner_failed) {
  double t = kNever;
  if (c.failure.mode == CmgFailureMode::Stop && !outer_failed) t = std::min(t, c.failure.time_s);
  if (c.inner.failure.mode == CmgFailureMode::Stop && !inner_failed) t = std::min(t, c.inner.failure.time_s);
  return t;
}

}  // namespace

void dgcmg_momentum_with_gimbals(const CmgComponent& c, double beta, double gamma, const DgcmgGimbalMotion& m, Vec3& h, Vec3& h_dot) {
  const act::DgcmgParams d = dgcmg_params(c);
  const Vec3& ao = d.outer_axis_B;
  const Vec3 g = act::dgcmg_spin_direction_B(d, beta, gamma);
  const Vec3 ai = act::dgcmg_inner_axis_B(d, beta);
  const double Io = c.params.gimbal_inertia_kgm2, Ii = c.inner.inertia_kgm2;
  h = d.momentum_Nms * g + (Io * m.outer_rate) * ao + (Ii * m.inner_rate) * ai;
  h_dot = d.momentum_Nms * (m.outer_rate * ao.cross(g) + m.inner_rate * ai.cross(g)) + (Io * m.outer_accel) * ao +
          Ii * (m.inner_accel * ai + (m.inner_rate * m.outer_rate) * ao.cross(ai));
}

void validate_dgcmg_drives(const CmgComponent& c) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument("cmg '" + c.name + "': double gimbal: " + what); };
  if (c.rotor.inertia_kgm2 != 0.0) fail("no variable-speed rotor (a constant G)");
  if (c.drive == CmgDriveModel::Book || c.inner.drive == CmgDriveModel::Book)
    fail("the drive models are ideal and rate_loop (the book gives no double-gimbal drive data, docs/cmg.md)");
  if (c.failure.mode == CmgFailureMode::FreeWheel || c.inner.failure.mode == CmgFailureMode::FreeWheel)
    fail("the failure modes are none and stop (no free_wheel)");
  const CmgComponent::InnerGimbal& in = c.inner;
  if (in.drive == CmgDriveModel::RateLoop && !(in.inertia_kgm2 > 0.0 && std::isfinite(in.inertia_kgm2)))
    fail("the inner gimbal's rate_loop needs its gimbal inertia > 0");
  if (in.drive == CmgDriveModel::Ideal && in.inertia_kgm2 != 0.0) fail("an inner gimbal inertia needs the inner drive model rate_loop");
  if (in.drive == CmgDriveModel::RateLoop && !(in.rate_loop_s > 0.0 && std::isfinite(in.rate_loop_s)))
    fail("the inner rate loop's time constant must be > 0");
  if (!(in.failure.time_s >= 0.0 && std::isfinite(in.failure.time_s))) fail("the inner gimbal's failure time must be finite and >= 0");
}

double SpacecraftSystem::cmg_inner_gimbal_rate(const Vector& x, std::size_t k) const {
  return cmg_dyn_blocks_[k].inner_rate >= 0 ? x[cmg_dyn_blocks_[k].inner_rate] : cmg_inner_rate_[k];
}

// The right-hand side of a driven DGCMG: each driven gimbal's rate is its state and its acceleration the
// rate loop's (0 once stopped: the state was zeroed at the lock, so the angle stays put to the last bit);
// an ideal gimbal follows its latched rate (beta'' = 0 between ticks).
void SpacecraftSystem::dgcmg_drive_momentum(const Vector& x, std::size_t i, Vec3& h, Vec3& h_dot) const {
  const CmgComponent& c = model_.cmgs[i];
  const CmgBlocks& b = cmg_dyn_blocks_[i];
  CmgScratch& sc = cmg_scratch_[i];
  DgcmgGimbalMotion m;
  m.outer_rate = cmg_rate_[i];
  if (b.rate >= 0) {
    m.outer_rate = x[b.rate];
    m.outer_accel = cmg_failed_[i] ? 0.0 : dgcmg_rate_loop_accel(cmg_rate_[i], m.outer_rate, c.rate_loop_s);
    sc.rate = m.outer_rate;
    sc.accel = m.outer_accel;
    sc.coupled = false;
  }
  m.inner_rate = cmg_inner_rate_[i];
  if (b.inner_rate >= 0) {
    m.inner_rate = x[b.inner_rate];
    m.inner_accel = cmg_inner_failed_[i] ? 0.0 : dgcmg_rate_loop_accel(cmg_inner_rate_[i], m.inner_rate, c.inner.rate_loop_s);
    sc.inner_rate = m.inner_rate;
    sc.inner_accel = m.inner_accel;
  }
  dgcmg_momentum_with_gimbals(c, x[static_cast<Eigen::Index>(cmg_blocks_[i])], x[b.inner], m, h, h_dot);
}

double SpacecraftSystem::cmg_failure_event_g(std::size_t k, double t) const {
  const CmgComponent& c = model_.cmgs[k];
  if (!c.inner.present) return cmg_failed_[k] ? 1.0 : t - c.failure.time_s;  // a single gimbal, as before
  const double tn = next_failure_time(c, cmg_failed_[k] != 0, cmg_inner_failed_[k] != 0);
  return std::isfinite(tn) ? t - tn : 1.0;
}

// A DGCMG's gimbal failure (its event, or t = 0 from reset_cmgs): every pending Stop at the earliest pending
// time. The gimbal locks: its latched rate to zero and it takes no more commands; a driven gimbal's relative
// momentum (I_o beta' a_o, I_i gamma' a_i) goes to the body, J_B dw = dh (the wheels' relative speeds held),
// and the kinetic energy the lock takes is booked in cmgs.work (as apply_cmg_failure does for one gimbal).
void SpacecraftSystem::apply_dgcmg_failure(std::size_t k, Vector& x) {
  const CmgComponent& c = model_.cmgs[k];
  const CmgBlocks& b = cmg_dyn_blocks_[k];
  const double tn = next_failure_time(c, cmg_failed_[k] != 0, cmg_inner_failed_[k] != 0);
  if (!std::isfinite(tn)) return;
  const bool outer = c.failure.mode == CmgFailureMode::Stop && !cmg_failed_[k] && c.failure.time_s == tn;
  const bool inner = c.inner.failure.mode == CmgFailureMode::Stop && !cmg_inner_failed_[k] && c.inner.failure.time_s == tn;
  const double T0 = rotational_kinetic_energy(x);
  Vec3 dh = Vec3::Zero();
  if (outer) {
    if (b.rate >= 0) {
      dh += (c.params.gimbal_inertia_kgm2 * x[b.rate]) * c.params.gimbal_axis_B;
      x[b.rate] = 0.0;
    }
    cmg_rate_[k] = 0.0;
    cmg_failed_[k] = 1;
  }
  if (inner) {
    if (b.inner_rate >= 0) {
      dh += (c.inner.inertia_kgm2 * x[b.inner_rate]) * act::dgcmg_inner_axis_B(dgcmg_params(c), x[static_cast<Eigen::Index>(cmg_blocks_[k])]);
      x[b.inner_rate] = 0.0;
    }
    cmg_inner_rate_[k] = 0.0;
    cmg_inner_failed_[k] = 1;
  }
  if (!dh.isZero(0.0)) {
    body_.w_B.of(x) += model_.base.rigid.J_B.inverse() * dh;
    if (cmg_work_ >= 0) x[cmg_work_] += rotational_kinetic_energy(x) - T0;
  }
  refresh_discrete_caches();
}

// The failed columns of a DGCMG module's stacked Jacobian, for run_dgcmg_steering (spacecraft_cmg_steering_ext.cpp):
// bit 2i for unit i's outer gimbal, bit 2i + 1 for its inner one (control/dgcmg_steering.hpp failed_columns);
// 0 while no gimbal of the module has failed.
unsigned SpacecraftSystem::dgcmg_failed_columns(std::size_t k) const {
  const CmgSteeringModule& s = model_.cmg_steerings[k];
  unsigned failed = 0;
  for (std::size_t i = 0; i < s.cmgs.size(); ++i) {
    if (cmg_failed_[s.cmgs[i]]) failed |= 1u << (2 * i);
    if (cmg_inner_failed_[s.cmgs[i]]) failed |= 1u << (2 * i + 1);
  }
  return failed;
}

}  // namespace kosmodyn::sim::spacecraft
