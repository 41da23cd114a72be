// CMG envelopes (momentum S, torque W, moment characteristics, singular surfaces) and the slew /
// sizing calculators (digest reference/book_ch5.md §1.3, §1.10–§1.15, V1, V2, V5, V9, V10).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_envelope.hpp"
#include "kosmodyn/control/cmg_sizing.hpp"
#include "kosmodyn/control/cmg_steering.hpp"

namespace {

using kosmodyn::math::Vec3;
using namespace kosmodyn::control;
constexpr double kPi = 3.14159265358979323846;

TEST(CmgEnvelope, SquareSystemCapacitiesV1) {
  // digest V1 [book §5.1, §5.6.1]: H_x max = 4G, H_y max = H_z max = 2G, chi_min = 0,5, chi_max = 1.
  const CmgCluster c = two_pair_cluster(1000.0, 0.2);
  EXPECT_NEAR(cmg_support_function(c, Vec3::UnitX()), 4000.0, 1e-9);
  EXPECT_NEAR(cmg_support_function(c, Vec3::UnitY()), 2000.0, 1e-9);
  EXPECT_NEAR(cmg_support_function(c, Vec3::UnitZ()), 2000.0, 1e-9);
  const CapacityRange r = cmg_capacity_range(c);
  EXPECT_NEAR(r.min_Nms / 4000.0, 0.5, 1e-6);
  EXPECT_NEAR(r.max_Nms / 4000.0, 1.0, 1e-9);
  // Body rates: omega_x = 4G/J_x etc. follow by conservation from these capacities.
}

TEST(CmgEnvelope, PolyhedralCapacitiesV1) {
  // Dodecahedron (Mir) [book §5.1]: "along Ox 4,47G, along Oy and Oz 4,75G"; chi_x = 0,745, chi_y = 0,79.
  // [derived]: H_x = 2 sqrt5 G = 4.4721G, perpendicular range 4.7497-4.7528G, global 4.477-4.768G.
  const CmgCluster d = polyhedral_cluster(6, 1.0, 0.2);
  EXPECT_NEAR(cmg_support_function(d, Vec3::UnitX()), 2 * std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(cmg_support_function(d, Vec3::UnitX()), 4.47, 5e-3);
  EXPECT_NEAR(cmg_chi(d, Vec3::UnitX()), 0.745, 5e-4);
  for (const Vec3& r : {Vec3(Vec3::UnitY()), Vec3(Vec3::UnitZ())}) {
    EXPECT_NEAR(cmg_support_function(d, r), 4.75, 5e-3);
    EXPECT_NEAR(cmg_chi(d, r), 0.79, 5e-3);  // the book's two digits (4.7528/6 = 0.7921)
  }
  double lo = 1e9, hi = 0;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2 * kPi * k / 3600;
    const double s = cmg_support_function(d, Vec3(0, std::cos(a), std::sin(a)));
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  EXPECT_NEAR(lo, 4.7497, 1e-4);
  EXPECT_NEAR(hi, 4.7528, 1e-4);
  const CapacityRange rd = cmg_capacity_range(d);
  EXPECT_NEAR(rd.min_Nms, 4.472, 5e-3);  // the digest's global "4.477" vs the exact 2 sqrt5 = 4.4721 along a gimbal axis
  EXPECT_LE(rd.min_Nms, 2 * std::sqrt(5.0) + 1e-12);
  EXPECT_NEAR(rd.max_Nms, 4.768, 1e-3);
  // Octahedron = pyramid [derived]: 2 sqrt2 G = 2.828G along a gimbal axis, 4 sqrt(2/3) G = 3.266G on the axis.
  const CmgCluster o = polyhedral_cluster(4, 1.0, 0.2);
  const CapacityRange ro = cmg_capacity_range(o);
  EXPECT_NEAR(ro.min_Nms, 2 * std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(ro.max_Nms, 4 * std::sqrt(2.0 / 3), 1e-8);
  EXPECT_NEAR(cmg_support_function(o, Vec3(1, 1, 1)), 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(cmg_support_function(o, Vec3::UnitZ()), 4 * std::sqrt(2.0 / 3), 1e-12);
  // Icosahedron [derived]: 7.657G (along a gimbal axis) to 7.947G.
  const CmgCluster i = polyhedral_cluster(10, 1.0, 0.2);
  const CapacityRange ri = cmg_capacity_range(i);
  EXPECT_NEAR(ri.min_Nms, 7.657, 1e-3);
  EXPECT_NEAR(cmg_support_function(i, Vec3(i.gimbal_axes_B.col(0))), 7.657, 1e-3);
  EXPECT_NEAR(ri.max_Nms, 7.947, 1e-3);
}

TEST(CmgEnvelope, TwoPairSurfaceClosedForm) {
  // digest §1.10 / V1: S = disc(Oxy, 2) + disc(Oxz, 2); the curved part |x| = (4-y^2)^1/2 + (4-z^2)^1/2
  // satisfies the book's x^2 + y^2 + z^2 - 2[(4 - y^2)(4 - z^2)]^1/2 - 8 = 0. The farthest point of S
  // along r (each group's momentum 2 along its in-plane projection of r) lies on it, at the support value.
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  for (const Vec3& r0 : {Vec3(1, 0.3, -0.5), Vec3(2, -1, 0.4), Vec3(1, 0.1, 0.1)}) {
    const Vec3 r = r0.normalized();
    const Vec3 p = 2 * Vec3(r.x(), r.y(), 0).normalized() + 2 * Vec3(r.x(), 0, r.z()).normalized();
    EXPECT_NEAR(r.dot(p), cmg_support_function(c, r), 1e-12);
    EXPECT_NEAR(two_pair_envelope_residual(p.x(), p.y(), p.z()), 0.0, 1e-12);
    EXPECT_NEAR(two_pair_envelope_x(p.y(), p.z()), p.x(), 1e-12);
    EXPECT_GE(p.x() * p.x() + p.z() * p.z(), 4.0);  // both side conditions (digest §6 item 9)
    EXPECT_GE(p.x() * p.x() + p.y() * p.y(), 4.0);
    // The configuration with g_i along those projections is saturated (external singular).
    const double b = std::atan2(p.y(), p.x()), bz = std::atan2(p.z(), p.x());
    CmgVector beta(4);
    beta << b, b, bz, bz;
    EXPECT_EQ(classify_singularity(c, beta).kind, CmgSingularity::External);
    // The margin is measured along H's own direction, which is not the boundary normal r here: it is
    // small and positive, not 0 (documented: a sufficient, not a necessary, saturation test).
    EXPECT_GT(saturation_margin(c, beta), 0.0);
    EXPECT_LT(saturation_margin(c, beta), 0.01);
  }
  CmgVector bx = CmgVector::Zero(4);  // every rotor along +x: H = 4G x, on the boundary along its own direction
  EXPECT_NEAR(saturation_margin(c, bx), 0.0, 1e-15);
  EXPECT_EQ(classify_singularity(c, bx).kind, CmgSingularity::External);
  EXPECT_NEAR(two_pair_envelope_x(0, 0), 4.0, 1e-15);
}

TEST(CmgEnvelope, SingularSurfacesAndClassification) {
  // Pyramid: the envelope patterns (all +) have |H| = support; internal patterns are inside S and every
  // point is a singular configuration (sigma_min = 0), classified Internal / External.
  const CmgCluster c = pyramid_cluster(1.0, 0.2);
  const auto pts = singular_surface_points(c, 200);
  EXPECT_EQ(pts.size(), 200u * 8u);
  int checked = 0;
  for (std::size_t k = 0; k < pts.size(); k += 37) {
    const auto& p = pts[k];
    const double s = cmg_support_function(c, p.direction_B);
    if (p.external) {
      EXPECT_NEAR(p.direction_B.dot(p.H_normalised), s, 1e-12);
    } else {
      EXPECT_LT(p.direction_B.dot(p.H_normalised), s - 1e-9);
    }
    // rebuild the configuration and check that it is singular with u as the singular direction
    CmgVector beta(4);
    for (int i = 0; i < 4; ++i) {
      const Vec3 h = c.gimbal_axes_B.col(i), r = c.spin_refs_B.col(i);
      const int e = (i > 0 && ((p.pattern >> i) & 1)) ? -1 : 1;
      const Vec3 g = e * (p.direction_B - h.dot(p.direction_B) * h).normalized();
      beta[i] = std::atan2(g.dot(h.cross(r)), g.dot(r));
    }
    EXPECT_LT((normalised_momentum(c, beta) - p.H_normalised).norm(), 1e-12);
    const auto cls = classify_singularity(c, beta);
    EXPECT_EQ(cls.kind, p.external ? CmgSingularity::External : CmgSingularity::Internal);
    ++checked;
  }
  EXPECT_GT(checked, 30);
  CmgVector b0 = CmgVector::Zero(4);
  EXPECT_EQ(classify_singularity(c, b0).kind, CmgSingularity::None);
  EXPECT_NEAR(saturation_margin(c, b0), 1.0, 1e-15);
}

TEST(CmgEnvelope, TorqueEnvelopeAndMomentCharacteristicsV5) {
  // W of the pyramid at beta = 0: the zonotope volume equals 8 (G lambda*)^3 sum |det| (digest §1.11).
  const CmgCluster c = pyramid_cluster(10.0, 0.2);
  const CmgVector b = CmgVector::Zero(4);
  const Envelope W = cmg_torque_envelope(c, b);
  const double Gl = 10.0 * 0.2;
  EXPECT_NEAR(W.volume, std::pow(Gl, 3) * singularity_measures(torque_jacobian(c, b)).w_volume, 1e-9);
  EXPECT_LE(W.faces.size(), 12u);  // at most 2 C(n, 2) faces, all rhombi
  for (const Vec3& r : {Vec3(Vec3::UnitX()), Vec3(Vec3(1, 2, -1).normalized())})
    EXPECT_NEAR(cmg_max_torque_along(c, b, r), support(W, r), 1e-9);
  // The pair, symmetric motion (book §5.6.3): (M_x/(G lambda*))^2 + (H_x/G)^2 = 4; max 2 at H = 0, 0 at 2G.
  EXPECT_DOUBLE_EQ(pair_moment_characteristic(0.0), 2.0);
  EXPECT_DOUBLE_EQ(pair_moment_characteristic(2.0), 0.0);
  const CmgCluster p = pair_cluster(1.0, 1.0);
  for (double b1 : {0.3, 0.9, 1.4}) {
    CmgVector bb(2);
    bb << b1, -b1;
    // the symmetric rates (lambda*, -lambda*) give M_x = 2 sin(b1) lambda*: on the circle
    CmgVector rr(2);
    rr << -1.0, 1.0;
    const double Mx = cluster_body_torque_B(p, bb, rr, Vec3::Zero()).x();
    EXPECT_NEAR(std::abs(Mx), pair_moment_characteristic(2 * std::cos(b1)), 1e-12);
  }
  // Three CMGs along g_j (book §5.7.2): m(g) = lambda*[4 - (g - 1)^2]^1/2; lambda* = 0,2: 0.3464, 0.4000, 0.3464, 0.
  const double vals[] = {0.3464, 0.4000, 0.3464, 0.0};
  for (int g = 0; g <= 3; ++g) EXPECT_NEAR(0.2 * three_parallel_characteristic_along_gj(g), vals[g], 5e-5);
  // ... which is the W support along g at the symmetric state with the middle vector along g.
  const CmgCluster t = parallel_cluster(3, 1.0, 0.2);
  for (double g : {0.5, 1.5, 2.5}) {
    const double th = std::acos((g - 1) / 2);  // 1 + 2 cos th = g
    CmgVector bb(3);
    bb << -th, 0.0, th;
    EXPECT_NEAR(cmg_max_torque_along(t, bb, Vec3::UnitX()), 0.2 * three_parallel_characteristic_along_gj(g), 1e-12);
  }
}

TEST(CmgSizing, FourCmgMomentCharacteristicV10) {
  // digest V10 [book §5.9]: arcs meet at x = 4 sin^2 a, m_x = 2 sin 2a: (2, 2), (1, 1.732), (3, 1.732).
  const double as[] = {45, 30, 60}, xs[] = {2, 1, 3}, ms[] = {2, 1.7320508, 1.7320508};
  for (int k = 0; k < 3; ++k) {
    const double a = as[k] * kPi / 180;
    EXPECT_NEAR(4 * std::pow(std::sin(a), 2), xs[k], 1e-12);
    EXPECT_NEAR(four_cmg_moment_characteristic(xs[k], a), ms[k], 5e-7);
    EXPECT_NEAR(four_cmg_moment_characteristic(xs[k] - 1e-9, a), ms[k], 1e-6);
    EXPECT_NEAR(four_cmg_moment_characteristic(xs[k] + 1e-9, a), ms[k], 1e-6);
  }
  // (5.47)/(5.48): the corrected "+" makes H_x' the derivative of H_x and puts (x, m_x) on the circles.
  const double G = 1.0, a = 0.6, l = 0.2;
  for (double t : {0.5, 1.5, 2.9, 5.0, 9.0, 14.0}) {
    const double h = 1e-6;
    const double d = (four_cmg_momentum_x(G, a, l, t + h) - four_cmg_momentum_x(G, a, l, t - h)) / (2 * h);
    EXPECT_NEAR(four_cmg_momentum_rate_x(G, a, l, t), d, 1e-8);
    const double x = four_cmg_momentum_x(G, a, l, t), m = four_cmg_momentum_rate_x(G, a, l, t) / l;
    if (l * t < kPi - a) {
      EXPECT_NEAR(m, four_cmg_moment_characteristic(x, a), 1e-10);
    }
  }
  EXPECT_DOUBLE_EQ(four_cmg_momentum_x(1000.0, a, l, 100.0), 4000.0);  // 4G (the book prints "4g")
}

TEST(CmgSizing, FourCmgSpinUpAndSizingTableV10) {
  // Spin-up angle in units of omega/lambda: 4.0000, 5.5585, 5.9700, 6.1888, 6.2832 at 90, 60, 45, 30, 0 deg.
  const double ad[] = {90, 60, 45, 30, 0}, acc[] = {4.0000, 5.5585, 5.9700, 6.1888, 6.2832};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(four_cmg_spinup_total_angle(1.0, ad[k] * kPi / 180, 1.0), acc[k], 5e-5);
  // (constructed) a = 45 deg, lambda = 0.2, omega = 0.01, t = (pi - a)/lambda + 5 s: phi = 0.498501 (corrected
  // (5.51)), simulated 0.498504 in the digest; rate 0.04 = 4 omega.
  const double a = kPi / 4, l = 0.2, w = 0.01, t = (kPi - a) / l + 5;
  EXPECT_NEAR(four_cmg_spinup_angle(w, a, l, t), 0.498501, 5e-7);
  EXPECT_NEAR(four_cmg_spinup_rate(w, a, l, t), 0.04, 1e-15);
  // Independent check: integrate phi' = -H_x/I of the gimbal program 2 (beta1,2 = +-(a + lt) to +-pi,
  // beta3,4 = +-(pi - a + lt) to +-pi) with RK4.
  auto Hx = [&](double s) {
    const double b1 = std::min(a + l * s, kPi), b3 = std::min(kPi - a + l * s, kPi);
    return 2 * std::cos(b1) + 2 * std::cos(b3);  // normalised: H_x/G
  };
  double phi = 0, s = 0;
  const double dt = 1e-3;
  while (s < t - 1e-12) {
    const double h = std::min(dt, t - s);
    const double k1 = -w * Hx(s), k2 = -w * Hx(s + h / 2), k4 = -w * Hx(s + h);
    phi += h / 6 * (k1 + 4 * k2 + k4);
    s += h;
  }
  EXPECT_NEAR(phi, four_cmg_spinup_angle(w, a, l, t), 1e-8);
  for (double tt : {1.0, 3.0, 8.0, 12.0}) {  // the corrected first branch and the others against quadrature
    double p = 0, q = 0;
    while (q < tt - 1e-12) {
      const double h = std::min(dt, tt - q);
      p += h / 6 * (-w * Hx(q) - 4 * w * Hx(q + h / 2) - w * Hx(q + h));
      q += h;
    }
    EXPECT_NEAR(p, four_cmg_spinup_angle(w, a, l, tt), 1e-8) << tt;
  }
  // Sizing (5.53), phi_n = 1 rad: required omega = G/I (digest V10 table).
  const double table[5][3] = {{0.0046047, 0.0143132, 0.0510548},
                              {0.0047212, 0.0165274, 0.0589530},
                              {0.0048673, 0.0202419, 0.0722024},
                              {0.0050718, 0.0286142, 0.1021096},
                              {0.0056444, 0.1414126, 0.6075493}};
  const double Ts[3] = {60, 60, 20}, ls[3] = {0.2, 0.02, 0.05};
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(four_cmg_required_omega(1.0, Ts[j], ls[j], ad[k] * kPi / 180), table[k][j], 6e-8) << k << " " << j;
  // Lower bound as lambda -> infinity: (1/4) phi_n / T = 0.0041667 for T = 60 s.
  EXPECT_NEAR(four_cmg_min_momentum(1.0, 1.0, 60.0), 0.0041667, 5e-8);
  EXPECT_GT(four_cmg_required_omega(1.0, 60.0, 1e4, kPi / 4), 0.0041667 - 1e-7);
  EXPECT_NEAR(four_cmg_required_omega(1.0, 60.0, 1e4, kPi / 4), 0.25 / 60, 1e-5);
  // Admissible region (G24): just above the boundary G = I omega it fits, just below it does not.
  const double I = 1e5, Greq = I * four_cmg_required_omega(1.0, 60.0, 0.2, kPi / 4);
  EXPECT_TRUE(four_cmg_admissible(Greq * 1.001, 0.2, I, 1.0, 60.0, kPi / 4));
  EXPECT_FALSE(four_cmg_admissible(Greq * 0.999, 0.2, I, 1.0, 60.0, kPi / 4));
}

TEST(CmgSizing, PairSlewV9) {
  // digest V9 (constructed): G = 1000, I = 1e5, lambda* = 0.2, phi_n = 1: t1 = 7.853982 s, coast rate
  // 0.02 rad/s, t_n = 55.707963 s, full-rate minimum angle 0.2 rad; T = |A| = 20 J, ratio 2.
  const double G = 1000, I = 1e5, l = 0.2;
  const PairSlewPlan p = pair_slew_plan(G, I, l, 1.0);
  EXPECT_TRUE(p.full_rate);
  EXPECT_NEAR(p.t1_s, 7.853982, 5e-7);
  EXPECT_NEAR(p.coast_rate_rad_s, 0.02, 1e-15);
  EXPECT_NEAR(p.tn_s, 55.707963, 5e-7);
  EXPECT_NEAR(p.min_full_rate_angle_rad, 0.2, 1e-15);
  EXPECT_NEAR(pair_slew_angle(p, G, I, l, p.tn_s), 1.0, 1e-12);
  // Simulate the bang-coast-bang gimbal profile: beta1' = +lambda, 0, -lambda; phi' = -2 (G/I) cos beta1.
  auto rate = [&](double t) { return t < p.t1_s ? l : (t < p.tn_s - p.t1_s ? 0.0 : -l); };
  double beta = kPi / 2, phi = 0, t = 0;
  const double dt = 1e-3;
  while (t < p.tn_s - 1e-12) {
    const double h = std::min(dt, p.tn_s - t);
    // RK4 on (beta, phi) (beta is exact for the piecewise-constant rate, so RK4 reduces to Simpson for
    // phi); steps are split at the switch times
    const double tsw[2] = {p.t1_s, p.tn_s - p.t1_s};
    double hh = h;
    for (double s : tsw)
      if (t < s && t + hh > s) hh = s - t;
    const double r = rate(t + hh / 2);
    auto f = [&](double b) { return -2 * (G / I) * std::cos(b); };
    const double k1 = f(beta), k2 = f(beta + r * hh / 2), k4 = f(beta + r * hh);
    phi += hh / 6 * (k1 + 4 * k2 + k4);
    beta += r * hh;
    t += hh;
    if (std::abs(t - 20.0) < 5e-4) {
      EXPECT_NEAR(phi, pair_slew_angle(p, G, I, l, t), 1e-9);
    }
  }
  EXPECT_NEAR(phi, 1.0, 1e-6);  // the digest's simulation: 1.000001
  EXPECT_NEAR(beta, kPi / 2, 1e-10);
  // Energy: beta_n = arccos(-I omega_n/(2G)) = pi; T = 20 J, |A| = 20 J, n = 2 (book §5.8).
  const double bn = pair_gimbal_angle_for_rate(G, I, 0.02);
  EXPECT_NEAR(bn, kPi, 1e-7);
  const SlewEnergy e = pair_slew_energy(G, I, bn);
  EXPECT_NEAR(e.kinetic_J, 0.5 * I * 0.02 * 0.02, 1e-9);
  EXPECT_NEAR(e.kinetic_J, 20.0, 1e-9);
  // |A| by quadrature of 2 int_{pi/2}^{beta_n} M_Gz d beta1, M_Gz = (G^2/I) sin 2 beta1 (independent of the formula)
  double A = 0;
  const int N = 2000;
  for (int k = 0; k < N; ++k) {
    const double b0 = kPi / 2 + (bn - kPi / 2) * k / N, b1 = kPi / 2 + (bn - kPi / 2) * (k + 1) / N;
    auto m = [&](double b) { return (G * G / I) * std::sin(2 * b); };
    A += 2 * (b1 - b0) / 6 * (m(b0) + 4 * m(0.5 * (b0 + b1)) + m(b1));
  }
  EXPECT_NEAR(std::abs(A), e.drive_work_J, 1e-9);
  EXPECT_NEAR(e.ratio, 2.0, 1e-15);
  EXPECT_NEAR(wheel_energy_ratio(I, 1.0), 1.0 + 1e5, 1e-9);
  EXPECT_NEAR(pair_body_rate(G, I, bn), 0.02, 1e-12);  // omega = -2 (G/I) cos beta_n (5.46)
  // Short slew (no coast): phi_n = 0.1 < 0.2 rad.
  const PairSlewPlan s = pair_slew_plan(G, I, l, 0.1);
  EXPECT_FALSE(s.full_rate);
  EXPECT_NEAR(pair_slew_angle(s, G, I, l, s.tn_s), 0.1, 1e-12);
  EXPECT_NEAR(s.tn_s, 2 * std::acos(1 - I * l * 0.1 / (4 * G)) / l, 1e-12);
  EXPECT_THROW(pair_slew_plan(G, I, 0.0, 1.0), std::invalid_argument);
}

TEST(CmgSizing, TorqueAmplificationV2) {
  // digest V2 (constructed): G = 1000, J = 1e5, I_d = 0.01: nu_lo = 0.009999999 ~ G/J, nu_hi = 100000.01
  // ~ G/I_d, k_M = 1 at both edges, k_M -> infinity at nu0 = G/(J I_d)^1/2 = 31.62 rad/s.
  const double G = 1000, J = 1e5, Id = 0.01;
  const AmplificationBand b = torque_amplification_band(G, J, Id);
  EXPECT_NEAR(b.lower_rad_s, 0.009999999, 1e-11);
  EXPECT_NEAR(b.upper_rad_s, 100000.01, 1e-6);
  EXPECT_NEAR(b.resonance_rad_s, 31.6228, 5e-5);
  EXPECT_NEAR(torque_amplification(G, J, Id, b.lower_rad_s), 1.0, 1e-9);
  EXPECT_NEAR(torque_amplification(G, J, Id, b.upper_rad_s), 1.0, 1e-9);
  EXPECT_GT(torque_amplification(G, J, Id, 31.6), 1e3);
  EXPECT_LT(torque_amplification(G, J, Id, 1e-3), 1.0);  // outside the band: attenuation
  EXPECT_NEAR(b.lower_rad_s * b.upper_rad_s, G * G / (J * Id), 1e-6);  // product G^2/(J I_d)
  EXPECT_NEAR(b.upper_rad_s - b.lower_rad_s, G / Id, 1e-6);
}

}  // namespace
