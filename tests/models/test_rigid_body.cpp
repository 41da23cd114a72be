// Rigid-body and gyrostat right-hand sides against the book's component equations, frame
// covariance, and the conservation identities; attitude kinematics against each other.
#include "kosmodyn/models/rigid_body.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "kosmodyn/models/kinematics.hpp"

namespace km = kosmodyn::models;
namespace mth = kosmodyn::math;
using km::Mat3;
using km::Vec3;

namespace {
Mat3 random_rotation(std::mt19937& gen) {
  std::normal_distribution<double> n(0.0, 1.0);
  return mth::dcm_from_quat(mth::quat_normalized(mth::Quat(n(gen), n(gen), n(gen), n(gen))));
}
}  // namespace

TEST(RigidBody, PrincipalAxesMatchBookEulerEquations213) {
  // book eq. (2.13): I_x w_x' + (I_z - I_y) w_y w_z = M_x, and cyclic.
  const double Ix = 1200, Iy = 1750, Iz = 900;
  const auto body = km::make_rigid_body_model(km::InertiaTensor::diagonal(Ix, Iy, Iz));
  const Vec3 w(0.03, -0.11, 0.07), M(0.5, -0.2, 0.9);
  const Vec3 wd = km::angular_acceleration_B(body, w, M);
  EXPECT_NEAR(wd.x(), (M.x() - (Iz - Iy) * w.y() * w.z()) / Ix, 1e-17);
  EXPECT_NEAR(wd.y(), (M.y() - (Ix - Iz) * w.x() * w.z()) / Iy, 1e-17);
  EXPECT_NEAR(wd.z(), (M.z() - (Iy - Ix) * w.x() * w.y()) / Iz, 1e-17);
}

TEST(RigidBody, GyrostatMatchesBookEquation218) {
  // book eq. (2.18): I_x w_x' + (I_z - I_y) w_y w_z = M0x - H_x' + H_y w_z - H_z w_y, and cyclic.
  const double Ix = 1200, Iy = 1750, Iz = 900;
  const auto body = km::make_rigid_body_model(km::InertiaTensor::diagonal(Ix, Iy, Iz));
  const Vec3 w(0.03, -0.11, 0.07), M(0.5, -0.2, 0.9), H(12.0, -30.0, 4.0), Hd(0.1, 0.3, -0.2);
  const Vec3 wd = km::angular_acceleration_B(body, w, M, H, Hd);
  EXPECT_NEAR(wd.x(), (M.x() - Hd.x() + H.y() * w.z() - H.z() * w.y() - (Iz - Iy) * w.y() * w.z()) / Ix, 1e-17);
  EXPECT_NEAR(wd.y(), (M.y() - Hd.y() + H.z() * w.x() - H.x() * w.z() - (Ix - Iz) * w.x() * w.z()) / Iy, 1e-17);
  EXPECT_NEAR(wd.z(), (M.z() - Hd.z() + H.x() * w.y() - H.y() * w.x() - (Iy - Ix) * w.x() * w.y()) / Iz, 1e-17);
}

TEST(RigidBody, FullTensorIsFrameCovariant) {
  // The same motion seen in principal axes P and in construction axes B (J_B = C_BP J_P C_BP^T):
  // every vector maps with C_BP, so w_dot_B must equal C_BP w_dot_P. Exercises all products.
  std::mt19937 gen(3);
  const Vec3 moments(800, 1300, 1700);
  const auto body_P = km::make_rigid_body_model(km::InertiaTensor::diagonal(moments.x(), moments.y(), moments.z()));
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 C_BP = random_rotation(gen);
    const auto body_B = km::make_rigid_body_model(km::InertiaTensor(C_BP * body_P.J_B * C_BP.transpose()));
    const Vec3 w_P(0.2, -0.1, 0.05 * trial), M_P(0.3, 1.0, -0.4), h_P(5, -2, 9), hd_P(0.2, 0.0, -0.7);
    const Vec3 wd_P = km::angular_acceleration_B(body_P, w_P, M_P, h_P, hd_P);
    const Vec3 wd_B = km::angular_acceleration_B(body_B, C_BP * w_P, C_BP * M_P, C_BP * h_P, C_BP * hd_P);
    EXPECT_LT((wd_B - C_BP * wd_P).norm(), 1e-14 * (1.0 + wd_P.norm()));
    // Precomputed inverse is the inverse.
    EXPECT_LT((body_B.J_inv_B * body_B.J_B - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(RigidBody, TorqueFreeInvariantsHaveZeroRate) {
  // Torque-free: d/dt (0.5 w^T J w) = w^T J w_dot = 0 and d/dt |J w + h|^2 = 0 for constant h.
  const auto body = km::make_rigid_body_model(km::InertiaTensor::from_moments_and_products(900, 1100, 1400, 30, -20, 45));
  const Vec3 w(0.3, -0.2, 0.5), h(3.0, 1.0, -2.0);
  const Vec3 wd = km::angular_acceleration_B(body, w, Vec3::Zero(), h, Vec3::Zero());
  const Vec3 H = km::angular_momentum_B(body, w, h);
  // Relative to the size of the terms that cancel (|w| |J w_dot| and |H| |J w_dot|).
  EXPECT_NEAR(w.dot(body.J_B * wd), 0.0, 1e-15 * w.norm() * (body.J_B * wd).norm());
  EXPECT_NEAR(H.dot(body.J_B * wd), 0.0, 1e-15 * H.norm() * (body.J_B * wd).norm());
  EXPECT_NEAR(km::rotational_kinetic_energy(body, w), 0.5 * w.dot(body.J_B * w), 1e-15);
}

TEST(RigidBody, RejectsSingularInertia) {
  EXPECT_THROW(km::make_rigid_body_model(km::point_mass(1.0).J_C_B), std::invalid_argument);
  // A thin rod: zero moment about its axis.
  EXPECT_THROW(km::make_rigid_body_model(km::InertiaTensor::diagonal(0.0, 1.0, 1.0)), std::invalid_argument);
}

TEST(Gyrostat, TorqueDrivenRotorsSatisfyBodyAndRotorEquations) {
  // Independent check of the eliminated system: with the accelerations returned, (i) the total
  // momentum balance (*) holds with h_dot = sum I_a Omega_dot a, and (ii) each rotor's axial
  // equation I_a (a . w_dot + Omega_dot) = u holds.
  std::vector<km::RotorSpec> rotors{{"w1", Vec3(1, 0, 0), 0.08}, {"w2", Vec3(0, 1, 1), 0.05}, {"w3", Vec3(0, 0, 2), 0.1}};
  const auto g = km::make_gyrostat_model(km::InertiaTensor::from_moments_and_products(50, 60, 70, 2, -1, 3), rotors);
  EXPECT_NEAR(g.rotors[1].axis_B.norm(), 1.0, 1e-15);
  const Vec3 w(0.1, -0.3, 0.2), M(0.01, 0.02, -0.03);
  Eigen::VectorXd Omega(3), u(3), Omega_dot(3);
  Omega << 200.0, -150.0, 80.0;
  u << 0.05, -0.02, 0.01;
  const Vec3 wd = km::gyrostat_accelerations(g, km::RotorDrive::MotorTorque, w, M, Omega, u, Omega_dot);
  Vec3 h_dot = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const auto& r = g.rotors[static_cast<std::size_t>(k)];
    h_dot += r.axial_inertia_kgm2 * Omega_dot[k] * r.axis_B;
    EXPECT_NEAR(r.axial_inertia_kgm2 * (r.axis_B.dot(wd) + Omega_dot[k]), u[k], 1e-15);
  }
  const Vec3 wd_ref = km::angular_acceleration_B(g.body, w, M, km::rotor_momentum_B(g, Omega), h_dot);
  EXPECT_LT((wd - wd_ref).norm(), 1e-15);

  // Constant speed: Omega_dot = 0 and the motor torque that holds it is I_a a . w_dot.
  Eigen::VectorXd u_out(3);
  const Vec3 wd_c = km::gyrostat_accelerations(g, km::RotorDrive::ConstantSpeed, w, M, Omega, u_out, Omega_dot);
  EXPECT_EQ(Omega_dot.norm(), 0.0);
  EXPECT_LT((wd_c - km::angular_acceleration_B(g.body, w, M, km::rotor_momentum_B(g, Omega), Vec3::Zero())).norm(), 1e-16);
  for (int k = 0; k < 3; ++k) {
    const auto& r = g.rotors[static_cast<std::size_t>(k)];
    EXPECT_NEAR(u_out[k], r.axial_inertia_kgm2 * r.axis_B.dot(wd_c), 1e-16);
  }
}

TEST(Gyrostat, KineticEnergyIsBodyPlusAbsoluteRotorSpin) {
  // T = 0.5 w^T (J - sum I_a a a^T) w + sum 0.5 I_a (a.w + Omega)^2 (rotor with absolute axial rate).
  std::vector<km::RotorSpec> rotors{{"w1", Vec3(0, 0, 1), 0.2}};
  const auto J = km::InertiaTensor::diagonal(10, 12, 14);
  const auto g = km::make_gyrostat_model(J, rotors);
  const Vec3 w(0.1, 0.2, 0.3);
  Eigen::VectorXd Om(1);
  Om << 50.0;
  const double T_ref = 0.5 * (10 * 0.01 + 12 * 0.04 + (14 - 0.2) * 0.09) + 0.5 * 0.2 * (0.3 + 50.0) * (0.3 + 50.0);
  EXPECT_NEAR(km::gyrostat_kinetic_energy(g, w, Om), T_ref, 1e-12);
  // Book Example 2.4: ring flywheel I = 100 kg m^2 at 10 rad/s: T = 5000 J; N = T / 5 s = 1 kW.
  const auto wheel = km::make_rigid_body_model(km::InertiaTensor::diagonal(100, 60, 60));
  const double T24 = km::rotational_kinetic_energy(wheel, Vec3(10, 0, 0));
  EXPECT_NEAR(T24, 5000.0, 1e-12);
  EXPECT_NEAR(T24 / 5.0, 1000.0, 1e-12);
  // Book Example 2.5: I_p = 1 kg m^2 at 10000 rev/min. The book uses Omega ~ 1000 rad/s:
  // T = 5e5 J, t1 = T / 100 W = 5000 s = 1.39 h. With the exact Omega = 1047.2 rad/s:
  // T = 5.483e5 J, t1 = 5483 s = 1.52 h (digest §3 E2.5).
  const auto rotor = km::make_rigid_body_model(km::InertiaTensor::diagonal(1.0, 0.6, 0.6));
  EXPECT_NEAR(km::rotational_kinetic_energy(rotor, Vec3(1000, 0, 0)) / 100.0, 5000.0, 1e-9);
  const double T25 = km::rotational_kinetic_energy(rotor, Vec3(2 * mth::kPi * 10000 / 60, 0, 0));
  EXPECT_NEAR(T25, 5.48311e5, 1.0);
  EXPECT_NEAR(T25 / 100.0 / 3600.0, 1.523, 1e-3);
}

TEST(Gyrostat, RejectsInconsistentRotors) {
  const auto J = km::InertiaTensor::diagonal(1, 1, 1);
  EXPECT_THROW(km::make_gyrostat_model(J, {{"w", Vec3::Zero(), 0.1}}), std::invalid_argument);
  EXPECT_THROW(km::make_gyrostat_model(J, {{"w", Vec3::UnitX(), 0.0}}), std::invalid_argument);
  EXPECT_THROW(km::make_gyrostat_model(J, {{"", Vec3::UnitX(), 0.1}}), std::invalid_argument);
  EXPECT_THROW(km::make_gyrostat_model(J, {{"w", Vec3::UnitX(), 0.1}, {"w", Vec3::UnitY(), 0.1}}), std::invalid_argument);
  // Rotor axial inertia larger than the vehicle's (J must include the rotors).
  EXPECT_THROW(km::make_gyrostat_model(J, {{"w", Vec3::UnitX(), 1.5}}), std::invalid_argument);
}

TEST(Kinematics, QuaternionAndDcmDerivativesAgree) {
  // d/dt C(q(t)) computed by central differences along the quaternion flow equals the
  // Euler-Poisson derivative of the DCM block.
  const mth::Quat q = mth::quat_normalized(mth::Quat(0.8, -0.3, 0.4, 0.2));
  const Vec3 w(0.21, -0.53, 0.34);
  Eigen::VectorXd qs(4), qd(4), Cs(9), Cd(9);
  km::set_attitude(km::AttitudeRepresentation::Quaternion, q, qs);
  km::set_attitude(km::AttitudeRepresentation::Dcm, q, Cs);
  km::attitude_derivative(km::AttitudeRepresentation::Quaternion, qs, w, qd);
  km::attitude_derivative(km::AttitudeRepresentation::Dcm, Cs, w, Cd);
  const double eps = 1e-6;
  const Mat3 Cp = mth::dcm_from_quat(mth::Quat(qs + eps * qd));
  const Mat3 Cm = mth::dcm_from_quat(mth::Quat(qs - eps * qd));
  const Mat3 dC_fd = (Cp - Cm) / (2 * eps);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> dC(Cd.data());
  EXPECT_LT((dC_fd - Mat3(dC)).cwiseAbs().maxCoeff(), 1e-10);
  // Row-major storage: the first three numbers are the body x axis in inertial components (paper eq. (20)).
  const Vec3 ex_I = mth::dcm_from_quat(q).transpose() * Vec3::UnitX();
  EXPECT_LT((Cs.head<3>() - ex_I).norm(), 1e-15);
  // Paper eq. (18): de_x/dt = w_I x e_x.
  const Vec3 w_I = mth::dcm_from_quat(q).transpose() * w;
  EXPECT_LT((Cd.head<3>() - w_I.cross(ex_I)).norm(), 1e-15);
}

TEST(Kinematics, NormalisationOnlyOnRequest) {
  Eigen::VectorXd q(4), C(9);
  q << 2.0, 0.0, 0.0, 0.0;
  EXPECT_NEAR(km::attitude_defect(km::AttitudeRepresentation::Quaternion, q), 1.0, 1e-15);
  km::normalize_attitude(km::AttitudeRepresentation::Quaternion, q);
  EXPECT_NEAR(q.norm(), 1.0, 1e-16);
  km::set_attitude(km::AttitudeRepresentation::Dcm, mth::quat_from_axis_angle(Vec3(1, 2, 3), 0.7), C);
  C[1] += 1e-6;
  EXPECT_GT(km::attitude_defect(km::AttitudeRepresentation::Dcm, C), 5e-7);
  km::normalize_attitude(km::AttitudeRepresentation::Dcm, C);
  EXPECT_LT(km::attitude_defect(km::AttitudeRepresentation::Dcm, C), 1e-15);
  const mth::Quat back = km::quat_from_attitude_state(km::AttitudeRepresentation::Dcm, C);
  EXPECT_LT(mth::quat_angle_between(back, mth::quat_from_axis_angle(Vec3(1, 2, 3), 0.7)), 1e-6);
  EXPECT_THROW(km::parse_attitude_representation("euler"), std::invalid_argument);
  EXPECT_EQ(km::parse_attitude_representation("dcm"), km::AttitudeRepresentation::Dcm);
  Eigen::VectorXd wrong(5);
  EXPECT_THROW(km::set_attitude(km::AttitudeRepresentation::Quaternion, mth::quat_identity(), wrong), std::invalid_argument);
}
