#pragma once
// Test support: the rigid_body kind's preset of the spacecraft assembly
// (scenario::rigid_body_preset_model) for a body configuration, with views that read its state
// (attitude, body rate, rotor speeds) the way the retired hand-written RigidBodySystem did. The
// views are computed here from the model functions (models/kinematics, models/rigid_body), not
// by the system under test; the system's own energy() and angular_momentum_I() are forwarded.
#include <string>
#include <vector>

#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/models/rigid_body.hpp"
#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::test {

class RigidPreset {
 public:
  /// The preset for `config` with initial rotor speeds `speeds` (empty: all zero).
  explicit RigidPreset(sim::RigidBodySystemConfig config, std::vector<double> speeds = {})
      : config_(std::move(config)),
        speeds_(std::move(speeds)),
        sys_(scenario::rigid_body_preset_model(config_, speeds_)),  // first: its errors are the system's
        model_(models::make_gyrostat_model(config_.J_B, config_.rotors)) {}

  sim::spacecraft::SpacecraftSystem& system() { return sys_; }
  const sim::spacecraft::SpacecraftSystem& system() const { return sys_; }
  operator sim::HybridSystem&() { return sys_; }
  operator const sim::HybridSystem&() const { return sys_; }

  const sim::RigidBodySystemConfig& config() const { return config_; }
  /// The body and its rotors as the model functions take them (rotor axes normalised).
  const models::GyrostatModel& model() const { return model_; }
  const sim::StateLayout& layout() const { return sys_.layout(); }

  /// A state with attitude q_BI, body rate w_B and the rotor speeds given at construction.
  sim::Vector initial_state(const math::Quat& q_BI, const Eigen::Vector3d& w_B) { return sys_.initial_state({}, q_BI, w_B); }

  // ---- views of a state vector -----------------------------------------------------------
  models::ConstAttitudeView attitude(const sim::Vector& x) const { return sys_.body_blocks().attitude.of(x); }
  /// normalised (nearest rotation for a DCM state)
  math::Quat q_BI(const sim::Vector& x) const { return models::quat_from_attitude_state(config_.attitude, attitude(x)); }
  /// of the normalised attitude
  math::Mat3 C_BI(const sim::Vector& x) const {
    if (config_.attitude == models::AttitudeRepresentation::Quaternion) return math::dcm_from_quat(q_BI(x));
    return math::orthonormalize(models::dcm_from_attitude_state(config_.attitude, attitude(x))).C;
  }
  Eigen::Vector3d w_B(const sim::Vector& x) const { return sys_.body_blocks().w_B.of(x); }
  Eigen::VectorXd rotor_speeds(const sim::Vector& x) const {
    Eigen::VectorXd Omega(static_cast<Eigen::Index>(config_.rotors.size()));
    for (std::size_t k = 0; k < config_.rotors.size(); ++k)
      Omega[static_cast<Eigen::Index>(k)] = x[static_cast<Eigen::Index>(sys_.layout().block(config_.rotors[k].name + ".Omega").offset)];
    return Omega;
  }
  Eigen::Vector3d rotor_momentum_B(const sim::Vector& x) const {
    if (config_.rotors.empty()) return Eigen::Vector3d::Zero();
    return models::rotor_momentum_B(model_, rotor_speeds(x));
  }
  /// J w + h [N m s]
  Eigen::Vector3d angular_momentum_B(const sim::Vector& x) const {
    return models::angular_momentum_B(model_.body, w_B(x), rotor_momentum_B(x));
  }
  /// body + rotors [J]
  double kinetic_energy(const sim::Vector& x) const {
    if (config_.rotors.empty()) return models::rotational_kinetic_energy(model_.body, w_B(x));
    return models::gyrostat_kinetic_energy(model_, w_B(x), rotor_speeds(x));
  }
  /// | |q| - 1 | or |C^T C - I|
  double attitude_defect(const sim::Vector& x) const { return models::attitude_defect(config_.attitude, attitude(x)); }

  // ---- the system's own answers --------------------------------------------------------------
  std::size_t state_size() const { return sys_.state_size(); }
  std::string state_name(std::size_t i) const { return sys_.state_name(i); }
  std::vector<sim::SignalDecl> signals() const { return sys_.signals(); }
  void outputs(double t, const sim::Vector& x, sim::Vector& y) const { sys_.outputs(t, x, y); }
  sim::RhsStatus derivatives(double t, const sim::Vector& x, sim::Vector& xdot) const { return sys_.derivatives(t, x, xdot); }
  std::size_t sample_clock_count() const { return sys_.sample_clock_count(); }
  sim::SampleClockDecl sample_clock(std::size_t k) const { return sys_.sample_clock(k); }
  void on_sample(std::size_t k, std::int64_t tick, double t, sim::Vector& x) { sys_.on_sample(k, tick, t, x); }
  bool has_invariants() const { return sys_.has_invariants(); }
  double energy(double t, const sim::Vector& x) const { return sys_.energy(t, x); }
  Eigen::Vector3d angular_momentum_I(double t, const sim::Vector& x) const { return sys_.angular_momentum_I(t, x); }

 private:
  sim::RigidBodySystemConfig config_;
  std::vector<double> speeds_;
  sim::spacecraft::SpacecraftSystem sys_;
  models::GyrostatModel model_;
};

}  // namespace kosmodyn::test
