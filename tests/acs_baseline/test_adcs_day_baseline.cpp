// Checks of the hand-written ADCS-day baseline (bench/adcs_day_baseline.hpp), the reference the
// general spacecraft assembly is compared with: the RK4 is fourth order, the PD holds the
// orbital attitude, and with no external or motor torque the inertial angular momentum
// C_IB (J w + h) is conserved.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "../../bench/adcs_day_baseline.hpp"

namespace {
using namespace kosmodyn;
using bench::AdcsDayParams;
using bench::AdcsDayState;
using bench::run_adcs_day_baseline;
using math::Vec3;

// Euclidean norm of the difference of two states over x[first .. first + n).
double block_diff(const AdcsDayState& a, const AdcsDayState& b, int first, int n) {
  double s = 0.0;
  for (int i = first; i < first + n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

struct Block {
  const char* name;
  int first, n;
};
constexpr std::array<Block, 5> kBlocks{{{"r_I", 0, 3}, {"v_I", 3, 3}, {"q_BI", 6, 4}, {"w_B", 10, 3}, {"Omega", 13, 4}}};

// Final states of a 600 s run, control off, gravity gradient on, at h = 0.2, 0.1, 0.05 s.
std::array<AdcsDayState, 3> final_states_three_steps(AdcsDayParams p) {
  p.control = false;
  p.gravity_gradient = true;
  std::array<AdcsDayState, 3> xs;
  const double hs[3] = {0.2, 0.1, 0.05};
  for (int i = 0; i < 3; ++i) {
    p.step_s = hs[i];
    const bench::AdcsDayBaselineResult r = run_adcs_day_baseline(p, 600.0);
    EXPECT_DOUBLE_EQ(r.t_s.back(), 600.0);
    xs[i] = r.x.back();
  }
  return xs;
}

// Attitude error of a row relative to F_orb-A [rad].
double attitude_error_rad(const AdcsDayState& x) {
  const Vec3 r_I(x[0], x[1], x[2]), v_I(x[3], x[4], x[5]);
  const math::Quat q_BI = math::quat_normalized(math::Quat(x[6], x[7], x[8], x[9]));
  const math::Mat3 C_BR = math::dcm_from_quat(q_BI) * models::orbit::book_a_from_inertial(r_I, v_I).transpose();
  const math::Quat q_BR = math::quat_from_dcm(C_BR);
  return 2.0 * std::atan2(q_BR.tail<3>().norm(), std::abs(q_BR[0]));
}

TEST(AdcsDayBaseline, Rk4IsFourthOrderOnATumblingBody) {
  // At the day's own rates (|w| ~ 1e-3 rad/s, orbital rate 1.1e-3 rad/s) the RK4 truncation at
  // h <= 0.2 s is below double rounding (see the next test), so the order cannot be seen there.
  // A tumble of ~0.37 rad/s makes the attitude error large enough (~1e-6 at h = 0.2) to measure
  // while still in the asymptotic range: the Richardson ratio |x(0.2) - x(0.1)| / |x(0.1) - x(0.05)|
  // must be 2^4 = 16. (Measured: 16.09 for q, 16.05 for w and Omega.)
  AdcsDayParams p;
  p.rate_offset_B_rad_s = {0.3, -0.21, 0.12};
  const std::array<AdcsDayState, 3> xs = final_states_three_steps(p);
  for (const Block& b : {kBlocks[2], kBlocks[3], kBlocks[4]}) {
    const double e1 = block_diff(xs[0], xs[1], b.first, b.n), e2 = block_diff(xs[1], xs[2], b.first, b.n);
    EXPECT_GT(e2, 0.0) << b.name;
    EXPECT_NEAR(e1 / e2, 16.0, 3.0) << b.name << ": e(0.2 - 0.1) = " << e1 << ", e(0.1 - 0.05) = " << e2;
  }
}

TEST(AdcsDayBaseline, TruncationAtTheDaysRatesIsAtRoundingLevel) {
  // The literal case of the brief (default rates, control off, gravity gradient on): the step
  // changes the 600 s state only at the rounding level, so no order can be measured. What this
  // means for the assembly: at h = 0.1 s the baseline's numbers are the exact solution to
  // ~1e-14, and a 1e-12 comparison tests the model, not the integrator's truncation.
  // Measured (h 0.2/0.1 and 0.1/0.05): |dr| 1.4e-8 / 3.6e-8 m (of 6.9e6 m), |dq| 1.5e-14 / 1.8e-14,
  // |dw| 5e-18 / 1.1e-17 rad/s; the ratios (0.2..0.8) are those of accumulated rounding.
  const std::array<AdcsDayState, 3> xs = final_states_three_steps(AdcsDayParams{});
  const double r_norm = Vec3(xs[2][0], xs[2][1], xs[2][2]).norm();
  const double v_norm = Vec3(xs[2][3], xs[2][4], xs[2][5]).norm();
  for (int i : {0, 1}) {
    EXPECT_LT(block_diff(xs[i], xs[i + 1], 0, 3) / r_norm, 1e-13);
    EXPECT_LT(block_diff(xs[i], xs[i + 1], 3, 3) / v_norm, 1e-13);
    EXPECT_LT(block_diff(xs[i], xs[i + 1], 6, 4), 1e-12);
    EXPECT_LT(block_diff(xs[i], xs[i + 1], 10, 3), 1e-15);  // rad/s, |w| ~ 1e-3
    EXPECT_LT(block_diff(xs[i], xs[i + 1], 13, 4), 1e-15);  // rad/s
  }
}

TEST(AdcsDayBaseline, ControlHoldsTheOrbitalFrame) {
  // From 7 deg off (1-2-3 angles 5, -3, 4 deg) the PD (nu = 0.05 rad/s, xi = 0.8) settles in a
  // few hundred seconds; what remains is the gravity-gradient offset M_gg / Kp, ~4.4e-5 rad.
  const bench::AdcsDayBaselineResult r = run_adcs_day_baseline(AdcsDayParams{}, 2000.0);
  ASSERT_EQ(r.x.size(), 201u);
  EXPECT_GT(attitude_error_rad(r.x.front()), 0.1);
  EXPECT_LT(attitude_error_rad(r.x.back()), 1e-3);
  // The relative rate is small too: w_B - C_BI w_orb_I.
  const AdcsDayState& x = r.x.back();
  const Vec3 r_I(x[0], x[1], x[2]), v_I(x[3], x[4], x[5]);
  const math::Mat3 C_BI = math::dcm_from_quat(math::quat_normalized(math::Quat(x[6], x[7], x[8], x[9])));
  const Vec3 w_BR_B = Vec3(x[10], x[11], x[12]) - C_BI * models::orbit::orbital_frame_rate_I(r_I, v_I);
  EXPECT_LT(w_BR_B.norm(), 1e-6);
}

// C_IB (J w + h) over all rows, relative to its value at t = 0: the largest deviation.
double momentum_drift(const AdcsDayParams& p, double duration_s) {
  const bench::AdcsDayBaselineResult r = run_adcs_day_baseline(p, duration_s);
  const math::Mat3 J = models::InertiaTensor::from_moments_and_products(p.I_x, p.I_y, p.I_z, p.I_xy, p.I_xz, p.I_yz).matrix();
  const double s3 = 1.0 / std::sqrt(3.0);
  const std::array<Vec3, 4> a{Vec3(1, 1, 1) * s3, Vec3(1, -1, 1) * s3, Vec3(1, -1, -1) * s3, Vec3(1, 1, -1) * s3};
  Vec3 H0_I = Vec3::Zero();
  double worst = 0.0;
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const AdcsDayState& x = r.x[k];
    Vec3 H_B = J * Vec3(x[10], x[11], x[12]);
    for (int j = 0; j < 4; ++j) H_B += p.wheel_axial_inertia_kg_m2 * x[13 + j] * a[j];
    // The rows are taken before the tick's renormalisation; |q| - 1 is at rounding level there,
    // and the attitude is the normalised quaternion.
    const Vec3 H_I = math::dcm_from_quat(math::quat_normalized(math::Quat(x[6], x[7], x[8], x[9]))).transpose() * H_B;
    if (k == 0) H0_I = H_I;
    worst = std::max(worst, (H_I - H0_I).norm() / H0_I.norm());
  }
  return worst;
}

TEST(AdcsDayBaseline, InertialAngularMomentumIsConservedWithoutTorques) {
  // Gravity gradient off, zero wheel commands: no torque acts on body + wheels, so C_IB (J w + h)
  // is constant. RK4 truncation at these rates is far below 1e-12; what is left is rounding.
  // Measured over 600 s: 2.4e-14 (wheels at rest), 1.9e-14 (wheels spinning).
  AdcsDayParams p;
  p.gravity_gradient = false;
  p.control = false;
  EXPECT_LT(momentum_drift(p, 600.0), 1e-12);
  // With spinning wheels the coupling terms (w x h, a_k . w_dot) are exercised as well.
  p.wheel_speed0_rad_s = {100.0, -50.0, 30.0, 80.0};
  EXPECT_LT(momentum_drift(p, 600.0), 1e-12);
}

TEST(AdcsDayBaseline, RowsAndInitialState) {
  // Rows every 10 s from t = 0; the last row is the final state also off the output grid.
  AdcsDayParams p;
  const bench::AdcsDayBaselineResult r = run_adcs_day_baseline(p, 25.0);
  ASSERT_EQ(r.t_s.size(), 4u);
  ASSERT_EQ(r.x.size(), 4u);
  EXPECT_DOUBLE_EQ(r.t_s[0], 0.0);
  EXPECT_DOUBLE_EQ(r.t_s[1], 10.0);
  EXPECT_DOUBLE_EQ(r.t_s[2], 20.0);
  EXPECT_DOUBLE_EQ(r.t_s[3], 25.0);
  EXPECT_TRUE(std::isfinite(r.checksum));

  // Row 0 is the initial state of the brief, built here independently.
  namespace orb = models::orbit;
  const orb::CentralBody body = orb::earth_modern();
  const orb::CartesianState s0 =
      orb::state_from_elements(orb::circular_elements(body.radius_m + 500e3, 97.4 * math::kPi / 180.0, 0.0, 0.0), body.mu_m3_s2);
  const double deg = math::kPi / 180.0;
  const math::Mat3 C_BI = math::dcm_from_angles(math::kSeq123, Vec3(5 * deg, -3 * deg, 4 * deg)) * orb::book_a_from_inertial(s0.r_I, s0.v_I);
  const math::Quat q0 = math::quat_from_dcm(C_BI);
  const Vec3 w0 = C_BI * orb::orbital_frame_rate_I(s0.r_I, s0.v_I) + Vec3(0.01, -0.02, 0.015) * deg;
  const AdcsDayState& x = r.x[0];
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x[i], s0.r_I[i], 1e-15 * s0.r_I.norm());
    EXPECT_NEAR(x[3 + i], s0.v_I[i], 1e-15 * s0.v_I.norm());
    EXPECT_NEAR(x[10 + i], w0[i], 1e-18);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(x[6 + i], q0[i], 1e-15);  // 97.4 * (pi / 180) vs 97.4 * pi / 180: an ulp or two
    EXPECT_EQ(x[13 + i], 0.0);
  }
  EXPECT_NEAR(Vec3(x[0], x[1], x[2]).norm(), body.radius_m + 500e3, 1e-8);
}

TEST(AdcsDayBaseline, RejectsAnOutputIntervalOffTheStepGrid) {
  AdcsDayParams p;
  p.output_interval_s = 0.25;  // 2.5 steps of 0.1 s
  EXPECT_THROW(run_adcs_day_baseline(p, 10.0), std::invalid_argument);
}

}  // namespace
