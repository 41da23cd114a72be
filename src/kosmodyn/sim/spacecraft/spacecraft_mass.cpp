// Variable mass properties of the spacecraft assembly (issue 14): with the tanks placed in the body
// (SpacecraftModel::variable_mass), the centre of mass C and the inertia J about it follow the
// propellant states, and the body's rotation obeys the variable-mass rigid-body equation about the
// moving centre of mass (docs/derivations/variable_mass.md, eq. (V9)):
//
//   (J_C - sum_free I_a a a^T) w' = M_O + (tau_C - tau_O) - (J_C' + D) w - w x (J_C w + h) - sum_free a M_m
//
//   tau_C - tau_O = -c x F_jets          the jets' arms from the current centre c (positions are from O)
//   J_C'  = -sum_k outflow_k [dJ_k/dm + I(p_k - c)]     (the tanks drain)
//   D     =  sum_n mu_n I(r_n - c)        the exhaust leaving at the nozzles (jet damping)
//
// The hook is variable_mass_at (called at the end of evaluate_body_and_environment, after jets_at
// has set the flows now); body_acceleration_B takes the J, its inverse and the extra torque from
// the evaluation. Without placed tanks nothing here runs and the assembly is as before, bit for bit.
//
// The audit: jets.angular_impulse_I[0..2] integrates C_IB (tau_C - D w), so that C_IB (J_C w + h)
// less it stays constant without other torques (eq. (V10)); jets.exhaust_angular_momentum_I the
// part the exhaust carried away, C_IB D w; jets.work[0] the rotational energy's rate
// w.tau_C - w.(J_C'/2 + D) w (eq. (V11)).
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/models/actuators/thruster_ramp.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;

void validate_variable_mass(const SpacecraftModel& m) {
  if (!m.variable_mass) return;
  const models::VariableMassModel& vm = *m.variable_mass;
  models::validate(vm);
  if (m.tanks.empty()) throw std::invalid_argument("spacecraft: variable mass properties need at least one propellant tank");
  if (vm.tanks.size() != m.tanks.size())
    throw std::invalid_argument("spacecraft: variable mass properties place " + std::to_string(vm.tanks.size()) + " tanks, the spacecraft has " +
                                std::to_string(m.tanks.size()));
  // the totals at t = 0 must be the body's mass and inertia (the disturbance models and the flight
  // software keep those)
  std::vector<double> p0;
  for (const TankComponent& tk : m.tanks) p0.push_back(tk.propellant_kg);
  const models::MassSnapshot s = models::mass_snapshot(vm, p0);
  if (!(std::abs(s.mass_kg - m.base.mass_kg) <= 1e-9 * m.base.mass_kg))
    throw std::invalid_argument("spacecraft: the dry body and the tanks' propellant (" + std::to_string(s.mass_kg) + " kg) must make the spacecraft's mass (" +
                                std::to_string(m.base.mass_kg) + " kg)");
  if (!((s.J_C_B - m.base.rigid.J_B).norm() <= 1e-9 * m.base.rigid.J_B.norm()))
    throw std::invalid_argument("spacecraft: the dry body and the tanks' propellant must make the spacecraft's inertia at t = 0");
}

void SpacecraftSystem::add_mass_blocks() {
  variable_mass_ = model_.variable_mass.has_value();
  if (!variable_mass_) return;
  // the tanks' propellant states are consecutive (add_thruster_blocks_and_events): one span
  for (std::size_t k = 1; k < tank_blocks_.size(); ++k)
    if (tank_blocks_[k] != tank_blocks_[0] + k) throw std::logic_error("spacecraft: the tanks' propellant states are not consecutive");
  if (jets_L_ >= 0) exhaust_L_ = static_cast<int>(layout_.add_block("jets.exhaust_angular_momentum_I", 3, 1.0).offset);
}

void SpacecraftSystem::add_mass_signals() {
  if (!variable_mass_) return;
  for (const char* c : {"x", "y", "z"}) signals_.push_back({std::string("com_B.") + c, "m"});
  for (const char* c : {"xx", "yy", "zz", "xy", "xz", "yz"}) signals_.push_back({std::string("inertia_B.") + c, "kg m^2"});
}

void SpacecraftSystem::mass_outputs(const Vector& x, Vector& y, Eigen::Index& k) const {
  if (!variable_mass_) return;
  const models::MassSnapshot s = mass_properties(x);
  y.segment<3>(k) = s.com_B;
  // the tensor's entries (the off-diagonal ones are minus the book's products, mass_properties.hpp)
  y[k + 3] = s.J_C_B(0, 0);
  y[k + 4] = s.J_C_B(1, 1);
  y[k + 5] = s.J_C_B(2, 2);
  y[k + 6] = s.J_C_B(0, 1);
  y[k + 7] = s.J_C_B(0, 2);
  y[k + 8] = s.J_C_B(1, 2);
  k += 9;
}

models::MassSnapshot SpacecraftSystem::mass_properties(const Vector& x) const {
  if (!variable_mass_) return {mass_kg(x), Vec3::Zero(), model_.base.rigid.J_B};
  const std::span<const double> propellant(x.data() + static_cast<Eigen::Index>(tank_blocks_[0]), tank_blocks_.size());
  return models::mass_snapshot(*model_.variable_mass, propellant);
}

Mat3 SpacecraftSystem::body_inertia_B(const Vector& x) const {
  if (!variable_mass_) return model_.base.rigid.J_B;
  return mass_properties(x).J_C_B;
}

Vec3 SpacecraftSystem::exhaust_angular_momentum_I(const Vector& x) const {
  return exhaust_L_ < 0 ? Vec3::Zero() : Vec3(x.segment<3>(exhaust_L_));
}

void SpacecraftSystem::variable_mass_at(double t, const Vector& x, SpacecraftEvaluation& e) const {
  const models::VariableMassModel& vm = *model_.variable_mass;
  const models::MassSnapshot s = mass_properties(x);
  e.com_B = s.com_B;
  e.J_now_B = s.J_C_B;
  // the free wheels' axial inertia out of J, as refresh_discrete_caches does for the fixed J
  Mat3 J_reduced = s.J_C_B;
  for (std::size_t k = 0; k < wheel_hot_.size(); ++k)
    if (wheel_state_[k].mode == WheelMode::Free) J_reduced -= wheel_hot_[k].Ia_axis_B * wheel_hot_[k].axis_B.transpose();
  J_reduced -= cmg_coupled_B_;  // free-wheeling CMG gimbals, cached by refresh_discrete_caches (they change only at a CMG failure)
  e.J_reduced_inv_now_B = J_reduced.inverse();
  const Vec3& w = e.w_B;
  // J_C' from the tanks' outflows now (jets_at of this evaluation)
  const Mat3 J_dot = models::inertia_rate(vm, s, tank_flow_now_kg_s_);
  // D from each nozzle's flow now: full while open, its ramp level while ramping (the same
  // levels refresh_jets and jets_at use for the force and the flows)
  Mat3 D = Mat3::Zero();
  for (std::size_t k = 0; k < model_.thrusters.size(); ++k) {
    const act::RampPhase phase = thruster_state_[k].ramp.phase;
    if (phase == act::RampPhase::Off) continue;
    const ThrusterComponent& th = model_.thrusters[k];
    const double level = phase == act::RampPhase::Open ? 1.0 : act::ramp_level(th.ramp, thruster_state_[k].ramp, t);
    D += (level * act::mass_flow_kg_s(th.params)) * models::point_inertia(th.params.position_B - s.com_B);
  }
  const Vec3 arm_correction = -s.com_B.cross(jet_force_now_B_);  // tau_C = tau_O - c x F
  e.jet_torque_com_B = jet_torque_now_B_ + arm_correction;
  e.exhaust_torque_B = -(D * w);
  e.variable_mass_torque_B = arm_correction - J_dot * w + e.exhaust_torque_B;
  e.variable_mass_power_W = w.dot(e.jet_torque_com_B) - 0.5 * w.dot(J_dot * w) + w.dot(e.exhaust_torque_B);
}

void SpacecraftSystem::variable_mass_audit_derivatives(const SpacecraftEvaluation& e, Vector& xdot) const {
  const Mat3 C_IB = e.C_BI.transpose();
  xdot.segment<3>(jets_L_) = C_IB * (e.jet_torque_com_B + e.exhaust_torque_B);
  xdot[jets_W_] = e.variable_mass_power_W;
  if (exhaust_L_ >= 0) xdot.segment<3>(exhaust_L_) = -(C_IB * e.exhaust_torque_B);
}

}  // namespace kosmodyn::sim::spacecraft
