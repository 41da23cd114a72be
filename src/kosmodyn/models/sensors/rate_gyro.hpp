#pragma once
// Rate gyros (book §1.8; digest book_ch1 §2.4, S12-S14): the two-degree-of-freedom rate gyro (DUS)
// with its frame ("gimbal") dynamics, and the digital rate sensor's error model, on the common
// output chain.
//
// Frame dynamics, one measuring axis (book (1.3), with the digest's corrections §5 items 1-5):
//   J beta'' + h beta' + c beta + M_T sign(beta') = G psi' cos(beta)
// J the frame + rotor inertia about the output axis Ox_p, h viscous damping, c the spring (or the
// "electric spring" of the force-rebalance variant, book [E8.10]), M_T dry friction, G = J_p Omega
// the rotor momentum, psi' the rate about the input axis. The linear model (1.4) drops M_T and
// cos(beta). The pick-off reads u = k_DU beta, calibrated so that k_DU k = 1 with k = G/c (book
// [E8.6]), hence the readout
//   u = k1 (c / G) beta            [rad/s]   (k1 = 1 after calibration, book [E8.10])
// and the transfer function W(s) = u/psi' = k1 nu^2 / (s^2 + 2 xi nu s + nu^2), nu = sqrt(c/J),
// xi = h / (2 sqrt(J c)) (book [E8.7]). Steady state beta = (G/c) psi' (1.5); threshold
// psi'_min = M_T / G at beta = 0 ([E8.8]).
// Sign convention (digest §5 item 8: pick one and test it): beta > 0 for psi' > 0 about the input
// axis, the input axis being row i of the mounting C_SB.
// The force-rebalance ("electric spring") variant has the same equations: c and h are the
// rebalance loop's stiffness and damping, the output is the torquer current scaled by k1 (book
// [E8.10]); it is the same model with other numbers.
// Not modelled (not in the book): the cross-axis rate about the spin axis (G sin(beta) terms), the
// frame's reaction to the base's angular acceleration about the output axis, frame stops.
//
// Dry friction is a stick-slip law (digest §5 item 10), not smoothed: a frame at rest stays at rest
// while |G psi' cos(beta) - c beta| <= M_T (frame_sticks()). Two ways to integrate the frames:
//  * inside the sensor (propagate_frame(), used by sample_rate_gyro()): the frames are discrete
//    state advanced from one sample to the next by RK4 substeps (at most 0.05 / nu each) under a
//    first-order hold of the rate between the two samples, with stick detection at each substep;
//  * as state components of the spacecraft assembly (exact, with located events): the right-hand
//    side frame_derivative(), the guard frame_rate (beta' = 0 while sliding) and
//    frame_breakaway_margin (|drive| - M_T = 0 while stuck).
#include <complex>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"

namespace kosmodyn::models::sensors {

struct GyroFrameParams {
  double inertia_kgm2 = 0.0;       ///< J: frame + rotor about the output axis
  double damping_Nms_rad = 0.0;    ///< h
  double stiffness_Nm_rad = 0.0;   ///< c (spring or rebalance loop)
  double momentum_Nms = 0.0;       ///< G = J_p Omega
  double dry_friction_Nm = 0.0;    ///< M_T
  bool cos_beta = true;            ///< true: the nonlinear model (1.3); false: G psi' without cos(beta)
  double output_gain = 1.0;        ///< k1 (1 after calibration)
};

/// nu = sqrt(c/J) [rad/s], xi = h/(2 sqrt(J c)), k = G/c [s], psi'_min = M_T/G [rad/s].
double frame_natural_frequency(const GyroFrameParams& f);
double frame_damping_ratio(const GyroFrameParams& f);
double frame_gain_s(const GyroFrameParams& f);
double frame_threshold_rate(const GyroFrameParams& f);
/// A frame with natural frequency nu and damping xi for given J and G: c = J nu^2 and
/// h = 2 xi sqrt(J c) (the corrected form of book L905, digest §5 item 2).
GyroFrameParams frame_for_bandwidth(double nu_rad_s, double xi, double inertia_kgm2, double momentum_Nms);

/// W(j omega) of the linear model, readout over rate (book [E8.7], [E8.9]).
std::complex<double> frame_frequency_response(const GyroFrameParams& f, double omega_rad_s);
/// R(omega) = |W(j omega)| and phi(omega) = arg W by atan2, continuous from 0 to -pi (digest §5 item 3).
double frame_magnitude(const GyroFrameParams& f, double omega_rad_s);
double frame_phase_rad(const GyroFrameParams& f, double omega_rad_s);

struct GyroFrameState {
  double beta_rad = 0.0;
  double beta_dot_rad_s = 0.0;
  bool stuck = true;  ///< at rest held by dry friction (only with M_T > 0)
};

/// G psi' cos(beta) - c beta: the torque the dry friction must hold for the frame to stay at rest.
double frame_drive_torque(const GyroFrameParams& f, double beta_rad, double rate_rad_s);
/// A frame at rest sticks: |drive| <= M_T.
inline bool frame_sticks(const GyroFrameParams& f, double beta_rad, double rate_rad_s) {
  const double d = frame_drive_torque(f, beta_rad, rate_rad_s);
  return d <= f.dry_friction_Nm && d >= -f.dry_friction_Nm;
}
/// Guard while stuck: |drive| - M_T (breakaway at a rising zero).
inline double frame_breakaway_margin(const GyroFrameParams& f, double beta_rad, double rate_rad_s) {
  const double d = frame_drive_torque(f, beta_rad, rate_rad_s);
  return (d < 0 ? -d : d) - f.dry_friction_Nm;
}

struct FrameDerivative {
  double beta_dot = 0.0;
  double beta_ddot = 0.0;
};
/// The right-hand side of (1.3) (or (1.4)); a stuck frame has zero derivatives. While sliding,
/// the friction acts against beta' (against the drive at beta' = 0, the instant of breakaway).
FrameDerivative frame_derivative(const GyroFrameParams& f, const GyroFrameState& x, double rate_rad_s);

/// Advances a frame over dt under a rate going linearly from rate0 to rate1 (first-order hold):
/// RK4 substeps of at most 0.05/nu (and dt/4), a sliding frame stops and sticks when beta'
/// changes sign within a substep and the friction can hold it, a stuck frame breaks away when
/// |drive| exceeds M_T (then integrated from rest).
void propagate_frame(const GyroFrameParams& f, GyroFrameState& x, double rate0_rad_s, double rate1_rad_s, double dt_s);

/// The readout k1 (c/G) beta [rad/s].
inline double frame_readout(const GyroFrameParams& f, const GyroFrameState& x) {
  return f.output_gain * f.stiffness_Nm_rad / f.momentum_Nms * x.beta_rad;
}

void validate(const GyroFrameParams& f, const std::string& who);

// ---- the sensor ---------------------------------------------------------------------------------

/// A rate gyro unit of 1 to 3 measuring axes: the rows of chain.C_SB are the input axes. The
/// chain's unit is rad/s.
struct RateGyroParams {
  std::string name;
  OutputChainParams chain;
  bool frame_dynamics = false;  ///< each axis through the frame dynamics above (else ideal, W = 1)
  GyroFrameParams frame;        ///< the same frame on every axis
};

struct RateGyroState {
  OutputChainState chain;
  std::array<GyroFrameState, kMaxAxes> frames{};
  Vec3 last_rate_S = Vec3::Zero();  ///< the input at the previous sample (first-order hold)
  double last_t_s = 0.0;
  bool started = false;
};

void validate(const RateGyroParams& p);
RateGyroState make_rate_gyro_state(const RateGyroParams& p, const NoiseStream& noise);

/// One sample at t: w_B the true body rate [rad/s] (truth: sc.w_B). value[i] = measured rate
/// about input axis i [rad/s]. With frame dynamics the frames are advanced from the previous
/// sample (they start at rest at the first one: the sensor is switched on there).
ChainOutput sample_rate_gyro(const RateGyroParams& p, RateGyroState& s, double t_s, const Vec3& w_B);

// ---- the book's digital rate sensor (§1.8 L931-935, digest §4.2 rows 32-36, §7.2) ---------------

/// Two-axis digital rate sensor: bias 0.3 deg/h, noise 0.1 deg/h (1 sigma per sample: the book
/// gives bounds, read here as the 1-sigma figure), LSB 2e-3 deg/h, range 0.5 deg/s (nominal) or
/// 2 deg/s (extended), input axes = the first two rows of `C_SB`, sample period `period_s`.
/// The book's bandwidth "up to 5 Hz" (L911) is available as frame dynamics with nu = 2 pi 5 rad/s,
/// xi = 0.707, switched off here (frame_dynamics = false): at the usual 10 Hz sampling a 5 Hz
/// bandwidth is at the Nyquist frequency and the frame only delays the signal by about 2 xi / nu.
RateGyroParams digital_rate_sensor_preset(const std::string& name, const Mat3& C_SB, double period_s, bool extended_range);
/// Three two-axis units covering every body axis twice (book L911: "full duplication"): measuring
/// (x, y), (y, z), (z, x).
std::array<RateGyroParams, 3> digital_rate_sensor_redundant_set(double period_s, bool extended_range);

}  // namespace kosmodyn::models::sensors
