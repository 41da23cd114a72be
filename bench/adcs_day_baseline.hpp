#pragma once
// The hand-written BASELINE of "the ADCS day": one spacecraft with four reaction wheels in the
// book's pyramid on a 500 km sun-synchronous-like circular orbit, a 10 Hz quaternion PD about the
// book's orbital frame F_orb-A, a minimum-norm wheel distribution with saturation, classic RK4 at
// a fixed 0.1 s step, for one day (864 000 steps).
//
// Why it exists: the project's general spacecraft assembly (state effectors, sampled controllers,
// recorder) is timed against this loop (goal: within 1.75x) and checked against it (same numbers
// to ~1e-12 relative). So this file is deliberately a straight loop over fixed arrays with no
// generality, no virtual calls and no allocation inside the loop; every physical formula below is
// the specification the assembly must follow, and any change here changes the reference numbers.
//
// Model (all SI; frames in names as in docs/conventions.md):
//  * Orbit: two-body gravity only, a_I = -mu r_I / |r|^3 (no J2), modern Earth constants.
//  * Body: inertia J_B with every wheel counted as locked to the body; wheel k has axial inertia
//    I_a, unit axis a_k (body axes) and speed Omega_k RELATIVE to the body. The motor torque u_k
//    acts ON the rotor; the body receives -a_k u_k. With h_B = sum I_a Omega_k a_k:
//      (J - sum I_a a_k a_k^T) w_dot = M_gg - w x (J w + h) - sum a_k u_k,
//      Omega_dot_k = u_k / I_a - a_k . w_dot,
//    from dH/dt = M - w x H (H = J w + h, body axes) and the rotor's axial equation
//    I_a (a_k . w_dot + Omega_dot_k) = u_k.
//  * Gravity gradient: M_gg_B = 3 mu / |r|^5 r_B x (J r_B), r_B = C_BI r_I (book §2.8.1).
//  * Kinematics: q_dot = 0.5 q (x) (0, w_B) (math::quat_derivative); C_BI = math::dcm_from_quat
//    of the stage quaternion as it is (not renormalised inside a stage).
//  * Flight software tick at t_k = k h, BEFORE the step from t_k: renormalise q in the state;
//    truth sensor (q, w, r, v, Sun unit vector and tilted-dipole field in body axes: the last two
//    only feed the checksum); PD torque, minimum-norm distribution, saturation by scaling; the
//    motor torques are held over the step (zero-order hold). The tick runs at every step, so its
//    rate is 1/h (10 Hz at the default h = 0.1 s).
//  * Output rows every output_interval_s: the integrated state at t = k * output_interval_s,
//    taken BEFORE that tick's renormalisation. The last row is always the final state (also when
//    the duration is not a whole number of output intervals).
//  * checksum = sum over all ticks of (sum of the components of s_B + sum of those of B_B), with
//    s_B the unit vector spacecraft -> Sun and B_B the field [T], both in body axes at the tick.
//    It depends on the attitude at every tick, and keeps the sensor work from being optimised
//    away.
#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/environment/environment.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/models/mass_properties.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/orbit/frames.hpp"

namespace kosmodyn::bench {

/// State layout of one row: r_I (0..2) [m], v_I (3..5) [m/s], q_BI (6..9, Hamilton, scalar
/// first), w_B (10..12) [rad/s], Omega (13..16, wheel speeds relative to the body) [rad/s].
inline constexpr int kAdcsDayStateSize = 17;
using AdcsDayState = std::array<double, kAdcsDayStateSize>;

struct AdcsDayParams {
  // Time stepping.
  double step_s = 0.1;              ///< RK4 step and flight-software period (the tick runs every step)
  double output_interval_s = 10.0;  ///< a row every this many seconds (a whole number of steps)
  // Epoch and orbit.
  std::string epoch_utc = "2026-03-20T00:00:00Z";
  double altitude_m = 500e3;  ///< above CentralBody::radius_m (circular orbit)
  double inclination_rad = 97.4 * (math::kPi / 180.0);
  double raan_rad = 0.0;
  double argument_of_latitude_rad = 0.0;
  // Body (book moments and positive products, book §2.1; the tensor carries -I_xy etc.).
  double I_x = 120.0, I_y = 100.0, I_z = 80.0;      ///< [kg m^2], wheels counted as locked
  double I_xy = 2.0, I_xz = -1.0, I_yz = 1.5;       ///< [kg m^2]
  double wheel_axial_inertia_kg_m2 = 0.02;          ///< I_a of each of the four wheels
  std::array<double, 4> wheel_speed0_rad_s{0.0, 0.0, 0.0, 0.0};  ///< Omega_k at t = 0
  // Initial attitude: body relative to F_orb-A by the 1-2-3 angles, and the rate offset.
  std::array<double, 3> angles123_rad{5.0 * (math::kPi / 180.0), -3.0 * (math::kPi / 180.0), 4.0 * (math::kPi / 180.0)};
  std::array<double, 3> rate_offset_B_rad_s{0.01 * (math::kPi / 180.0), -0.02 * (math::kPi / 180.0),
                                            0.015 * (math::kPi / 180.0)};  ///< added to the orbital rate
  // Control.
  double nu_rad_s = 0.05;  ///< PD natural frequency: Kp = diag(I) nu^2
  double xi = 0.8;         ///< PD damping ratio: Kd = 2 xi nu diag(I)
  double u_max_N_m = 0.1;  ///< largest motor torque; the whole u is scaled down to it
  // Switches for the tests.
  bool gravity_gradient = true;  ///< off: M_gg = 0
  bool control = true;           ///< off: the wheel commands are zero (the tick still renormalises q and samples)
};

struct AdcsDayBaselineResult {
  std::vector<double> t_s;
  std::vector<AdcsDayState> x;
  double checksum = 0.0;
};

namespace adcs_day_detail {

using math::Mat3;
using math::Quat;
using math::Vec3;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat43 = Eigen::Matrix<double, 4, 3>;
using Vec4 = Eigen::Vector4d;

/// The constants of the right-hand side, computed once.
struct Rhs {
  double mu = 0.0;
  Mat3 J = Mat3::Zero();
  Mat3 J_reduced_inv = Mat3::Zero();  ///< (J - sum I_a a_k a_k^T)^-1
  Mat34 A = Mat34::Zero();            ///< columns a_k
  double I_a = 0.0;
  bool gravity_gradient = true;
};

/// The right-hand side's constants of the day (mu from the central body).
template <typename Params>
inline Rhs make_rhs(const Params& p, double mu) {
  Rhs c;
  c.mu = mu;
  c.J = models::InertiaTensor::from_moments_and_products(p.I_x, p.I_y, p.I_z, p.I_xy, p.I_xz, p.I_yz).matrix();
  c.I_a = p.wheel_axial_inertia_kg_m2;
  c.gravity_gradient = p.gravity_gradient;
  // The book's pyramid (§4.6.2): four axes at alpha = arctan sqrt2 from body x, 90 deg apart about x.
  const double s3 = 1.0 / std::sqrt(3.0);
  c.A.col(0) = Vec3(1, 1, 1) * s3;
  c.A.col(1) = Vec3(1, -1, 1) * s3;
  c.A.col(2) = Vec3(1, -1, -1) * s3;
  c.A.col(3) = Vec3(1, 1, -1) * s3;
  c.J_reduced_inv = (c.J - c.I_a * (c.A * c.A.transpose())).inverse();
  return c;
}

/// dx = f(x) with the held motor torques u. Autonomous: no term depends on t.
inline void derivatives(const Rhs& c, const double* x, const Vec4& u, double* dx) {
  const Eigen::Map<const Vec3> r_I(x + 0), v_I(x + 3), w_B(x + 10);
  const Eigen::Map<const Quat> q_BI(x + 6);
  const Eigen::Map<const Vec4> Omega(x + 13);

  const double r2 = r_I.squaredNorm();
  const double rn = std::sqrt(r2);
  Eigen::Map<Vec3>(dx + 0) = v_I;
  Eigen::Map<Vec3>(dx + 3) = (-c.mu / (r2 * rn)) * r_I;

  Vec3 M_B = Vec3::Zero();
  if (c.gravity_gradient) {
    const Mat3 C_BI = math::dcm_from_quat(q_BI);
    const Vec3 r_B = C_BI * r_I;
    M_B = (3.0 * c.mu / (r2 * r2 * rn)) * r_B.cross(c.J * r_B);
  }
  const Vec3 h_B = c.I_a * (c.A * Omega);
  const Vec3 w_dot = c.J_reduced_inv * (M_B - w_B.cross(c.J * w_B + h_B) - c.A * u);
  Eigen::Map<Vec3>(dx + 10) = w_dot;
  Eigen::Map<Vec4>(dx + 13) = u / c.I_a - c.A.transpose() * w_dot;
  Eigen::Map<Quat>(dx + 6) = math::quat_derivative(q_BI, w_B);
}

}  // namespace adcs_day_detail

/// Runs the ADCS day for duration_s (rounded to a whole number of steps). Throws
/// std::invalid_argument for a step or output interval that is not positive, or an output
/// interval that is not a whole number of steps.
inline AdcsDayBaselineResult run_adcs_day_baseline(const AdcsDayParams& p, double duration_s) {
  using namespace adcs_day_detail;
  namespace env = models::environment;
  namespace orb = models::orbit;
  constexpr int N = kAdcsDayStateSize;

  if (!(p.step_s > 0.0) || !(p.output_interval_s > 0.0) || !(duration_s >= 0.0))
    throw std::invalid_argument("adcs day: step, output interval must be > 0 and the duration >= 0");
  const double h = p.step_s;
  const long long steps_per_row = std::llround(p.output_interval_s / h);
  if (steps_per_row < 1 || std::abs(steps_per_row * h - p.output_interval_s) > 1e-9 * p.output_interval_s)
    throw std::invalid_argument("adcs day: the output interval must be a whole number of steps");
  const long long n_steps = std::llround(duration_s / h);

  // ---- environment: modern Earth, epoch, Sun ephemeris, tilted dipole ----------------------
  const orb::CentralBody body = orb::earth_modern();
  const env::Epoch epoch = env::epoch_from_iso8601_utc(p.epoch_utc, 0.0);
  env::EnvironmentModel em = env::make_environment(epoch, body);
  // The same dipole as scenario/orbit_scenario.cpp (book §6.2.2: B0 = 0.31e-4 T at 6370 km,
  // tilt 11.5 deg; pole longitude -72.68 deg from IGRF-13, not in the book), written the way
  // that file writes it so that the numbers agree to the last bit.
  {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const double B0_T = 0.31e-4, R0_m = 6370e3;
    em.dipole.tilt_rad = 11.5 * kDeg;
    em.dipole.pole_longitude_rad = -72.68 * kDeg;
    em.dipole.P3_T_m3 = B0_T * R0_m * R0_m * R0_m;  // book [6.2-f]: B0 = P3 / r^3
  }

  // ---- constants of the right-hand side ------------------------------------------------------
  const Rhs c = make_rhs(p, body.mu_m3_s2);
  // Minimum-norm distribution u = -A^T (A A^T)^-1 M_c: the 4x3 matrix once.
  const Mat43 P_dist = -c.A.transpose() * (c.A * c.A.transpose()).inverse();
  const Vec3 I_diag(p.I_x, p.I_y, p.I_z);
  const Vec3 Kp = I_diag * (p.nu_rad_s * p.nu_rad_s);
  const Vec3 Kd = I_diag * (2.0 * p.xi * p.nu_rad_s);

  // ---- initial state ----------------------------------------------------------------------
  const orb::CartesianState s0 = orb::state_from_elements(
      orb::circular_elements(body.radius_m + p.altitude_m, p.inclination_rad, p.raan_rad, p.argument_of_latitude_rad),
      body.mu_m3_s2);
  const Mat3 C_BA0 = math::dcm_from_angles(math::kSeq123, Vec3(p.angles123_rad[0], p.angles123_rad[1], p.angles123_rad[2]));
  const Mat3 C_BI0 = C_BA0 * orb::book_a_from_inertial(s0.r_I, s0.v_I);
  const Vec3 w0_B = C_BI0 * orb::orbital_frame_rate_I(s0.r_I, s0.v_I) +
                    Vec3(p.rate_offset_B_rad_s[0], p.rate_offset_B_rad_s[1], p.rate_offset_B_rad_s[2]);
  alignas(64) double x[N];
  Eigen::Map<Vec3>(x + 0) = s0.r_I;
  Eigen::Map<Vec3>(x + 3) = s0.v_I;
  Eigen::Map<Quat>(x + 6) = math::quat_from_dcm(C_BI0);
  Eigen::Map<Vec3>(x + 10) = w0_B;
  for (int k = 0; k < 4; ++k) x[13 + k] = p.wheel_speed0_rad_s[k];

  // ---- output rows, all allocated here ------------------------------------------------------
  const std::size_t n_rows =
      static_cast<std::size_t>(n_steps / steps_per_row) + 1 + (n_steps % steps_per_row != 0 ? 1 : 0);
  AdcsDayBaselineResult out;
  out.t_s.resize(n_rows);
  out.x.resize(n_rows);
  std::size_t row = 0;
  auto record = [&](double t) {
    out.t_s[row] = t;
    std::copy(x, x + N, out.x[row].begin());
    ++row;
  };

  // ---- the loop -----------------------------------------------------------------------------
  alignas(64) double k1[N], k2[N], k3[N], k4[N], xs[N];
  Vec4 u = Vec4::Zero();
  double checksum = 0.0;
  long long until_row = 0;  // steps to the next output row
  for (long long k = 0; k < n_steps; ++k) {
    const double t = static_cast<double>(k) * h;
    if (until_row == 0) {
      record(t);  // the integrated state, before this tick's renormalisation
      until_row = steps_per_row;
    }
    --until_row;

    // Flight-software tick. Renormalise the quaternion in the state (the RK4 drift of |q| is
    // removed once per tick, never inside a stage).
    {
      Eigen::Map<Quat> q(x + 6);
      q /= q.norm();
    }
    const Eigen::Map<const Vec3> r_I(x + 0), v_I(x + 3), w_B(x + 10);
    const Eigen::Map<const Quat> q_BI(x + 6);
    const Eigen::Map<const Vec4> Omega(x + 13);
    const Mat3 C_BI = math::dcm_from_quat(q_BI);
    // Truth sensors: Sun direction (as sample_environment: unit vector spacecraft -> Sun, the
    // low-precision Sun) and tilted-dipole field, body axes. Only the checksum sees them.
    {
      const Vec3 d_I = env::sun_position_low_precision_I(em.sun, t) - r_I;
      const Vec3 s_B = C_BI * (d_I / d_I.norm());
      const Vec3 B_B = C_BI * env::dipole_field_I(em.dipole, env::earth_fixed_from_inertial(em.earth, t), r_I);
      checksum += s_B.sum() + B_B.sum();
    }
    if (p.control) {
      // Quaternion PD about F_orb-A (the reference frame R).
      const Mat3 C_RI = orb::book_a_from_inertial(r_I, v_I);
      const Mat3 C_BR = C_BI * C_RI.transpose();
      const Quat q_BR = math::quat_canonical(math::quat_from_dcm(C_BR));  // shortest way round
      const Vec3 e = 2.0 * q_BR.tail<3>();
      const Vec3 w_BR_B = w_B - C_BI * orb::orbital_frame_rate_I(r_I, v_I);
      const Vec3 h_B = c.I_a * (c.A * Omega);
      const Vec3 M_c = -Kp.cwiseProduct(e) - Kd.cwiseProduct(w_BR_B) + w_B.cross(h_B);
      u = P_dist * M_c;
      const double u_peak = u.cwiseAbs().maxCoeff();
      if (u_peak > p.u_max_N_m) u *= p.u_max_N_m / u_peak;  // keeps the torque direction
    } else {
      u.setZero();
    }

    // Classic RK4 with u held.
    derivatives(c, x, u, k1);
    for (int i = 0; i < N; ++i) xs[i] = x[i] + 0.5 * h * k1[i];
    derivatives(c, xs, u, k2);
    for (int i = 0; i < N; ++i) xs[i] = x[i] + 0.5 * h * k2[i];
    derivatives(c, xs, u, k3);
    for (int i = 0; i < N; ++i) xs[i] = x[i] + h * k3[i];
    derivatives(c, xs, u, k4);
    for (int i = 0; i < N; ++i) x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  record(static_cast<double>(n_steps) * h);  // the final state (on the grid or not)
  out.checksum = checksum;
  return out;
}

}  // namespace kosmodyn::bench
