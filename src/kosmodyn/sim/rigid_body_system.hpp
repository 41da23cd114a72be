#pragma once
// One rigid body (optionally a gyrostat with N fixed-axis rotors) as a HybridSystem.
//
// State (sim::StateLayout blocks, in this order; <b> = config.name, <r> = rotor name):
//   "<b>.q_BI"  4  quaternion, Hamilton scalar first     (attitude = Quaternion), or
//   "<b>.C_BI"  9  DCM row-major = (e_x, e_y, e_z)_I     (attitude = Dcm, paper eqs. (18), (20))
//   "<b>.w_B"   3  body rate relative to inertial, body axes [rad/s]
//   "<r>.Omega" 1  rotor speed relative to the body [rad/s], one block per rotor
//
// Dynamics: models::gyrostat_accelerations (w_dot = J^-1 (M - w x (J w + h) - h_dot), book
// eq. (2.18) generalised to a full tensor), kinematics models::attitude_derivative. External
// torque: a constant body-frame torque plus a constant inertial torque carried into body axes,
// M_B = torque_B + C_BI torque_I (for tests and simple scenarios; disturbance and control
// torques belong to later components).
//
// Normalisation: the right-hand side never normalises. With renormalize_period_s > 0 a sample
// clock "<b>.normalize_attitude" re-normalises the attitude block at t0 + k * period (a handling
// point); outputs always report the normalised attitude.
#include <string>
#include <vector>

#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/rigid_body.hpp"
#include "kosmodyn/sim/state_layout.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct RigidBodySystemConfig {
  std::string name = "body";
  /// Inertia about the centre of mass in body axes, rotors counted as locked to the body.
  models::InertiaTensor J_B;
  models::AttitudeRepresentation attitude = models::AttitudeRepresentation::Quaternion;
  std::vector<models::RotorSpec> rotors;
  models::RotorDrive rotor_drive = models::RotorDrive::ConstantSpeed;
  /// MotorTorque drive only: constant commanded axial motor torque per rotor [N m]; empty means
  /// all zero (free-spinning rotors). Must be empty or have one entry per rotor.
  std::vector<double> motor_torque_Nm;
  Eigen::Vector3d torque_B_Nm = Eigen::Vector3d::Zero();  ///< constant external torque, body axes
  Eigen::Vector3d torque_I_Nm = Eigen::Vector3d::Zero();  ///< constant external torque, inertial axes
  double renormalize_period_s = 0.0;  ///< > 0: re-normalise the attitude at this period
  /// Absolute-tolerance scales of the blocks (the integrator uses atol * scale).
  double attitude_atol_scale = 1.0;
  double rate_atol_scale = 1.0;
  double rotor_speed_atol_scale = 1.0;
};

class RigidBodySystem final : public HybridSystem {
 public:
  /// Checks the configuration (positive-definite J, rotors, torques finite, period >= 0) and
  /// throws std::invalid_argument with the offending field named.
  explicit RigidBodySystem(RigidBodySystemConfig config);

  const StateLayout& layout() const { return layout_; }
  const models::GyrostatModel& model() const { return model_; }
  const RigidBodySystemConfig& config() const { return config_; }

  /// A state vector with attitude q_BI, body rate w_B and rotor speeds Omega (one per rotor,
  /// or empty for all zero).
  Vector initial_state(const math::Quat& q_BI, const Eigen::Vector3d& w_B, const std::vector<double>& Omega = {}) const;

  // ---- views of a state vector -----------------------------------------------------------
  math::Quat q_BI(const Vector& x) const;  ///< normalised (nearest rotation for a DCM state)
  math::Mat3 C_BI(const Vector& x) const;  ///< of the normalised attitude
  Eigen::Vector3d w_B(const Vector& x) const;
  Eigen::Vector3d rotor_momentum_B(const Vector& x) const;   ///< h_B [N m s]
  Eigen::Vector3d angular_momentum_B(const Vector& x) const; ///< J w + h [N m s]
  double kinetic_energy(const Vector& x) const;              ///< body + rotors [J]
  double attitude_defect(const Vector& x) const;             ///< | |q| - 1 | or |C^T C - I|
  /// Re-normalises the attitude block of x in place.
  void normalize(Vector& x) const;

  // ---- HybridSystem -------------------------------------------------------------------------
  std::size_t state_size() const override { return layout_.size(); }
  std::string state_name(std::size_t i) const override { return layout_.state_name(i); }
  void absolute_tolerance_scale(Vector& scale) const override { layout_.absolute_tolerance_scale(scale); }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override;

  std::size_t sample_clock_count() const override { return config_.renormalize_period_s > 0.0 ? 1u : 0u; }
  SampleClockDecl sample_clock(std::size_t k) const override;
  void on_sample(std::size_t k, std::int64_t tick, double t, Vector& x) override;

  /// "<b>.q_BI[0..3]", "<b>.w_B[0..2]", "<b>.H_I[0..2]", "<b>.T", "<b>.attitude_defect",
  /// then per rotor "<r>.Omega" and "<r>.motor_torque".
  std::vector<SignalDecl> signals() const override;
  void outputs(double t, const Vector& x, Vector& y) const override;

  /// True when no external torque acts and no motor does work that is not accounted for:
  /// no rotors, constant-speed rotors, or torque-driven rotors with zero commanded torque.
  bool has_invariants() const override { return has_invariants_; }
  /// Conserved energy [J]. Without rotors or with torque-driven rotors: the total kinetic
  /// energy of body and rotors. With ConstantSpeed rotors the speed loops do work
  /// u Omega = Omega I_a a.w_dot on the rotors, so the total kinetic energy is not conserved;
  /// what is conserved is the kinetic energy minus that work, which up to a constant equals
  /// T - h.w = 0.5 w^T J w + 0.5 sum I_a Omega^2 (the gyrostat energy integral). That is returned.
  double energy(double t, const Vector& x) const override;
  /// H_I = C_IB (J w_B + h_B) about the centre of mass [N m s].
  Eigen::Vector3d angular_momentum_I(double t, const Vector& x) const override;

 private:
  RigidBodySystemConfig config_;
  models::GyrostatModel model_;
  StateLayout layout_;
  Block attitude_;
  FixedBlock<3> w_;
  Block rotor_speeds_;  ///< contiguous: the rotor blocks are declared one after another
  bool has_invariants_ = false;
  Eigen::VectorXd commanded_torque_;     ///< MotorTorque input, size N
  mutable Eigen::VectorXd motor_torque_work_;  ///< workspace of derivatives()/outputs(), size N
  mutable Vector xdot_work_;                   ///< workspace of outputs(), state size
};

}  // namespace kosmodyn::sim
