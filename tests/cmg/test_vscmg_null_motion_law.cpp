// The VSCMG velocity steering's null motion and failed columns (review after issue 15; control/cmg_steering.hpp
// vscmg_velocity_steering with VscmgSteeringOptions): Schaub & Junkins' weighted minimum-norm steering with the
// preferred rotor accelerations -k (Omega - Omega_ref) projected by P = I - W Q^T (Q W Q^T)^-1 Q. Expected values
// are closed forms derived here for the 54.74 deg pyramid at beta = 0 (not the law's own output), and the
// torques come from the model's vscmg_body_torque_B, not from the law's matrix Q.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_steering.hpp"

namespace kosmodyn {
namespace {

using control::CmgCluster;
using control::CmgVector;
using control::VscmgSteeringOptions;
using control::VscmgSteeringParams;
using math::Vec3;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;

// The condition number of Q W Q^T for the tolerances below: a backward-stable 3 x 3 solve of M x = b leaves
// |b - M x| <= c eps kappa(M) |b| (c small; 10 is used).
double kappa_QWQt(const CmgCluster& c, const CmgVector& beta, const CmgVector& Om, const VscmgSteeringParams& p, double Ws,
                  const VscmgSteeringOptions& o) {
  const auto g = control::spin_directions(c, beta);
  const auto A = control::torque_jacobian(c, beta);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int i = 0; i < c.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3 qs = -p.spin_inertia_kgm2 * Vec3(g.col(i)), qg = p.spin_inertia_kgm2 * Om[i] * Vec3(A.col(i));
    if (!o.wheel_out[k]) M += Ws * qs * qs.transpose();
    if (!o.gimbal_out[k]) M += p.gimbal_weight * qg * qg.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  return es.eigenvalues()[2] / es.eigenvalues()[0];
}

VscmgSteeringParams params(double Js, double h_bar, double Ws0, double mu) {
  VscmgSteeringParams p;
  p.spin_inertia_kgm2 = Js;
  p.h_bar_Nms = h_bar;
  p.wheel_weight0 = Ws0;
  p.mu = mu;
  return p;
}

// The null motion adds no body torque: at a generic state of the pyramid (angles, unequal rotor speeds, a
// body rate, a torque request) the null part eta_n = P eta_p gives Q eta_n = 0 to 10 eps kappa(Q W Q^T) |Q eta_p|,
// the total still realises u (to 10 eps kappa |u + w x H|), and total - null is the law without null motion.
TEST(VscmgNullMotionLaw, TheNullMotionAddsNoBodyTorque) {
  const CmgCluster c = control::pyramid_cluster(100.0, 0.2);
  const VscmgSteeringParams p = params(0.1, 100.0, 2e4, 0.0);
  CmgVector beta(4), Om(4);
  beta << 0.3, -0.7, 1.1, 0.2;
  Om << 950.0, 1020.0, 1100.0, 980.0;
  const Vec3 u(3.0, -2.0, 1.0), w(0.01, -0.02, 0.005);
  VscmgSteeringOptions o;
  o.null_gain_1_s = 0.5;
  o.speed_reference_rad_s = CmgVector::Constant(4, 1000.0);
  const auto r = control::vscmg_velocity_steering(c, beta, Om, u, w, p, o);
  const auto r0 = control::vscmg_velocity_steering(c, beta, Om, u, w, p);
  ASSERT_FALSE(r.singular);
  const double kappa = kappa_QWQt(c, beta, Om, p, r.wheel_weight, o);
  // |Q eta_p| = k J |sum (Omega_i - Omega_ref) g_i|
  const auto g = control::spin_directions(c, beta);
  Vec3 Qeta_p = Vec3::Zero();
  for (int i = 0; i < 4; ++i) Qeta_p += o.null_gain_1_s * p.spin_inertia_kgm2 * (Om[i] - 1000.0) * Vec3(g.col(i));
  const Vec3 Mn = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, r.null_gimbal_rates_rad_s, r.null_wheel_accel_rad_s2, Vec3::Zero());
  const double tol_n = 10 * kEps * kappa * Qeta_p.norm();
  EXPECT_LT(Mn.norm(), tol_n);
  // the null motion is not trivial: the wheels move by a good part of -k e
  EXPECT_GT(r.null_wheel_accel_rad_s2.norm(), 0.1 * o.null_gain_1_s * (Om - o.speed_reference_rad_s).norm());
  const Vec3 M = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, r.gimbal_rates_rad_s, r.wheel_accel_rad_s2, w);
  Vec3 H = Vec3::Zero();
  for (int i = 0; i < 4; ++i) H += p.spin_inertia_kgm2 * Om[i] * Vec3(g.col(i));
  EXPECT_LT((M - u).norm(), 10 * kEps * kappa * (u + w.cross(H)).norm() + tol_n);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.wheel_accel_rad_s2[i] - r.null_wheel_accel_rad_s2[i], r0.wheel_accel_rad_s2[i], 1e-12 * r0.wheel_accel_rad_s2.norm());
    EXPECT_NEAR(r.gimbal_rates_rad_s[i] - r.null_gimbal_rates_rad_s[i], r0.gimbal_rates_rad_s[i], 1e-12 * r0.gimbal_rates_rad_s.norm());
  }
  std::printf("null motion: kappa %.3e, |Q eta_n| %.3e N m (tolerance %.3e), |M - u| %.3e N m\n", kappa, Mn.norm(), tol_n, (M - u).norm());
}

// The decay rate at the pyramid at beta = 0, u = 0, w = 0 (h_i = (S cos a_i, S sin a_i, C), a_i = 45 + 90 i deg,
// g_i = (-sin a_i, cos a_i, 0), m_i = g_i x h_i = (C cos a_i, C sin a_i, -S); S, C of the skew angle).
// With e_i = Omega_i - Omega_ref: Q eta_p = k J_s sum e_i g_i = k J_s G e.
//  * e in the null space of G (e = (1, -1, 1, -1), (1, 1, 1, 1)): Q eta_p = 0, P eta_p = eta_p: Omega' = -k e
//    exactly and the gimbals stay at rest, so e(t) = e(0) exp(-k t) (checked by RK4 over 3/k to 1e-6 relative).
//  * e = eps (-1, -1, 1, 1): G e = 2 sqrt2 eps x, and the x row of Q W Q^T decouples (the Omega_i^2 of the gimbal
//    columns sum out of the xy and xz terms for this pattern): M_xx = J_s^2 (2 W_s + W_g C^2 sum Omega_i^2 / 2). So
//      Omega'_i = -lambda e_i,  lambda = k (1 - 2 W_s / (2 W_s + W_g C^2 sum Omega_i^2 / 2)),
//      beta'_i = -W_g J_s Omega_i C cos a_i (k J_s 2 sqrt2 eps) / M_xx,
//    exact (not linearised); checked to 1e-12 relative (kappa(Q W Q^T) eps = 2e-15 here).
TEST(VscmgNullMotionLaw, TheWheelSpeedErrorDecaysAtTheRateOfTheProjector) {
  const double skew = 0.95531661812450919, S = std::sin(skew), C = std::cos(skew);
  const CmgCluster c = control::pyramid_cluster(1.0, 10.0, skew);
  const double Js = 0.1, Oref = 10.0, k = 0.2, eps = 0.5;
  const VscmgSteeringParams p = params(Js, Js * Oref, 30.0, 0.0);  // mu = 0: W_s = W_s0
  const CmgVector beta = CmgVector::Zero(4);
  // the geometry the derivation assumes
  const auto g0 = control::spin_directions(c, beta);
  const auto A0 = control::torque_jacobian(c, beta);
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4 + i * kPi / 2;
    EXPECT_LT((Vec3(g0.col(i)) - Vec3(-std::sin(a), std::cos(a), 0)).norm(), 1e-15);
    EXPECT_LT((Vec3(A0.col(i)) - Vec3(C * std::cos(a), C * std::sin(a), -S)).norm(), 1e-15);
  }
  VscmgSteeringOptions o;
  o.null_gain_1_s = k;
  o.speed_reference_rad_s = CmgVector::Constant(4, Oref);
  // the range mode, instantaneous
  CmgVector e(4);
  e << -eps, -eps, eps, eps;
  const CmgVector Om = CmgVector::Constant(4, Oref) + e;
  const auto r = control::vscmg_velocity_steering(c, beta, Om, Vec3::Zero(), Vec3::Zero(), p, o);
  ASSERT_FALSE(r.singular);
  const double sumOm2 = Om.squaredNorm(), Ws = p.wheel_weight0, Wg = p.gimbal_weight;
  const double Mxx = Js * Js * (2 * Ws + Wg * C * C * sumOm2 / 2), lambda = k * (1 - 2 * Ws / (2 * Ws + Wg * C * C * sumOm2 / 2));
  EXPECT_GT(lambda, 0.3 * k);
  EXPECT_LT(lambda, 0.7 * k);  // a real share: the projector, not the bare -k e
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4 + i * kPi / 2;
    EXPECT_NEAR(r.wheel_accel_rad_s2[i], -lambda * e[i], 1e-12 * lambda * eps) << i;
    const double bd = -Wg * Js * Om[i] * C * std::cos(a) * (k * Js * 2 * std::sqrt(2.0) * eps) / Mxx;
    EXPECT_NEAR(r.gimbal_rates_rad_s[i], bd, 1e-12 * std::abs(bd)) << i;
  }
  std::printf("range mode: lambda/k = %.12f (closed form), measured %.12f\n", lambda / k, -r.wheel_accel_rad_s2[0] / (k * e[0]));
  // the null-space modes, over time (RK4 of the continuous law over 3/k)
  CmgVector b = CmgVector::Zero(4), W(4);
  W << 1.5, -0.5, 1.5, -0.5;  // (1, 1, 1, 1)/2 + (1, -1, 1, -1)
  CmgVector Ow = CmgVector::Constant(4, Oref) + W;
  auto f = [&](const CmgVector& bb, const CmgVector& oo, CmgVector& db, CmgVector& dO) {
    const auto q = control::vscmg_velocity_steering(c, bb, oo, Vec3::Zero(), Vec3::Zero(), p, o);
    db = q.gimbal_rates_rad_s;
    dO = q.wheel_accel_rad_s2;
  };
  const double dt = 0.01 / k, T = 3 / k;
  const int steps = static_cast<int>(std::lround(T / dt));
  // one classical RK4 step of (beta, Omega) under the law
  auto rk4_step = [&] {
    CmgVector k1b, k1o, k2b, k2o, k3b, k3o, k4b, k4o;
    f(b, Ow, k1b, k1o);
    f(b + 0.5 * dt * k1b, Ow + 0.5 * dt * k1o, k2b, k2o);
    f(b + 0.5 * dt * k2b, Ow + 0.5 * dt * k2o, k3b, k3o);
    f(b + dt * k3b, Ow + dt * k3o, k4b, k4o);
    b += dt / 6 * (k1b + 2 * k2b + 2 * k3b + k4b);
    Ow += dt / 6 * (k1o + 2 * k2o + 2 * k3o + k4o);
  };
  double max_beta = 0;
  for (int s = 0; s < steps; ++s) {
    rk4_step();
    max_beta = std::max(max_beta, b.cwiseAbs().maxCoeff());
  }
  const double decay = std::exp(-k * T);
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(Ow[i] - Oref, W[i] * decay, 1e-6 * std::abs(W[i]) * decay) << i;
    worst = std::max(worst, std::abs((Ow[i] - Oref) / (W[i] * decay) - 1));
  }
  EXPECT_LT(max_beta, 1e-12);
  std::printf("null-space modes after 3/k: worst relative error against exp(-k t) %.2e, max |beta| %.2e\n", worst, max_beta);
  // the range mode over time: the gimbals move (the geometry changes), but |e|^2 never grows
  // (u = 0: e^T Omega' = -(W_s/k) eta_p^T W^-1 P eta_p <= 0, W^-1 P being symmetric positive semi-definite) and
  // falls well below its start
  b.setZero();
  Ow = Om;
  double prev = e.squaredNorm();
  bool monotone = true;
  for (int s = 0; s < 3 * steps; ++s) {
    rk4_step();
    const double v = (Ow - o.speed_reference_rad_s).squaredNorm();
    monotone = monotone && v <= prev * (1 + 1e-14);
    prev = v;
  }
  EXPECT_TRUE(monotone);
  EXPECT_LT(std::sqrt(prev), 0.05 * e.norm());
  std::printf("range mode after 9/k: |e| %.3e of %.3e\n", std::sqrt(prev), e.norm());
}

// A failed unit leaves the law: unit 2 out (both columns) at a generic state of the pyramid: its gimbal rate and
// wheel acceleration are exactly 0, the three others (6 columns) realise u to 10 eps kappa(reduced Q W Q^T) |u|,
// delta is the det(D D^T)/h^6 of the three gimbal columns left (computed here from the model's Jacobian), the
// null motion leaves the failed wheel alone (its preferred rate 0) and still adds no torque. With every gimbal out
// the wheels alone act as a reaction-wheel array: at generic angles they realise u; at beta = 0 their spin axes
// are all horizontal (rank 2) and the law reports `singular` with zero rates.
TEST(VscmgFailuresLaw, AFailedUnitLeavesAndTheOthersRealiseTheTorque) {
  const CmgCluster c = control::pyramid_cluster(100.0, 0.2);
  const VscmgSteeringParams p = params(0.1, 100.0, 2.0, 10.0);
  CmgVector beta(4), Om(4);
  beta << 0.4, -0.3, 0.9, -1.2;
  Om << 1000.0, 990.0, 1010.0, 1005.0;
  const Vec3 u(5.0, 2.0, -4.0);
  VscmgSteeringOptions o;
  o.gimbal_out[2] = o.wheel_out[2] = true;
  o.null_gain_1_s = 0.3;
  o.speed_reference_rad_s = CmgVector::Constant(4, 1000.0);
  const auto r = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p, o);
  ASSERT_FALSE(r.singular);
  EXPECT_EQ(r.gimbal_rates_rad_s[2], 0.0);
  EXPECT_EQ(r.wheel_accel_rad_s2[2], 0.0);
  EXPECT_EQ(r.null_wheel_accel_rad_s2[2], 0.0);
  EXPECT_EQ(r.null_gimbal_rates_rad_s[2], 0.0);
  const double kappa = kappa_QWQt(c, beta, Om, p, r.wheel_weight, o);
  const Vec3 M = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, r.gimbal_rates_rad_s, r.wheel_accel_rad_s2, Vec3::Zero());
  EXPECT_LT((M - u).norm(), 10 * kEps * kappa * (u.norm() + 1.0));
  const auto A = control::torque_jacobian(c, beta);
  Eigen::Matrix3d D;
  for (int j = 0, i = 0; i < 4; ++i)
    if (i != 2) D.col(j++) = p.spin_inertia_kgm2 * Om[i] * Vec3(A.col(i));
  const double delta = (D * D.transpose()).determinant() / std::pow(p.h_bar_Nms, 6);
  EXPECT_NEAR(r.delta, delta, 1e-12 * delta);
  EXPECT_NEAR(r.wheel_weight, 2.0 * std::exp(-10.0 * delta), 1e-15);
  std::printf("unit 2 out: kappa %.3e, |M - u| %.3e N m, delta %.4f\n", kappa, (M - u).norm(), delta);
  // every gimbal out: the wheels alone
  VscmgSteeringOptions wheels;
  wheels.gimbal_out.fill(true);
  const auto rw = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p, wheels);
  ASSERT_FALSE(rw.singular);
  EXPECT_EQ(rw.gimbal_rates_rad_s.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(rw.delta, 0.0);
  const Vec3 Mw = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, rw.gimbal_rates_rad_s, rw.wheel_accel_rad_s2, Vec3::Zero());
  EXPECT_LT((Mw - u).norm(), 10 * kEps * kappa_QWQt(c, beta, Om, p, rw.wheel_weight, wheels) * u.norm());
  const auto rs = control::vscmg_velocity_steering(c, CmgVector::Zero(4), Om, u, Vec3::Zero(), p, wheels);
  EXPECT_TRUE(rs.singular);
  EXPECT_EQ(rs.wheel_accel_rad_s2.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(rs.gimbal_rates_rad_s.cwiseAbs().maxCoeff(), 0.0);
}

// With default options the 7-argument form is the 6-argument law, and bad options are named.
TEST(VscmgNullMotionLaw, DefaultOptionsAreThePlainLawAndBadOptionsAreNamed) {
  const CmgCluster c = control::pyramid_cluster(100.0, 0.2);
  const VscmgSteeringParams p = params(0.1, 100.0, 2.0, 10.0);
  CmgVector beta(4), Om = CmgVector::Constant(4, 1000.0);
  beta << 0.1, 0.2, 0.3, 0.4;
  const Vec3 u(1.0, 2.0, 3.0);
  const auto a = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p);
  const auto b = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p, VscmgSteeringOptions{});
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.gimbal_rates_rad_s[i], b.gimbal_rates_rad_s[i]);
    EXPECT_EQ(a.wheel_accel_rad_s2[i], b.wheel_accel_rad_s2[i]);
    EXPECT_EQ(b.null_wheel_accel_rad_s2[i], 0.0);
  }
  auto throws_naming = [&](const VscmgSteeringOptions& o, const std::string& what) {
    try {
      control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p, o);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  VscmgSteeringOptions o;
  o.null_gain_1_s = -1.0;
  throws_naming(o, "null_gain_1_s");
  o.null_gain_1_s = 0.1;  // no reference
  throws_naming(o, "speed_reference_rad_s");
  o.speed_reference_rad_s = CmgVector::Constant(4, std::nan(""));
  throws_naming(o, "speed_reference_rad_s");
}

}  // namespace
}  // namespace kosmodyn
