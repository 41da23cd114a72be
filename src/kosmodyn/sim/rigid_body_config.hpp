#pragma once
// The configuration of one rigid body (optionally a gyrostat with N fixed-axis rotors), as the
// rigid_body scenario kind builds it and scenario::rigid_body_preset_model turns it into the
// spacecraft assembly (docs/rigid_body.md). (The hand-written RigidBodySystem that first took it
// was retired once the preset was shown equal to it; docs/validation.md.)
//
// State of the preset (blocks in this order; <b> = name, <r> = rotor name):
//   "<b>.q_BI"  4  quaternion, Hamilton scalar first     (attitude = Quaternion), or
//   "<b>.C_BI"  9  DCM row-major = (e_x, e_y, e_z)_I     (attitude = Dcm, paper eqs. (18), (20))
//   "<b>.w_B"   3  body rate relative to inertial, body axes [rad/s]
//   "<r>.Omega" 1  rotor speed relative to the body [rad/s], one block per rotor
#include <string>
#include <vector>

#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/rigid_body.hpp"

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

}  // namespace kosmodyn::sim
