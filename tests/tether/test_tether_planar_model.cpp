// Planar tether model (paper eqs. (1)-(8), N satellites) checked at right-hand-side level
// against methods that do not use the Lagrange equations: Newton's law for every satellite and
// Newton-Euler for the hub, the angular-momentum and energy balances (finite differences of
// H and T along the vector field), and the locked-reel / arrest identities.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "kosmodyn/control/nominal_program.hpp"
#include "kosmodyn/models/tether_planar.hpp"

using namespace kosmodyn::models;
namespace ctl = kosmodyn::control;

namespace {
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d e(double a) { return {std::cos(a), std::sin(a)}; }
Eigen::Vector2d e_perp(double a) { return {-std::sin(a), std::cos(a)}; }

TetherPlanarModel table1(int n = 3) {
  TetherPlanarModel m;  // paper Table 1: J = 320 kg m^2, r = 2 m, m = 20 kg
  m.satellite_count = n;
  return m;
}

TetherPlanarState random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TetherPlanarState x;
  x.q = {5.0 + 500.0 * (u(rng) + 1.0), 3.0 * u(rng), 3.0 * u(rng)};
  x.q_dot = {2.0 * u(rng), 0.3 * u(rng), 0.2 * u(rng)};
  return x;
}

TetherPlanarInputs random_inputs(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {2.0 + u(rng), 1.0 * u(rng), 5.0 + 4.0 * u(rng), 3.0 * u(rng)};
}

// d/dt of f along the exact vector field (x_dot, q_ddot), central difference.
template <class F>
double derivative_along(const F& f, const TetherPlanarState& x, const Eigen::Vector3d& qdd, double h) {
  TetherPlanarState p = x, m = x;
  p.q += h * x.q_dot;
  p.q_dot += h * qdd;
  m.q -= h * x.q_dot;
  m.q_dot -= h * qdd;
  return (f(p) - f(m)) / (2.0 * h);
}
}  // namespace

TEST(TetherPlanarModel, ValidateRejectsBadParameters) {
  TetherPlanarModel m = table1();
  m.satellite_count = 1;
  EXPECT_THROW(validate(m), std::invalid_argument);
  m = table1();
  m.hub_inertia_kgm2 = -1.0;
  EXPECT_THROW(validate(m), std::invalid_argument);
  m = table1();
  m.satellite_mass_kg = std::nan("");
  EXPECT_THROW(validate(m), std::invalid_argument);
  EXPECT_NO_THROW(validate(table1()));
}

TEST(TetherPlanarModel, MassMatrixSymmetricWithDeterminantJM2l2) {
  // det A = J M^2 l^2 (digest §11 gives J l^2/(3m) for A/(3m), i.e. the same up to (3m)^3).
  std::mt19937_64 rng(3);
  for (int n = 2; n <= 5; ++n) {
    const TetherPlanarModel model = table1(n);
    for (int i = 0; i < 50; ++i) {
      const TetherPlanarState x = random_state(rng);
      const Eigen::Matrix3d A = mass_matrix(model, x.q);
      EXPECT_LT((A - A.transpose()).cwiseAbs().maxCoeff(), 1e-12);
      const double M = n * model.satellite_mass_kg;
      const double det_expected = model.hub_inertia_kgm2 * M * M * x.q[0] * x.q[0];
      EXPECT_NEAR(A.determinant() / det_expected, 1.0, 1e-9);
      // T = 1/2 q_dot^T A q_dot equals the sum of the bodies' kinetic energies.
      double T = 0.5 * model.hub_inertia_kgm2 * x.q_dot[1] * x.q_dot[1];
      for (int k = 0; k < n; ++k) {
        const double a0 = 2.0 * kPi * k / n;
        const Eigen::Vector2d v = model.hub_radius_m * x.q_dot[1] * e_perp(x.q[1] + a0) +
                                  x.q_dot[0] * e(x.q[2] + a0) + x.q[0] * x.q_dot[2] * e_perp(x.q[2] + a0);
        T += 0.5 * model.satellite_mass_kg * v.squaredNorm();
      }
      EXPECT_NEAR(kinetic_energy(model, x), T, 1e-10 * T);
    }
  }
}

TEST(TetherPlanarModel, LagrangeAgreesWithNewtonForEverySatelliteAndNewtonEulerForHub) {
  // Independent check: the satellite accelerations implied by q_ddot (second derivative of
  // paper eqs. (2)-(3)) must equal (thrust + tether force)/m, and the hub must obey
  // J theta_ddot = M_theta - N r F_c sin(delta) (digest §11, 3 generalised to N).
  std::mt19937_64 rng(7);
  for (int n = 2; n <= 5; ++n) {
    const TetherPlanarModel model = table1(n);
    const double r = model.hub_radius_m;
    const double m = model.satellite_mass_kg;
    for (int i = 0; i < 100; ++i) {
      const TetherPlanarState x = random_state(rng);
      const TetherPlanarInputs u = random_inputs(rng);
      const Eigen::Vector3d qdd = accelerations(model, x, u);
      const double l = x.q[0], th = x.q[1], tt = x.q[2];
      const double ld = x.q_dot[0], thd = x.q_dot[1], ttd = x.q_dot[2];
      for (int k = 0; k < n; ++k) {
        const double a0 = 2.0 * kPi * k / n;
        const Eigen::Vector2d acc = r * qdd[1] * e_perp(th + a0) - r * thd * thd * e(th + a0) +
                                    (qdd[0] - l * ttd * ttd) * e(tt + a0) +
                                    (2.0 * ld * ttd + l * qdd[2]) * e_perp(tt + a0);
        const Eigen::Vector2d force =
            u.thrust_N * (std::cos(u.thrust_angle_rad) * e(tt + a0) + std::sin(u.thrust_angle_rad) * e_perp(tt + a0)) -
            u.tension_N * e(tt + a0);
        EXPECT_LT((m * acc - force).norm(), 1e-9 * (1.0 + force.norm())) << "N=" << n << " k=" << k;
      }
      const double hub = model.hub_inertia_kgm2 * qdd[1] - u.hub_torque_Nm - hub_tether_torque(model, x.q, u.tension_N);
      EXPECT_NEAR(hub, 0.0, 1e-9 * (1.0 + std::fabs(u.hub_torque_Nm)));
      EXPECT_NEAR(hub_tether_torque(model, x.q, u.tension_N), -n * r * u.tension_N * std::sin(th - tt), 1e-12);
    }
  }
}

TEST(TetherPlanarModel, AngularMomentumAndEnergyBalances) {
  // dH/dt = Q_theta + Q_theta_t and dT/dt = Q . q_dot, by central differences of H and T along
  // the vector field. Step 1e-3 s: truncation ~ h^2/6 |f'''| ~ 1e-8 |f| for rates <= 0.3 1/s,
  // round-off ~ eps |f| / h ~ 2e-13 |f|; the tolerance is 1e-8 of |H| (|T|) plus 1e-9 of the rate.
  std::mt19937_64 rng(11);
  for (int n = 2; n <= 5; ++n) {
    const TetherPlanarModel model = table1(n);
    for (int i = 0; i < 50; ++i) {
      const TetherPlanarState x = random_state(rng);
      const TetherPlanarInputs u = random_inputs(rng);
      const Eigen::Vector3d qdd = accelerations(model, x, u);
      const Eigen::Vector3d Q = generalized_forces(model, x.q, u);
      const double Hdot = derivative_along([&](const TetherPlanarState& s) { return angular_momentum(model, s); }, x, qdd, 1e-3);
      const double Tdot = derivative_along([&](const TetherPlanarState& s) { return kinetic_energy(model, s); }, x, qdd, 1e-3);
      const double H0 = std::fabs(angular_momentum(model, x)), T0 = kinetic_energy(model, x);
      EXPECT_NEAR(Hdot, Q[1] + Q[2], 1e-8 * H0 + 1e-9 * std::fabs(Q[1] + Q[2]));
      EXPECT_NEAR(Tdot, generalized_power(model, x, u), 1e-8 * T0 + 1e-9 * std::fabs(Q.dot(x.q_dot)));
      // Closed form of H (digest §11, 3 -> N).
      const double M = n * model.satellite_mass_kg, r = model.hub_radius_m, d = x.q[1] - x.q[2];
      const double H = model.hub_inertia_kgm2 * x.q_dot[1] +
                       M * (r * r * x.q_dot[1] + x.q[0] * x.q[0] * x.q_dot[2] +
                            r * x.q[0] * std::cos(d) * (x.q_dot[1] + x.q_dot[2]) - r * x.q_dot[0] * std::sin(d));
      EXPECT_NEAR(angular_momentum(model, x), H, 1e-10 * std::fabs(H) + 1e-12);
    }
  }
}

TEST(TetherPlanarModel, LockedReelReactionHoldsTheLength) {
  // The reaction of the locked reel, fed back as the tension of the free model with l_dot = 0,
  // must give l_ddot = 0 and the same angular accelerations.
  std::mt19937_64 rng(13);
  for (int n = 2; n <= 5; ++n) {
    const TetherPlanarModel model = table1(n);
    for (int i = 0; i < 50; ++i) {
      TetherPlanarState x = random_state(rng);
      x.q_dot[0] = 0.0;
      TetherPlanarInputs u = random_inputs(rng);
      const LockedReelAccelerations lock = locked_reel_accelerations(model, x, u);
      u.tension_N = lock.tension_N;
      const Eigen::Vector3d qdd = accelerations(model, x, u);
      EXPECT_NEAR(qdd[0], 0.0, 1e-10);
      EXPECT_NEAR(qdd[1], lock.theta_ddot, 1e-10);
      EXPECT_NEAR(qdd[2], lock.theta_t_ddot, 1e-12);
    }
  }
}

TEST(TetherPlanarModel, ReelArrestConservesAngularMomentaAndReportsImpulse) {
  std::mt19937_64 rng(17);
  const TetherPlanarModel model = table1(3);
  for (int i = 0; i < 50; ++i) {
    const TetherPlanarState x = random_state(rng);
    const ReelArrest a = arrest_reel(model, x);
    const Eigen::Vector3d p0 = generalized_momenta(model, x);
    const Eigen::Vector3d p1 = generalized_momenta(model, a.after);
    EXPECT_EQ(a.after.q_dot[0], 0.0);
    EXPECT_NEAR(p1[1], p0[1], 1e-9 * std::fabs(p0[1]) + 1e-9);
    EXPECT_NEAR(p1[2], p0[2], 1e-9 * std::fabs(p0[2]) + 1e-9);
    // The arrest removes energy (an inelastic impulse), never adds it.
    EXPECT_LE(kinetic_energy(model, a.after), kinetic_energy(model, x) + 1e-9);
  }
  // Aligned hub and tethers: the impulse is m l_dot and the rates do not change.
  TetherPlanarState x;
  x.q = {992.5, 0.3, 0.3};
  x.q_dot = {0.0758, 0.05, 0.05};
  const ReelArrest a = arrest_reel(model, x);
  EXPECT_NEAR(a.impulse_Ns, model.satellite_mass_kg * 0.0758, 1e-12);
  EXPECT_NEAR(a.after.q_dot[1], 0.05, 1e-14);
  EXPECT_NEAR(a.after.q_dot[2], 0.05, 1e-14);
}

TEST(TetherPlanarModel, PerfectAlignmentGivesLinearBrakeDynamics) {
  // Digest §11: with theta == theta_t and theta_dot == theta_t_dot, F_in of eq. (10) cancels the
  // centrifugal term exactly and l_ddot = F cos(phi)/m - (k_v/m) l_dot.
  const ctl::DeploymentProgram prog;  // Table 1
  for (int n = 2; n <= 5; ++n) {
    const TetherPlanarModel model = table1(n);
    for (double l : {0.01, 3.0, 500.0, 1000.0}) {
      for (double w : {0.02, 0.1}) {
        TetherPlanarState x;
        x.q = {l, 0.7, 0.7};
        x.q_dot = {1.3, w, w};
        TetherPlanarInputs u;
        u.thrust_N = prog.thrust_N;
        u.thrust_angle_rad = prog.thrust_angle_rad;
        u.tension_N = ctl::brake_force(prog, model.satellite_mass_kg, l, x.q_dot[0], model.hub_radius_m, w, w);
        const Eigen::Vector3d qdd = accelerations(model, x, u);
        const double expected = (prog.thrust_N * std::cos(prog.thrust_angle_rad) - prog.brake_gain_kgps * x.q_dot[0]) /
                                model.satellite_mass_kg;
        EXPECT_NEAR(qdd[0], expected, 1e-12) << "N=" << n << " l=" << l;
      }
    }
  }
}

TEST(TetherPlanarModel, HubPendulumFrequencyWithoutHubControl) {
  // k_theta = 0, locked reel, steady spin omega: small hub-tether misalignment delta oscillates
  // at Omega ~ omega sqrt(N m r (l + r) / J) (digest §11, 3 -> N; period 3.24 s at 1 km,
  // omega = 0.1, N = 3). Linearise the locked-reel dynamics in (delta, theta_dot, theta_t_dot)
  // numerically and compare the eigen-frequency with the approximation (1 %: the formula
  // neglects the tethers' own swing, of relative size ~ r/l and J/(M l^2)).
  for (int n : {3, 4, 5}) {
    const TetherPlanarModel model = table1(n);
    const double l = 1000.0, w = 0.1;
    auto f = [&](const Eigen::Vector3d& y) {
      TetherPlanarState x;
      x.q = {l, y[0], 0.0};
      x.q_dot = {0.0, y[1], y[2]};
      const LockedReelAccelerations a = locked_reel_accelerations(model, x, TetherPlanarInputs{});
      return Eigen::Vector3d(y[1] - y[2], a.theta_ddot, a.theta_t_ddot);
    };
    const Eigen::Vector3d y0(0.0, w, w);
    Eigen::Matrix3d Jac;
    const double h = 1e-7;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dp = y0, dm = y0;
      dp[j] += h;
      dm[j] -= h;
      Jac.col(j) = (f(dp) - f(dm)) / (2.0 * h);
    }
    const Eigen::Vector3cd ev = Jac.eigenvalues();
    double omega_osc = 0.0;
    for (int j = 0; j < 3; ++j) omega_osc = std::max(omega_osc, std::fabs(ev[j].imag()));
    const double approx = w * std::sqrt(n * model.satellite_mass_kg * model.hub_radius_m * (l + model.hub_radius_m) /
                                        model.hub_inertia_kgm2);
    EXPECT_NEAR(omega_osc / approx, 1.0, 0.01) << "N=" << n;
    if (n == 3) {
      EXPECT_NEAR(2.0 * kPi / omega_osc, 3.24, 0.02);  // digest §11
    }
  }
}

TEST(TetherPlanarModel, PaperPrintedBRow1FailsTheNewtonCheck) {
  // The Newton check above has power: the paper's printed B row 1 (digest §9.5),
  //   Q_l - m (3 r thd^2 c - 6 r thd ttd c - 3 l ttd^2),
  // differs from ours by 6 m r thd (thd - ttd) c and makes the satellites' radial Newton balance
  // fail by far more than the check's tolerance whenever the hub and tethers spin at different rates.
  const TetherPlanarModel model = table1(3);
  TetherPlanarState x;
  x.q = {100.0, 0.2, 0.1};
  x.q_dot = {1.0, 0.12, 0.08};
  const TetherPlanarInputs u{2.0, kPi / 3.0, 5.0, 0.0};
  const double m = model.satellite_mass_kg, r = model.hub_radius_m;
  const double c = std::cos(x.q[1] - x.q[2]);
  const double thd = x.q_dot[1], ttd = x.q_dot[2];
  Eigen::Vector3d B = generalized_forces(model, x.q, u) + velocity_terms(model, x);
  const double printed_row1 = generalized_forces(model, x.q, u)[0] -
                              m * (3 * r * thd * thd * c - 6 * r * thd * ttd * c - 3 * x.q[0] * ttd * ttd);
  EXPECT_NEAR(B[0] - printed_row1, 6 * m * r * thd * (thd - ttd) * c, 1e-12);
  B[0] = printed_row1;
  const Eigen::Vector3d qdd = mass_matrix(model, x.q).ldlt().solve(B);
  // Radial component (along the tether) of m a - F for satellite 0.
  const double tt = x.q[2], th = x.q[1];
  const Eigen::Vector2d acc = r * qdd[1] * e_perp(th) - r * thd * thd * e(th) + (qdd[0] - x.q[0] * ttd * ttd) * e(tt) +
                              (2.0 * x.q_dot[0] * ttd + x.q[0] * qdd[2]) * e_perp(tt);
  const Eigen::Vector2d force = u.thrust_N * (std::cos(u.thrust_angle_rad) * e(tt) + std::sin(u.thrust_angle_rad) * e_perp(tt)) -
                                u.tension_N * e(tt);
  EXPECT_GT((m * acc - force).norm(), 1e-3);
  RecordProperty("newton_residual_N", std::to_string((m * acc - force).norm()));
}
