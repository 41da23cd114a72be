#pragma once
// A reaction wheel ("electric motor-flywheel", book §1.11 and §4.3, Fig. 4.11) as plain data and
// pure functions. The spacecraft assembly (sim/spacecraft/) owns the wheel's states and modes and
// calls these functions inside its right-hand side; nothing here keeps state.
//
// Signs (book §4.1, digest book_ch3_4 §0): the wheel's COMMAND is the control torque it is to
// apply to the spacecraft along +axis, M = -dH/dt (so a PD law's body torque can be wired to a
// wheel without a sign). The motor's torque on the ROTOR is the opposite, and the rotor obeys
//   I_a (a . w_dot + Omega_dot) = M_m,   M_m = M_e - M_f                     (book (1.6), [E11.2])
// with Omega the speed relative to the body, M_e the electromagnetic torque and M_f friction.
// The body receives -M_m a. The book's model of M_e (§4.3, Fig. 4.11):
//   M_e = (1 + a sin n gamma) k(Omega) M(u)
// with M(u) the input characteristic (slope k_M, saturation, threshold) followed by an optional
// first-order lag tau, k(Omega) the torque-speed factor (1 at low speed, 0 at Omega_max, book
// Fig. 1.46), and the cogging term (1 + a sin n gamma) with the rotor angle gamma.
//
// Friction (beyond the book's dry + viscous, as Basilisk and 42 offer): Stribeck,
//   M_f = [M_c + (M_s - M_c) exp(-(Omega/Omega_s)^2)] sign(Omega) + k_B Omega,
// which is the book's M_T sign(Omega) + k_B Omega when M_s = M_c. At Omega = 0 the wheel sticks
// while the drive torque stays within M_s; stick and slip are located events of the assembly,
// never smoothed (a tanh would change the static error of book Ex. 4.1).
//
// Imbalance (jitter, as Basilisk's and 42's wheels have; not in the book): a static imbalance U_s
// (rotor mass times centre-of-mass offset) and a dynamic imbalance U_d (the rotor's product of
// inertia about its axis), rotating with the rotor angle gamma. On the body they give
//   F_B = U_s Omega^2 e_r(gamma),     tau_B = r_w x F_B - U_d Omega^2 e_t(gamma),
// e_r = cos gamma e_1 + sin gamma e_2, e_t = -sin gamma e_1 + cos gamma e_2, (e_1, e_2, a) a
// right-handed body-fixed triad: the centripetal pull of the offset mass, and the reaction to the
// turning transverse momentum U_d Omega e_r of a tilted rotor. The force is internal to the
// spacecraft (it shakes the bus about the system's centre of mass, which the orbit state is), so
// only its torque acts on the attitude; the force is reported for jitter analysis.
#include <limits>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::actuators {

using math::Vec3;

/// What the command input means.
enum class WheelCommandMode {
  Torque,  ///< command = control torque on the body along +axis [N m]
  Speed,   ///< command = wheel speed relative to the body [rad/s], held by an inner speed loop
};

/// Torque-speed characteristic k(Omega) (book Fig. 1.46).
enum class TorqueSpeedCurve {
  None,    ///< k = 1 at every speed (the speed limit is then the located over-speed event)
  Linear,  ///< k = 1 up to knee_speed, falling linearly to 0 at max_speed (back-EMF limited drive)
  Table,   ///< k(|Omega|) interpolated linearly in a table (speeds ascending)
};

struct WheelDriveParams {
  double gain = 1.0;  ///< k_M: demanded torque per commanded torque (book §4.5.1) [-]
  double max_torque_Nm = std::numeric_limits<double>::infinity();  ///< saturation of M(u)
  double threshold_Nm = 0.0;  ///< |k_M u| below this gives no torque (breakaway zone of Fig. 4.10)
  double lag_s = 0.0;         ///< first-order lag tau (book §4.3); 0: no lag, no state
  TorqueSpeedCurve curve = TorqueSpeedCurve::None;
  double knee_speed_rad_s = 0.0;           ///< Linear: where k starts to fall
  std::vector<double> table_speed_rad_s;   ///< Table: |Omega| knots, ascending, first 0
  std::vector<double> table_factor;        ///< Table: k at the knots, in [0, 1]
  /// Speed mode: the inner loop's proportional gain, rotor torque = K (Omega_cmd - Omega).
  double speed_loop_gain_Nm_s = 0.0;
};

struct WheelFrictionParams {
  double coulomb_Nm = 0.0;             ///< M_c (book's dry friction M_T)
  double static_Nm = 0.0;              ///< M_s >= M_c, breakaway torque (Stribeck peak)
  double stribeck_speed_rad_s = 0.0;   ///< Omega_s; 0 means no Stribeck term (M_s acts at rest only)
  double viscous_Nm_s = 0.0;           ///< k_B (book §4.3)
  bool has_dry() const { return coulomb_Nm > 0.0 || static_Nm > 0.0; }
};

struct WheelCoggingParams {
  double amplitude = 0.0;  ///< a, relative (book §4.3)
  int pole_pairs = 0;      ///< n
};

struct WheelImbalanceParams {
  double static_kg_m = 0.0;    ///< U_s = rotor mass x centre-of-mass offset
  double dynamic_kg_m2 = 0.0;  ///< U_d = rotor product of inertia about its axis
  Vec3 position_B = Vec3::Zero();  ///< wheel centre relative to the spacecraft's centre of mass [m]
  bool any() const { return static_kg_m != 0.0 || dynamic_kg_m2 != 0.0; }
};

struct WheelPowerParams {
  double motor_efficiency = 1.0;  ///< mechanical/electrical in motoring, in (0, 1]
  double drive_efficiency = 1.0;  ///< electronics, in (0, 1]
  double idle_power_W = 0.0;      ///< electronics standby
  bool regenerative = false;      ///< braking returns power (book §4.7 end); else braking costs 0
};

struct ReactionWheelParams {
  std::string name;
  Vec3 axis_B = Vec3::UnitX();     ///< unit spin axis in body axes
  double inertia_kgm2 = 0.0;       ///< axial inertia I_a (J_m of the book)
  double max_speed_rad_s = std::numeric_limits<double>::infinity();  ///< hard speed limit (event)
  WheelCommandMode mode = WheelCommandMode::Torque;
  WheelDriveParams drive;
  WheelFrictionParams friction;
  WheelCoggingParams cogging;
  WheelImbalanceParams imbalance;
  WheelPowerParams power;
  /// Two body-fixed unit vectors completing (e_1, e_2, axis) to a right-handed triad: the
  /// reference of the rotor angle gamma (filled by validate()).
  Vec3 e1_B = Vec3::UnitY(), e2_B = Vec3::UnitZ();

  double max_momentum_Nms() const { return inertia_kgm2 * max_speed_rad_s; }
  bool needs_angle() const { return cogging.amplitude != 0.0 || imbalance.any(); }
  bool has_lag() const { return drive.lag_s > 0.0; }
};

/// Checks the parameters (finite, in range, axis non-zero, table ascending, M_s >= M_c ...),
/// normalises the axis and fills e1_B, e2_B. Throws std::invalid_argument naming the field.
void validate(ReactionWheelParams& w);

/// The input characteristic M(u) of the drive (book Fig. 4.10, §4.3 item 1): k_M u saturated at
/// max_torque, zero below threshold. In the rotor's sign: u is the torque demanded on the rotor.
inline double input_characteristic_Nm(const WheelDriveParams& d, double u_Nm) {
  const double m = d.gain * u_Nm;
  if (m < d.threshold_Nm && m > -d.threshold_Nm) return 0.0;
  return m > d.max_torque_Nm ? d.max_torque_Nm : (m < -d.max_torque_Nm ? -d.max_torque_Nm : m);
}

/// k(Omega) for a demanded rotor torque M: the back-EMF limit acts only when the torque would
/// raise |Omega| (motoring); braking keeps k = 1.
double torque_speed_factor_curve(const ReactionWheelParams& w, double Omega_rad_s);
inline double torque_speed_factor(const ReactionWheelParams& w, double Omega_rad_s, double M_demand_Nm) {
  if (w.drive.curve == TorqueSpeedCurve::None || M_demand_Nm * Omega_rad_s <= 0.0) return 1.0;
  return torque_speed_factor_curve(w, Omega_rad_s);
}

/// The cogging factor 1 + a sin(n gamma).
double cogging_factor_sine(const WheelCoggingParams& c, double gamma_rad);
inline double cogging_factor(const WheelCoggingParams& c, double gamma_rad) {
  return c.amplitude == 0.0 ? 1.0 : cogging_factor_sine(c, gamma_rad);
}

/// Sliding friction torque opposing the motion in `direction` (+1, -1) at speed Omega; the
/// Stribeck and Coulomb parts take the sign of `direction` (which is sign(Omega) while sliding, and
/// the sign of the motion about to start at breakaway), the viscous part k_B Omega.
double sliding_friction_Nm(const WheelFrictionParams& f, double Omega_rad_s, int direction);

/// Breakaway torque: the largest drive torque a stuck wheel resists (M_s, or M_c if M_s = 0).
inline double breakaway_torque_Nm(const WheelFrictionParams& f) { return f.static_Nm > f.coulomb_Nm ? f.static_Nm : f.coulomb_Nm; }

/// Electrical power drawn [W] for electromagnetic torque M_e (on the rotor) at relative speed Omega.
double electrical_power_W(const WheelPowerParams& p, double M_e_Nm, double Omega_rad_s);

/// Imbalance force and torque on the body, body axes.
struct ImbalanceLoad {
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();
};
ImbalanceLoad imbalance_load_B(const ReactionWheelParams& w, double Omega_rad_s, double gamma_rad);

// ---- presets of the book's wheels (§1.11, §4.2; digest book_ch1 §7.2 and book_ch3_4 V9) -------

/// Names: "DM1-20", "DM20-250", "ring", "ball_axis". Each fills inertia, max speed and max torque
/// from the book's figures. Throws std::invalid_argument for another name (the message lists them).
ReactionWheelParams wheel_preset(const std::string& name);
std::vector<std::string> wheel_preset_names();

}  // namespace kosmodyn::models::actuators
