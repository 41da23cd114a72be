// Control moment gyros in the spacecraft assembly (issue 15): single-gimbal CMGs as state
// components, and the cmg_steering flight-software module.
//
// A CMG's gimbal angle beta is a continuous state. Its gimbal rate is commanded over the bus and
// latched at step 5 of the tick, clipped to the rate limit lambda* (models/actuators/cmg.hpp
// cmg_limit_gimbal_rate), and held to the next latch: the gimbal follows the held rate exactly
// (an ideal rate loop). The gimbal frame's own inertia is NOT modelled here (the library has the
// torque with it, cmg_body_torque_with_gimbal_inertia_B, but with a held rate its beta'' is zero
// between ticks and a jump at each latch, i.e. an impulse this assembly does not apply); the rotor's
// transverse inertia is taken as part of the body's J.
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

#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;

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
  }
  for (const CmgSteeringModule& s : m.cmg_steerings) {
    if (s.cmgs.empty() || s.cmgs.size() > static_cast<std::size_t>(control::kMaxCmgs))
      throw std::invalid_argument("cmg_steering '" + s.name + "': 1 to " + std::to_string(control::kMaxCmgs) + " CMGs");
    for (const std::size_t k : s.cmgs)
      if (k >= m.cmgs.size()) throw std::invalid_argument("cmg_steering '" + s.name + "': no such CMG");
    if (s.cluster.size() != static_cast<int>(s.cmgs.size())) throw std::invalid_argument("cmg_steering '" + s.name + "': cluster size");
    if (s.angles.wired() && s.angles.size != m.cmgs.size())
      throw std::invalid_argument("cmg_steering '" + s.name + "': the angles input must have one value per CMG of the model");
  }
}

void SpacecraftSystem::add_cmg_blocks() {
  for (const CmgComponent& c : model_.cmgs) cmg_blocks_.push_back(layout_.add_block(c.name + ".beta", 1).offset);
  // the motors' work (scaled like the wheels' energy states)
  if (!model_.cmgs.empty()) cmg_work_ = static_cast<int>(layout_.add_block("cmgs.work", 1, 1e3).offset);
  cmg_rate_.assign(model_.cmgs.size(), 0.0);
  cmg_steer_peak_.assign(model_.cmg_steerings.size(), 0.0);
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
  }
}

void SpacecraftSystem::cmg_outputs(const Vector& x, Vector& y, Eigen::Index& k) const {
  if (model_.cmgs.empty()) return;
  Vec3 h = Vec3::Zero(), h_dot = Vec3::Zero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = cmg_angle_rad(x, i);
    const Vec3 hi = act::cmg_momentum_B(p, beta);
    h += hi;
    h_dot += cmg_rate_[i] * p.gimbal_axis_B.cross(hi);
  }
  y.segment<3>(k) = h;
  y.segment<3>(k + 3) = -h_dot;
  y[k + 6] = cmg_work_J(x);
  k += 7;
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = cmg_angle_rad(x, i);
    y[k++] = beta;
    y[k++] = cmg_rate_[i];
    y.segment<3>(k) = act::cmg_momentum_B(p, beta);
    k += 3;
  }
}

Vec3 SpacecraftSystem::cmg_momentum_B(const Vector& x) const {
  Vec3 h = Vec3::Zero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) h += act::cmg_momentum_B(model_.cmgs[i].params, cmg_angle_rad(x, i));
  return h;
}

void SpacecraftSystem::cmg_momentum(const Vector& x, SpacecraftEvaluation& e) const {
  e.h_cmg_B.setZero();
  e.cmg_momentum_rate_B.setZero();
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const act::CmgParams& p = model_.cmgs[i].params;
    const double beta = x[static_cast<Eigen::Index>(cmg_blocks_[i])];
    const double c = std::cos(beta), s = std::sin(beta);
    // G g(beta) = G (cos beta g_ref + sin beta h x g_ref); d/dt = beta' G h x g (cmg.hpp)
    const Vec3 hxr = p.gimbal_axis_B.cross(p.spin_ref_B);
    const Vec3 hi = p.momentum_Nms * (c * p.spin_ref_B + s * hxr);
    e.h_cmg_B += hi;
    e.cmg_momentum_rate_B += (cmg_rate_[i] * p.momentum_Nms) * (c * hxr - s * p.spin_ref_B);
  }
}

void SpacecraftSystem::cmg_derivatives(const SpacecraftEvaluation& e, Vector& xdot) const {
  for (std::size_t i = 0; i < cmg_blocks_.size(); ++i) xdot[static_cast<Eigen::Index>(cmg_blocks_[i])] = cmg_rate_[i];
  xdot[cmg_work_] = e.w_dot_B.dot(e.h_cmg_B);
}

void SpacecraftSystem::latch_cmgs() {
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) {
    const CmgComponent& c = model_.cmgs[i];
    if (!c.command.wired()) continue;
    const double v = read(c.command);
    cmg_rate_[i] = std::isfinite(v) ? act::cmg_limit_gimbal_rate(c.params, v) : 0.0;
  }
}

void SpacecraftSystem::reset_cmgs(Vector& x) {
  for (std::size_t i = 0; i < model_.cmgs.size(); ++i) x[static_cast<Eigen::Index>(cmg_blocks_[i])] = model_.cmgs[i].initial_angle_rad;
  std::fill(cmg_rate_.begin(), cmg_rate_.end(), 0.0);
  std::fill(cmg_steer_peak_.begin(), cmg_steer_peak_.end(), 0.0);
}

void SpacecraftSystem::run_cmg_steering(std::size_t k, double t) {
  const CmgSteeringModule& s = model_.cmg_steerings[k];
  const control::CmgCluster& c = s.cluster;
  const int n = c.size();
  control::CmgVector beta(n);
  for (int i = 0; i < n; ++i) beta[i] = read(s.angles, s.cmgs[static_cast<std::size_t>(i)]);
  const Vec3 u = read3(s.torque);
  const Vec3 w = s.rate.wired() ? read3(s.rate) : Vec3::Zero();
  // the fixed-base torque per unit G: A lambda = m; with a rate, m = u/G + w x g (digest A1)
  const Vec3 m = s.rate.wired() ? control::required_fixed_base_torque(c, beta, u, w) : Vec3(u / c.momentum_Nms);
  const control::CmgMatrix A = control::torque_jacobian(c, beta);
  control::SteeringResult r;
  switch (s.law) {
    case CmgSteeringLaw::PseudoInverse: r = control::pseudo_inverse_steering(A, m, s.det_min); break;
    case CmgSteeringLaw::SrInverse: r = control::sr_inverse_steering(A, m, s.sr, t); break;
    case CmgSteeringLaw::Weighted: r = control::weighted_pseudo_inverse_steering(A, m, s.weights, s.det_min); break;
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
