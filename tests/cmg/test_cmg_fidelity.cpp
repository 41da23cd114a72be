// Higher-fidelity gyrodyne pieces: the rotor in an elastic suspension (G17), the EM bearings (5.2)
// (G18), the gimbal drive (G19), the power-off free-wheel (G27). Digest reference/book_ch5.md §1.5–§1.7,
// §1.9 (parameter table), V3.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "kosmodyn/models/actuators/cmg.hpp"

namespace {

using kosmodyn::math::Vec3;
using namespace kosmodyn::models::actuators;
constexpr double kPi = 3.14159265358979323846;

TEST(RotorSuspension, StructuralFormHasThePrecessionAndNutationFrequencies) {
  // Fig. 5.18 as a linear system; its eigenvalues +-j w must be rho1 * (5.1) (digest V3). Independent of
  // the closed form: the eigenvalues come from the ODE matrix.
  const double rho1 = 50.0, nu = 500.0;  // n = 10
  Eigen::Matrix4d M;
  for (int k = 0; k < 4; ++k) M.col(k) = rotor_suspension_derivative(Eigen::Vector4d::Unit(k), rho1, nu);
  Eigen::EigenSolver<Eigen::Matrix4d> es(M);
  std::vector<double> w;
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(es.eigenvalues()[k].real(), 0.0, 1e-9);
    if (es.eigenvalues()[k].imag() > 0) w.push_back(es.eigenvalues()[k].imag() / rho1);
  }
  ASSERT_EQ(w.size(), 2u);
  std::sort(w.begin(), w.end());
  const auto f = rotor_suspension_frequencies(nu / rho1);
  EXPECT_NEAR(w[0], f.precession, 1e-10);  // 0.0990195
  EXPECT_NEAR(w[1], f.nutation, 1e-10);    // 10.0990195
}

TEST(EmBearings, PrecessionFrequencyIsGAndThePdRegulatorDamps) {
  // digest V3 / §1.6: with W = 1 the precession-only model (5.2) oscillates at g = C/G (book §5.5.2:
  // g = 10 1/s); with W = 1 + T s the roots are s = (-g^2 T +- j g)/(1 + g^2 T^2) (derived here from
  // s^2 + g^2 (1 + T s)^2 = 0).
  for (double T : {0.0, 0.08}) {
    EmBearingParams p;
    p.g_rad_s = 10.0;
    p.T_s = T;
    Eigen::Matrix2d M;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector4d x = Eigen::Vector4d::Zero();
      x[k] = 1.0;
      M.col(k) = em_bearing_rates(p, x, 0.0, 0.0).derivative.head<2>();
    }
    Eigen::EigenSolver<Eigen::Matrix2d> es(M);
    const double g = 10.0, den = 1 + g * g * T * T;
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(es.eigenvalues()[k].real(), -g * g * T / den, 1e-12);
      EXPECT_NEAR(std::abs(es.eigenvalues()[k].imag()), g / den, 1e-12);
    }
  }
  // Torque consistency (digest §1.6, derived): M2 = C W alpha2 + G lambda = G (beta' + alpha1').
  EmBearingParams p;
  p.T_s = 0.08;
  p.T0_s = 0.6;
  const Eigen::Vector4d x(1e-4, -2e-4, 3e-5, 1e-5);
  const double G = 1000.0, C = p.g_rad_s * G, bd = 0.05, lam = 0.07;
  const auto r = em_bearing_rates(p, x, bd, lam);
  EXPECT_NEAR(C * r.W_alpha2 + G * lam, G * (bd + r.derivative[0]), 1e-9);
}

TEST(GimbalDrive, LinearZoneQuadraticLawAndBacklash) {
  // digest §1.7: x* = (z*/k)^(1/2) = 2.236e-3 for k = 1e6, z* = 5 (book §5.5.2 values).
  const GimbalDriveParams p;
  EXPECT_NEAR(drive_linear_zone(p), 2.2360680e-3, 1e-10);
  const double xs = drive_linear_zone(p);
  EXPECT_NEAR(drive_acceleration_law(p, xs), 5.0, 1e-12);  // continuous at x*
  EXPECT_DOUBLE_EQ(drive_acceleration_law(p, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(drive_acceleration_law(p, -1.0), -5.0);
  EXPECT_NEAR(drive_acceleration_law(p, -1e-3), -1.0, 1e-12);  // k |x| x
  // Backlash chi = 0.0012: dead inside, rho^2 (delta - chi) outside.
  EXPECT_EQ(drive_backlash_torque(p, 0.001), 0.0);
  EXPECT_NEAR(drive_backlash_torque(p, 0.0022), 1e4 * 0.001, 1e-12);
  EXPECT_NEAR(drive_backlash_torque(p, -0.0022), -1e4 * 0.001, 1e-12);
}

TEST(GimbalDrive, GimbalRateFollowsTheCommand) {
  // Closed loop with the book's §5.5.2 drive values (T3 = T2: unity corrector): the mean gimbal rate
  // over t = 2..10 s tracks a constant command. Bound (derived): the gimbal position wanders within the
  // backlash (+-chi) around the motor, and the static speed error is x2 = ((d1 + h d2)/k)^(1/2) = 3e-4 rad/s,
  // so |mean rate - lambda| <= 2 chi / 8 s + 3e-4.
  GimbalDriveParams p;
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();
  const double lam = 0.05, dt = 1e-5;
  double t = 0;
  auto f = [&](const Eigen::Matrix<double, 5, 1>& s) { return gimbal_drive_derivative(p, s, lam); };
  double beta_at_8 = 0;
  while (t < 10.0 - 1e-12) {
    const auto k1 = f(x), k2 = f(x + dt / 2 * k1), k3 = f(x + dt / 2 * k2), k4 = f(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
    if (std::abs(t - 2.0) < dt / 2) beta_at_8 = x[3];
  }
  EXPECT_NEAR((x[3] - beta_at_8) / 8.0, lam, 2 * p.backlash_rad / 8.0 + std::sqrt((p.d1 + p.h * p.d2) / p.k));
  const Eigen::Matrix<double, 5, 1> rest = Eigen::Matrix<double, 5, 1>::Zero();
  EXPECT_EQ(gimbal_drive_derivative(p, rest, 0.0).norm(), 0.0);
  // a small gear reaction below d2 does not move a resting gimbal
  EXPECT_EQ(gimbal_drive_derivative(p, rest, 0.0, 0.3)[4], 0.0);
  EXPECT_NEAR(gimbal_drive_derivative(p, rest, 0.0, 0.5)[4], 0.1, 1e-12);
}

TEST(FreeWheel, PowerOffGimbalSwingsLikeAPendulumAndTheBrakeDissipates) {
  // book §5.2 (G27): power off, omega along Ox, h = z: beta'' = -(G w/I_g) sin beta, whose integral
  // (1/2) I_g beta'^2 - G w cos beta is conserved without the brake (derived); with the brake it falls.
  CmgParams p = gyrodyne_preset();
  p.gimbal_inertia_kgm2 = 2.0;
  const Vec3 w(0.01, 0, 0);
  auto energy = [&](double b, double bd) { return 0.5 * p.gimbal_inertia_kgm2 * bd * bd - p.momentum_Nms * w.x() * std::cos(b); };
  for (double brake : {0.0, 5.0}) {
    double b = 2.5, bd = 0.0, t = 0;
    const double dt = 1e-3, E0 = energy(b, bd);
    double maxrate = 0;
    auto acc = [&](double bb, double v) { return cmg_freewheel_gimbal_acceleration(p, bb, v, w, Vec3::Zero(), brake, 0.0); };
    while (t < 20.0) {
      const double a1 = acc(b, bd), v1 = bd;
      const double a2 = acc(b + dt / 2 * v1, bd + dt / 2 * a1), v2 = bd + dt / 2 * a1;
      const double a3 = acc(b + dt / 2 * v2, bd + dt / 2 * a2), v3 = bd + dt / 2 * a2;
      const double a4 = acc(b + dt * v3, bd + dt * a3), v4 = bd + dt * a3;
      b += dt / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
      bd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      t += dt;
      maxrate = std::max(maxrate, std::abs(bd));
    }
    if (brake == 0.0) {
      EXPECT_NEAR(energy(b, bd), E0, 1e-9 * std::abs(E0));
      // peak rate from energy: (1/2) I_g v^2 = G w (1 - cos 2.5) ... at beta = 0
      EXPECT_NEAR(maxrate, std::sqrt(2 * 1000 * 0.01 * (1 - std::cos(2.5)) / 2.0), 1e-3);
    } else {
      EXPECT_LT(energy(b, bd), E0 - 1.0);
    }
  }
  EXPECT_THROW(cmg_freewheel_gimbal_acceleration(gyrodyne_preset(), 0, 0, w), std::invalid_argument);
}

}  // namespace
