// Magnetorquers and the magnetic flight software of the spacecraft assembly (issue 16).
//
// A magnetorquer is a force/torque component without continuous state: at every tick it reads its
// command (a body dipole, or one moment per coil), allocates it over its coils and saturates it
// (models/actuators/magnetorquer.hpp: least squares over the axes, one common scale so that every
// coil stays within its limit, the direction kept; a per-coil command is clipped coil by coil).
// The latched moments are held to the next tick. The torque M = P x B_B is evaluated in the
// right-hand side with the field at the current position (the environment's field model, the one
// the disturbance torque and the magnetometer see): along the orbit B turns, so M changes within a
// tick even with the dipole held.
//
// The modules (control/magnetic_unloading.hpp) are sampled at their ticks like the others:
//   bdot                P = -(k/|B|^2) dB/dt, dB/dt by differencing successive field samples or -w x B;
//   magnetic_unloading  the cross-product law P = c (k x B)/B^2 (6.3)-(6.5) or c1 (k x B) (6.6);
//   meteor_relay        the Meteor two-magnet relay of Fig. 6.8 (the digest's corrected sign).
// A field input of (near) zero, e.g. a magnetometer that is off, gives no dipole (the laws divide
// by |B|^2) and restarts the B-dot difference.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;
namespace env = models::environment;

namespace {
/// |B| at or below this is no measurement (the Earth's field in orbit is 1e-5..6e-5 T).
constexpr double kNoField_T = 1e-12;
}  // namespace

void SpacecraftSystem::reset_magnetics() {
  mtq_state_.assign(model_.magnetorquers.size(), MagnetorquerDiscrete{});
  mtq_total_dipole_B_.setZero();
  for (std::size_t k = 0; k < model_.magnetorquers.size(); ++k) {
    const MagnetorquerComponent& q = model_.magnetorquers[k];
    mtq_state_[k].moments = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(q.coils.coils.size()));
    mtq_total_dipole_B_ += q.coils.residual_dipole_B_Am2;
  }
  bdot_prev_B_.assign(model_.bdots.size(), Vec3::Zero());
  bdot_have_prev_.assign(model_.bdots.size(), 0);
  unloading_state_.assign(model_.magnetic_unloadings.size(), 0);
  meteor_state_.assign(model_.meteor_relays.size(), control::MeteorRelayState{});
}

void SpacecraftSystem::add_magnetorquer_signals() {
  if (model_.magnetorquers.empty()) return;
  auto vec = [&](const std::string& n, const std::string& unit) {
    for (const char* c : {"x", "y", "z"}) signals_.push_back({n + "." + c, unit});
  };
  vec("torque.magnetorquers_B", "N m");
  vec("dipole.magnetorquers_B", "A m^2");  // every coil and residual dipole acting
  for (const MagnetorquerComponent& q : model_.magnetorquers) {
    vec(q.name + ".commanded_dipole_B", "A m^2");
    vec(q.name + ".dipole_B", "A m^2");
    for (std::size_t i = 0; i < q.coils.coils.size(); ++i) signals_.push_back({q.name + ".moment[" + std::to_string(i) + "]", "A m^2"});
    signals_.push_back({q.name + ".saturated", "1"});
    signals_.push_back({q.name + ".power", "W"});
  }
}

void SpacecraftSystem::magnetorquer_outputs(Vector& y, Eigen::Index& k) const {
  if (model_.magnetorquers.empty()) return;
  y.segment<3>(k) = eval_.magnetorquer_torque_B;  // outputs() evaluated at (t, x) just before
  y.segment<3>(k + 3) = mtq_total_dipole_B_;
  k += 6;
  for (std::size_t i = 0; i < model_.magnetorquers.size(); ++i) {
    const MagnetorquerDiscrete& st = mtq_state_[i];
    y.segment<3>(k) = st.commanded_B;
    y.segment<3>(k + 3) = st.dipole_B;
    k += 6;
    for (Eigen::Index c = 0; c < st.moments.size(); ++c) y[k++] = st.moments[c];
    y[k++] = st.saturated ? 1.0 : 0.0;
    y[k++] = act::coil_power_W(model_.magnetorquers[i].coils, st.moments);
  }
}

Vec3 SpacecraftSystem::field_I(double t, const Vec3& r, const Vec3& v) const {
  const env::EnvironmentModel& em = model_.base.environment;
  if (em.field_model == env::FieldModel::TiltedDipole) {
    // the tilted dipole with its axis computed once, as the truth sensor does
    return env::dipole_field(r, env::earth_fixed_from_inertial(em.earth, t).transpose() * dipole_axis_E_, em.dipole.P3_T_m3);
  }
  const env::EnvironmentNeeds needs{false, false, true};
  return env::sample_environment(em, needs, t, r, v).B_I;
}

void SpacecraftSystem::magnetorquer_torque(double t, SpacecraftEvaluation& e) const {
  // With the residual-dipole disturbance on, the environment sample already holds the field at r_I.
  const Vec3 B_I = model_.base.torques.magnetic ? e.env.B_I : field_I(t, e.r_I, e.v_I);
  e.magnetorquer_field_B = e.C_BI * B_I;
  e.magnetorquer_torque_B = act::magnetic_torque_B(mtq_total_dipole_B_, e.magnetorquer_field_B);  // (6.2)
}

void SpacecraftSystem::latch_magnetorquers(double t) {
  if (model_.magnetorquers.empty()) return;
  mtq_total_dipole_B_.setZero();
  for (std::size_t k = 0; k < model_.magnetorquers.size(); ++k) {
    const MagnetorquerComponent& q = model_.magnetorquers[k];
    MagnetorquerDiscrete& st = mtq_state_[k];
    const auto n = st.moments.size();
    if (q.command.wired()) {
      st.saturated = false;
      if (q.command_kind == MagnetorquerCommandKind::DipoleB) {
        const Vec3 P = read3(q.command);
        if (!P.allFinite()) throw IntegrationError(t, "magnetorquer '" + q.name + "': a non-finite dipole command");
        st.commanded_B = P;
        st.moments.noalias() = q.allocation * P;  // least squares over the coils (allocate_dipole)
        double scale = 1.0;
        for (Eigen::Index c = 0; c < n; ++c) {
          const double lim = q.coils.coils[static_cast<std::size_t>(c)].max_dipole_Am2;
          const double mc = std::abs(st.moments[c]);
          if (mc > lim) scale = std::min(scale, lim / mc);
        }
        st.moments *= scale;  // one factor for every coil: the direction is kept
        st.saturated = scale < 1.0;
      } else {
        st.commanded_B.setZero();
        for (Eigen::Index c = 0; c < n; ++c) {
          const act::MagnetorquerCoil& coil = q.coils.coils[static_cast<std::size_t>(c)];
          const double v = read(q.command, static_cast<std::size_t>(c));
          if (!std::isfinite(v)) throw IntegrationError(t, "magnetorquer '" + q.name + "': a non-finite coil command");
          st.commanded_B += v * coil.axis_B;
          st.moments[c] = std::clamp(v, -coil.max_dipole_Am2, coil.max_dipole_Am2);  // each coil's own driver saturates
          st.saturated = st.saturated || std::abs(v) > coil.max_dipole_Am2;
        }
      }
      st.dipole_B.setZero();
      for (Eigen::Index c = 0; c < n; ++c) st.dipole_B += st.moments[c] * q.coils.coils[static_cast<std::size_t>(c)].axis_B;
      // bookkeeping: the coils' power held over the tick
      MagnetorquerRecord& r = st.record;
      ++r.latches;
      if (st.saturated) ++r.saturated_latches;
      r.energy_J += act::coil_power_W(q.coils, st.moments) * model_.base_period_s;
      r.max_dipole_norm_Am2 = std::max(r.max_dipole_norm_Am2, st.dipole_B.norm());
    }
    mtq_total_dipole_B_ += st.dipole_B + q.coils.residual_dipole_B_Am2;
  }
}

void SpacecraftSystem::run_magnetic_module(const ScheduleEntry& entry, double /*t*/) {
  auto put3 = [&](std::size_t off, const Vec3& v) {
    for (int i = 0; i < 3; ++i) bus_[off + static_cast<std::size_t>(i)] = v[i];
  };
  switch (entry.type) {
    case ModuleType::Bdot: {
      const BdotModule& m = model_.bdots[entry.index];
      const Vec3 B = read3(m.field);
      Vec3 B_dot = Vec3::Zero();
      Vec3 P = Vec3::Zero();
      if (!(B.norm() > kNoField_T)) {
        bdot_have_prev_[entry.index] = 0;  // no measurement: the next difference starts afresh
      } else {
        if (m.use_rate) {
          B_dot = control::field_rate_from_body_rate(read3(m.rate), B);
        } else if (bdot_have_prev_[entry.index]) {
          B_dot = control::field_rate_from_samples(B, bdot_prev_B_[entry.index], model_.base_period_s * m.every_ticks);
        }
        bdot_prev_B_[entry.index] = B;
        bdot_have_prev_[entry.index] = 1;
        P = control::bdot_law(m.params, B_dot, B).dipole_B_Am2;
      }
      put3(m.out_dipole_B, P);
      put3(m.out_field_rate_B, B_dot);
      return;
    }
    case ModuleType::MagneticUnloading: {
      const MagneticUnloadingModule& m = model_.magnetic_unloadings[entry.index];
      const Vec3 B = read3(m.field);
      Vec3 k = read3(m.momentum);
      if (m.rate.wired()) k += m.J_B * read3(m.rate);  // k_c = J w + H (book [6.1-h])
      int& state = unloading_state_[entry.index];
      state = m.hysteresis ? std::abs(control::hysteresis_relay(m.levels, k.norm(), state)) : 1;
      control::DipoleCommand c;
      if (state != 0 && B.norm() > kNoField_T) c = control::cross_product_law(m.law, k, B);
      put3(m.out_dipole_B, c.dipole_B_Am2);
      put3(m.out_torque_B, c.torque_B_Nm);
      bus_[m.out_active] = state != 0 ? 1.0 : 0.0;
      return;
    }
    case ModuleType::MeteorRelay: {
      const MeteorRelayModule& m = model_.meteor_relays[entry.index];
      const Vec3 B = read3(m.field), H = read3(m.momentum);
      const control::MeteorRelayOutput o = control::meteor_relay_step(m.params, meteor_state_[entry.index], B.y(), H.x(), H.z());
      put3(m.out_dipole_B, o.dipole_B_Am2);
      bus_[m.out_U] = o.U_B;
      bus_[m.out_U + 1] = o.U_x;
      bus_[m.out_U + 2] = o.U_z;
      return;
    }
    default: return;
  }
}

}  // namespace kosmodyn::sim::spacecraft
