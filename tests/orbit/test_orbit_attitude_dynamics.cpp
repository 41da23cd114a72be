// The coupled orbit + attitude system (the orbit_attitude kind's preset of the spacecraft
// assembly; these tests first ran on the hand-written OrbitAttitudeSystem, retired after commit
// 898a482), driven by an independent integrator (Boost.Odeint
// RKF78) so that the model is checked on its own: gravity-gradient pitch libration frequency
// against the analytic small-angle value (book axes, digest book_ch2 §6.3), invariants of the
// torque-free case, signals consistent with the models, and a clean failure below the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "odeint_reference.hpp"
#include "orbit_preset.hpp"

using namespace kosmodyn;
using kosmodyn::math::kPi;
namespace orb = kosmodyn::models::orbit;
namespace env = kosmodyn::models::environment;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

namespace {
constexpr double deg = kPi / 180.0;

sim::OrbitAttitudeModel make_model(const Mat3& J, bool gg, bool j2) {
  sim::OrbitAttitudeModel m;
  m.environment = env::make_environment(env::epoch_from_utc(2026, 3, 1, 0, 0, 0.0), orb::earth_book());
  m.j2 = j2;
  m.rigid = models::make_rigid_body_model(models::InertiaTensor(J));
  m.disturbance.I_B = J;
  m.torques = {};
  m.torques.gravity_gradient = gg;
  return m;
}

/// Integrates the system with RKF78 and calls `observe(t, x)` every `dt_out` seconds.
template <class Obs>
void run(const test::OrbitPreset& sys, sim::Vector x0, double t_end, double dt_out, Obs observe) {
  auto f = [&](const std::vector<double>& xv, std::vector<double>& dxv, double t) {
    const sim::Vector x = Eigen::Map<const sim::Vector>(xv.data(), static_cast<Eigen::Index>(xv.size()));
    sim::Vector dx(x.size());
    sys.derivatives(t, x, dx);
    dxv.assign(dx.data(), dx.data() + dx.size());
  };
  std::vector<double> x(x0.data(), x0.data() + x0.size());
  observe(0.0, x0);
  for (double t = 0.0; t < t_end - 1e-9; t += dt_out) {
    x = kosmodyn_test::integrate_rkf78_vec(f, x, t, t + dt_out, 1e-12, 1e-12, 1.0);
    observe(t + dt_out, Eigen::Map<const sim::Vector>(x.data(), static_cast<Eigen::Index>(x.size())));
  }
}
}  // namespace

TEST(OrbitAttitudePreset, PitchLibrationFrequencyUnderGravityGradient) {
  // Book axes (F_orb-A: x along track, y radial, z = -orbit normal). Small-angle pitch
  // libration in a circular orbit: Omega = omega0 sqrt(3 (I_x - I_y) / I_z) (digest book_ch2
  // §6.3, from (2.16) + (2.19)); stable for I_x > I_y. Measured from zero crossings of the pitch
  // angle over ~4 libration periods.
  const double Ix = 1200, Iy = 800, Iz = 1000;
  test::OrbitPreset sys(make_model(models::InertiaTensor::diagonal(Ix, Iy, Iz).matrix(), true, false));
  const orb::CentralBody& b = sys.model().environment.body;
  const double r = b.radius_m + 500e3;
  const double w0 = orb::circular_orbit_rate(r, b.mu_m3_s2);
  const double Omega = w0 * std::sqrt(3.0 * (Ix - Iy) / Iz);
  const orb::CartesianState s = orb::state_from_elements(orb::circular_elements(r, 60 * deg, 0.3, 0.0), b.mu_m3_s2);
  const double th0 = 0.5 * deg;
  const sim::Vector x0 = sys.initial_state_orbital(s, math::passive_rotation(3, th0), Vec3::Zero());
  std::vector<double> crossings;
  double prev_t = 0, prev_th = th0, max_th = 0, max_roll = 0;
  const double T_lib = 2 * kPi / Omega;
  run(sys, x0, 4.2 * T_lib, 10.0, [&](double t, const sim::Vector& x) {
    const math::KrylovAngles a = sys.attitude_book_a(x);
    if (t > 0 && (prev_th > 0) != (a.pitch_theta > 0))
      crossings.push_back(prev_t + (t - prev_t) * prev_th / (prev_th - a.pitch_theta));
    prev_t = t;
    prev_th = a.pitch_theta;
    max_th = std::max(max_th, std::abs(a.pitch_theta));
    max_roll = std::max(max_roll, std::abs(a.roll_phi) + std::abs(a.yaw_psi));
  });
  ASSERT_GE(crossings.size(), 8u);
  const double half_periods = static_cast<double>(crossings.size() - 1);
  const double measured = kPi * half_periods / (crossings.back() - crossings.front());
  std::printf("[measured] pitch libration: Omega = %.6e rad/s, analytic %.6e rad/s (ratio %.6f), amplitude %.4f deg\n",
              measured, Omega, measured / Omega, max_th / deg);
  EXPECT_NEAR(measured / Omega, 1.0, 1e-3);
  EXPECT_NEAR(max_th, th0, 1e-3 * th0);  // bounded: stable for I_x > I_y, amplitude kept
  EXPECT_LT(max_roll, 1e-9);            // pitch is decoupled from roll and yaw
}

TEST(OrbitAttitudePreset, PitchUnstableWhenIyExceedsIx) {
  // Book Ex. 2.7 / digest book_ch2 §5.23: with I_y > I_x the nominal pitch attitude is unstable.
  test::OrbitPreset sys(make_model(models::InertiaTensor::diagonal(800, 1200, 1000).matrix(), true, false));
  const orb::CentralBody& b = sys.model().environment.body;
  const orb::CartesianState s = orb::state_from_elements(orb::circular_elements(b.radius_m + 500e3, 1.0, 0, 0), b.mu_m3_s2);
  const sim::Vector x0 = sys.initial_state_orbital(s, math::passive_rotation(3, 0.1 * deg), Vec3::Zero());
  double max_th = 0;
  run(sys, x0, 3000.0, 50.0, [&](double, const sim::Vector& x) { max_th = std::max(max_th, std::abs(sys.attitude_book_a(x).pitch_theta)); });
  EXPECT_GT(max_th, 1.0 * deg);  // grows from 0.1 deg (e-folding time 1/(omega0 sqrt(1.2)) ~ 800 s)
}

TEST(OrbitAttitudePreset, TorqueFreeInvariants) {
  // No torques, no J2: E = m (v^2/2 - mu/r) + w.J w/2 and H = m r x v + C_IB J w are conserved.
  const Mat3 J = models::InertiaTensor::from_moments_and_products(300, 500, 700, 10, -20, 15).matrix();
  test::OrbitPreset sys(make_model(J, false, false));
  ASSERT_TRUE(sys.has_invariants());
  const orb::CentralBody& b = sys.model().environment.body;
  const orb::CartesianState s = orb::state_from_elements(orb::elements_from_semi_major_axis(7.5e6, 0.1, 1.0, 0.2, 0.3, 0.0), b.mu_m3_s2);
  const sim::Vector x0 = sys.initial_state(s, math::quat_from_axis_angle(Vec3(1, 2, 3).normalized(), 0.7), Vec3(0.1, -0.05, 0.2));
  const double E0 = sys.energy(0, x0);
  const Vec3 H0 = sys.angular_momentum_I(0, x0);
  double dE = 0, dH = 0;
  run(sys, x0, 6000.0, 600.0, [&](double t, const sim::Vector& x) {
    dE = std::max(dE, std::abs(sys.energy(t, x) - E0) / std::abs(E0));
    dH = std::max(dH, (sys.angular_momentum_I(t, x) - H0).norm() / H0.norm());
  });
  std::printf("[measured] torque-free orbit+attitude, 6000 s: |dE/E| = %.2e, |dH|/|H| = %.2e\n", dE, dH);
  EXPECT_LT(dE, 1e-10);
  EXPECT_LT(dH, 1e-10);
}

TEST(OrbitAttitudePreset, SignalsMatchTheModels) {
  const Mat3 J = models::InertiaTensor::diagonal(1000, 2000, 3000).matrix();
  sim::OrbitAttitudeModel m = make_model(J, true, true);
  m.torques.magnetic = true;
  m.disturbance.residual_dipole_B = Vec3(1, 0, 0);
  test::OrbitPreset sys(m);
  const auto sig = sys.signals();
  const orb::CartesianState s = orb::state_from_elements(orb::circular_elements(7.0e6, 1.0, 0, 0.4), sys.model().environment.body.mu_m3_s2);
  const math::Quat q = math::quat_from_axis_angle(Vec3(0, 0, 1), 0.3);
  const sim::Vector x = sys.initial_state(s, q, Vec3(0, 0, 1e-3));
  sim::Vector y(static_cast<Eigen::Index>(sig.size()));
  sys.outputs(0.0, x, y);
  auto at = [&](const std::string& n) {
    for (std::size_t i = 0; i < sig.size(); ++i)
      if (sig[i].name == n) return y[static_cast<Eigen::Index>(i)];
    ADD_FAILURE() << "no signal " << n;
    return 0.0;
  };
  const Vec3 gg = models::disturbances::gravity_gradient_torque_B(sys.model().environment.body.mu_m3_s2, math::dcm_from_quat(q) * s.r_I, J);
  EXPECT_NEAR(at("torque.gravity_gradient_B.z"), gg.z(), 1e-14 * gg.norm());
  EXPECT_NEAR(at("torque.gravity_gradient.norm"), gg.norm(), 1e-14 * gg.norm());
  const Vec3 B_B(at("B_B.x"), at("B_B.y"), at("B_B.z"));
  EXPECT_GT(B_B.norm(), 1e-5);
  EXPECT_NEAR(at("torque.magnetic_B.y"), Vec3(1, 0, 0).cross(B_B).y(), 1e-18);
  EXPECT_NEAR(at("torque.total_B.z"), gg.z() + Vec3(1, 0, 0).cross(B_B).z(), 1e-15);
  EXPECT_EQ(at("torque.aerodynamic.norm"), 0.0);  // switched off
  EXPECT_NEAR(at("altitude"), 7.0e6 - 6370e3, 1e-6);
  EXPECT_EQ(sys.state_size(), 13u);
  EXPECT_EQ(sys.state_name(6), "sc.q_BI[0]");
}

TEST(OrbitAttitudePreset, BelowTheSurfaceIsAFatalIntegrationError) {
  sim::OrbitAttitudeModel m = make_model(Mat3::Identity() * 10, false, false);
  m.torques.aerodynamic = true;
  test::OrbitPreset sys(m);
  const sim::Vector x = sys.initial_state({Vec3(6.0e6, 0, 0), Vec3(0, 7e3, 0)}, math::quat_identity(), Vec3::Zero());  // 370 km deep
  sim::Vector dx(x.size());
  EXPECT_THROW(sys.derivatives(0.0, x, dx), sim::IntegrationError);
  sim::OrbitAttitudeModel bad = make_model(Mat3::Identity() * 10, false, false);
  bad.disturbance.I_B = Mat3::Identity() * 11;
  EXPECT_THROW(test::OrbitPreset{bad}, std::invalid_argument);
}

TEST(OrbitAttitudePreset, HeldAttitudeIntegratesOnlyTheOrbit) {
  // Ideal stabilisation: the body stays at C_BA relative to F_orb-A; the state is r_I, v_I only
  // and the gravity-gradient torque is that of the held attitude (book Ex. 2.7 form).
  const Mat3 J = models::InertiaTensor::diagonal(6000, 2000, 6500).matrix();
  sim::OrbitAttitudeModel m = make_model(J, true, false);
  const double th = 2 * deg;
  m.held_C_BA = math::passive_rotation(3, th);
  test::OrbitPreset sys(m);
  EXPECT_EQ(sys.state_size(), 6u);
  EXPECT_FALSE(sys.has_invariants());
  const orb::CentralBody& b = sys.model().environment.body;
  const double r = b.radius_m + 600e3;
  const orb::CartesianState s = orb::state_from_elements(orb::circular_elements(r, 1.0, 0.0, 0.0), b.mu_m3_s2);
  double worst = 0.0;
  sim::spacecraft::SpacecraftEvaluation e;
  std::vector<sim::spacecraft::WheelEvaluation> no_wheels;
  run(sys, sys.initial_state(s, math::quat_identity(), Vec3::Zero()), 3000.0, 100.0, [&](double t, const sim::Vector& x) {
    EXPECT_NEAR(sys.attitude_book_a(x).pitch_theta, th, 1e-12);
    sys.system().evaluate(t, x, e, no_wheels);
    const double w2 = b.mu_m3_s2 / std::pow(x.head<3>().norm(), 3);
    worst = std::max(worst, std::abs(e.disturbance.gravity_gradient_B.z() - 1.5 * w2 * (2000.0 - 6000.0) * std::sin(2 * th)));
  });
  EXPECT_LT(worst, 1e-12);
}
