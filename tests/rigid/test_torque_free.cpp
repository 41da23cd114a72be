// Torque-free rigid body and gyrostat: simulation against closed forms (validation cases of
// docs/validation.md, "rigid body" section), on the rigid_body kind's preset of the spacecraft
// assembly (these first ran on the hand-written RigidBodySystem, retired after commit 898a482).
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "kosmodyn/sim/rigid_body_config.hpp"
#include "propagate.hpp"
#include "rigid_preset.hpp"

namespace km = kosmodyn::models;
namespace ks = kosmodyn::sim;
namespace mth = kosmodyn::math;
namespace kt = kosmodyn::test;
using km::Mat3;
using km::Vec3;

namespace {

ks::RigidBodySystemConfig config_for(const km::InertiaTensor& J, km::AttitudeRepresentation rep) {
  ks::RigidBodySystemConfig c;
  c.name = "hub";
  c.J_B = J;
  c.attitude = rep;
  return c;
}

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

// Unwrapped phase of a sequence of complex numbers.
std::vector<double> unwrapped_phase(const std::vector<std::complex<double>>& z) {
  std::vector<double> p;
  double prev = std::arg(z.front()), acc = prev;
  p.push_back(acc);
  for (std::size_t i = 1; i < z.size(); ++i) {
    const double a = std::arg(z[i]);
    acc += mth::wrap_pi(a - prev);
    prev = a;
    p.push_back(acc);
  }
  return p;
}

double max_rel_dev(const std::vector<kt::Sample>& s, const std::function<Vec3(const ks::Vector&)>& f) {
  const Vec3 f0 = f(s.front().x);
  double m = 0;
  for (const auto& k : s) m = std::max(m, (f(k.x) - f0).norm() / f0.norm());
  return m;
}

}  // namespace

// ---- axisymmetric body: body-frame precession at lambda = (I3 - I1)/I1 w3 ----------------------
TEST(TorqueFree, AxisymmetricPrecessionFrequency) {
  // Euler's equations (book eq. (2.13), M = 0) with I1 = I2: w3 = const and w1 + i w2 rotates at
  // lambda = (I3 - I1)/I1 w3. In inertial space the symmetry axis keeps the nutation angle
  // cos(theta) = I3 w3 / |H| and cones about H at phi_dot = |H| / I1.
  const double I1 = 100.0, I3 = 160.0;
  const Vec3 w0(0.05, 0.02, 0.3);
  const double lambda = (I3 - I1) / I1 * w0.z();
  for (auto rep : {km::AttitudeRepresentation::Quaternion, km::AttitudeRepresentation::Dcm}) {
    kt::RigidPreset sys(config_for(km::InertiaTensor::diagonal(I1, I1, I3), rep));
    const auto q0 = mth::quat_from_axis_angle(Vec3(1, -2, 0.5), 0.8);
    const auto traj = kt::propagate(sys, sys.initial_state(q0, w0), 350.0, 0.5);  // 10 precession periods
    std::vector<double> t;
    std::vector<std::complex<double>> z, zeta;
    const Vec3 H_I0 = sys.angular_momentum_I(0.0, traj.front().x);
    const double Hn = H_I0.norm();
    const Vec3 h = H_I0 / Hn;
    // Orthonormal pair spanning the plane normal to H, for the inertial coning phase.
    const Vec3 p1 = h.unitOrthogonal(), p2 = h.cross(p1);
    const double cos_theta_expected = I3 * w0.z() / Hn;
    double worst_nutation = 0, worst_w3 = 0;
    for (const auto& s : traj) {
      const Vec3 w = sys.w_B(s.x);
      t.push_back(s.t);
      z.emplace_back(w.x(), w.y());
      const Vec3 ez_I = sys.C_BI(s.x).row(2).transpose();
      zeta.emplace_back(ez_I.dot(p1), ez_I.dot(p2));
      worst_nutation = std::max(worst_nutation, std::abs(ez_I.dot(h) - cos_theta_expected));
      worst_w3 = std::max(worst_w3, std::abs(w.z() - w0.z()));
    }
    const double lambda_measured = slope(t, unwrapped_phase(z));
    const double coning_measured = slope(t, unwrapped_phase(zeta));
    std::printf("[measured] %s: lambda %.12e (analytic %.12e, rel %.2e); coning %.12e (analytic %.12e, rel %.2e)\n",
                km::to_string(rep).c_str(), lambda_measured, lambda, std::abs(lambda_measured / lambda - 1),
                coning_measured, Hn / I1, std::abs(coning_measured / (Hn / I1) - 1));
    EXPECT_NEAR(lambda_measured / lambda, 1.0, 1e-9) << km::to_string(rep);
    EXPECT_NEAR(coning_measured / (Hn / I1), 1.0, 1e-9) << km::to_string(rep);
    EXPECT_LT(worst_w3, 1e-12);
    EXPECT_LT(worst_nutation, 1e-10);
    const double dH = max_rel_dev(traj, [&](const ks::Vector& x) { return sys.angular_momentum_I(0.0, x); });
    std::printf("[measured] %s: max |H_I - H_I0|/|H_I0| = %.2e\n", km::to_string(rep).c_str(), dH);
    EXPECT_LT(dH, 1e-10);
  }
}

// ---- triaxial body against the Jacobi elliptic solution --------------------------------------
namespace {

// Closed-form torque-free motion in principal axes (Landau & Lifshitz, Mechanics §37), for
// I1 < I2 < I3, H^2 > 2 T I2 and initial rate (w1, 0, w3) with w1, w3 > 0:
//   w1 = sqrt((2 T I3 - H^2) / (I1 (I3 - I1))) cn(tau, k)
//   w2 = sqrt((2 T I3 - H^2) / (I2 (I3 - I2))) sn(tau, k)
//   w3 = sqrt((H^2 - 2 T I1) / (I3 (I3 - I1))) dn(tau, k)
//   tau = t sqrt((I3 - I2)(H^2 - 2 T I1) / (I1 I2 I3)),
//   k^2 = (I2 - I1)(2 T I3 - H^2) / ((I3 - I2)(H^2 - 2 T I1)).
struct JacobiSolution {
  double A1, A2, A3, rate, k, period;
  JacobiSolution(const Vec3& I, const Vec3& w0) {
    const double T2 = I.dot(w0.cwiseProduct(w0));               // 2 T
    const double H2 = (I.cwiseProduct(w0)).squaredNorm();        // H^2
    A1 = std::sqrt((T2 * I[2] - H2) / (I[0] * (I[2] - I[0])));
    A2 = std::sqrt((T2 * I[2] - H2) / (I[1] * (I[2] - I[1])));
    A3 = std::sqrt((H2 - T2 * I[0]) / (I[2] * (I[2] - I[0])));
    rate = std::sqrt((I[2] - I[1]) * (H2 - T2 * I[0]) / (I[0] * I[1] * I[2]));
    k = std::sqrt((I[1] - I[0]) * (T2 * I[2] - H2) / ((I[2] - I[1]) * (H2 - T2 * I[0])));
    period = 4.0 * boost::math::ellint_1(k) / rate;
  }
  Vec3 w(double t) const {
    double cn = 0, dn_boost = 0;
    const double sn = boost::math::jacobi_elliptic(k, rate * t, &cn, &dn_boost);
    // Boost 1.74 (like cephes' ellpj before scipy PR #6387) evaluates dn in the AGM descent as
    // a ratio of cosines that is 0/0 at the quarter periods sn = +-1: we measured errors of
    // 1e-3 there. dn = sqrt(1 - k^2 sn^2) (dn > 0 for k < 1) is the exact identity.
    (void)dn_boost;
    const double dn = std::sqrt(1.0 - k * k * sn * sn);
    return Vec3(A1 * cn, A2 * sn, A3 * dn);
  }
};

}  // namespace

TEST(TorqueFree, TriaxialMatchesJacobiEllipticSolution) {
  const Vec3 I(100.0, 150.0, 200.0);
  const Vec3 w0_P(0.1, 0.0, 0.3);
  const JacobiSolution ref(I, w0_P);
  ASSERT_NEAR(ref.A1, w0_P.x(), 1e-15);  // the closed form starts where the simulation does
  ASSERT_NEAR(ref.A3, w0_P.z(), 1e-15);
  // The body axes B are construction axes rotated from the principal axes P, so the simulated
  // tensor is full (all products non-zero) and the comparison goes through C_PB.
  const Mat3 C_BP = mth::dcm_from_angles(mth::kSeq123, Vec3(0.3, -0.5, 0.9));
  const km::InertiaTensor J_B(C_BP * I.asDiagonal() * C_BP.transpose());
  ASSERT_GT(std::abs(J_B.I_xy()), 1.0);
  const double t_final = 100.0 * ref.period;
  for (auto rep : {km::AttitudeRepresentation::Quaternion, km::AttitudeRepresentation::Dcm}) {
    kt::RigidPreset sys(config_for(J_B, rep));
    const auto x0 = sys.initial_state(mth::quat_from_axis_angle(Vec3(0.2, 1, -0.3), 2.0), C_BP * w0_P);
    const auto traj = kt::propagate(sys, x0, t_final, ref.period / 20.0);
    double worst_w = 0;
    for (const auto& s : traj) {
      const Vec3 w_P = C_BP.transpose() * sys.w_B(s.x);
      const Vec3 w_ref = ref.w(s.t);
      worst_w = std::max(worst_w, (w_P - w_ref).norm() / w_ref.norm());
    }
    const double T0 = sys.energy(0, x0);
    const double H0 = sys.angular_momentum_B(x0).norm();
    double worst_T = 0, worst_Hn = 0;
    for (const auto& s : traj) {
      worst_T = std::max(worst_T, std::abs(sys.energy(s.t, s.x) / T0 - 1));
      worst_Hn = std::max(worst_Hn, std::abs(sys.angular_momentum_B(s.x).norm() / H0 - 1));
    }
    const double dH_I = max_rel_dev(traj, [&](const ks::Vector& x) { return sys.angular_momentum_I(0.0, x); });
    std::printf("[measured] %s: period %.6f s, 100 periods; max rel |w - w_Jacobi| %.2e; energy %.2e; |H| %.2e; H_I %.2e; "
                "attitude defect at end %.2e\n",
                km::to_string(rep).c_str(), ref.period, worst_w, worst_T, worst_Hn, dH_I,
                sys.attitude_defect(traj.back().x));
    EXPECT_LT(worst_w, 1e-9) << km::to_string(rep);
    EXPECT_LT(worst_T, 1e-10) << km::to_string(rep);
    EXPECT_LT(worst_Hn, 1e-10) << km::to_string(rep);
    EXPECT_LT(dH_I, 1e-10) << km::to_string(rep);  // the attitude check: H_I is constant
  }
}

// ---- intermediate-axis instability ------------------------------------------------------------
TEST(TorqueFree, IntermediateAxisInstabilityGrowthRate) {
  // Spin Omega about the intermediate axis 2 of I1 < I2 < I3. Linearised (book eq. (2.13), M = 0):
  // w1' = (I2 - I3)/I1 Omega w3, w3' = (I1 - I2)/I3 Omega w1, growth rate
  // sigma = Omega sqrt((I2 - I1)(I3 - I2)/(I1 I3)). The perturbation is put on the growing
  // eigenvector w3 = (sigma / a) w1, a = (I2 - I3)/I1 Omega.
  const Vec3 I(100.0, 200.0, 300.0);
  const double Omega = 0.5;
  const double sigma = Omega * std::sqrt((I[1] - I[0]) * (I[2] - I[1]) / (I[0] * I[2]));
  const double a = (I[1] - I[2]) / I[0] * Omega;
  const double eps = 1e-6 * Omega;
  kt::RigidPreset sys(config_for(km::InertiaTensor::diagonal(I[0], I[1], I[2]), km::AttitudeRepresentation::Quaternion));
  const Vec3 w0(eps, Omega, eps * sigma / a);
  const double spin_period = mth::kTwoPi / Omega;
  const auto traj = kt::propagate(sys, sys.initial_state(mth::quat_identity(), w0), 6.0 * spin_period, 0.05);
  // Growth rate from the times the transverse rate crosses 1e-4 and 1e-2 of Omega (linear regime).
  auto crossing = [&](double level) {
    for (std::size_t i = 1; i < traj.size(); ++i) {
      const double d0 = std::hypot(traj[i - 1].x[4], traj[i - 1].x[6]);
      const double d1 = std::hypot(traj[i].x[4], traj[i].x[6]);
      if (d0 < level && d1 >= level) {  // log-linear interpolation
        return traj[i - 1].t + (traj[i].t - traj[i - 1].t) * std::log(level / d0) / std::log(d1 / d0);
      }
    }
    return std::nan("");
  };
  const double t1 = crossing(1e-4 * Omega), t2 = crossing(1e-2 * Omega);
  const double sigma_measured = std::log(100.0) / (t2 - t1);
  double max_transverse = 0, min_w2 = Omega;
  for (const auto& s : traj) {
    max_transverse = std::max(max_transverse, std::hypot(s.x[4], s.x[6]));
    min_w2 = std::min(min_w2, s.x[5]);
  }
  std::printf("[measured] intermediate axis: sigma %.6e (linearised %.6e, rel %.2e); max transverse %.3f Omega, min w2 %.3f "
              "Omega within 6 spin periods\n",
              sigma_measured, sigma, std::abs(sigma_measured / sigma - 1), max_transverse / Omega, min_w2 / Omega);
  EXPECT_NEAR(sigma_measured / sigma, 1.0, 0.02);
  EXPECT_GT(max_transverse, 0.5 * Omega);  // O(1) within a few periods
  EXPECT_LT(min_w2, 0.0);                  // the body flips over (the w2 component reverses)
}

TEST(TorqueFree, MajorAndMinorAxisSpinsStayBounded) {
  const Vec3 I(100.0, 200.0, 300.0);
  const double Omega = 0.5, eps = 1e-3 * Omega;
  for (int axis : {0, 2}) {
    Vec3 w0 = Vec3::Constant(eps);
    w0[axis] = Omega;
    kt::RigidPreset sys(config_for(km::InertiaTensor::diagonal(I[0], I[1], I[2]), km::AttitudeRepresentation::Quaternion));
    const auto traj = kt::propagate(sys, sys.initial_state(mth::quat_identity(), w0), 20.0 * mth::kTwoPi / Omega, 0.05);
    auto transverse = [&](const ks::Vector& x) {
      Vec3 w = x.segment<3>(4);
      w[axis] = 0.0;
      return w.norm();
    };
    const double d0 = transverse(traj.front().x);
    double dmax = 0;
    for (const auto& s : traj) dmax = std::max(dmax, transverse(s.x));
    std::printf("[measured] spin about axis %d: max transverse / initial = %.3f over 20 periods\n", axis + 1, dmax / d0);
    EXPECT_LT(dmax, 2.0 * d0) << "axis " << axis + 1;
  }
}

// ---- gyrostat ------------------------------------------------------------------------------------
TEST(Gyrostat, ConstantSpeedRotorsConserveMomentumAndEnergyIntegral) {
  // Full tensor, two constant-speed rotors on skew axes (book §2.7.2, eq. (2.18) generalised).
  ks::RigidBodySystemConfig c = config_for(km::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11),
                                           km::AttitudeRepresentation::Quaternion);
  c.rotors = {{"wheel1", Vec3(1, 1, 0), 0.05}, {"wheel2", Vec3(0, -0.3, 1), 0.08}};
  c.rotor_drive = km::RotorDrive::ConstantSpeed;
  for (auto rep : {km::AttitudeRepresentation::Quaternion, km::AttitudeRepresentation::Dcm}) {
    c.attitude = rep;
    kt::RigidPreset sys(c, {300.0, -150.0});
    ASSERT_TRUE(sys.has_invariants());
    const auto x0 = sys.initial_state(mth::quat_from_axis_angle(Vec3(1, 0, 1), 0.4), Vec3(0.05, -0.2, 0.1));
    const auto traj = kt::propagate(sys, x0, 600.0, 1.0);
    // energy() = 0.5 w^T J w + 0.5 sum I_a Omega^2 here; the rotor term is constant and large
    // (3150 J against 3.5 J), so the deviation is measured against the body part 0.5 w0^T J w0.
    const double E0 = sys.energy(0, x0);
    const double T_body0 = km::rotational_kinetic_energy(sys.model().body, sys.w_B(x0));
    double dE = 0;
    for (const auto& s : traj) {
      dE = std::max(dE, std::abs(sys.energy(s.t, s.x) - E0) / T_body0);
      // independent form of the same integral
      EXPECT_NEAR(km::rotational_kinetic_energy(sys.model().body, sys.w_B(s.x)), T_body0, 1e-10 * T_body0);
    }
    const double dH = max_rel_dev(traj, [&](const ks::Vector& x) { return sys.angular_momentum_I(0.0, x); });
    // The rotor speeds really are held, and the body really tumbles (the test is not trivial).
    EXPECT_EQ(traj.back().x[sys.layout().block("wheel1.Omega").offset], 300.0);
    EXPECT_GT((sys.w_B(traj.back().x) - sys.w_B(x0)).norm(), 0.01);
    std::printf("[measured] gyrostat constant speed (%s): energy integral %.2e (of 0.5 w^T J w), H_I %.2e over 600 s\n",
                km::to_string(rep).c_str(), dE, dH);
    EXPECT_LT(dE, 1e-10);
    EXPECT_LT(dH, 1e-10);
  }
}

TEST(Gyrostat, FreeSpinningRotorConservesTotalEnergyAndMomentum) {
  ks::RigidBodySystemConfig c = config_for(km::InertiaTensor::from_moments_and_products(120, 150, 180, 8, -5, 11),
                                           km::AttitudeRepresentation::Quaternion);
  c.rotors = {{"wheel1", Vec3(0.2, 1, 0.1), 0.6}};
  c.rotor_drive = km::RotorDrive::MotorTorque;  // zero commanded torque: a free rotor
  kt::RigidPreset sys(c, {100.0});
  ASSERT_TRUE(sys.has_invariants());
  const auto x0 = sys.initial_state(mth::quat_identity(), Vec3(0.05, -0.2, 0.1));
  const auto traj = kt::propagate(sys, x0, 600.0, 1.0);
  // The rotor's spin energy (3000 J) dwarfs the body's (~3 J): deviations are measured against
  // the body part 0.5 w0^T J w0 so that the check is not diluted.
  const double E0 = sys.energy(0, x0);
  const double T_body0 = km::rotational_kinetic_energy(sys.model().body, sys.w_B(x0));
  double dE = 0, dOm = 0;
  const std::size_t iOm = sys.layout().block("wheel1.Omega").offset;
  const Vec3 a = sys.model().rotors[0].axis_B;
  const double abs_axial0 = a.dot(sys.w_B(x0)) + x0[static_cast<Eigen::Index>(iOm)];
  for (const auto& s : traj) {
    dE = std::max(dE, std::abs(sys.energy(s.t, s.x) - E0) / T_body0);
    // A free axisymmetric rotor keeps its absolute axial rate a.w + Omega.
    dOm = std::max(dOm, std::abs(a.dot(sys.w_B(s.x)) + s.x[static_cast<Eigen::Index>(iOm)] - abs_axial0));
  }
  const double dH = max_rel_dev(traj, [&](const ks::Vector& x) { return sys.angular_momentum_I(0.0, x); });
  std::printf("[measured] free rotor: total energy %.2e (of 0.5 w^T J w), H_I %.2e, absolute axial rate %.2e rad/s\n", dE, dH, dOm);
  EXPECT_LT(dE, 1e-10);
  EXPECT_LT(dH, 1e-10);
  EXPECT_LT(dOm, 1e-9);
}

TEST(Gyrostat, RotorStabilisesIntermediateAxisSpin) {
  // With rotor momentum h along axis 2 the linearised transverse equations are
  // I1 w1' = [(I2 - I3) Omega + h] w3, I3 w3' = [(I1 - I2) Omega - h] w1 (from eq. (2.18)):
  // stable when h > (I3 - I2) Omega. The perturbation that tumbles the bare body stays small.
  const Vec3 I(100.0, 200.0, 300.0);
  const double Omega = 0.5, h = 2.0 * (I[2] - I[1]) * Omega, Ia = 0.5;
  ks::RigidBodySystemConfig c = config_for(km::InertiaTensor::diagonal(I[0], I[1], I[2]), km::AttitudeRepresentation::Quaternion);
  c.rotors = {{"wheel", Vec3::UnitY(), Ia}};
  kt::RigidPreset sys(c, {h / Ia});
  const double eps = 1e-3 * Omega;
  const auto traj = kt::propagate(sys, sys.initial_state(mth::quat_identity(), Vec3(eps, Omega, eps)),
                                  20.0 * mth::kTwoPi / Omega, 0.05);
  double dmax = 0;
  for (const auto& s : traj) dmax = std::max(dmax, std::hypot(s.x[4], s.x[6]));
  // Bounded oscillation: the semi-axis ratio of the ellipse is sqrt(|k1 I3| / |k3 I1|) ~ 2.
  EXPECT_LT(dmax, 5.0 * std::sqrt(2.0) * eps);
  // Linearised oscillation frequency: nu^2 = -[(I2 - I3) Omega + h][(I1 - I2) Omega - h] / (I1 I3).
  const double nu = std::sqrt(-((I[1] - I[2]) * Omega + h) * ((I[0] - I[1]) * Omega - h) / (I[0] * I[2]));
  std::vector<double> t;
  std::vector<std::complex<double>> z;
  const double k1 = (I[1] - I[2]) * Omega + h;  // scale w1 and w3 to a circle: w1 / sqrt(k1/I1) ...
  const double k3 = -((I[0] - I[1]) * Omega - h);
  for (const auto& s : traj) {
    t.push_back(s.t);
    z.emplace_back(s.x[4] / std::sqrt(k1 / I[0]), s.x[6] / std::sqrt(k3 / I[2]));
  }
  const double nu_measured = std::abs(slope(t, unwrapped_phase(z)));
  std::printf("[measured] rotor-stabilised intermediate axis: max transverse %.3e (initial %.3e), nu %.6e (linearised "
              "%.6e)\n",
              dmax, std::sqrt(2.0) * eps, nu_measured, nu);
  EXPECT_NEAR(nu_measured / nu, 1.0, 1e-3);  // linearised: relative error O(eps^2 / Omega^2)
}
