// Two-body and J2 accelerations, integrated with an independent integrator (Boost.Odeint RKF78):
// conservation of energy and angular momentum, agreement with Kepler propagation, the J2
// potential as the source of the J2 acceleration, and the nodal regression / sun-synchronous
// rate against the closed-form secular rates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"
#include "odeint_reference.hpp"

using namespace kosmodyn::models::orbit;
using kosmodyn::math::kPi;
using kosmodyn_test::State6;

namespace {
constexpr double deg = kPi / 180.0;

State6 pack(const CartesianState& s) { return {s.r_I.x(), s.r_I.y(), s.r_I.z(), s.v_I.x(), s.v_I.y(), s.v_I.z()}; }
CartesianState unpack(const State6& x) { return {Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5])}; }

auto rhs(const CentralBody& b, bool j2) {
  return [b, j2](const State6& x, State6& dx, double) {
    const Vec3 r(x[0], x[1], x[2]);
    Vec3 a = two_body_acceleration(r, b.mu_m3_s2);
    if (j2) a += j2_acceleration(r, b);
    dx = {x[3], x[4], x[5], a.x(), a.y(), a.z()};
  };
}
}  // namespace

TEST(Gravity, J2AccelerationIsMinusGradientOfPotential) {
  const CentralBody b = earth_modern();
  const Vec3 pole = Vec3(0.1, -0.2, 1.0).normalized();
  const Vec3 r(5.1e6, -3.3e6, 3.9e6);
  const Vec3 a = j2_acceleration(r, b, pole);
  const double h = 1.0;
  for (int k = 0; k < 3; ++k) {
    Vec3 dr = Vec3::Zero();
    dr[k] = h;
    const double grad = (j2_potential(r + dr, b, pole) - j2_potential(r - dr, b, pole)) / (2 * h);
    EXPECT_NEAR(a[k], -grad, 1e-9 * a.norm());
  }
}

TEST(Gravity, TwoBodyConservesEnergyMomentumAndMatchesKepler) {
  const CentralBody b = earth_modern();
  const KeplerianElements el = elements_from_semi_major_axis(1.2e7, 0.3, 0.8, 0.4, 1.0, 0.0);
  const CartesianState s0 = state_from_elements(el, b.mu_m3_s2);
  const double T = period(el, b.mu_m3_s2);
  const CartesianState s1 = unpack(kosmodyn_test::integrate_rkf78(rhs(b, false), pack(s0), 0.0, 10 * T, 1e-13, 1e-6));
  const double E0 = specific_energy(s0, b.mu_m3_s2);
  EXPECT_NEAR(specific_energy(s1, b.mu_m3_s2), E0, 1e-10 * std::abs(E0));
  EXPECT_LT((specific_angular_momentum(s1) - specific_angular_momentum(s0)).norm(), 1e-10 * specific_angular_momentum(s0).norm());
  // After 10 periods the state returns (Kepler: analytic truth).
  EXPECT_LT((s1.r_I - s0.r_I).norm(), 1.0);  // metres, over 10 orbits of 13 000 km
}

TEST(Gravity, J2ConservesEnergyAndPolarAngularMomentum) {
  const CentralBody b = earth_modern();
  const CartesianState s0 = state_from_elements(elements_from_semi_major_axis(7.1e6, 0.01, 1.0, 0.2, 0.3, 0.0), b.mu_m3_s2);
  auto energy = [&](const CartesianState& s) { return 0.5 * s.v_I.squaredNorm() + two_body_potential(s.r_I, b.mu_m3_s2) + j2_potential(s.r_I, b); };
  const CartesianState s1 = unpack(kosmodyn_test::integrate_rkf78(rhs(b, true), pack(s0), 0.0, 86400.0, 1e-13, 1e-6));
  EXPECT_NEAR(energy(s1), energy(s0), 1e-10 * std::abs(energy(s0)));
  // The J2 field is axisymmetric: h_z is conserved, h_x, h_y are not.
  EXPECT_NEAR(specific_angular_momentum(s1).z(), specific_angular_momentum(s0).z(), 1e-10 * specific_angular_momentum(s0).norm());
}

namespace {
/// Mean nodal rate measured from an integration: RAAN sampled once per orbit at the same
/// argument of latitude (where the short-period terms repeat), least-squares slope.
double measured_raan_rate(const CentralBody& b, const KeplerianElements& el0, int orbits) {
  const double T = period(el0, b.mu_m3_s2);
  State6 x = pack(state_from_elements(el0, b.mu_m3_s2));
  double sum_t = 0, sum_w = 0, sum_tt = 0, sum_tw = 0;
  double t = 0, raan_prev = el0.raan_rad, unwrapped = el0.raan_rad;
  for (int k = 0; k <= orbits; ++k) {
    if (k > 0) {
      // Step to the next ascending node crossing: integrate one nodal period approximately,
      // then refine to z = 0 with small steps (the secant on z).
      x = kosmodyn_test::integrate_rkf78(rhs(b, true), x, t, t + T, 1e-12, 1e-6);
      t += T;
      for (int it = 0; it < 8; ++it) {
        const double dt = -x[2] / x[5];
        x = kosmodyn_test::integrate_rkf78(rhs(b, true), x, t, t + dt, 1e-12, 1e-6, dt / 4);
        t += dt;
      }
    }
    const KeplerianElements el = elements_from_state(unpack(x), b.mu_m3_s2);
    unwrapped += kosmodyn::math::wrap_pi(el.raan_rad - raan_prev);
    raan_prev = el.raan_rad;
    sum_t += t; sum_w += unwrapped; sum_tt += t * t; sum_tw += t * unwrapped;
  }
  const double n = orbits + 1;
  return (n * sum_tw - sum_t * sum_w) / (n * sum_tt - sum_t * sum_t);
}
}  // namespace

TEST(Gravity, J2NodalRegressionMatchesClosedForm) {
  // 51.6 deg, 400 km: dOmega/dt = -(3/2) n J2 (R/p)^2 cos i (Vallado eq. 9-41) ~ -5.0 deg/day.
  const CentralBody b = earth_modern();
  const KeplerianElements el = circular_elements(b.radius_m + 400e3, 51.6 * deg, 0.5, 0.0);
  const double closed = j2_secular_rates(el, b).raan_dot_rad_s;
  const double measured = measured_raan_rate(b, el, 15);
  EXPECT_NEAR(closed * 86400 / deg, -5.0, 0.2);
  // First-order secular theory started from osculating elements: agreement to O(J2) ~ 0.5 %.
  EXPECT_NEAR(measured / closed, 1.0, 1e-2);
  std::printf("[measured] nodal regression 51.6 deg 400 km: measured %.6f deg/day, closed form %.6f deg/day\n",
              measured * 86400 / deg, closed * 86400 / deg);
}

TEST(Gravity, SunSynchronousResursOrbitPrecessesWithTheSun) {
  // Book §8.2: Resurs, sun-synchronous, 600-800 km, i ~ 98 deg. At 700 km and the closed-form
  // SSO inclination the measured nodal rate must equal 360 deg per tropical year (0.9856 deg/day).
  const CentralBody b = earth_modern();
  const double a = b.radius_m + 700e3;
  const double i = sun_synchronous_inclination(a, 0.0, b);
  EXPECT_NEAR(i / deg, 98.19, 0.01);
  const double measured = measured_raan_rate(b, circular_elements(a, i, 1.0, 0.0), 15);
  EXPECT_NEAR(measured / sun_synchronous_nodal_rate_rad_s(), 1.0, 1e-2);
  EXPECT_NEAR(measured * 86400 / deg, 0.9856, 0.01);
  std::printf("[measured] SSO 700 km i = %.4f deg: nodal rate %.6f deg/day (sun %.6f)\n", i / deg, measured * 86400 / deg,
              sun_synchronous_nodal_rate_rad_s() * 86400 / deg);
}

TEST(Frames, CanonicalOrbitalFrameAndBookAdapters) {
  const CentralBody b = earth_modern();
  const CartesianState s = state_from_elements(elements_from_semi_major_axis(7.5e6, 0.1, 1.2, 0.3, 0.4, 0.5), b.mu_m3_s2);
  const Mat3 C_OI = orbital_from_inertial(s.r_I, s.v_I);
  EXPECT_LT((C_OI * C_OI.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(C_OI.determinant(), 1.0, 1e-15);
  const Vec3 r_hat = s.r_I.normalized(), h_hat = s.r_I.cross(s.v_I).normalized();
  // Book F_orb-A (ch. 2/6): y0 radial, x0 transverse in the flight direction, z0 = -orbit normal.
  const Mat3 C_AI = book_a_from_inertial(s.r_I, s.v_I);
  EXPECT_LT((C_AI * r_hat - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((C_AI * h_hat + Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_GT((C_AI * s.v_I).x(), 0.0);
  // Book F_orb-B (Ex. 2.8, ch. 7): z0 radial, y0 = +orbit normal, omega0 along +y0.
  const Mat3 C_BI = book_b_from_inertial(s.r_I, s.v_I);
  EXPECT_LT((C_BI * r_hat - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((C_BI * h_hat - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_GT((C_BI * s.v_I).x(), 0.0);
  // omega0 in F_orb-A is along -z0 and in F_orb-B along +y0.
  const Vec3 w_I = orbital_frame_rate_I(s.r_I, s.v_I);
  EXPECT_LT((C_AI * w_I).head<2>().norm(), 1e-18);
  EXPECT_LT((C_AI * w_I).z(), 0.0);
  EXPECT_GT((C_BI * w_I).y(), 0.0);
  EXPECT_NEAR(C_AI.determinant(), 1.0, 1e-15);
  EXPECT_NEAR(C_BI.determinant(), 1.0, 1e-15);
}

TEST(Frames, OrbitalFrameRateMatchesFiniteDifferenceUnderJ2) {
  // d(C_OI)/dt = -[w_OI_O x] C_OI, with w from orbital_frame_rate_I(r, v, a) (exact for any a).
  const CentralBody b = earth_modern();
  State6 x = pack(state_from_elements(elements_from_semi_major_axis(7.0e6, 0.05, 1.0, 0.2, 0.3, 0.4), b.mu_m3_s2));
  const double h = 0.5;
  const State6 xp = kosmodyn_test::integrate_rkf78(rhs(b, true), x, 0.0, h, 1e-14, 1e-9, 0.1);
  const State6 xm = kosmodyn_test::integrate_rkf78(rhs(b, true), x, 0.0, -h, 1e-14, 1e-9, -0.1);
  const CartesianState s = unpack(x), sp = unpack(xp), sm = unpack(xm);
  const Mat3 dC = (orbital_from_inertial(sp.r_I, sp.v_I) - orbital_from_inertial(sm.r_I, sm.v_I)) / (2 * h);
  const Mat3 C = orbital_from_inertial(s.r_I, s.v_I);
  const Vec3 a = two_body_acceleration(s.r_I, b.mu_m3_s2) + j2_acceleration(s.r_I, b);
  const Vec3 w_O = C * orbital_frame_rate_I(s.r_I, s.v_I, a);
  const Mat3 W = kosmodyn::math::skew(w_O);
  EXPECT_LT((dC + W * C).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(std::abs(w_O.x()), 1e-9);  // the J2 out-of-plane rotation is resolved
}
