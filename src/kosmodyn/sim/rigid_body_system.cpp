#include "kosmodyn/sim/rigid_body_system.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::sim {
namespace {

using models::AttitudeRepresentation;
using models::RotorDrive;

void require_finite(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument("RigidBodySystem: " + what + " must be finite");
}

// The model checks (positive-definite J, rotors) with the body named in the message.
models::GyrostatModel build_model(const RigidBodySystemConfig& c) {
  try {
    return models::make_gyrostat_model(c.J_B, c.rotors);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("RigidBodySystem '" + c.name + "': " + e.what());
  }
}

}  // namespace

RigidBodySystem::RigidBodySystem(RigidBodySystemConfig config)
    : config_(std::move(config)), model_(build_model(config_)) {
  const std::size_t n = model_.rotors.size();
  require_finite(config_.torque_B_Nm, "torque_B_Nm");
  require_finite(config_.torque_I_Nm, "torque_I_Nm");
  if (!(config_.renormalize_period_s >= 0.0) || !std::isfinite(config_.renormalize_period_s)) {
    throw std::invalid_argument("RigidBodySystem: renormalize_period_s must be >= 0 and finite");
  }
  if (!config_.motor_torque_Nm.empty()) {
    if (config_.rotor_drive != RotorDrive::MotorTorque) {
      throw std::invalid_argument("RigidBodySystem: motor_torque_Nm is given but the rotor drive is ConstantSpeed");
    }
    if (config_.motor_torque_Nm.size() != n) {
      throw std::invalid_argument("RigidBodySystem: motor_torque_Nm has " + std::to_string(config_.motor_torque_Nm.size()) +
                                  " entries, expected one per rotor (" + std::to_string(n) + ")");
    }
  }
  commanded_torque_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < config_.motor_torque_Nm.size(); ++k) {
    const double u = config_.motor_torque_Nm[k];
    if (!std::isfinite(u)) throw std::invalid_argument("RigidBodySystem: motor_torque_Nm[" + std::to_string(k) + "] must be finite");
    commanded_torque_[static_cast<Eigen::Index>(k)] = u;
  }
  motor_torque_work_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));

  const std::string& b = config_.name;
  attitude_ = layout_.add_block(b + "." + models::attitude_block_suffix(config_.attitude),
                                models::attitude_state_size(config_.attitude), config_.attitude_atol_scale);
  w_ = layout_.add_fixed_block<3>(b + ".w_B", config_.rate_atol_scale);
  for (std::size_t k = 0; k < n; ++k) {
    const Block r = layout_.add_block(model_.rotors[k].name + ".Omega", 1, config_.rotor_speed_atol_scale);
    if (k == 0) rotor_speeds_ = Block{r.offset, 0};
    rotor_speeds_.size += 1;
  }

  xdot_work_ = Vector::Zero(static_cast<Eigen::Index>(layout_.size()));
  const bool no_external = config_.torque_B_Nm.isZero(0.0) && config_.torque_I_Nm.isZero(0.0);
  const bool no_motor_work = config_.rotor_drive == RotorDrive::ConstantSpeed || commanded_torque_.isZero(0.0);
  has_invariants_ = no_external && no_motor_work;
}

Vector RigidBodySystem::initial_state(const math::Quat& q_BI, const Eigen::Vector3d& w_B,
                                      const std::vector<double>& Omega) const {
  const std::size_t n = model_.rotors.size();
  if (!Omega.empty() && Omega.size() != n) {
    throw std::invalid_argument("RigidBodySystem::initial_state: " + std::to_string(Omega.size()) +
                                " rotor speeds given, expected " + std::to_string(n));
  }
  require_finite(w_B, "initial w_B");
  Vector x = Vector::Zero(static_cast<Eigen::Index>(layout_.size()));
  models::set_attitude(config_.attitude, q_BI, attitude_.of(x));
  w_.of(x) = w_B;
  for (std::size_t k = 0; k < Omega.size(); ++k) {
    if (!std::isfinite(Omega[k])) throw std::invalid_argument("RigidBodySystem::initial_state: rotor speed must be finite");
    x[static_cast<Eigen::Index>(rotor_speeds_.offset + k)] = Omega[k];
  }
  return x;
}

math::Quat RigidBodySystem::q_BI(const Vector& x) const {
  return models::quat_from_attitude_state(config_.attitude, attitude_.of(x));
}

math::Mat3 RigidBodySystem::C_BI(const Vector& x) const {
  if (config_.attitude == AttitudeRepresentation::Quaternion) return math::dcm_from_quat(q_BI(x));
  return math::orthonormalize(models::dcm_from_attitude_state(config_.attitude, attitude_.of(x))).C;
}

Eigen::Vector3d RigidBodySystem::w_B(const Vector& x) const { return w_.of(x); }

Eigen::Vector3d RigidBodySystem::rotor_momentum_B(const Vector& x) const {
  if (model_.rotors.empty()) return Eigen::Vector3d::Zero();
  return models::rotor_momentum_B(model_, rotor_speeds_.of(x));
}

Eigen::Vector3d RigidBodySystem::angular_momentum_B(const Vector& x) const {
  return models::angular_momentum_B(model_.body, w_B(x), rotor_momentum_B(x));
}

double RigidBodySystem::kinetic_energy(const Vector& x) const {
  if (model_.rotors.empty()) return models::rotational_kinetic_energy(model_.body, w_B(x));
  return models::gyrostat_kinetic_energy(model_, w_B(x), rotor_speeds_.of(x));
}

double RigidBodySystem::attitude_defect(const Vector& x) const {
  return models::attitude_defect(config_.attitude, attitude_.of(x));
}

void RigidBodySystem::normalize(Vector& x) const { models::normalize_attitude(config_.attitude, attitude_.of(x)); }

RhsStatus RigidBodySystem::derivatives(double /*t*/, const Vector& x, Vector& xdot) const {
  const Eigen::Vector3d w = w_.of(x);
  Eigen::Vector3d M_B = config_.torque_B_Nm;
  if (!config_.torque_I_Nm.isZero(0.0)) {
    // The stored attitude as it is (no normalisation inside the RHS); for a quaternion
    // dcm_from_quat of a slightly non-unit q scales by |q|^2, a drift of the order of the
    // integration error.
    if (config_.attitude == AttitudeRepresentation::Quaternion) {
      M_B += math::dcm_from_quat(math::Quat(attitude_.of(x))) * config_.torque_I_Nm;
    } else {
      M_B += models::dcm_from_attitude_state(config_.attitude, attitude_.of(x)) * config_.torque_I_Nm;
    }
  }
  if (model_.rotors.empty()) {
    w_.of(xdot) = models::angular_acceleration_B(model_.body, w, M_B);
  } else {
    if (config_.rotor_drive == RotorDrive::MotorTorque) motor_torque_work_ = commanded_torque_;
    auto Omega_dot = rotor_speeds_.of(xdot);
    w_.of(xdot) = models::gyrostat_accelerations(model_, config_.rotor_drive, w, M_B, rotor_speeds_.of(x),
                                                 motor_torque_work_, Omega_dot);
  }
  models::attitude_derivative(config_.attitude, attitude_.of(x), w, attitude_.of(xdot));
  return RhsStatus::Ok;
}

SampleClockDecl RigidBodySystem::sample_clock(std::size_t k) const {
  if (k != 0 || config_.renormalize_period_s <= 0.0) throw std::out_of_range("RigidBodySystem: no sample clock " + std::to_string(k));
  return SampleClockDecl{config_.name + ".normalize_attitude", config_.renormalize_period_s};
}

void RigidBodySystem::on_sample(std::size_t k, std::int64_t /*tick*/, double /*t*/, Vector& x) {
  if (k != 0) throw std::out_of_range("RigidBodySystem: no sample clock " + std::to_string(k));
  normalize(x);  // a handling point: the only place the state's attitude is re-normalised
}

std::vector<SignalDecl> RigidBodySystem::signals() const {
  const std::string& b = config_.name;
  std::vector<SignalDecl> s;
  for (int i = 0; i < 4; ++i) s.push_back({b + ".q_BI[" + std::to_string(i) + "]", "-"});
  for (int i = 0; i < 3; ++i) s.push_back({b + ".w_B[" + std::to_string(i) + "]", "rad/s"});
  for (int i = 0; i < 3; ++i) s.push_back({b + ".H_I[" + std::to_string(i) + "]", "N m s"});
  s.push_back({b + ".T", "J"});
  s.push_back({b + ".attitude_defect", "-"});
  for (const auto& r : model_.rotors) {
    s.push_back({r.name + ".Omega", "rad/s"});
    s.push_back({r.name + ".motor_torque", "N m"});
  }
  return s;
}

void RigidBodySystem::outputs(double t, const Vector& x, Vector& y) const {
  const math::Quat q = q_BI(x);
  y.segment<4>(0) = q;
  y.segment<3>(4) = w_B(x);
  y.segment<3>(7) = angular_momentum_I(t, x);
  y[10] = kinetic_energy(x);
  y[11] = attitude_defect(x);
  const std::size_t n = model_.rotors.size();
  if (n == 0) return;
  // The motor torques are those of the right-hand side at this state.
  (void)derivatives(t, x, xdot_work_);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(12 + 2 * k);
    y[i] = x[static_cast<Eigen::Index>(rotor_speeds_.offset + k)];
    y[i + 1] = motor_torque_work_[static_cast<Eigen::Index>(k)];
  }
}

double RigidBodySystem::energy(double /*t*/, const Vector& x) const {
  const double T = kinetic_energy(x);
  if (!model_.rotors.empty() && config_.rotor_drive == RotorDrive::ConstantSpeed) return T - rotor_momentum_B(x).dot(w_B(x));
  return T;
}

Eigen::Vector3d RigidBodySystem::angular_momentum_I(double /*t*/, const Vector& x) const {
  return C_BI(x).transpose() * angular_momentum_B(x);
}

}  // namespace kosmodyn::sim
