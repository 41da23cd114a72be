// Wheel sizing calculators (control/wheel_sizing): V10's numbers, A7's closed form against an
// independent integration of the vector equation (4.13), the stabilisation and slew
// requirements of §4.8.1-§4.8.2, and the text report.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "kosmodyn/control/linear_loop.hpp"
#include "kosmodyn/control/wheel_sizing.hpp"

namespace kosmodyn::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Eigen::Vector3d;

// ---- V10 (digest book_ch3_4 §4 V10, book §4.8.3) ------------------------------------------------

OrbitalMomentumRequest v10() {
  OrbitalMomentumRequest r;
  r.orbital_rate_rad_s = 2.0 * kPi / 6000.0;  // V10: omega0 = 2 pi / 6000 s^-1
  r.Ixz_kgm2 = 5.0;                           // V10: I_xz = 5, I_yz = 3, I_xy = 2 kg m^2
  r.Iyz_kgm2 = 3.0;
  r.Ixy_kgm2 = 2.0;
  r.unload_interval_s = 3000.0;
  return r;
}

TEST(SizingV10, MomentumAtHalfAnOrbitCircleCentreAndRadius) {
  // The digest prints H(3000 s) = (-0.010472, -0.025133, 0.019739) N m s, centre (-0.0052360,
  // -0.0125664) and radius 0.0136136: tolerance half a unit of the last printed digit.
  const Vector3d H = orbital_wheel_momentum_book_a(v10(), 3000.0);
  EXPECT_NEAR(H.x(), -0.010472, 5e-7);
  EXPECT_NEAR(H.y(), -0.025133, 5e-7);
  EXPECT_NEAR(H.z(), 0.019739, 5e-7);
  const OrbitalMomentumSizing s = size_for_orbital_hold(v10());
  EXPECT_NEAR(s.centre_Nms.x(), -0.0052360, 5e-8);
  EXPECT_NEAR(s.centre_Nms.y(), -0.0125664, 5e-8);
  EXPECT_NEAR(s.radius_Nms, 0.0136136, 5e-8);
  EXPECT_NEAR(s.z_growth_Nms, 0.019739, 5e-7);  // H_z over t_p = 3000 s
  EXPECT_NEAR(s.orbit_period_s, 6000.0, 1e-9);
}

/// The right-hand side of (4.13) in vector form, for a body held in F_orb-A: dH/dt = M_g - w x
/// (k + H), k = J w, w = (0, 0, -w0), M_g = 3 w0^2 e_r x (J e_r), e_r = (0, 1, 0) (book (2.19)-(2.21)),
/// J with the products carried with a minus (book §2.1). Written from the vector law, not from
/// the digest's component equations, so that it checks their signs.
Vector3d momentum_rate(const OrbitalMomentumRequest& r, const Vector3d& H, const Vector3d& extra_torque) {
  Eigen::Matrix3d J;
  J << 100.0, -r.Ixy_kgm2, -r.Ixz_kgm2, -r.Ixy_kgm2, 120.0, -r.Iyz_kgm2, -r.Ixz_kgm2, -r.Iyz_kgm2, 80.0;
  const double w0 = r.orbital_rate_rad_s;
  const Vector3d w(0, 0, -w0), e_r(0, 1, 0);
  const Vector3d Mg = 3.0 * w0 * w0 * e_r.cross(J * e_r);
  return Mg + extra_torque - w.cross(J * w + H);
}

TEST(SizingV10, ClosedFormAgreesWithTheVectorEquationOverThreeOrbits) {
  // RK4 with 6000 steps an orbit: the local error (w0 h)^5 ~ 1e-15 of the radius; 1e-10 relative.
  for (OrbitalMomentumRequest r : {v10(), [] {
         OrbitalMomentumRequest q = v10();
         q.Ixy_kgm2 = -7.0;
         q.Ixz_kgm2 = -1.5;
         q.Iyz_kgm2 = 4.0;
         return q;
       }()}) {
    const double T = 2.0 * kPi / r.orbital_rate_rad_s, h = T / 6000.0;
    Vector3d H = Vector3d::Zero();
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < 3 * 6000; ++k) {
      const Vector3d z = Vector3d::Zero();
      const Vector3d k1 = momentum_rate(r, H, z), k2 = momentum_rate(r, H + 0.5 * h * k1, z), k3 = momentum_rate(r, H + 0.5 * h * k2, z),
                     k4 = momentum_rate(r, H + h * k3, z);
      H += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      const Vector3d Hc = orbital_wheel_momentum_book_a(r, (k + 1) * h);
      worst = std::max(worst, (H - Hc).norm());
      scale = std::max(scale, Hc.norm());
    }
    EXPECT_LT(worst, 1e-10 * scale);
    std::printf("[measured] A7 closed form vs RK4 of (4.13), 3 orbits: %.2e of max |H| = %.4g N m s\n", worst / scale, scale);
  }
}

TEST(SizingV10, PeaksFromRestAndTheInertiallyFixedTorque) {
  // Digest §7 item 24: from H(0) = 0 the x and y peaks are |B| + r and |A| + r (sampled here).
  const OrbitalMomentumRequest r = v10();
  const OrbitalMomentumSizing s = size_for_orbital_hold(r);
  double px = 0, py = 0;
  for (int k = 0; k <= 60000; ++k) {
    const Vector3d H = orbital_wheel_momentum_book_a(r, k * 0.1);
    px = std::max(px, std::abs(H.x()));
    py = std::max(py, std::abs(H.y()));
    // on the circle about (-B, A)
    EXPECT_NEAR(std::hypot(H.x() - s.centre_Nms.x(), H.y() - s.centre_Nms.y()), s.radius_Nms, 1e-15);
  }
  EXPECT_NEAR(px, s.peak_x_Nms, 1e-9);
  EXPECT_NEAR(py, s.peak_y_Nms, 1e-9);
  // Digest V10 and §7 item 25: a torque M_B fixed in inertial space (along x0 at t = 0, products
  // zero) gives |H| = M_B t, H_x = M_B t cos w0t: the book's -M_B t w0 sin w0t is wrong.
  OrbitalMomentumRequest q;
  q.orbital_rate_rad_s = r.orbital_rate_rad_s;
  const double MB = 1e-4, h = 1.0, w0 = q.orbital_rate_rad_s;
  Vector3d H = Vector3d::Zero();
  for (int k = 0; k < 9000; ++k) {
    const double t = k * h;
    auto M = [&](double tt) { return Vector3d(MB * std::cos(w0 * tt), MB * std::sin(w0 * tt), 0.0); };
    const Vector3d k1 = momentum_rate(q, H, M(t)), k2 = momentum_rate(q, H + 0.5 * h * k1, M(t + 0.5 * h)),
                   k3 = momentum_rate(q, H + 0.5 * h * k2, M(t + 0.5 * h)), k4 = momentum_rate(q, H + h * k3, M(t + h));
    H += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double t = 9000.0;
  EXPECT_NEAR(H.x(), MB * t * std::cos(w0 * t), 1e-12);
  EXPECT_NEAR(H.y(), MB * t * std::sin(w0 * t), 1e-12);
  EXPECT_NEAR(H.norm(), MB * t, 1e-12);
}

// ---- stabilisation and slews (§4.8.1, §4.8.2) -----------------------------------------------------

TEST(SizingStabilisation, MaxTorqueTheStepAndTheStaticErrors) {
  StabilisationRequest q;
  q.inertia_kgm2 = 500.0;
  q.natural_frequency_rad_s = 0.1;
  q.linear_zone_rad = 5.0 * kPi / 180.0;
  q.torque_ratio = 200.0;
  q.disturbance_Nm = 2e-4;
  const StabilisationSizing s = size_for_stabilisation(q);
  // M_max = I nu^2 phi_lin = 500 * 0.01 * 0.0872665 = 0.436332 N m (book §4.8.2, by hand)
  EXPECT_NEAR(s.max_torque_Nm, 0.436332, 5e-7);
  // the same through the PD design of §4.5.1: k1 k_M phi_lin with k1 from (nu, xi)
  EXPECT_NEAR(s.max_torque_Nm, pd_gains_from_spec(500.0, 1.0, 0.1, q.damping).k1_per_rad * q.linear_zone_rad, 1e-15);
  // the step: M_min = M_max/n, Delta phi = M_min/(k1 k_m) = phi_lin/n (book §4.8.2)
  EXPECT_NEAR(*s.threshold_torque_Nm, 0.436332 / 200.0, 5e-9);
  EXPECT_NEAR(*s.threshold_error_rad, q.linear_zone_rad / 200.0, 1e-15);
  // phi_st = M_b/(k1 k_m), and M_max = M_b phi_lin / phi_st (book §4.8.2)
  EXPECT_NEAR(*s.static_error_rad, 2e-4 / 5.0, 1e-15);
  EXPECT_NEAR(s.max_torque_Nm, *q.disturbance_Nm * q.linear_zone_rad / *s.static_error_rad, 1e-14);
  // digest V4: t_n = 3 pi / (2 sqrt2 nu) = 33.32 s at xi = sqrt2/2, nu = 0.1
  EXPECT_NEAR(*s.transient_time_s, 33.32, 5e-3);
  q.torque_ratio = 0.5;
  EXPECT_THROW(size_for_stabilisation(q), std::invalid_argument);
}

TEST(SizingSlew, RequirementOfTheChosenProfileAndTheBookMinimumPeakPowerRow) {
  SlewSizingRequest q;
  q.inertia_kgm2 = 600.0;
  q.angle_rad = 60.0 * kPi / 180.0;
  q.duration_s = 300.0;
  q.accel_time_s = 30.0;
  q.wheel_inertia_kgm2 = 0.2;
  const SlewSizing s = size_for_slew(q);
  ASSERT_EQ(s.cases.size(), 3u);
  EXPECT_EQ(s.cases[s.chosen].plan.kind, SlewKind::MinimumPeakPower);
  // book §4.8.1: H >= 1.5 I phi_n/t_n, M >= 4.5 I phi_n/t_n^2 for t1 = t_n/3
  EXPECT_NEAR(s.required_momentum_Nms, 1.5 * 600.0 * q.angle_rad / 300.0, 1e-12);
  EXPECT_NEAR(s.required_torque_Nm, 4.5 * 600.0 * q.angle_rad / (300.0 * 300.0), 1e-14);
  // the trapezoid of t1 = 30 s: H = I phi/(t_n - t1), M = I phi/((t_n - t1) t1)
  q.kind = SlewKind::Trapezoid;
  const SlewSizing t = size_for_slew(q);
  EXPECT_NEAR(t.required_momentum_Nms, 600.0 * q.angle_rad / 270.0, 1e-12);
  EXPECT_NEAR(t.required_torque_Nm, 600.0 * q.angle_rad / (270.0 * 30.0), 1e-14);
  q.accel_time_s.reset();
  EXPECT_THROW(size_for_slew(q), std::invalid_argument);
}

TEST(SizingAll, RequirementIsTheLargestModeAndTheReportNamesIt) {
  WheelSizingRequest q;
  SlewSizingRequest sl;
  sl.inertia_kgm2 = 600.0;
  sl.angle_rad = 1.0;
  sl.duration_s = 300.0;
  q.slew = sl;
  StabilisationRequest st;
  st.inertia_kgm2 = 600.0;
  st.natural_frequency_rad_s = 0.2;
  st.linear_zone_rad = 0.1;
  q.stabilisation = st;
  OrbitalMomentumRequest o = v10();
  o.unload_interval_s = 86400.0;
  q.orbital = o;
  const WheelSizing s = size_wheels(q);
  // slew H = 1.5 * 600/300 = 3 N m s; orbital H_z = 3 w0^2 * 2 * 86400 = 0.568 N m s
  EXPECT_EQ(s.momentum_driver, "slew");
  EXPECT_NEAR(s.required_momentum_Nms, 3.0, 1e-12);
  // stabilisation M = 600 * 0.04 * 0.1 = 2.4 N m beats the slew's 4.5 * 600/90000 = 0.03 N m
  EXPECT_EQ(s.torque_driver, "stabilisation");
  EXPECT_NEAR(s.required_torque_Nm, 2.4, 1e-12);
  const std::string text = wheel_sizing_report(s);
  for (const char* needle : {"minimum_peak_power", "bang_bang", "M_max = I nu^2 phi_lin", "H_z growth", "Requirement: H >= 3 N m s (slew)",
                             "M >= 2.4 N m (stabilisation)"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  EXPECT_THROW(size_wheels(WheelSizingRequest{}), std::invalid_argument);
}

TEST(SizingOrbit, CircularOrbitRate) {
  // r = 6378.137 + 500 km, mu = 398600.4418 km^3/s^2: omega0 = sqrt(mu/r^3) = 1.106783e-3 rad/s (by hand)
  EXPECT_NEAR(circular_orbit_rate_rad_s(500e3, models::orbit::earth_modern()), 1.106783e-3, 5e-10);
  EXPECT_THROW(circular_orbit_rate_rad_s(-1.0, models::orbit::earth_modern()), std::invalid_argument);
}

}  // namespace
}  // namespace kosmodyn::control
