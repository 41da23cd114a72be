// Table 1's nominal program against an independent integration of the planar equations.
// The reference is written here from the digest's corrected equations (paper.md §11: A q'' = B,
// Q of (8), the brake (10), the hub torque (11), the relay thrust (9)), apart from
// models/tether_planar and sim/planar_deployment_system: a fixed-step classical RK4 with the
// arcs' ends t1, t2 on the grid, the arrest at t2 conserving p_theta and p_theta_t (digest
// §10.2), the locked arc from the lower 2x2 block, and t_end at the first theta_t' = omega_end
// (digest §10.4) by cubic Hermite interpolation inside the step. Its error is measured by step
// halving in the test, and the tolerance is stated from that, not from the paper's rounding
// (Table 1 gives tau_3 = 170, i.e. t_end to +-5 s, and "1 km tethers").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/planar_deployment_system.hpp"

using namespace kosmodyn;

namespace {
struct Table1 {  // paper Table 1 (digest §3)
  double J = 320, m = 20, r = 2, F0 = 2, phi = 3.14159265358979323846 / 3, k_v = 0.202, k_theta = -100;
  double w0 = 0.1, w_end = 0.1, V_r = 0.1, t1 = 200, t2 = 600;
};
using State = std::array<double, 6>;  // l, theta, theta_t, l', theta', theta_t'

struct Reference {
  double l_t2 = 0, l_dot_t2 = 0, spin_t2 = 0, t_end = 0;
};

// q'' of the corrected planar equations (digest §11); locked: l' = l'' = 0 and the 2x2 block.
State rhs(const Table1& p, const State& x, double F, bool locked) {
  const double l = x[0], th = x[1], tt = x[2], ld = locked ? 0.0 : x[3], thd = x[4], ttd = x[5];
  const double d = th - tt, s = std::sin(d), c = std::cos(d), r = p.r, m = p.m;
  const double Fc = p.m * (l + r) * (thd + ttd) * (thd + ttd) / 4.0 + p.k_v * ld;  // (10)
  const double M = p.k_theta * (thd - ttd);                                         // (11)
  const double Ql = 3.0 * (F * std::cos(p.phi) - Fc);
  const double Qth = 3.0 * F * r * std::sin(p.phi - d) + M;
  const double Qtt = 3.0 * F * l * std::sin(p.phi);
  Eigen::Vector3d B((Ql + 3 * m * (r * thd * thd * c + l * ttd * ttd)) / (3 * m),
                    (Qth - 3 * m * ttd * (2 * r * ld * c + l * r * ttd * s)) / (3 * m),
                    (Qtt - 3 * m * l * (2 * ld * ttd - r * thd * thd * s)) / (3 * m));
  Eigen::Vector3d qdd;
  if (!locked) {
    Eigen::Matrix3d A;
    A << 1, -r * s, 0, -r * s, r * r + p.J / (3 * m), l * r * c, 0, l * r * c, l * l;
    qdd = A.partialPivLu().solve(B);
  } else {
    Eigen::Matrix2d A;
    A << r * r + p.J / (3 * m), l * r * c, l * r * c, l * l;
    const Eigen::Vector2d a = A.inverse() * B.tail<2>();
    qdd << 0.0, a[0], a[1];
  }
  return {ld, thd, ttd, qdd[0], qdd[1], qdd[2]};
}

State rk4(const Table1& p, const State& x, double h, double F, bool locked) {
  auto add = [](const State& a, const State& b, double k) {
    State o;
    for (int i = 0; i < 6; ++i) o[i] = a[i] + k * b[i];
    return o;
  };
  const State k1 = rhs(p, x, F, locked), k2 = rhs(p, add(x, k1, h / 2), F, locked);
  const State k3 = rhs(p, add(x, k2, h / 2), F, locked), k4 = rhs(p, add(x, k3, h), F, locked);
  State o;
  for (int i = 0; i < 6; ++i) o[i] = x[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return o;
}

Reference integrate(const Table1& p, double l0, double h) {
  State x{l0, 0.0, 0.0, p.V_r, p.w0, p.w0};
  Reference ref;
  const long n1 = std::lround(p.t1 / h), n2 = std::lround(p.t2 / h);
  // The first seconds at l ~ 1 cm are fast (det A = J l^2 / 3m): 1/100 of the step up to 10 s.
  for (long j = 0; j < 100 * std::lround(10.0 / h); ++j) x = rk4(p, x, h / 100.0, p.F0, false);
  long i = std::lround(10.0 / h);
  for (; i < n1; ++i) x = rk4(p, x, h, p.F0, false);
  for (; i < n2; ++i) x = rk4(p, x, h, 0.0, false);
  ref.l_t2 = x[0];
  ref.l_dot_t2 = x[3];
  // Arrest at t2: l' -> 0 with p_theta = J th' + 3m (r^2 th' - r l' s + r l c tt') and
  // p_theta_t = 3m (l^2 tt' + r l c th') conserved (the reel's impulse acts along l only).
  {
    const double l = x[0], d = x[1] - x[2], s = std::sin(d), c = std::cos(d), r = p.r, m = p.m;
    const double p_th = p.J * x[4] + 3 * m * (r * r * x[4] - r * x[3] * s + r * l * c * x[5]);
    const double p_tt = 3 * m * (l * l * x[5] + r * l * c * x[4]);
    Eigen::Matrix2d K;
    K << p.J + 3 * m * r * r, 3 * m * r * l * c, 3 * m * r * l * c, 3 * m * l * l;
    const Eigen::Vector2d w = K.inverse() * Eigen::Vector2d(p_th, p_tt);
    x[3] = 0.0;
    x[4] = w[0];
    x[5] = w[1];
  }
  ref.spin_t2 = x[5];
  double t = p.t2;
  for (int guard = 0; guard < 10'000'000; ++guard) {
    const State y = rk4(p, x, h, p.F0, true);
    if (y[5] >= p.w_end) {
      // Cubic Hermite of theta_t' on [t, t + h] with slopes theta_t'' at both ends; root by bisection.
      const double f0 = x[5] - p.w_end, f1 = y[5] - p.w_end;
      const double s0 = rhs(p, x, p.F0, true)[5] * h, s1 = rhs(p, y, p.F0, true)[5] * h;
      auto H = [&](double u) {
        const double u2 = u * u, u3 = u2 * u;
        return (2 * u3 - 3 * u2 + 1) * f0 + (u3 - 2 * u2 + u) * s0 + (-2 * u3 + 3 * u2) * f1 + (u3 - u2) * s1;
      };
      double a = 0, b = 1;
      for (int it = 0; it < 60; ++it) (H(0.5 * (a + b)) < 0 ? a : b) = 0.5 * (a + b);
      ref.t_end = t + 0.5 * (a + b) * h;
      return ref;
    }
    x = y;
    t += h;
  }
  return ref;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
}  // namespace

TEST(PlanarIndependent, Table1ProgramMatchesAnIndependentRk4Integration) {
  const Table1 p;
  for (const double l0 : {0.2, 0.01}) {  // fig3's l0 and the spatial cases' (digest §10.1)
    const Reference a = integrate(p, l0, 0.05), b = integrate(p, l0, 0.025);
    // RK4 is 4th order: the error of b is about |b - a| / 15.
    const double el = std::abs(b.l_t2 - a.l_t2) / 15.0, et = std::abs(b.t_end - a.t_end) / 15.0;
    sim::PlanarDeploymentConfig c;  // defaults: paper Table 1
    c.initial.l0_m = l0;
    c.program.hub_gain_kgm2ps = p.k_theta;
    c.targets.l_end_tolerance_m = 1.0;
    const auto r = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
    ASSERT_TRUE(r.completed) << r.failure;
    RecordProperty("l0_" + sci(l0) + "_l_t2_m", sci(r.end_of_braking_length_m) + " ref " + sci(b.l_t2));
    RecordProperty("l0_" + sci(l0) + "_t_end_s", sci(r.t_end_s) + " ref " + sci(b.t_end));
    std::printf("l0 %.2f: l(t2) %.10f ref %.10f (rk4 err %.1e); l'(t2) %.12f ref %.12f; spin(t2+) %.13f ref %.13f; "
                "t_end %.9f ref %.9f (rk4 err %.1e)\n",
                l0, r.end_of_braking_length_m, b.l_t2, el, r.end_of_braking_speed_mps, b.l_dot_t2,
                r.spin_at_end_of_braking_radps, b.spin_t2, r.t_end_s, b.t_end, et);
    // Tolerances: the reference's own error (step halving: < 1e-9 m, < 1e-9 s) is negligible;
    // the bound is the model's requested accuracy, rtol 1e-10 (default_planar_run_options) of
    // the 1000 m length: 1e-7 m on l(t2) (measured 4e-9 m), rtol of l' and of the spin (1e-11
    // m/s, 1e-12 1/s; measured 1e-10 m/s, 2e-11 1/s: take 1e-9 and 1e-10), and on t_end the spin
    // error over the arc-3 spin-up rate 8.6e-5 1/s^2: 1e-10 / 8.6e-5 ~ 1e-6 s (take 1e-5 s).
    EXPECT_LT(el, 1e-9);
    EXPECT_NEAR(r.end_of_braking_length_m, b.l_t2, 1e-7);
    EXPECT_NEAR(r.end_of_braking_speed_mps, b.l_dot_t2, 1e-9);
    EXPECT_NEAR(r.spin_at_end_of_braking_radps, b.spin_t2, 1e-10);
    EXPECT_LT(et, 1e-9);
    EXPECT_NEAR(r.t_end_s, b.t_end, 1e-5);
  }
}
