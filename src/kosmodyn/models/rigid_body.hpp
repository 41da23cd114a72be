#pragma once
// Rigid-body and gyrostat rotational dynamics (book ch. 2 §2.4-2.7; paper eq. (17)).
//
// Euler's equations for a full (non-diagonal) inertia tensor with internal angular momentum:
//
//   w_dot_B = J^-1 ( M_B - w_B x (J w_B + h_B) - h_dot_B )                              (*)
//
// J      inertia of the whole vehicle about its centre of mass in body axes, with every rotor
//        counted as if locked to the body (so J is constant for a gyrostat);
// w_B    angular velocity of the body relative to the inertial frame, body axes [rad/s];
// M_B    external torque about the centre of mass, body axes [N m];
// h_B    angular momentum of the internal rotors RELATIVE to the body, body axes [N m s];
// h_dot_B its time derivative as seen in the body frame [N m].
//
// (*) is book eq. (2.12) with k = J w + h, i.e. eq. (2.17) for constant inertia, and for
// principal axes it is the gyrostat form of book eq. (2.18) (verified term by term in the tests);
// with h = 0 it is paper eq. (17) and book eq. (2.13). The total angular momentum is
// H_B = J w_B + h_B and dH_I/dt = M_I.
//
// Extension design: the dynamics take (h_B, h_dot_B) as INPUTS. Reaction wheels, CMG gimbals
// and tether deployers that own their own states compute their contribution to h and h_dot
// from those states and sum it; this file never needs to know them. When h_dot itself depends
// on w_dot (a wheel driven by a motor TORQUE, whose speed relative to the body reacts to the
// body's acceleration), the coupled pair is solved once in closed form: see
// gyrostat_accelerations().
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/mass_properties.hpp"

namespace kosmodyn::models {

/// The constant data of one rigid body. J^-1 is computed once here, so right-hand sides never
/// invert (and never allocate).
struct RigidBodyModel {
  Mat3 J_B = Mat3::Identity();      ///< about the centre of mass, body axes [kg m^2]
  Mat3 J_inv_B = Mat3::Identity();  ///< J_B^-1
};

/// Builds the model; throws std::invalid_argument unless J is positive definite (a rigid body
/// needs every moment positive) and well conditioned enough to invert (condition < 1e12).
RigidBodyModel make_rigid_body_model(const InertiaTensor& J_B);

/// Equation (*): angular acceleration in body axes [rad/s^2].
inline Vec3 angular_acceleration_B(const RigidBodyModel& body, const Vec3& w_B, const Vec3& M_B, const Vec3& h_B,
                                   const Vec3& h_dot_B) {
  return body.J_inv_B * (M_B - w_B.cross(body.J_B * w_B + h_B) - h_dot_B);
}
/// Rigid body without rotors: w_dot = J^-1 (M - w x J w) (paper eq. (17), book eq. (2.12)).
inline Vec3 angular_acceleration_B(const RigidBodyModel& body, const Vec3& w_B, const Vec3& M_B) {
  return body.J_inv_B * (M_B - w_B.cross(body.J_B * w_B));
}

/// Total angular momentum about the centre of mass in body axes, H_B = J w_B + h_B (book §2.7.1,
/// k_c = k + H).
inline Vec3 angular_momentum_B(const RigidBodyModel& body, const Vec3& w_B, const Vec3& h_B = Vec3::Zero()) {
  return body.J_B * w_B + h_B;
}
/// Kinetic energy of the body with rotors locked, 0.5 w^T J w (book §2.3.2).
inline double rotational_kinetic_energy(const RigidBodyModel& body, const Vec3& w_B) {
  return 0.5 * w_B.dot(body.J_B * w_B);
}

// ---- gyrostat: body + N axisymmetric rotors with fixed spin axes (book §2.7.2) -------------

/// An axisymmetric rotor (reaction wheel, constant-speed momentum wheel, CMG rotor with its
/// gimbal locked) spinning about a fixed body axis. Its mass and transverse inertia are part of
/// the vehicle's J; only its axial inertia enters the relative momentum.
struct RotorSpec {
  std::string name;           ///< state block name prefix, e.g. "wheel1"
  Vec3 axis_B = Vec3::UnitX();  ///< spin axis in body axes (normalised by make_gyrostat_model)
  double axial_inertia_kgm2 = 0.0;
};

/// How a rotor's speed relative to the body evolves.
///  * ConstantSpeed: an ideal speed loop holds Omega constant (Omega_dot = 0). The motor
///    torque that does it, u = I_a a.w_dot, is an output; the motor does work u Omega.
///  * MotorTorque: a commanded axial motor torque u acts on the rotor (and -u on the body);
///    u = 0 is a free-spinning rotor. The rotor's axial equation I_a (a.w_dot + Omega_dot) = u
///    couples Omega_dot to w_dot.
enum class RotorDrive { ConstantSpeed, MotorTorque };

struct GyrostatModel {
  RigidBodyModel body;  ///< J with every rotor locked
  std::vector<RotorSpec> rotors;  ///< unit axes
  /// (J - sum I_a a a^T)^-1: the inverse of the inertia of the vehicle with the rotors' axial
  /// inertia removed, needed when rotors are torque driven.
  Mat3 J_reduced_inv_B = Mat3::Identity();
};

/// Builds the gyrostat model: normalises the axes, checks each rotor (non-zero axis, positive
/// axial inertia, unique non-empty name) and that J - sum I_a a a^T is positive definite (the
/// rotors' axial inertia cannot exceed the vehicle's). Throws std::invalid_argument otherwise.
GyrostatModel make_gyrostat_model(const InertiaTensor& J_B, std::vector<RotorSpec> rotors);

/// Relative rotor momentum h_B = sum_k I_a,k Omega_k a_k [N m s]. Omega: relative speeds [rad/s].
Vec3 rotor_momentum_B(const GyrostatModel& g, const Eigen::Ref<const Eigen::VectorXd>& Omega);

/// Accelerations of the gyrostat.
///  ConstantSpeed: w_dot from (*) with h_dot = 0; Omega_dot = 0; u_k = I_a,k a_k . w_dot.
///  MotorTorque:   (J - sum I_a a a^T) w_dot = M - w x (J w + h) - sum a_k u_k,
///                 Omega_dot_k = u_k / I_a,k - a_k . w_dot.
/// Omega_dot and motor_torque are written in place (size N each, preallocated by the caller).
/// For ConstantSpeed `motor_torque` is an output; for MotorTorque it is the input u.
/// No allocation.
Vec3 gyrostat_accelerations(const GyrostatModel& g, RotorDrive drive, const Vec3& w_B, const Vec3& M_B,
                            const Eigen::Ref<const Eigen::VectorXd>& Omega, Eigen::Ref<Eigen::VectorXd> motor_torque,
                            Eigen::Ref<Eigen::VectorXd> Omega_dot);

/// Total kinetic energy of body and rotors, 0.5 w^T J w + w . h + 0.5 sum I_a Omega^2
/// (each rotor's absolute axial rate is a.w + Omega). Conserved when no torque does work
/// (free rotors, no external torque).
double gyrostat_kinetic_energy(const GyrostatModel& g, const Vec3& w_B, const Eigen::Ref<const Eigen::VectorXd>& Omega);

}  // namespace kosmodyn::models
