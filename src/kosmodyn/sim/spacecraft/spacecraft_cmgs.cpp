// Control moment gyros in the spacecraft assembly (issue 15): single-gimbal CMGs as state
// components, and the cmg_steering flight-software module.
//
// A CMG's gimbal angle beta is a continuous state. Its gimbal rate is commanded over the bus and
// latched at step 5 of the tick, clipped to the rate limit lambda* (models/actuators/cmg.hpp
// cmg_limit_gimbal_rate), and held to the next latch: the gimbal follows the held rate exactly
// (an ideal rate loop). With the ideal loop the gimbal frame's own inertia is not modelled (with a held
// rate its beta'' is zero between ticks and a jump at each latch, an impulse); the rotor's transverse
// inertia is taken as part of the body's J.
//
// Gimbal dynamics (issue 15, G19): with a gimbal inertia I_g and a drive model (rate_loop, book) the
// gimbal rate beta' is a state, the gimbal's momentum I_g beta' h joins h_cmg (its I_g (h.w) part is in
// J) and I_g beta'' h joins dh/dt. The rate loop gives beta'' = (lambda - beta')/T; the book's drive
// (models/actuators/cmg.hpp gimbal_drive_derivative) gives beta'' from its corrector, saturated
// quadratic law, dry friction and backlash spring with the gyroscopic load h.(-w x G g)/I_g. Whatever
// beta'' is, the drive's torque is internal, so C_IB (J w + h_cmg) stays an invariant. Failures (G27):
// stop (locked; an event) and free_wheel, where I_g (beta'' + h.w') = load - brake couples beta'' to w'
// through the body's reduced inertia J - I_g h h^T (cmg_coupled_inertia_B), as a free wheel's rotor is.
//
// The body equation (spacecraft_system.cpp body_acceleration_B), book §5.2 / (5.4):
//   J w' = M - w x (J w + h_wheels + h_cmg) - dh_cmg/dt - (the wheels' reaction),
//   h_cmg = G sum g_i(beta_i),  dh_cmg/dt = G sum beta_i' h_i x g_i   (control/cmg_cluster.hpp),
// so the CMGs' torque on the body is -dh/dt - w x h, (5.30) summed. The momentum
// C_IB (J w + h_wheels + h_cmg) is an invariant without external torque.
//
// Energy: with G held constant (an ideal rotor speed loop) the kinetic energy 0.5 w.J w + w.h_cmg
// (+ the constant spin energy) changes at d/dt = w'.h_cmg: the gimbal motors (power
// G beta' h.(w x g)) and the rotor loops (G d(g.w)/dt) do that work. It is integrated as the
// audit state "cmgs.work", so energy() = T - W stays an invariant as with the jets' work.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "kosmodyn/sim/spacecraft/spacecraft_cmg_suspension.hpp"  // ---- rotor suspension (issue 15, G17/G18)
#include "kosmodyn/sim/spacecraft/spacecraft_dgcmg_drive.hpp"     // ---- DGCMG drives and failures (review)
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;

// ---- double gimbal (issue 15, G29) -------------------------------------------------------------
// A cmg with an inner gimbal is a DGCMG (models/actuators/cmg.hpp, digest A13): the outer gimbal
// (angle beta, axis a_o = the cmg's gimbal_axis) carries the inner one (angle gamma, axis
// a_i = R(a_o, beta) a_i0), g = R(a_o, beta) R(a_i0, gamma) g_ref, and
//   dh/dt = G (beta' a_o x g + gamma' a_i x g),
// which enters the body equation as the single gimbal's G beta' h x g does; the torque on the body is
// -dh/dt - w x h (dgcmg_body_torque_B). Both rates are latched commands held between ticks.
// ---- DGCMG drives and failures (review): with a rate loop on either gimbal, or a Stop failure, the unit takes
// the path of spacecraft_dgcmg_drive.{hpp,cpp} (h = G g + I_o beta' a_o + I_i gamma' a_i); the ideal unit keeps
// the code below.
namespace {

// G g and G dg/dt of a DGCMG at (beta, gamma) with rates (beta', gamma').
void dgcmg_momentum(const CmgComponent& c, double beta, double gamma, double beta_rate, double gamma_rate, Vec3& h, Vec3& h_dot) {
  const act::DgcmgParams d = dgcmg_params(c);
  const Vec3 g = act::dgcmg_spin_direction_B(d, beta, gamma);
  const Vec3 ai = act::dgcmg_inner_axis_B(d, beta);
  h = d.momentum_Nms * g;
  h_dot = d.momentum_Nms * (beta_rate * d.outer_axis_B.cross(g) + gamma_rate * ai.cross(g));
}

}  // namespace

void validate_cmgs(SpacecraftModel& m) {
  if (!m.cmgs.empty() && m.base.held_C_BA) throw std::invalid_argument("spacecraft: CMGs need a free attitude");
  for (const CmgComponent& c : m.cmgs) {
    try {
      act::validate(c.params);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument("cmg '" + c.name + "': " + err.what());
    }
    if (!std::isfinite(c.initial_angle_rad)) throw std::invalid_argument("cmg '" + c.name + "': the initial angle must be finite");
    if (c.command.wired() && c.command.size != 1) throw std::invalid_argument("cmg '" + c.name + "': the command must be one value (rad/s)");
    // ---- gimbal dynamics and failures (issue 15)
    const bool dynamic = c.drive != CmgDriveModel::Ideal;
    if (dynamic && !(c.params.gimbal_inertia_kgm2 > 0.0 && std::isfinite(c.params.gimbal_inertia_kgm2)))
      throw std::invalid_argument("cmg '" + c.name + "': a drive model needs a gimbal inertia > 0");
    if (!dynamic && c.params.gimbal_inertia_kgm2 != 0.0)
      throw std::invalid_argument("cmg '" + c.name + "': a gimbal inertia needs a drive model (rate_loop or book)");
    if (c.drive == CmgDriveModel::RateLoop && !(c.rate_loop_s > 0.0)) throw std::invalid_argument("cmg '" + c.name + "': the rate loop's time constant must be > 0");
    if (c.failure.mode == CmgFailureMode::FreeWheel && !dynamic)
      throw std::invalid_argument("cmg '" + c.name + "': the free-wheel failure needs a gimbal inertia and a drive model");
    const CmgComponent::Rotor& rt = c.rotor;
    if (rt.inertia_kgm2 != 0.0 && !(rt.inertia_kgm2 > 0.0 && rt.max_torque_Nm > 0.0 && rt.gain_1_s > 0.0 && std::isfinite(rt.initial_speed_rad_s) &&
                                    std::isfinite(rt.speed_reference_rad_s)))
      throw std::invalid_argument("cmg '" + c.name + "': a variable-speed rotor needs inertia, max_torque and gain > 0 and finite speeds");
    if (!(c.failure.time_s >= 0.0) || !(c.failure.brake_coeff >= 0.0) || !(c.failure.brake_activation_rad_s >= 0.0))
      throw std::invalid_argument("cmg '" + c.name + "': the failure's time, brake coefficient and activation rate must be >= 0");
    if (c.failure.mode == CmgFailureMode::RotorLoss && !(rt.inertia_kgm2 > 0.0))  // ---- VSCMG failures (review)
      throw std::invalid_argument("cmg '" + c.name + "': the rotor_loss failure needs a variable-speed rotor (rotor inertia > 0)");
    // ---- double gimbal (issue 15, G29)
    if (c.inner.present) {
      try {
        act::validate(dgcmg_params(c));
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument("cmg '" + c.name + "': double gimbal: " + err.what());
      }
      validate_dgcmg_drives(c);  // ---- DGCMG drives and failures (review): rate_loop and stop on either gimbal
      if (!std::isfinite(c.inner.initial_angle_rad)) throw std::invalid_argument("cmg '" + c.name + "': the inner initial angle must be finite");
      if (c.inner.command.wired() && c.inner.command.size != 1)
        throw std::invalid_argument("cmg '" + c.name + "': the inner command must be one value (rad/s)");
    }
    validate_cmg_suspension(c);  // ---- rotor suspension (issue 15, G17/G18)
  }
  for (const CmgSteeringModule& s : m.cmg_steerings) {
    if (s.cmgs.empty() || s.cmgs.size() > static_cast<std::size_t>(control::kMaxCmgs))
      throw std::invalid_argument("cmg_steering '" + s.name + "': 1 to " + std::to_string(control::kMaxCmgs) + " CMGs");
    for (const std::size_t k : s.cmgs) {
      if (k >= m.cmgs.size()) throw std::invalid_argument("cmg_steering '" + s.name + "': no such CMG");
      if (m.cmgs[k].inner.present != s.double_gimbal)  // ---- double gimbal (issue 15, G29); DGCMG steering (issue 15)
        throw std::invalid_argument("cmg_steering '" + s.name + "': cmg '" + m.cmgs[k].name + "': the CMGs must all have a double gimbal or none");
    }
    if (s.cluster.size() != static_cast<int>(s.cmgs.size())) throw std::invalid_argument("cmg_steering '" + s.name + "': cluster size");
    if (s.angles.wired() && s.angles.size != m.cmgs.size())
      throw std::invalid_argument("cmg_steering '" + s.name + "': the angles input must have one value per CMG of the model");
  }
}

void SpacecraftSystem::add_cmg_blocks() {
  for (const CmgComponent& c : model_.cmgs) cmg_blocks_.push_back(layout_.add_block(c.name + ".beta", 1).offset);
  // a dynamic gimbal's rate, and the book drive's corrector state w and motor angle and rate (gamma, gamma')
  for (std::size_t k = 0; k < model_.cmgs.size(); ++k) {
    const CmgComponent& c = model_.cmgs[k];
    CmgBlocks b;
    if (c.drive != CmgDriveModel::Ideal) b.rate = static_cast<int>(layout_.add_block(c.name + ".beta_rate", 1).offset);
    if (c.drive == CmgDriveModel::Book) b.drive = static_cast<int>(layout_.add_block(c.name + ".drive", 3).offset);
    if (c.rotor.inertia_kgm2 > 0.0) b.speed = static_cast<int>(layout_.add_block(c.name + ".rotor_speed", 1, 1e3).offset);
    if (c.inner.present) b.inner = static_cast<int>(layout_.add_block(c.name + ".gamma", 1).offset);  // ---- double gimbal (G29)
    if (c.inner.present && c.inner.drive != CmgDriveModel::Ideal)  // ---- DGCMG drives and failures (review): gamma'
      b.inner_rate = static_cast<int>(layout_.add_block(c.name + ".gamma_rate", 1).offset);
    // ---- rotor suspension (issue 15, G17/G18): the tilt state, small angles (a tighter absolute tolerance)
    if (c.suspension.model != CmgComponent::SuspensionModel::Rigid) b.tilt = static_cast<int>(layout_.add_block(c.name + ".tilt", kCmgTiltStates, 1e-3).offset);
    cmg_dyn_blocks_.push_back(b);
    // ---- DGCMG drives and failures (review): one event per CMG, for its next pending gimbal (cmg_failure_event_g)
    const bool inner_fails = c.inner.present && c.inner.failure.mode != CmgFailureMode::None && c.inner.failure.time_s > 0.0;
    if ((c.failure.mode != CmgFailureMode::None && c.failure.time_s > 0.0) || inner_fails)
      events_.push_back({EventKind::CmgFailure, static_cast<std::uint32_t>(k)});
  }
  cmg_failed_.assign(model_.cmgs.size(), 0);
  cmg_inner_failed_.assign(model_.cmgs.size(), 0);  // ---- DGCMG drives and failures (review)
  cmg_scratch_.assign(model_.cmgs.size(), CmgScratch{});
  // the motors' work (scaled like the wheels' energy states)
  if (!model_.cmgs.empty()) cmg_work_ = static_cast<int>(layout_.add_block("cmgs.work", 1, 1e3).offset);
  cmg_rate_.assign(model_.cmgs.size(), 0.0);
  cmg_inner_rate_.assign(model_.cmgs.size(), 0.0);  // ---- double gimbal (G29)
  cmg_steer_peak_.assign(model_.cmg_steerings.size(), 0.0);
  cmg_rotor_accel_.assign(model_.cmgs.size(), 0.0);  // ---- VSCMG steering (issue 15)
}

void SpacecraftSystem::add_cmg_signals() {
  if (model_.cmgs.empty()) return;
  auto vec = [&](const std::string& n, const std::string& unit) {
    for (const char* c : {"x", "y", "z"}) signals_.push_back({n + "." + c, unit});
  };
  vec("h_cmg_B", "N m s");
  vec("torque.cmgs_B", "N m");  // -dh/dt, the fixed-base torque the steering realises
  signals_.push_back({"cmgs.work", "J"});
  for (const CmgComponent& c : model_.cmgs) {
    signals_.push_back({c.name + ".angle", "rad"});
    signals_.push_back({c.name + ".rate", "rad/s"});
    vec(c.name + ".momentum_B", "N m s");
    if (c.rotor.inertia_kgm2 > 0.0) signals_.push_back({c.name + ".rotor_speed", "rad/s"});
    if (c.inner.present) {  // ---- double gimbal (G29)
      signals_.push_back({c.name + ".inner_angle", "rad"});
      signals_.push_back({c.name + ".inner_rate", "rad/s"});
    }
    if (c.suspension.model != CmgComponent::SuspensionModel::Rigid) {  // ---- rotor suspension (issue 15, G17/G18)
      signals_.push_back({c.name + ".tilt_gimbal", "rad"});       // alpha1, about the gimbal axis
      signals_.push_back({c.name + ".tilt_sensitivity", "rad"});  // alpha2, about the sensitivity axis
    }
  }
}

void SpacecraftSystem::cmg_outputs(const Vector& x, Vector& y, Eigen::Index& k) const {
  if (model_.cmgs.empty()) return;
  Vec3 h = Vec3::Zero(), h_dot = Vec3::Zero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = cmg_angle_rad(x, i);
    if (model_.cmgs[i].inner.present) {  // ---- double gimbal (G29)
      Vec3 hd, hdd;
      if (dgcmg_driven(model_.cmgs[i])) {  // ---- DGCMG drives and failures (review): the state rates; h with the gimbals'
        const double ro = cmg_gimbal_rate(x, i), ri = cmg_inner_gimbal_rate(x, i);
        dgcmg_momentum(model_.cmgs[i], beta, cmg_inner_angle_rad(x, i), ro, ri, hd, hdd);
        h += hd + (p.gimbal_inertia_kgm2 * ro) * p.gimbal_axis_B +
             (model_.cmgs[i].inner.inertia_kgm2 * ri) * act::dgcmg_inner_axis_B(dgcmg_params(model_.cmgs[i]), beta);
        h_dot += hdd;  // (the gimbals' I beta'' parts left out, as for a single gimbal)
        continue;
      }
      dgcmg_momentum(model_.cmgs[i], beta, cmg_inner_angle_rad(x, i), cmg_rate_[i], cmg_inner_rate_[i], hd, hdd);
      h += hd;
      h_dot += hdd;
      continue;
    }
    if (cmg_dyn_blocks_[i].tilt >= 0) {  // ---- rotor suspension (issue 15, G17/G18): the tilted rotor's h_r and dh_r/dt
      const CmgSuspensionRates sr = cmg_suspension_rates(model_.cmgs[i], beta, cmg_gimbal_rate(x, i), cmg_rate_[i],
                                                         x.segment<kCmgTiltStates>(cmg_dyn_blocks_[i].tilt), body_rate_B(x));
      h += sr.h_B + p.gimbal_inertia_kgm2 * cmg_gimbal_rate(x, i) * p.gimbal_axis_B;
      h_dot += sr.h_dot_B;
      continue;
    }
    const Vec3 hi = (cmg_rotor_momentum_Nms(x, i) / p.momentum_Nms) * act::cmg_momentum_B(p, beta);
    h += hi + p.gimbal_inertia_kgm2 * cmg_gimbal_rate(x, i) * p.gimbal_axis_B;
    h_dot += cmg_gimbal_rate(x, i) * p.gimbal_axis_B.cross(hi);
    if (cmg_dyn_blocks_[i].speed >= 0) {  // ---- VSCMG null motion and failures (review): the wheel mode J_s Omega' g in torque.cmgs_B too
      const CmgComponent& c = model_.cmgs[i];
      const double Od = cmg_failed_[i] && c.failure.mode == CmgFailureMode::RotorLoss ? 0.0
                        : c.rotor_acceleration.wired()
                            ? cmg_rotor_accel_[i]
                            : act::rotor_speed_loop_acceleration(c.rotor.inertia_kgm2, x[cmg_dyn_blocks_[i].speed], c.rotor.speed_reference_rad_s, c.rotor.gain_1_s, c.rotor.max_torque_Nm);
      h_dot += (c.rotor.inertia_kgm2 * Od / p.momentum_Nms) * act::cmg_momentum_B(p, beta);  // J_s Omega' g
    }
  }
  // (a dynamic gimbal's I_g beta'' h is left out of torque.cmgs_B: it is the G-part -dh/dt the steering realises)
  y.segment<3>(k) = h;
  y.segment<3>(k + 3) = -h_dot;
  y[k + 6] = cmg_work_J(x);
  k += 7;
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = cmg_angle_rad(x, i);
    y[k++] = beta;
    y[k++] = cmg_gimbal_rate(x, i);
    if (model_.cmgs[i].inner.present) {  // ---- double gimbal (G29)
      Vec3 hd, hdd;
      dgcmg_momentum(model_.cmgs[i], beta, cmg_inner_angle_rad(x, i), 0.0, 0.0, hd, hdd);
      y.segment<3>(k) = hd;
      k += 3;
      y[k++] = cmg_inner_angle_rad(x, i);
      y[k++] = cmg_inner_gimbal_rate(x, i);  // ---- DGCMG drives and failures (review): the state with a drive
      continue;
    }
    if (cmg_dyn_blocks_[i].tilt >= 0) {  // ---- rotor suspension (issue 15, G17/G18)
      const Eigen::Vector4d tilt = x.segment<kCmgTiltStates>(cmg_dyn_blocks_[i].tilt);
      y.segment<3>(k) = cmg_suspended_momentum_B(model_.cmgs[i], beta, tilt);
      k += 3;
      const Eigen::Vector2d a = cmg_suspension_tilt(model_.cmgs[i], tilt);
      y[k++] = a[0];
      y[k++] = a[1];
      continue;
    }
    y.segment<3>(k) = (cmg_rotor_momentum_Nms(x, i) / p.momentum_Nms) * act::cmg_momentum_B(p, beta);
    k += 3;
    if (cmg_dyn_blocks_[i].speed >= 0) y[k++] = x[cmg_dyn_blocks_[i].speed];
  }
}

Vec3 SpacecraftSystem::cmg_momentum_B(const Vector& x) const {
  Vec3 h = Vec3::Zero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    if (model_.cmgs[i].inner.present) {  // ---- double gimbal (G29)
      Vec3 hd, hdd;
      dgcmg_momentum(model_.cmgs[i], cmg_angle_rad(x, i), cmg_inner_angle_rad(x, i), 0.0, 0.0, hd, hdd);
      h += hd;
      if (dgcmg_driven(model_.cmgs[i]))  // ---- DGCMG drives and failures (review): I_o beta' a_o + I_i gamma' a_i
        h += (p.gimbal_inertia_kgm2 * cmg_gimbal_rate(x, i)) * p.gimbal_axis_B +
             (model_.cmgs[i].inner.inertia_kgm2 * cmg_inner_gimbal_rate(x, i)) * act::dgcmg_inner_axis_B(dgcmg_params(model_.cmgs[i]), cmg_angle_rad(x, i));
      continue;
    }
    if (cmg_dyn_blocks_[i].tilt >= 0)  // ---- rotor suspension (issue 15, G17/G18): h_r of the tilted rotor
      h += cmg_suspended_momentum_B(model_.cmgs[i], cmg_angle_rad(x, i), x.segment<kCmgTiltStates>(cmg_dyn_blocks_[i].tilt));
    else
      h += (cmg_rotor_momentum_Nms(x, i) / p.momentum_Nms) * act::cmg_momentum_B(p, cmg_angle_rad(x, i));
    if (cmg_dyn_blocks_[i].rate >= 0) h += p.gimbal_inertia_kgm2 * x[cmg_dyn_blocks_[i].rate] * p.gimbal_axis_B;
  }
  return h;
}

double SpacecraftSystem::cmg_rotor_momentum_Nms(const Vector& x, std::size_t k) const {
  return cmg_dyn_blocks_[k].speed >= 0 ? model_.cmgs[k].rotor.inertia_kgm2 * x[cmg_dyn_blocks_[k].speed] : model_.cmgs[k].params.momentum_Nms;
}

double SpacecraftSystem::cmg_gimbal_rate(const Vector& x, std::size_t k) const {
  return cmg_dyn_blocks_[k].rate >= 0 ? x[cmg_dyn_blocks_[k].rate] : cmg_rate_[k];
}

void SpacecraftSystem::cmg_momentum(const Vector& x, SpacecraftEvaluation& e) const {
  e.h_cmg_B.setZero();
  e.cmg_momentum_rate_B.setZero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = x[static_cast<Eigen::Index>(cmg_blocks_[i])];
    if (cmg_dyn_blocks_[i].inner >= 0) {  // ---- double gimbal (G29): G g and G (beta' a_o x g + gamma' a_i x g)
      Vec3 hd, hdd;
      if (dgcmg_driven(model_.cmgs[i])) {  // ---- DGCMG drives and failures (review): with the gimbals' momentum
        dgcmg_drive_momentum(x, i, hd, hdd);
        e.h_cmg_B += hd;
        e.cmg_momentum_rate_B += hdd;
        continue;
      }
      dgcmg_momentum(model_.cmgs[i], beta, x[cmg_dyn_blocks_[i].inner], cmg_rate_[i], cmg_inner_rate_[i], hd, hdd);
      e.h_cmg_B += hd;
      e.cmg_momentum_rate_B += hdd;
      continue;
    }
    if (cmg_dyn_blocks_[i].tilt >= 0) {  // ---- rotor suspension (issue 15, G17/G18): h_r, dh_r/dt, the tilt rates, the gimbal's load
      const CmgBlocks& b = cmg_dyn_blocks_[i];
      CmgScratch& sc = cmg_scratch_[i];
      const double rate = b.rate >= 0 ? x[b.rate] : cmg_rate_[i];
      const CmgSuspensionRates sr = cmg_suspension_rates(model_.cmgs[i], beta, rate, cmg_rate_[i], x.segment<kCmgTiltStates>(b.tilt), e.w_B);
      sc.tilt_dot = sr.tilt_dot;
      sc.suspension_load = sr.gimbal_load_Nm;
      e.h_cmg_B += sr.h_B;
      e.cmg_momentum_rate_B += sr.h_dot_B;
      if (b.rate >= 0) {
        sc.rate = rate;
        sc.accel = cmg_gimbal_accel(i, x, e.w_B, sr.h_B, sc);
        e.h_cmg_B += p.gimbal_inertia_kgm2 * rate * p.gimbal_axis_B;
        e.cmg_momentum_rate_B += p.gimbal_inertia_kgm2 * sc.accel * p.gimbal_axis_B;
      }
      continue;
    }
    const double c = std::cos(beta), s = std::sin(beta);
    // G g(beta) = G (cos beta g_ref + sin beta h x g_ref); d/dt = beta' G h x g (cmg.hpp)
    const Vec3 hxr = p.gimbal_axis_B.cross(p.spin_ref_B);
    const CmgBlocks& b = cmg_dyn_blocks_[i];
    const double G = cmg_rotor_momentum_Nms(x, i);
    const Vec3 hi = G * (c * p.spin_ref_B + s * hxr);
    e.h_cmg_B += hi;
    if (b.speed >= 0) {
      // a variable-speed rotor (G28): its speed loop's Omega' (relative to the gimbal, the loop
      // cancelling the base's motion) changes G = J_s Omega, so dh/dt has J_s Omega' g too
      const CmgComponent::Rotor& rt = model_.cmgs[i].rotor;
      // ---- VSCMG steering (issue 15): a wired acceleration command (latched, clipped) replaces the loop
      // ---- VSCMG failures (review): a lost rotor (RotorLoss) keeps its speed, Omega' = 0
      const double Od = cmg_failed_[i] && model_.cmgs[i].failure.mode == CmgFailureMode::RotorLoss ? 0.0
                        : model_.cmgs[i].rotor_acceleration.wired()
                            ? cmg_rotor_accel_[i]
                            : act::rotor_speed_loop_acceleration(rt.inertia_kgm2, x[b.speed], rt.speed_reference_rad_s, rt.gain_1_s, rt.max_torque_Nm);
      cmg_scratch_[i].speed_dot = Od;
      e.cmg_momentum_rate_B += (rt.inertia_kgm2 * Od) * (c * p.spin_ref_B + s * hxr);
    }
    if (b.rate < 0) {
      e.cmg_momentum_rate_B += (cmg_rate_[i] * G) * (c * hxr - s * p.spin_ref_B);
      continue;
    }
    // A dynamic gimbal (G19, G27): its momentum I_g beta' h joins h_cmg, and its I_g beta'' h the rate.
    // beta'' = a - (coupled ? h.w' : 0); the coupled part's I_g h h^T sits in the body's reduced
    // inertia (cmg_coupled_inertia_B), so body_acceleration_B needs only I_g a h here.
    const double rate = x[b.rate];
    CmgScratch& sc = cmg_scratch_[i];
    sc.rate = rate;
    sc.accel = cmg_gimbal_accel(i, x, e.w_B, hi, sc);
    e.h_cmg_B += p.gimbal_inertia_kgm2 * rate * p.gimbal_axis_B;
    e.cmg_momentum_rate_B += (rate * G) * (c * hxr - s * p.spin_ref_B) + p.gimbal_inertia_kgm2 * sc.accel * p.gimbal_axis_B;
  }
}

double SpacecraftSystem::cmg_gimbal_accel(std::size_t i, const Vector& x, const Vec3& w_B, const Vec3& h_rotor_B, CmgScratch& sc) const {
  const CmgComponent& c = model_.cmgs[i];
  const act::CmgParams& p = c.params;
  const CmgBlocks& b = cmg_dyn_blocks_[i];
  const double rate = x[b.rate];
  // the gyroscopic load on the gimbal axis, h.(-w x G g) (book §5.2; cmg_gimbal_load_torque_Nm)
  double load = -p.gimbal_axis_B.dot(w_B.cross(h_rotor_B));
  if (b.tilt >= 0) load = sc.suspension_load;  // ---- rotor suspension (issue 15, G17/G18): the suspension's reaction
  sc.drive_dot.setZero();
  if (cmg_failed_[i] && c.failure.mode != CmgFailureMode::RotorLoss) {  // (RotorLoss: the gimbal still works; VSCMG failures, review)
    sc.coupled = c.failure.mode == CmgFailureMode::FreeWheel;
    if (!sc.coupled) return 0.0;  // stopped: the gimbal turns with the body
    // power off (G27): I_g (beta'' + h.w') = load - brake (cmg_freewheel_gimbal_acceleration with w' = 0)
    const double brake = std::abs(rate) > c.failure.brake_activation_rad_s ? c.failure.brake_coeff * rate * std::abs(rate) : 0.0;
    return (load - brake) / p.gimbal_inertia_kgm2;
  }
  if (c.drive == CmgDriveModel::RateLoop) {
    // an ideal loop of finite bandwidth: it cancels the load and the base's motion, beta'' = (lambda - beta')/T
    sc.coupled = false;
    return (cmg_rate_[i] - rate) / c.rate_loop_s;
  }
  // The book's drive (§5.4.4, G19), angles at the gearbox output, accelerations per unit I_g, as the
  // book writes it: relative to its base, beta'' = eps + load/I_g - d2 sign beta', the gyroscopic load
  // entering as the library's `reaction`. The base's own acceleration h.w' is left out of the gimbal's
  // equation (it is small beside the drive's, and with it the friction's exact sticking at beta' = 0
  // would not hold: the gimbal would chatter about zero rate); momentum is conserved exactly either way,
  // since the drive's torque is internal (the body takes I_g beta'' h through the rate below).
  sc.coupled = false;
  Eigen::Matrix<double, 5, 1> s;
  s << x[b.drive], x[b.drive + 1], x[b.drive + 2], x[static_cast<Eigen::Index>(cmg_blocks_[i])], rate;
  sc.drive_dot = act::gimbal_drive_derivative(c.drive_params, s, cmg_rate_[i], load / p.gimbal_inertia_kgm2);
  return sc.drive_dot[4];
}

Mat3 SpacecraftSystem::cmg_coupled_inertia_B() const {
  Mat3 J = Mat3::Zero();
  if (cmg_failed_.size() != model_.cmgs.size()) return J;  // (called before the CMG blocks exist)
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const CmgComponent& c = model_.cmgs[i];
    const bool coupled = cmg_failed_[i] && c.failure.mode == CmgFailureMode::FreeWheel;
    if (coupled) J += c.params.gimbal_inertia_kgm2 * c.params.gimbal_axis_B * c.params.gimbal_axis_B.transpose();
  }
  return J;
}

void SpacecraftSystem::cmg_derivatives(const SpacecraftEvaluation& e, Vector& xdot) const {
  for (std::size_t i = 0; i < cmg_blocks_.size(); ++i) {
    const CmgBlocks& b = cmg_dyn_blocks_[i];
    if (b.speed >= 0) xdot[b.speed] = cmg_scratch_[i].speed_dot;
    if (b.inner >= 0) xdot[b.inner] = b.inner_rate >= 0 ? cmg_scratch_[i].inner_rate : cmg_inner_rate_[i];  // ---- double gimbal (G29)
    if (b.inner_rate >= 0) xdot[b.inner_rate] = cmg_scratch_[i].inner_accel;  // ---- DGCMG drives and failures (review)
    if (b.tilt >= 0) xdot.segment<kCmgTiltStates>(b.tilt) = cmg_scratch_[i].tilt_dot;  // ---- rotor suspension (G17/G18)
    if (b.rate < 0) {
      xdot[static_cast<Eigen::Index>(cmg_blocks_[i])] = cmg_rate_[i];
      continue;
    }
    const CmgScratch& sc = cmg_scratch_[i];
    xdot[static_cast<Eigen::Index>(cmg_blocks_[i])] = sc.rate;
    xdot[b.rate] = sc.accel - (sc.coupled ? model_.cmgs[i].params.gimbal_axis_B.dot(e.w_dot_B) : 0.0);
    if (b.drive >= 0)
      for (int j = 0; j < 3; ++j) xdot[b.drive + j] = sc.drive_dot[j];
  }
  xdot[cmg_work_] = e.w_dot_B.dot(e.h_cmg_B);
}

void SpacecraftSystem::latch_cmgs() {
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const CmgComponent& c = model_.cmgs[i];
    if (!c.command.wired() || (cmg_failed_[i] && c.failure.mode != CmgFailureMode::RotorLoss)) continue;  // a failed drive takes no command (RotorLoss: the gimbal's does)
    const double v = read(c.command);
    cmg_rate_[i] = std::isfinite(v) ? act::cmg_limit_gimbal_rate(c.params, v) : 0.0;
  }
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {  // ---- double gimbal (G29): the inner rate, the same limit
    const CmgComponent& c = model_.cmgs[i];
    if (!c.inner.present || !c.inner.command.wired() || cmg_inner_failed_[i]) continue;  // (a locked inner gimbal: no command)
    const double v = read(c.inner.command);
    cmg_inner_rate_[i] = std::isfinite(v) ? act::cmg_limit_gimbal_rate(c.params, v) : 0.0;
  }
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {  // ---- VSCMG steering (issue 15): the rotor acceleration
    const CmgComponent& c = model_.cmgs[i];
    if (!c.rotor_acceleration.wired()) continue;
    const double v = read(c.rotor_acceleration), lim = c.rotor.max_torque_Nm / c.rotor.inertia_kgm2;
    cmg_rotor_accel_[i] = std::isfinite(v) ? std::clamp(v, -lim, lim) : 0.0;
    if (cmg_failed_[i] && c.failure.mode == CmgFailureMode::RotorLoss) cmg_rotor_accel_[i] = 0.0;  // ---- VSCMG failures (review): the command is lost
  }
}

void SpacecraftSystem::reset_cmgs(Vector& x) {
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) x[static_cast<Eigen::Index>(cmg_blocks_[i])] = model_.cmgs[i].initial_angle_rad;
  std::fill(cmg_rate_.begin(), cmg_rate_.end(), 0.0);
  std::fill(cmg_inner_rate_.begin(), cmg_inner_rate_.end(), 0.0);  // ---- double gimbal (G29)
  std::fill(cmg_rotor_accel_.begin(), cmg_rotor_accel_.end(), 0.0);  // ---- VSCMG steering (issue 15)
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i)
    if (cmg_dyn_blocks_[i].inner >= 0) x[cmg_dyn_blocks_[i].inner] = model_.cmgs[i].inner.initial_angle_rad;
  std::fill(cmg_steer_peak_.begin(), cmg_steer_peak_.end(), 0.0);
  // a dynamic gimbal starts at rest relative to the body, its book drive with the gearbox closed
  // (gamma = beta, so no backlash torque)
  std::fill(cmg_failed_.begin(), cmg_failed_.end(), std::uint8_t{0});
  std::fill(cmg_inner_failed_.begin(), cmg_inner_failed_.end(), std::uint8_t{0});  // ---- DGCMG drives and failures (review)
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const CmgBlocks& b = cmg_dyn_blocks_[i];
    if (b.rate >= 0) x[b.rate] = 0.0;
    if (b.inner_rate >= 0) x[b.inner_rate] = 0.0;  // ---- DGCMG drives and failures (review)
    if (b.speed >= 0) x[b.speed] = model_.cmgs[i].rotor.initial_speed_rad_s;
    if (b.tilt >= 0) x.segment<kCmgTiltStates>(b.tilt) = cmg_suspension_initial_state(model_.cmgs[i]);  // ---- rotor suspension (G17/G18)
    if (b.drive >= 0) {
      x[b.drive] = 0.0;
      x[b.drive + 1] = model_.cmgs[i].initial_angle_rad;
      x[b.drive + 2] = 0.0;
    }
    const CmgFailure& f = model_.cmgs[i].failure;
    const CmgFailure& fi = model_.cmgs[i].inner.failure;  // ---- DGCMG drives and failures (review): either gimbal at t = 0
    if ((f.mode != CmgFailureMode::None && f.time_s == 0.0) || (model_.cmgs[i].inner.present && fi.mode != CmgFailureMode::None && fi.time_s == 0.0))
      apply_cmg_failure(i, 0.0, x);
  }
}

// A CMG fails (G27; a located event at its time, or at t = 0 from reset_cmgs). Stop: the gimbal locks
// at once; a dynamic gimbal's momentum I_g beta' h goes to the body, J_B dw = I_g beta' h (the total
// C_IB (J w + h_wheels + h_cmg) is kept; the wheels' relative speeds are held), and the kinetic energy
// the lock takes is booked in cmgs.work so that T - W stays continuous. FreeWheel: the drive's power is
// cut and the gimbal goes on at its present rate under its load and brake (cmg_gimbal_accel). The
// steering modules drop a failed CMG's column from then on (run_cmg_steering).
void SpacecraftSystem::apply_cmg_failure(std::size_t k, double /*t*/, Vector& x) {
  if (model_.cmgs[k].inner.present) return apply_dgcmg_failure(k, x);  // ---- DGCMG drives and failures (review): per gimbal
  if (cmg_failed_[k]) return;
  const CmgComponent& c = model_.cmgs[k];
  const CmgBlocks& b = cmg_dyn_blocks_[k];
  if (c.failure.mode == CmgFailureMode::Stop) {
    if (b.rate >= 0 && x[b.rate] != 0.0) {
      const double T0 = rotational_kinetic_energy(x);
      const Vec3 dh = c.params.gimbal_inertia_kgm2 * x[b.rate] * c.params.gimbal_axis_B;
      body_.w_B.of(x) += model_.base.rigid.J_B.inverse() * dh;
      x[b.rate] = 0.0;
      if (cmg_work_ >= 0) x[cmg_work_] += rotational_kinetic_energy(x) - T0;
    }
    cmg_rate_[k] = 0.0;
  }
  cmg_failed_[k] = 1;
  refresh_discrete_caches();
}

void SpacecraftSystem::run_cmg_steering(std::size_t k, double t) {
  const CmgSteeringModule& s = model_.cmg_steerings[k];
  if (s.double_gimbal) return run_dgcmg_steering(k, t);          // ---- DGCMG / VSCMG steering (issue 15)
  if (s.law == CmgSteeringLaw::Vscmg) return run_vscmg_steering(k);
  const control::CmgCluster& c = s.cluster;
  const int n = c.size();
  control::CmgVector beta(n);
  for (int i = 0; i < n; ++i) beta[i] = read(s.angles, s.cmgs[static_cast<std::size_t>(i)]);
  const Vec3 u = read3(s.torque);
  const Vec3 w = s.rate.wired() ? read3(s.rate) : Vec3::Zero();
  // the fixed-base torque per unit G: A lambda = m; with a rate, m = u/G + w x g (digest A1)
  const Vec3 m = s.rate.wired() ? control::required_fixed_base_torque(c, beta, u, w) : Vec3(u / c.momentum_Nms);
  control::CmgMatrix A = control::torque_jacobian(c, beta);
  // A failed CMG (issue 15, G27): the general laws reconfigure at once by dropping its column (then
  // lambda = A^T(...) gives it zero rate and the others realise u alone, as a wheel distribution
  // re-solves without a failed wheel); the book's laws (pair, parallel, two_pair, three_parallel) are
  // written for their full groups and go on as they are (the failed gimbal ignores its command).
  for (int i = 0; i < n; ++i)
    if (cmg_failed_[s.cmgs[static_cast<std::size_t>(i)]]) A.col(i).setZero();
  control::SteeringResult r;
  switch (s.law) {
    case CmgSteeringLaw::PseudoInverse: r = control::pseudo_inverse_steering(A, m, s.det_min); break;
    case CmgSteeringLaw::SrInverse: r = control::sr_inverse_steering(A, m, s.sr, t); break;
    case CmgSteeringLaw::Weighted: r = control::weighted_pseudo_inverse_steering(A, m, s.weights, s.det_min); break;
    case CmgSteeringLaw::Vscmg: break;  // ---- VSCMG steering (issue 15): run_vscmg_steering
    case CmgSteeringLaw::Pair:
      // (5.6): the gyroscopic terms from w_z only when a rate is wired
      r = control::pair_steering_cramer(beta[0], beta[1], u.x(), u.y(), w.z(), c.momentum_Nms, s.det_min);
      break;
    case CmgSteeringLaw::TwoPair: {
      // (5.15) with Delta* from the selector at the normalised momentum g = H/G (digest A6-A9); outside
      // the envelope S (no feasible Delta) the selector throws: then Delta* = the current Delta (no tuning)
      const std::array<double, 4> b{beta[0], beta[1], beta[2], beta[3]};
      const Vec3 gn = control::normalised_momentum(c, beta);
      double delta_star = control::two_pair_state(b).delta;
      try {
        delta_star = control::select_delta(s.delta_selector, gn.x(), gn.y(), gn.z());
      } catch (const std::invalid_argument&) {
      }
      const control::TwoPairSteeringResult tp = control::two_pair_tuning_steering(b, m, delta_star, s.tau_s, s.det_min);
      r.rates_rad_s = control::CmgVector(4);
      for (int i = 0; i < 4; ++i) r.rates_rad_s[i] = tp.rates_rad_s[static_cast<std::size_t>(i)];
      r.determinant = std::min(std::abs(tp.D1), std::abs(tp.D2));  // the smaller rhombus area
      r.singular = tp.singular;
      bus_[s.out_delta_star] = delta_star;
      break;
    }
    case CmgSteeringLaw::Parallel: {
      // (5.10) takes the normalised torque (m_x, m_y) of a group with gimbals along +z
      r = control::parallel_group_steering(beta, m.x(), m.y(), s.det_min);
      break;
    }
    case CmgSteeringLaw::ThreeParallel: {
      // (5.12) with the middle-vector logic (digest A5): the two momentum rows take (m_x, m_y) as
      // (5.10) does, the third drives the outer two symmetric about the middle vector,
      // f_middle' = -f_middle/tau (the sign by the numbering, docs/cmg.md)
      const control::SymmetricSteeringResult q =
          control::three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, m.x(), m.y(), s.tau_s, s.numbering, s.det_min);
      r = q.steering;
      bus_[s.out_symmetry] = q.middle >= 0 ? q.f[static_cast<std::size_t>(q.middle)] : 0.0;
      bus_[s.out_middle] = q.middle;
      break;
    }
  }
  cmg_steer_peak_[k] = r.rates_rad_s.size() > 0 ? r.rates_rad_s.cwiseAbs().maxCoeff() : 0.0;
  double scale = 1.0;
  if (s.scale_to_limit) scale = control::scale_to_rate_limit(c, r.rates_rad_s);
  for (int i = 0; i < n; ++i) bus_[s.out_rates + static_cast<std::size_t>(i)] = r.rates_rad_s.size() == n ? r.rates_rad_s[i] : 0.0;
  const Mat3 AAt = A * A.transpose();
  bus_[s.out_gram] = AAt.determinant();
  bus_[s.out_determinant] = r.determinant;
  bus_[s.out_singular] = r.singular ? 1.0 : 0.0;
  bus_[s.out_scale] = scale;
}

}  // namespace kosmodyn::sim::spacecraft
