#include "kosmodyn/models/rigid_body.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kosmodyn::models {
namespace {

// Inverse of a symmetric positive-definite 3x3 matrix, with a check that it is one.
Mat3 spd_inverse(const Mat3& A, const std::string& what) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(A, Eigen::EigenvaluesOnly);
  const Vec3 ev = es.eigenvalues();
  const double tol = 1e-12 * std::max(std::abs(ev[2]), 1e-300);
  if (!(ev[0] > tol) || !std::isfinite(ev[2])) {
    std::ostringstream s;
    s.precision(10);
    s << what << " must be positive definite with condition number below 1e12; principal moments " << ev.transpose()
      << " kg m^2";
    throw std::invalid_argument(s.str());
  }
  Mat3 inv = A.inverse();
  return 0.5 * (inv + inv.transpose());
}

}  // namespace

RigidBodyModel make_rigid_body_model(const InertiaTensor& J_B) {
  RigidBodyModel m;
  m.J_B = J_B.matrix();
  m.J_inv_B = spd_inverse(m.J_B, "rigid body inertia tensor");
  return m;
}

GyrostatModel make_gyrostat_model(const InertiaTensor& J_B, std::vector<RotorSpec> rotors) {
  GyrostatModel g;
  g.body = make_rigid_body_model(J_B);
  Mat3 J_red = g.body.J_B;
  for (std::size_t k = 0; k < rotors.size(); ++k) {
    RotorSpec& r = rotors[k];
    const std::string label = "rotor " + std::to_string(k) + (r.name.empty() ? "" : " ('" + r.name + "')");
    if (r.name.empty()) throw std::invalid_argument(label + ": needs a name (its state block is '<name>.Omega')");
    for (std::size_t j = 0; j < k; ++j) {
      if (rotors[j].name == r.name) throw std::invalid_argument(label + ": duplicate rotor name");
    }
    const double n = r.axis_B.norm();
    if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument(label + ": spin axis must be a non-zero finite vector");
    r.axis_B /= n;
    if (!(r.axial_inertia_kgm2 > 0.0) || !std::isfinite(r.axial_inertia_kgm2)) {
      throw std::invalid_argument(label + ": axial inertia must be positive and finite, got " +
                                  std::to_string(r.axial_inertia_kgm2) + " kg m^2");
    }
    J_red -= r.axial_inertia_kgm2 * r.axis_B * r.axis_B.transpose();
  }
  g.J_reduced_inv_B = spd_inverse(J_red,
                                  "vehicle inertia minus the rotors' axial inertia (J - sum I_a a a^T; J must include the "
                                  "rotors)");
  g.rotors = std::move(rotors);
  return g;
}

Vec3 rotor_momentum_B(const GyrostatModel& g, const Eigen::Ref<const Eigen::VectorXd>& Omega) {
  Vec3 h = Vec3::Zero();
  for (std::size_t k = 0; k < g.rotors.size(); ++k) {
    h += g.rotors[k].axial_inertia_kgm2 * Omega[static_cast<Eigen::Index>(k)] * g.rotors[k].axis_B;
  }
  return h;
}

Vec3 gyrostat_accelerations(const GyrostatModel& g, RotorDrive drive, const Vec3& w_B, const Vec3& M_B,
                            const Eigen::Ref<const Eigen::VectorXd>& Omega, Eigen::Ref<Eigen::VectorXd> motor_torque,
                            Eigen::Ref<Eigen::VectorXd> Omega_dot) {
  const Vec3 h_B = rotor_momentum_B(g, Omega);
  const std::size_t n = g.rotors.size();
  if (drive == RotorDrive::ConstantSpeed) {
    const Vec3 w_dot = angular_acceleration_B(g.body, w_B, M_B, h_B, Vec3::Zero());
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      Omega_dot[i] = 0.0;
      motor_torque[i] = g.rotors[k].axial_inertia_kgm2 * g.rotors[k].axis_B.dot(w_dot);
    }
    return w_dot;
  }
  // Torque-driven rotors: eliminate Omega_dot from (*) with h_dot = sum I_a Omega_dot a and
  // I_a (a.w_dot + Omega_dot) = u:  h_dot = sum a u - (sum I_a a a^T) w_dot.
  Vec3 rhs = M_B - w_B.cross(g.body.J_B * w_B + h_B);
  for (std::size_t k = 0; k < n; ++k) rhs -= g.rotors[k].axis_B * motor_torque[static_cast<Eigen::Index>(k)];
  const Vec3 w_dot = g.J_reduced_inv_B * rhs;
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    Omega_dot[i] = motor_torque[i] / g.rotors[k].axial_inertia_kgm2 - g.rotors[k].axis_B.dot(w_dot);
  }
  return w_dot;
}

double gyrostat_kinetic_energy(const GyrostatModel& g, const Vec3& w_B, const Eigen::Ref<const Eigen::VectorXd>& Omega) {
  double T = rotational_kinetic_energy(g.body, w_B) + w_B.dot(rotor_momentum_B(g, Omega));
  for (std::size_t k = 0; k < g.rotors.size(); ++k) {
    const double Om = Omega[static_cast<Eigen::Index>(k)];
    T += 0.5 * g.rotors[k].axial_inertia_kgm2 * Om * Om;
  }
  return T;
}

}  // namespace kosmodyn::models
