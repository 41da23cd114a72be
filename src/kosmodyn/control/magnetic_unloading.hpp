#pragma once
// Magnetic momentum unloading and detumbling laws (book §6.2.3-§6.2.4; digest
// reference/book_ch6_8.md §1.7, §1.8, §2.5-§2.7, §5 items 1-3, 16, 30; features F9-F13, F16).
// Pure functions over plain data: measurements in (field B_B from a magnetometer, momenta from the
// rate sensors and wheel tachometers), dipole commands out. The relays' latched values U(n-1) live
// in small state structs that the caller owns and passes in; nothing is hidden.
//
// Signs. The external torque on the spacecraft changes its total angular momentum,
// dk_c/dt = M (+ other external torques), and with ideal stabilisation the wheels take it,
// dH/dt = M (book (4.2)). Unloading needs sign M = -sign k_c. All vectors are body axes (_B).
//
// * Cross-product law (6.3)-(6.5): P = c (k_c x B)/B^2 gives M = P x B = -c [k_c - b (b . k_c)],
//   b = B/|B|: the part of k_c perpendicular to B decays at the rate c [1/s]; the useful torque
//   along k_c is -c |k_c| sin^2(alpha) ([6.2-j], alpha the angle between k_c and B); nothing can
//   be done along B. Variant (6.6): P = c1 (k_c x B) with a constant c1 = c/B^2 (the efficiency
//   then varies with B^2). The book's relay variants (b) and (c) of §6.2.3 are options. Saturation
//   (not in the book; the physical limit) scales the whole dipole so that every axis is within
//   its limit: the direction, and so the direction of the torque, is kept.
// * The Meteor two-magnet relay (§6.2.4, Fig. 6.8): magnets on body x and z, a one-axis
//   magnetometer on y (radial in F_orb-A for the orbit-stabilised body), hysteresis on the wheel
//   momenta H_x, H_z (on above H_p, off below H_0, hold in between: U(n-1), trap 30) and a gate
//   |B_y| > B_*. The book prints P_x = P0 U_B U_z, P_z = P0 U_B U_x; with M = P x B this gives
//   M_z = +P0 |B_y| U_z, which ADDS to H_z (digest §5 item 3). The corrected law, the one (6.6)
//   reduces to with only B_y known, is P_x = -P0 U_B U_z, P_z = +P0 U_B U_x, so that
//   M_x = -P0 |B_y| U_x and M_z = -P0 |B_y| U_z. MeteorSign::AsPrinted keeps the book's sign for
//   comparison only.
// * The three-magnet system (§6.2.4, Fig. 6.9): three coils on the body axes, a 3-axis
//   magnetometer and the cross-product law; first detumbling with epsilon = I w (the rate
//   sensors), the wheels enabled when |I w| has fallen below a level; then unloading of
//   k_c = I w + H (or H alone without slews) with on/off hysteresis on |k_c|.
// * B-dot detumbling (not in the book; the law users expect first): P = -(k/|B|^2) dB_B/dt with
//   dB_B/dt from two magnetometer samples, or from the rates, dB_B/dt ~ -w x B_B (the field's
//   own motion along the orbit neglected). With the rates, M = -k [w - b (b . w)] and the
//   rotational energy can only decrease (w . M = -k |w_perp|^2). With the measured field rate the
//   body is brought to turn with the field, about twice the orbital rate on a polar orbit (the
//   dipole field direction turns twice per orbit in inertial space). Gain (Avanzini & Giulietti,
//   "Magnetic detumbling of a rigid spacecraft", J. Guidance, Control, and Dynamics 35(4), 2012,
//   doi 10.2514/1.53074): k = 2 omega_orb (1 + sin xi_m) J_min, with xi_m the inclination of the
//   orbit to the geomagnetic equator and J_min the smallest principal moment of inertia: the
//   value that makes the slowest averaged mode decay fastest (quasi-minimum detumbling time, also
//   with coil saturation). Their law is m = (k/|B|) b x w, the rate form here.
#include <Eigen/Core>
#include <limits>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

// ---- common pieces -------------------------------------------------------------------------------

/// Total angular momentum k_c = I w + H (book [6.1-h]; digest §1.4, §2.4): the trigger that a
/// programmed slew does not disturb. I_B the spacecraft's inertia, w_B from the rate sensors, H_B
/// the wheels' momentum from the tachometers (sum I_m Omega a).
Vec3 total_momentum_B(const Mat3& I_B, const Vec3& w_B, const Vec3& H_wheels_B);

/// On/off levels of a relay with hysteresis (Schmitt trigger, book §6.1 Fig. 6.2 and §6.2.4):
/// on when |x| > on_level (H_p), off when |x| < off_level (H_0), held in between.
struct HysteresisLevels {
  double on_level = 0.0;   ///< H_p > off_level
  double off_level = 0.0;  ///< H_0 >= 0
};
/// Throws std::invalid_argument unless 0 <= off_level < on_level, both finite.
void validate(const HysteresisLevels& h, const char* function);
/// U(n) from x and U(n-1) (book §6.2.4): sign(x) if |x| > on; 0 if |x| < off; else U(n-1).
int hysteresis_relay(const HysteresisLevels& h, double x, int previous);

/// A dipole command with its saturation and the torque it makes in the field it was computed for.
struct DipoleCommand {
  Vec3 dipole_B_Am2 = Vec3::Zero();       ///< after saturation
  Vec3 unsaturated_B_Am2 = Vec3::Zero();  ///< what the law asked for
  double scale = 1.0;                     ///< dipole = scale * unsaturated, scale in [0, 1]
  bool saturated = false;
  Vec3 torque_B_Nm = Vec3::Zero();        ///< P x B, eq. (6.2)
};

/// Scales P as a whole so that |P_i| <= max_i on every body axis (three orthogonal coils); the
/// direction is kept. max components > 0 (infinity allowed). Returns the scaled vector and sets
/// *scale when given.
Vec3 saturate_dipole_keep_direction(const Vec3& P_B_Am2, const Vec3& max_dipole_Am2, double* scale = nullptr);

// ---- the cross-product law (6.3)-(6.6) -----------------------------------------------------------

enum class CrossProductGain {
  Normalised,  ///< (6.4): P = c (k x B)/B^2, gain c [1/s]
  Constant,    ///< (6.6): P = c1 (k x B), gain c1 [A m^2 / (N m s T)]
};
enum class CrossProductVariant {
  Linear,         ///< (a): linear in k and B
  RelayMomentum,  ///< (b): k_i -> relay_momentum_Nms * U_i, U_i in {-1, 0, 1} (|k_i| > deadband)
  RelayDipole,    ///< (c): P_i = relay_dipole_Am2_i * sign(rhs_i) where |rhs_i| > threshold, else 0
};
struct CrossProductLawParams {
  CrossProductGain gain_form = CrossProductGain::Normalised;
  double gain = 0.0;  ///< c [1/s] or c1, > 0
  CrossProductVariant variant = CrossProductVariant::Linear;
  double relay_momentum_Nms = 0.0;           ///< (b): the level a relay k_i stands for
  double relay_momentum_deadband_Nms = 0.0;  ///< (b): |k_i| at or below this gives U_i = 0
  Vec3 relay_dipole_Am2 = Vec3::Zero();      ///< (c): the discrete moment per axis
  double relay_dipole_threshold_Am2 = 0.0;   ///< (c): |rhs_i| at or below this gives 0
  /// Per-axis coil limits (three coils on the body axes); the Linear and RelayMomentum dipoles are
  /// scaled as a whole to fit. Infinity: no limit.
  Vec3 max_dipole_Am2 = Vec3::Constant(std::numeric_limits<double>::infinity());
};
void validate(const CrossProductLawParams& p);
/// The dipole of the cross-product law for the momentum to unload k_B [N m s] (k_c, H, or I w for
/// detumbling) in the measured field B_B [T]. Throws for B = 0 or non-finite inputs.
DipoleCommand cross_product_law(const CrossProductLawParams& p, const Vec3& k_B_Nms, const Vec3& B_B_T);

// ---- the Meteor two-magnet relay (§6.2.4, Fig. 6.8) ----------------------------------------------

enum class MeteorSign {
  Corrected,  ///< P_x = -P0 U_B U_z, P_z = +P0 U_B U_x (digest §2.6, §5 item 3): unloads
  AsPrinted,  ///< P_x = +P0 U_B U_z, P_z = +P0 U_B U_x (the book's print): H_z grows
};
struct MeteorRelayParams {
  double dipole_Am2 = 400.0;  ///< P0 of each magnet (book §6.2.1: 400 A m^2 in the later Meteors)
  double field_gate_T = 0.0;  ///< B_*: the magnets work only where |B_y| > B_* (>= 0)
  HysteresisLevels momentum;  ///< H_p, H_0 of the wheel momenta H_x, H_z
  MeteorSign sign = MeteorSign::Corrected;
};
void validate(const MeteorRelayParams& p);
struct MeteorRelayState {
  int U_x = 0;  ///< U_x(n-1), starts at 0 (digest §5 item 30)
  int U_z = 0;
};
struct MeteorRelayOutput {
  Vec3 dipole_B_Am2 = Vec3::Zero();  ///< (P_x, 0, P_z)
  int U_B = 0, U_x = 0, U_z = 0;
};
/// One sample: B_y from the one-axis magnetometer, H_x and H_z from the wheel tachometers. Updates
/// state (U_x, U_z) and returns the magnets' moments.
MeteorRelayOutput meteor_relay_step(const MeteorRelayParams& p, MeteorRelayState& state, double B_y_T, double H_x_Nms, double H_z_Nms);

// ---- the three-magnet system (§6.2.4, Fig. 6.9) --------------------------------------------------

enum class ThreeMagnetMode {
  Detumbling,  ///< epsilon = I w, wheels off
  Unloading,   ///< wheels on; unloading of k_c (or H) with hysteresis on |k|
};
struct ThreeMagnetParams {
  CrossProductLawParams law;
  HysteresisLevels unloading;           ///< on/off levels of |k_c| (or |H|)
  double detumbled_momentum_Nms = 0.0;  ///< |I w| below this ends detumbling (> 0)
  bool use_total_momentum = true;       ///< k_c = I w + H; false: H alone (no slews, §6.2.4)
};
void validate(const ThreeMagnetParams& p);
struct ThreeMagnetState {
  ThreeMagnetMode mode = ThreeMagnetMode::Detumbling;
  int unloading = 0;  ///< hysteresis state of |k|: 1 unloading, 0 idle
};
struct ThreeMagnetOutput {
  DipoleCommand command;
  ThreeMagnetMode mode = ThreeMagnetMode::Detumbling;
  bool wheels_enabled = false;
  bool coils_active = false;  ///< detumbling, or unloading switched on
};
ThreeMagnetOutput three_magnet_step(const ThreeMagnetParams& p, ThreeMagnetState& state, const Vec3& B_B_T, const Mat3& I_B,
                                    const Vec3& w_B, const Vec3& H_wheels_B);

// ---- B-dot detumbling ----------------------------------------------------------------------------

/// k = 2 omega_orb (1 + sin xi_m) J_min [N m s] (Avanzini & Giulietti 2012; see the header).
/// omega_orb > 0, xi_m in [0, pi], J_min > 0.
double bdot_gain_Nms(double orbital_rate_rad_s, double geomagnetic_inclination_rad, double min_inertia_kgm2);
/// dB/dt from two magnetometer samples (B_now - B_prev)/dt, body axes [T/s]; dt > 0.
Vec3 field_rate_from_samples(const Vec3& B_now_B_T, const Vec3& B_prev_B_T, double dt_s);
/// dB/dt from the body rate, -w x B (the field's own motion along the orbit neglected) [T/s].
Vec3 field_rate_from_body_rate(const Vec3& w_B, const Vec3& B_B_T);
struct BdotParams {
  double gain_Nms = 0.0;  ///< k > 0
  Vec3 max_dipole_Am2 = Vec3::Constant(std::numeric_limits<double>::infinity());
};
void validate(const BdotParams& p);
/// P = -(k/|B|^2) dB/dt, saturated keeping its direction. Throws for B = 0 or non-finite input.
DipoleCommand bdot_law(const BdotParams& p, const Vec3& B_dot_B_T_s, const Vec3& B_B_T);

}  // namespace kosmodyn::control
