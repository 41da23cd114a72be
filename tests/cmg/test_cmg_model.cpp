// The single-gimbal CMG model, the double-gimbal option and the cluster presets (book §1.12, §5.2;
// digest reference/book_ch1.md §2.8 A11–A14, T3, §7.2 and reference/book_ch5.md §0, §1.1, §1.2, V3).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"

namespace {

using kosmodyn::math::Vec3;
using namespace kosmodyn::models::actuators;
using namespace kosmodyn::control;
constexpr double kPi = 3.14159265358979323846;

TEST(CmgModel, GyrodyneTorqueAtRateLimitIs209NmAgainstTheBooks200) {
  // book_ch1 §7.2 (derived): G delta' = 1000 * 12 pi/180 = 209.4 N m against the book's "200 N m".
  const CmgParams p = gyrodyne_preset();
  EXPECT_DOUBLE_EQ(p.momentum_Nms, 1000.0);
  EXPECT_NEAR(cmg_max_torque_Nm(p), 1000.0 * 12.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(cmg_max_torque_Nm(p), 209.4, 0.05);
  EXPECT_DOUBLE_EQ(p.rated_torque_Nm, 200.0);
  EXPECT_NEAR(cmg_max_torque_Nm(p) / p.rated_torque_Nm, 1.0472, 1e-4);  // the book rounds down by 4.7 %
  // book_ch1 §7.2: J_rotor = 1000 / (10 000 * 2 pi / 60) = 0.9549 kg m^2.
  EXPECT_NEAR(cmg_rotor_inertia_kgm2(p), 0.95493, 1e-5);
  // A14: Skylab's double-gimbal CMGs, 2500 N m s.
  EXPECT_DOUBLE_EQ(skylab_dgcmg_preset().momentum_Nms, 2500.0);
}

TEST(CmgModel, TorqueIsMinusTheMomentumRateMinusOmegaCrossG) {
  // book §5.2: M = -lambda x G - omega x G. Independent check: -dH/dt by a central difference of
  // G g(beta) along the gimbal, plus the gyroscopic term.
  CmgParams p = gyrodyne_preset();
  p.gimbal_axis_B = Vec3(1, 2, 2).normalized();
  p.spin_ref_B = p.gimbal_axis_B.cross(Vec3::UnitX()).normalized();
  validate(p);
  const double beta = 0.7, rate = 0.13, h = 1e-6;
  const Vec3 w(0.01, -0.02, 0.03);
  const Vec3 dH = (cmg_momentum_B(p, beta + h) - cmg_momentum_B(p, beta - h)) / (2 * h) * rate;
  const Vec3 expect = -dH - w.cross(cmg_momentum_B(p, beta));
  EXPECT_LT((cmg_body_torque_B(p, beta, rate, w) - expect).norm(), 1e-6);
  // The control term is G lambda m with m = -h x g, perpendicular to the rotor and the gimbal.
  const Vec3 m = cmg_torque_direction_B(p, beta);
  EXPECT_NEAR(m.dot(cmg_spin_direction_B(p, beta)), 0.0, 1e-15);
  EXPECT_NEAR(m.dot(p.gimbal_axis_B), 0.0, 1e-15);
  EXPECT_NEAR(m.norm(), 1.0, 1e-15);
  EXPECT_LT((cmg_body_torque_B(p, beta, rate, Vec3::Zero()) - p.momentum_Nms * rate * m).norm(), 1e-12);
}

TEST(CmgModel, GimbalLoadOfThePairIsMinusGOmegaSinBeta) {
  // book §5.8: with omega along Ox, M_Gz = -G omega sin(beta1) on gimbal 1 (h = +z, g_ref = +x).
  const CmgParams p = gyrodyne_preset();
  for (double b : {0.3, 1.2, 2.5, -0.8}) {
    const double w = 0.02;
    EXPECT_NEAR(cmg_gimbal_load_torque_Nm(p, b, Vec3(w, 0, 0)), -1000.0 * w * std::sin(b), 1e-12);
  }
}

TEST(CmgModel, RateLimitAndArgumentChecks) {
  const CmgParams p = gyrodyne_preset();
  EXPECT_DOUBLE_EQ(cmg_limit_gimbal_rate(p, 1.0), 12.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(cmg_limit_gimbal_rate(p, -1.0), -12.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(cmg_limit_gimbal_rate(p, 0.1), 0.1);
  EXPECT_THROW(cmg_limit_gimbal_rate(p, std::nan("")), std::invalid_argument);
  CmgParams bad = p;
  bad.spin_ref_B = Vec3(1, 0, 1).normalized();  // not perpendicular to h = z
  EXPECT_THROW(validate(bad), std::invalid_argument);
  bad = p;
  bad.momentum_Nms = -1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_THROW(cmg_rotor_inertia_kgm2(CmgParams{}), std::invalid_argument);
}

TEST(ScissoredPair, MomentumIsTwoGCosBetaT3) {
  // book_ch1 T3 / [E12.1]: each G_i at angle beta from Ox (g1 at +beta, g2 at -beta):
  // H_x = 2 G cos beta, 0 at beta = 90 deg and 2G at beta = 0 (saturation); omega_x = -2 (G/I) cos beta.
  const double G = 1000.0, I = 1e5;
  const CmgCluster c = pair_cluster(G, 0.2);
  for (double bdeg : {90.0, 60.0, 30.0, 0.0}) {
    const double b = bdeg * kPi / 180;
    CmgVector beta(2);
    beta << b, -b;
    const Vec3 H = cluster_momentum_B(c, beta);
    EXPECT_NEAR(H.x(), 2 * G * std::cos(b), 1e-9);
    EXPECT_NEAR(H.y(), 0.0, 1e-9);
    EXPECT_NEAR(H.z(), 0.0, 1e-12);
    EXPECT_NEAR(-H.x() / I, -2 * (G / I) * std::cos(b), 1e-15);  // body rate by conservation
    // dH_x/dt = -2 G sin(beta) beta' for rates (beta', -beta') (book_ch1 §2.8, derived).
    CmgVector rates(2);
    rates << 0.1, -0.1;
    EXPECT_NEAR(cluster_momentum_rate_B(c, beta, rates).x(), -2 * G * std::sin(b) * 0.1, 1e-9);
  }
  CmgVector b0(2);
  b0 << kPi / 2, -kPi / 2;
  EXPECT_LT(cluster_momentum_B(c, b0).norm(), 1e-12);  // antiparallel start: H = 0
  // General form (book_ch1 §2.8, derived): H = 2G cos((d1-d2)/2) [cos((d1+d2)/2), sin((d1+d2)/2)].
  CmgVector d(2);
  d << 1.1, -0.4;
  const Vec3 H = cluster_momentum_B(c, d);
  EXPECT_NEAR(H.x(), 2 * G * std::cos(0.75) * std::cos(0.35), 1e-9);
  EXPECT_NEAR(H.y(), 2 * G * std::cos(0.75) * std::sin(0.35), 1e-9);
}

TEST(CmgCluster, TwoPairGroupTwoTurnsTowardPlusZ) {
  // digest §0 / §6 item 38: g3, g4 = (cos beta, 0, sin beta), so h = -y.
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  CmgVector beta(4);
  beta << 0.3, 0.5, 0.7, 1.1;
  const auto g = spin_directions(c, beta);
  EXPECT_LT((Vec3(g.col(0)) - Vec3(std::cos(0.3), std::sin(0.3), 0)).norm(), 1e-15);
  EXPECT_LT((Vec3(g.col(2)) - Vec3(std::cos(0.7), 0, std::sin(0.7))).norm(), 1e-15);
  // (5.30) corrected: m4 = (z4, 0, -x4) (the book prints +x4).
  const auto A = torque_jacobian(c, beta);
  EXPECT_LT((Vec3(A.col(3)) - Vec3(std::sin(1.1), 0, -std::cos(1.1))).norm(), 1e-15);
  EXPECT_LT((Vec3(A.col(0)) - Vec3(std::sin(0.3), -std::cos(0.3), 0)).norm(), 1e-15);
}

TEST(CmgCluster, PresetGeometry) {
  // Octahedron = the 54.74 deg pyramid: gimbal axes the cube diagonals (digest §1.1).
  const CmgCluster oct = polyhedral_cluster(4, 1.0, 0.2), pyr = pyramid_cluster(1.0, 0.2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::acos(Vec3(pyr.gimbal_axes_B.col(i)).z()) * 180 / kPi, 54.7356, 1e-4);
    EXPECT_NEAR(std::abs(oct.gimbal_axes_B(0, i)), 1 / std::sqrt(3.0), 1e-15);
    EXPECT_LT((Vec3(oct.gimbal_axes_B.col(i)) - Vec3(pyr.gimbal_axes_B.col(i))).norm(), 1e-12);
  }
  CmgVector z4 = CmgVector::Zero(4);
  EXPECT_LT(normalised_momentum(pyr, z4).norm(), 1e-15);  // g_ref,i horizontal and summing to zero
  // Dodecahedron (Mir): one gimbal along Ox, five at arctan 2 = 63.435 deg from Ox, 72 deg apart.
  const CmgCluster dod = polyhedral_cluster(6, 1.0, 0.2);
  EXPECT_NEAR(dod.gimbal_axes_B(0, 0), 1.0, 1e-15);
  for (int i = 1; i < 6; ++i) EXPECT_NEAR(std::acos(dod.gimbal_axes_B(0, i)) * 180 / kPi, 63.4349, 1e-4);
  // Icosahedron: ten axes, no two parallel, every pair at 70.53 or 41.81 deg (dodecahedron vertices).
  const CmgCluster ico = polyhedral_cluster(10, 1.0, 0.2);
  ASSERT_EQ(ico.size(), 10);
  for (int i = 0; i < 10; ++i)
    for (int j = i + 1; j < 10; ++j) {
      const double c = std::abs(Vec3(ico.gimbal_axes_B.col(i)).dot(Vec3(ico.gimbal_axes_B.col(j))));
      EXPECT_TRUE(std::abs(c - 1.0 / 3.0) < 1e-12 || std::abs(c - std::sqrt(5.0) / 3.0) < 1e-12) << c;
    }
  for (const auto& name : named_cmg_cluster_names()) {
    const CmgCluster c = named_cmg_cluster(name, 1.0, 0.2);
    for (int i = 0; i < c.size(); ++i) EXPECT_NEAR(Vec3(c.gimbal_axes_B.col(i)).dot(Vec3(c.spin_refs_B.col(i))), 0.0, 1e-12);
  }
  EXPECT_THROW(named_cmg_cluster("cube", 1.0, 0.2), std::invalid_argument);
  EXPECT_THROW(polyhedral_cluster(5, 1.0, 0.2), std::invalid_argument);
  EXPECT_THROW(parallel_cluster(13, 1.0, 0.2), std::invalid_argument);
  EXPECT_THROW(pair_cluster(0.0, 0.2), std::invalid_argument);
}

TEST(CmgCluster, BodyPlusCmgMomentumConservedWithoutExternalTorque) {
  // issue 15: body + CMG momentum conserved to 1e-12 relative with no external torque. The body obeys
  // I w' + w x I w = M_cmg (M = -dH*/dt - w x H, (5.4)), the gimbals turn at prescribed rates; the
  // inertial momentum's magnitude |I w + H| is frame-independent and must stay constant.
  const CmgCluster c = pyramid_cluster(1000.0, 0.2);
  const Eigen::Matrix3d I = Eigen::Vector3d(2e4, 1.8e4, 1.2e4).asDiagonal();
  const Eigen::Matrix3d Ii = I.inverse();
  auto rates_at = [](double t) {
    CmgVector r(4);
    r << 0.1 * std::cos(0.3 * t), -0.08, 0.05 * std::sin(0.2 * t), 0.12;
    return r;
  };
  // State: w (3) and beta (4).
  Eigen::Matrix<double, 7, 1> s;
  s << 0.01, -0.02, 0.005, 0.1, -0.4, 0.7, 1.3;
  auto rhs = [&](double t, const Eigen::Matrix<double, 7, 1>& x) {
    const Vec3 w = x.head<3>();
    const CmgVector beta = x.tail<4>();
    const CmgVector r = rates_at(t);
    const Vec3 M = cluster_body_torque_B(c, beta, r, w);
    Eigen::Matrix<double, 7, 1> d;
    d.head<3>() = Ii * (M - w.cross(I * w));
    d.tail<4>() = r;
    return d;
  };
  auto L = [&](const Eigen::Matrix<double, 7, 1>& x) {
    const CmgVector beta = x.tail<4>();
    return (I * Vec3(x.head<3>()) + cluster_momentum_B(c, beta)).norm();
  };
  const double L0 = L(s), dt = 1e-3;
  double t = 0, worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const auto k1 = rhs(t, s), k2 = rhs(t + dt / 2, s + dt / 2 * k1), k3 = rhs(t + dt / 2, s + dt / 2 * k2),
               k4 = rhs(t + dt, s + dt * k3);
    s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
    worst = std::max(worst, std::abs(L(s) - L0) / L0);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CmgModel, GimbalInertiaKeepsTheTotalMomentumConserved) {
  // One gyrodyne with gimbal inertia on a rigid body, the gimbal driven with a varying rate: the
  // inertial momentum I w + G g + I_g beta' h keeps its magnitude (1e-12 relative).
  CmgParams p = gyrodyne_preset();
  p.gimbal_inertia_kgm2 = 50.0;
  p.gimbal_axis_B = Vec3(0, 1, 1).normalized();
  p.spin_ref_B = Vec3::UnitX();
  validate(p);
  const Eigen::Matrix3d I = Eigen::Vector3d(3e3, 2.5e3, 2e3).asDiagonal(), Ii = I.inverse();
  auto rate = [](double t) { return 0.2 * std::sin(0.5 * t); };
  auto accel = [](double t) { return 0.1 * std::cos(0.5 * t); };
  auto beta_of = [](double t) { return 0.4 * (1 - std::cos(0.5 * t)); };
  auto rhs = [&](double t, const Vec3& w) {
    const Vec3 M = cmg_body_torque_with_gimbal_inertia_B(p, beta_of(t), rate(t), accel(t), w);
    return Vec3(Ii * (M - w.cross(I * w)));
  };
  auto L = [&](double t, const Vec3& w) {
    return (I * w + cmg_momentum_B(p, beta_of(t)) + p.gimbal_inertia_kgm2 * rate(t) * p.gimbal_axis_B).norm();
  };
  Vec3 w(0.01, 0.0, -0.02);
  double t = 0, worst = 0;
  const double L0 = L(0, w), dt = 1e-3;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 k1 = rhs(t, w), k2 = rhs(t + dt / 2, w + dt / 2 * k1), k3 = rhs(t + dt / 2, w + dt / 2 * k2), k4 = rhs(t + dt, w + dt * k3);
    w += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
    worst = std::max(worst, std::abs(L(t, w) - L0) / L0);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CmgModel, RotorSpinUpAtTheTorqueLimitTakesJOmegaOverM) {
  // G28: from rest at the torque limit the gyrodyne rotor (J = 0.9549 kg m^2, 10 000 rpm) needs
  // J Omega / M_max; with M_max = 0.5 N m that is 1000/0.5 = 2000 s (G = J Omega = 1000 N m s).
  const CmgParams p = gyrodyne_preset();
  const double J = cmg_rotor_inertia_kgm2(p), ref = p.rotor_speed_rad_s, M = 0.5;
  double W = 0, t = 0;
  const double dt = 0.01;
  while (W < ref * (1 - 1e-9) && t < 5000) {
    W += dt * rotor_speed_loop_acceleration(J, W, ref, 1.0, M);
    t += dt;
  }
  // Saturated until the error is M/(J k) (2000 s - 1/k), then the linear tail e0 exp(-k t) down to 1e-9 ref
  // (k = 1/s); Euler with dt = 0.01 s shortens the tail by ~dt/2 per unit of k t.
  EXPECT_NEAR(t, 2000.0 - 1.0 + std::log(M / J / (1e-9 * ref)), 0.2);
  EXPECT_NEAR(J * W, 1000.0, 1e-5);
}

TEST(DoubleGimbalCmg, TorqueLockAndSteering) {
  const DgcmgParams p = skylab_dgcmg_preset();
  validate(p);
  const double a = 0.4, g = -0.3, ar = 0.05, gr = -0.07, h = 1e-6;
  const Vec3 w(0.001, 0.002, -0.003);
  const Vec3 dg = (dgcmg_spin_direction_B(p, a + h * ar, g + h * gr) - dgcmg_spin_direction_B(p, a - h * ar, g - h * gr)) / (2 * h);
  const Vec3 expect = -2500.0 * dg - w.cross(2500.0 * dgcmg_spin_direction_B(p, a, g));
  EXPECT_LT((dgcmg_body_torque_B(p, a, g, ar, gr, w) - expect).norm(), 1e-5);
  EXPECT_NEAR(dgcmg_lock_measure(p, 0.0, 0.0), 1.0, 1e-15);
  EXPECT_NEAR(dgcmg_lock_measure(p, 0.3, kPi / 2), 0.0, 1e-15);  // rotor along the outer axis: locked
  // Steering realises the part of u perpendicular to the rotor exactly.
  const Vec3 u(30, -20, 10);
  const Eigen::Vector2d r = dgcmg_steering_rates(p, a, g, u, w);
  const Vec3 M = dgcmg_body_torque_B(p, a, g, r[0], r[1], w);
  const Vec3 gv = dgcmg_spin_direction_B(p, a, g);
  const Vec3 target = u - (u + w.cross(2500.0 * gv)).dot(gv) * gv;
  EXPECT_LT((M - target).norm() / u.norm(), 1e-12);
  EXPECT_THROW(dgcmg_steering_rates(p, 0.3, kPi / 2, u, w), std::invalid_argument);
}

TEST(RotorSuspension, PrecessionAndNutationFrequenciesV3) {
  // digest V3: (5.1) with the corrected sign order; n = 10: 0.0990195 and 10.0990195; w1 w2 = 1, w2 - w1 = n.
  const auto f = rotor_suspension_frequencies(10.0);
  EXPECT_NEAR(f.precession, 0.0990195, 5e-8);
  EXPECT_NEAR(f.nutation, 10.0990195, 5e-8);
  EXPECT_NEAR(f.precession * f.nutation, 1.0, 1e-14);
  EXPECT_NEAR(f.nutation - f.precession, 10.0, 1e-14);
  const auto f0 = rotor_suspension_frequencies(0.0);  // no spin: one frequency rho1
  EXPECT_DOUBLE_EQ(f0.precession, 1.0);
  EXPECT_DOUBLE_EQ(f0.nutation, 1.0);
  // Both roots satisfy w^4 - (2 + n^2) w^2 + 1 = 0.
  for (double w : {f.precession, f.nutation}) EXPECT_NEAR(std::pow(w, 4) - 102 * w * w + 1, 0.0, 1e-9);
}

}  // namespace
