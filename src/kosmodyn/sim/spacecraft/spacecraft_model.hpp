#pragma once
// The spacecraft assembly's const model: one rigid body on its orbit (the orbit_attitude model),
// and flat, per-type arrays of components in four roles (design.md, "Composing a spacecraft"):
//
//   state components   own continuous states and exchange momentum with the body
//                      (reaction wheels now; CMG gimbals, array drives, gyro frames later);
//   force/torque       components without state (the disturbance torques now; jets and
//                      magnetorquers later) add to the body's sums;
//   sensors            sampled at their ticks through their error models (the `truth` sensor now);
//   flight software    sampled modules reading sensor and module outputs, writing held commands.
//
// Sensors and modules talk over a bus of named, typed slots (unit, frame, size), resolved at load
// into offsets (SignalRef); at run time only offsets remain. A component type is a struct here,
// its parameters plain data, its law a pure function in models/ or control/; the right-hand side
// and the tick loop dispatch over the closed set of types by a switch, never a virtual call.
//
// How to add a component type: docs/acs.md ("Adding a component type").
#include <Eigen/Core>
#include <array>  // issue 13: the yaw Sun sensors
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kosmodyn/control/attitude_determination.hpp"
#include "kosmodyn/control/attitude_laws.hpp"
#include "kosmodyn/control/jet_slew.hpp"
#include "kosmodyn/control/thruster_allocation.hpp"
#include "kosmodyn/models/actuators/thruster_ramp.hpp"
#include "kosmodyn/models/actuators/reaction_wheel.hpp"
#include "kosmodyn/models/actuators/thruster.hpp"
#include "kosmodyn/models/actuators/magnetorquer.hpp"
#include "kosmodyn/control/jet_unloading.hpp"
#include "kosmodyn/control/magnetic_unloading.hpp"
#include "kosmodyn/control/gravity_gradient_unloading.hpp"
#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_steering.hpp"
#include "kosmodyn/control/dgcmg_steering.hpp"  // ---- DGCMG / VSCMG steering (issue 15)
#include "kosmodyn/control/earth_acquisition.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"
#include "kosmodyn/control/solar_array_pointing.hpp"
#include "kosmodyn/models/actuators/solar_array_drive.hpp"
#include "kosmodyn/models/variable_mass.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "kosmodyn/sim/spacecraft/sensor_components.hpp"

namespace kosmodyn::sim::spacecraft {

using math::Mat3;
using math::Vec3;

// ---- the bus -----------------------------------------------------------------------------------

/// One named slot: "gyro.rate_B" with its unit, frame and size. Frames: "B" (body axes), "I"
/// (inertial axes), "BI" (an attitude q_BI), "" (a scalar or a per-wheel list without a frame).
struct Slot {
  std::string name;
  std::string unit;
  std::string frame;
  std::size_t offset = 0;
  std::size_t size = 1;
  int producer_order = -1;  ///< position of the producing module in the tick (-1: a sensor)
};

/// A resolved input: where to read, how many numbers, and whether it reads the previous tick's
/// value (a declared one-tick delay).
struct SignalRef {
  std::size_t offset = 0;
  std::size_t size = 0;
  bool delayed = false;
  bool wired() const { return size > 0; }
};

// ---- state components ----------------------------------------------------------------------------

/// How a wheel fails. NoTorque: the drive gives nothing (the rotor coasts under friction);
/// StuckCommand: the drive keeps its last command; Seized: the bearing locks the rotor to the body
/// at once (the body takes its momentum), for good.
enum class WheelFailureMode : std::uint8_t { None, NoTorque, StuckCommand, Seized };
struct WheelFailure {
  WheelFailureMode mode = WheelFailureMode::None;
  double time_s = 0.0;
};

struct WheelComponent {
  models::actuators::ReactionWheelParams params;
  SignalRef command;           ///< torque [N m] (control torque on the body) or speed [rad/s]
  double initial_speed_rad_s = 0.0;
  /// A constant command instead of a wired one (the rigid_body kind's motor torques).
  std::optional<double> fixed_command;
  /// An ideal speed loop holds the speed relative to the body for ever (a constant-speed momentum
  /// wheel, book §2.7.2): the rotor is locked to the body at its speed, the loop's torque is
  /// I_a a . w_dot (the rigid_body kind's constant_speed rotors).
  bool held_speed = false;
  /// A failure injected at a time (issue 12): the distribution stops using the wheel.
  WheelFailure failure;
};

/// A single-gimbal control moment gyro (issue 15; models/actuators/cmg.hpp): a state component
/// whose gimbal angle beta is a continuous state. The gimbal rate is commanded from the bus [rad/s],
/// clipped to the rate limit at the latch and held to the next one (like a wheel's command); the
/// gimbal follows it exactly (an ideal rate loop; the gimbal's own inertia only with a drive model below). Its
/// momentum h = G g(beta) joins the body's, and its rate dh/dt = beta' G (h x g) is the reaction
/// on the body (spacecraft_cmgs.cpp).
/// ---- CMG gimbal dynamics and failures (issue 15, G19, G27; spacecraft_cmgs.cpp)
/// How the gimbal follows its rate command: Ideal, exactly (no gimbal inertia, as above); RateLoop,
/// beta'' = (lambda - beta')/T (a stiff loop that cancels its load); Book, the drive of book §5.4.4
/// (models/actuators/cmg.hpp gimbal_drive_derivative) with the gyroscopic load on the gimbal. With
/// RateLoop and Book the gimbal rate is a state and its momentum I_g beta' h joins the body's.
enum class CmgDriveModel : std::uint8_t { Ideal, RateLoop, Book };
/// A CMG failure at a time (G27): Stop, the gimbal locks (its rate to zero at once, the body takes
/// the gimbal's momentum); FreeWheel, the drive loses power and the gimbal turns under its load
/// alone, I_g (beta'' + h.w') = h.(-w x G g) - brake (needs a gimbal inertia and a drive model).
/// ---- VSCMG null motion and failures (review): RotorLoss, a variable-speed rotor's speed loop and acceleration
/// command are lost: from then on Omega' = 0 (it keeps its speed relative to the gimbal; no bearing friction),
/// the gimbal goes on as commanded.
enum class CmgFailureMode : std::uint8_t { None, Stop, FreeWheel, RotorLoss };
struct CmgFailure {
  CmgFailureMode mode = CmgFailureMode::None;
  double time_s = 0.0;
  double brake_coeff = 0.0;             ///< c of the centrifugal brake c beta'|beta'| [N m s^2]
  double brake_activation_rad_s = 0.0;  ///< the brake acts above this |beta'|
};
struct CmgComponent {
  std::string name;
  models::actuators::CmgParams params;  ///< G, lambda*, gimbal axis h, reference rotor direction g_ref (body axes)
  double initial_angle_rad = 0.0;
  SignalRef command;                    ///< gimbal rate [rad/s]
  // ---- gimbal dynamics and failures (issue 15)
  CmgDriveModel drive = CmgDriveModel::Ideal;  ///< RateLoop and Book need params.gimbal_inertia_kgm2 > 0
  double rate_loop_s = 0.05;                   ///< RateLoop: the time constant T
  models::actuators::GimbalDriveParams drive_params;  ///< Book
  CmgFailure failure;
  /// A variable-speed rotor (G28; 0 inertia: G constant): the rotor speed Omega relative to its gimbal
  /// is a state, G = J_s Omega, driven by the speed loop Omega' = clamp(k (Omega_ref - Omega), +-M/J_s)
  /// (models/actuators/cmg.hpp rotor_speed_loop_acceleration; the loop cancels the base's motion).
  struct Rotor {
    double inertia_kgm2 = 0.0, initial_speed_rad_s = 0.0, speed_reference_rad_s = 0.0, gain_1_s = 1.0, max_torque_Nm = 0.0;
  } rotor;
  // ---- double gimbal (issue 15, G29): with an inner gimbal the cmg is a DGCMG (models/actuators/cmg.hpp
  // DgcmgParams): params.gimbal_axis_B is the outer axis a_o (fixed in the body, angle beta), the inner
  // axis a_i = R(a_o, beta) inner_axis0_B is carried by the outer gimbal (angle gamma, its own latched
  // rate command), g = R(a_o, beta) R(a_i0, gamma) g_ref. No rotor; drives and failures as below.
  struct InnerGimbal {
    bool present = false;
    Vec3 axis0_B = Vec3::UnitY();  ///< a_i0, unit, perpendicular to a_o and g_ref
    double initial_angle_rad = 0.0;
    SignalRef command;             ///< inner gimbal rate [rad/s]
    // ---- DGCMG drives and failures (review; sim/spacecraft/spacecraft_dgcmg_drive.{hpp,cpp}, docs/cmg.md): the
    // outer gimbal's drive and failure are the cmg's own (drive, rate_loop_s, params.gimbal_inertia_kgm2 = I_o,
    // the moment of inertia about a_o of the outer gimbal with the inner gimbal and rotor it carries; failure);
    // these are the inner gimbal's. RateLoop only (gamma'' = (lambda_i - gamma')/T_i; the book gives no DGCMG
    // drive data) and Stop only.
    CmgDriveModel drive = CmgDriveModel::Ideal;  ///< Ideal or RateLoop
    double rate_loop_s = 0.05;                   ///< RateLoop: T_i
    double inertia_kgm2 = 0.0;                   ///< I_i: the inner gimbal with the rotor about a_i (RateLoop: > 0)
    CmgFailure failure;                          ///< Stop at failure.time_s (the gimbal locks; mode None: never)
  } inner;
  // ---- rotor suspension (issue 15, G17/G18; spacecraft_cmg_suspension.{hpp,cpp}): the rotor tilts
  // relative to the gimbal by alpha1 (about the gimbal axis h) and alpha2 (about the sensitivity axis
  // s = g x h), states <name>.tilt. Elastic: a spring C1 (and damper) with the rotor's transverse inertia
  // I3 (book §5.4.2, Fig. 5.18, models/actuators/cmg.hpp rotor_suspension_derivative); EmBearing: the
  // precession-only bearing model (5.2) with its PD/PID regulator and the G lambda feedforward
  // (em_bearing_rates, g = C/G). Constant-speed single-gimbal CMGs only.
  enum class SuspensionModel : std::uint8_t { Rigid, Elastic, EmBearing };
  struct Suspension {
    SuspensionModel model = SuspensionModel::Rigid;
    double transverse_inertia_kgm2 = 0.0;  ///< I3 (Elastic)
    double stiffness_Nm_rad = 0.0;         ///< C1 (Elastic) or C (EmBearing), angular
    double damping_Nms_rad = 0.0;          ///< Elastic: a viscous damper in parallel with C1
    models::actuators::EmBearingParams bearing;  ///< EmBearing: T, T0 (g_rad_s = C/G is set from C)
    double initial_tilt_rad[2] = {0.0, 0.0};       ///< (alpha1, alpha2) at t = 0
    double initial_tilt_rate_rad_s[2] = {0.0, 0.0};  ///< Elastic: (alpha1', alpha2') at t = 0
  } suspension;
  // ---- VSCMG steering (issue 15): with a variable-speed rotor, a wired acceleration command replaces
  // the speed loop: Omega' = clamp(command, +-max_torque/J_s), latched at each tick and held
  SignalRef rotor_acceleration;  ///< [rad/s^2]
};
// ---- solar arrays (issue 16) -----------------------------------------------------------------------

/// How a solar-array drive reads its command: the motor's electromagnetic torque [N m] held between
/// ticks, or an output-shaft rate [rad/s] that the drive's own (analog) speed loop follows:
/// T_m = clamp(k (N rate - phi'), +-T_max) evaluated continuously (as a wheel's speed mode).
enum class SolarArrayCommandKind : std::uint8_t { MotorTorque, Rate };
/// A solar array on a geared single-axis drive (models/actuators/solar_array_drive.hpp): a state
/// component with theta, theta', the motor's phi, phi' and, with a separate compensating flywheel,
/// its speed. The array's inertia moves with theta (composite inertia) and its momentum joins the
/// body's (spacecraft_solar_arrays.cpp). The array's centre of mass lies on its hinge line.
struct SolarArrayComponent {
  std::string name;
  models::actuators::SolarArrayDriveParams params;
  control::SingleAxisMount mount;  ///< a = the hinge axis, n0 = the array normal at theta = 0 (body axes)
  SolarArrayCommandKind command_kind = SolarArrayCommandKind::Rate;
  double rate_loop_gain_Nm_s = 0.0;  ///< k of the speed loop, on the motor shaft [N m s/rad]
  double max_motor_torque_Nm = std::numeric_limits<double>::infinity();
  /// A separate flywheel's regulator: T_f = -k (J_a theta' + J_m phi' + J_f Omega_f) (the book's
  /// Meteor compensator "regulated so that the sum of the momenta is near zero") [1/s].
  double flywheel_gain_per_s = 0.0;
  double area_m2 = 0.0, specific_power_W_m2 = 0.0;  ///< power = p A illumination max(0, cos delta)
  double initial_angle_rad = 0.0;
  SignalRef command;
};

// ---- force/torque components (no state) ------------------------------------------------------------

/// A constant external torque (the book's step disturbance M_B of §4.5.1, or a test load): body
/// axes plus inertial axes carried into the body. Jets and magnetorquers join this role later.
struct ConstantTorqueComponent {
  std::string name;
  Vec3 torque_B = Vec3::Zero();
  Vec3 torque_I = Vec3::Zero();
};

/// How a thruster fails (issue 14): Off, the valve stays closed for good; StuckOn, it stays open
/// for good (it stops only when its tank is empty).
enum class ThrusterFailureMode : std::uint8_t { None, Off, StuckOn };
struct ThrusterFailure {
  ThrusterFailureMode mode = ThrusterFailureMode::None;
  double time_s = 0.0;
};

/// How a thruster reads its command. Level: the valve is commanded open while fire_when * value
/// > 0.5 (a relay's state -1/0/+1, or a 0/1 signal), re-read at every latch (ticks and relay
/// applications). OnTime: at each tick a value v > 0 commands one pulse of max(v, min_on) seconds
/// from the tick (pulse-width modulation).
enum class ThrusterCommandKind : std::uint8_t { Level, OnTime };

/// A reaction-jet thruster with its valve (models/actuators/thruster.hpp): force and torque while
/// open, propellant drawn from its tank. The delays, the minimum and maximum on-time and the
/// failure are located events; the valve never opens or closes inside a step.
struct ThrusterComponent {
  /// The thruster as built: thrust and direction with the scenario's errors applied.
  models::actuators::ThrusterParams params;
  /// The nominal thrust and direction (what an allocation would assume).
  double nominal_thrust_N = 0.0;
  Vec3 nominal_direction_B = Vec3::UnitX();
  SignalRef command;
  ThrusterCommandKind command_kind = ThrusterCommandKind::Level;
  int fire_when = 1;       ///< Level: +1 fires on a positive value, -1 on a negative one
  std::size_t tank = 0;    ///< index into SpacecraftModel::tanks
  ThrusterFailure failure;
  /// The valve's thrust transients (book Fig. 1.43, solid line; all zero: the dashed line).
  models::actuators::ThrusterRamp ramp;
};

/// A propellant tank: its propellant is a state; the spacecraft's mass is the dry mass plus every
/// tank's propellant (the scenario's `mass` is the initial total). A tank that empties stops its
/// thrusters (a located event); no propellant is drawn while every valve on it is closed.
struct TankComponent {
  std::string name;
  double propellant_kg = 0.0;  ///< initial
};

/// How a magnetorquer reads its command (issue 16): a body-frame dipole [A m^2] allocated over the
/// coils (least squares, then one common scale so that every coil is within its limit: the
/// direction is kept, models/actuators/magnetorquer.hpp allocate_dipole), or one moment per coil,
/// each clipped to its own limit.
enum class MagnetorquerCommandKind : std::uint8_t { DipoleB, PerCoil };

/// Magnetorquers (rod electromagnets, book §1.9, §6.2): a force/torque component without
/// continuous state. The coils' moments are latched at the ticks (held between them); the torque
/// M = P x B_B is evaluated in the right-hand side with the current field (the environment's field
/// model at r_I), P the latched coil dipole plus the set's residual dipole.
struct MagnetorquerComponent {
  std::string name;
  models::actuators::MagnetorquerSet coils;  ///< coils with axes and limits, residual dipole
  SignalRef command;
  MagnetorquerCommandKind command_kind = MagnetorquerCommandKind::DipoleB;
  /// n x 3 pseudo-inverse of the coils' axes (built by validate): the allocation of a body dipole.
  Eigen::MatrixXd allocation;
};

// ---- sensors -------------------------------------------------------------------------------------

/// The exact state, until the sensor models of part 3: attitude, rate, position, velocity, the
/// Sun direction and the geomagnetic field in body axes (both evaluated at every tick), the wheel
/// speeds and the wheels' momentum.
struct TruthSensor {
  std::string name;
  int every_ticks = 1;
  std::size_t q_BI = 0, w_B = 0, r_I = 0, v_I = 0, sun_B = 0, B_B = 0, wheel_speed = 0, h_wheels_B = 0;
  /// With CMGs (issue 15): every gimbal angle [rad] in the order of `actuators`, the CMGs' momentum.
  std::size_t cmg_angles = 0, h_cmg_B = 0;
  // ---- DGCMG / VSCMG steering (issue 15): with a double-gimbal CMG every inner angle [rad] (0 for a
  // single gimbal), with a variable-speed rotor every rotor speed [rad/s] (0 for a constant G)
  std::size_t cmg_inner_angles = 0, cmg_rotor_speeds = 0;
  /// With solar arrays (issue 16): each array's angle theta [rad] and rate [rad/s], in the order of `actuators`.
  std::size_t array_angles = 0, array_rates = 0;
};

// ---- flight software -------------------------------------------------------------------------------

/// Which frame a law's target is given relative to.
enum class Reference { Inertial, OrbitalBookA };

/// Three-axis quaternion-error PD with an optional rest-to-rest slew of the commanded frame.
struct AttitudePdModule {
  std::string name;
  int every_ticks = 1;
  Reference reference = Reference::OrbitalBookA;
  Mat3 C_TR = Mat3::Identity();  ///< target frame relative to the reference
  Vec3 kp = Vec3::Zero(), kd = Vec3::Zero();  ///< per body axis [N m/rad], [N m s/rad]
  bool gyroscopic_compensation = false;       ///< adds w x h (needs wheel_momentum)
  bool slew = false;
  Vec3 slew_axis_T = Vec3::UnitZ();  ///< slew axis in the target frame (unit)
  double slew_start_s = 0.0;
  control::SlewProfile slew_profile;
  Mat3 J_B = Mat3::Identity();  ///< the body's inertia for the slew's feed-forward
  SignalRef attitude, rate, position, velocity, wheel_momentum;
  std::size_t out_torque_B = 0, out_error_B = 0, out_rate_error_B = 0;
  // ---- unloading modules (issue 16): an attitude offset from the bus (a gravity_unloading's)
  /// Rotation vector theta of the commanded frame relative to the target (target axes, rad) and
  /// its rate about that axis (rad/s), after the slew; unwired: none.
  SignalRef offset, offset_rate;
};

/// The book's single-axis PD (§4.5.1): M = -k1 (phi - phi_n) - k2 phi' about one body axis, phi the
/// error angle of that axis relative to the reference (small angles), phi_n stepped at step_time.
struct AxisPdModule {
  std::string name;
  int every_ticks = 1;
  Reference reference = Reference::Inertial;
  int axis = 0;
  double k1 = 0.0, k2 = 0.0;  ///< [N m/rad], [N m s/rad] (the book's k1 k_M, k2 k_M)
  double commanded_angle_rad = 0.0, step_time_s = 0.0;
  SignalRef attitude, rate, position, velocity;
  std::size_t out_torque = 0, out_torque_B = 0, out_angle = 0;
};

/// The book's tachometric loop (§4.5.3): M = -k (phi + (1/T) int phi dt - R Omega), the integral
/// kept by the rectangle rule at the module's period.
struct TachometricModule {
  std::string name;
  int every_ticks = 1;
  Reference reference = Reference::Inertial;
  int axis = 0;
  double k = 0.0, T_s = 1.0, R_s = 0.0;
  SignalRef attitude, position, velocity, wheel_speed;
  std::size_t out_torque = 0, out_angle = 0, out_integral = 0;
  // ---- hand-over inputs (review; spacecraft_handover.cpp): conditional integration. While
  // |hold| > 0.5 (read at the tick) the integral of phi is frozen; unwired: it always integrates.
  // torque_B is the torque on the module's body axis (3 values, B), for an axis_select's primary.
  SignalRef hold;
  std::size_t out_torque_B = 0;
  // ---- bumpless hand-back (review): how `hold` holds. Freeze: S is constant while held (above).
  // Bumpless: S/T - R Omega is constant while held and at the release tick, S = S_held + T R (Omega -
  // Omega_at_hold): the integral re-referenced to the wheel speed the unloading moved, so the torque
  // at the hand-back differs from the torque at the hold only by -k (phi_release - phi_hold)
  // (docs/unloading.md, "Bumpless hand-back"; spacecraft_handover.cpp).
  enum class HoldMode : std::uint8_t { Freeze, Bumpless };
  HoldMode hold_mode = HoldMode::Freeze;
};

/// Minimum-norm distribution of a body torque over a set of wheels (book §4.6.1).
struct DistributionModule {
  std::string name;
  int every_ticks = 1;
  Eigen::MatrixXd A;         ///< 3 x n, the wheels' unit axes (body axes)
  Eigen::MatrixXd pinv;      ///< n x 3, A^T (A A^T)^-1 (all wheels working)
  Eigen::VectorXd limit_Nm;  ///< per wheel
  std::vector<std::size_t> wheels;  ///< model wheel index of each column
  SignalRef torque;
  /// Added to `torque` when wired (a jet_unloading's wheel_torque_B: braking or feed-forward).
  SignalRef feed_forward;
  /// The speeds of every wheel of the model (truth.wheel_speed), for the momentum limits, null
  /// motion and the envelope margin; unwired: none of them.
  SignalRef wheel_speeds;
  bool momentum_limits = false;  ///< no wheel is asked past its speed limit within one period
  double null_gain_per_s = 0.0;  ///< null motion toward target_speed_rad_s (0: off)
  Eigen::VectorXd target_speed_rad_s;  ///< per wheel
  std::size_t out_wheel_torque = 0;
  std::size_t out_envelope_margin = 0;  ///< with wheel_speeds: distance of h to the envelope's boundary [N m s]
  std::size_t wheel_count = 0;
};

/// A test signal: `initial` until step_time, then `final` (a commanded wheel torque or speed).
struct CommandProfileModule {
  std::string name;
  int every_ticks = 1;
  double initial = 0.0, final = 0.0, step_time_s = 0.0;
  /// More steps after the first: (time, value) pairs in increasing time; the value of the last
  /// step at or before t holds (a bang-coast-bang firing schedule, a staircase of speeds).
  std::vector<std::pair<double, double>> steps;
  std::size_t out_value = 0;
};

/// The multiplicative extended Kalman filter with gyro-bias estimation (issue 13;
/// control/attitude_determination.hpp): propagated at its period with the gyro's rate held over
/// the interval, updated with each new valid star-tracker attitude. It starts at the first valid
/// measurement (q from it, bias zero, P from the initial sigmas); until then it outputs valid = 0.
/// Its noise model comes from the sensors it reads (the gyro's white noise and bias walk, the star
/// tracker's mounting and per-axis sigmas), so a wiring change puts the loop on the estimate.
struct MekfModule {
  std::string name;
  int every_ticks = 1;
  double dt_s = 0.1;                   ///< its period
  control::GyroNoiseModel noise;       ///< sigma_v [rad/sqrt(s)], sigma_u [rad/s/sqrt(s)]
  Mat3 C_SB = Mat3::Identity();        ///< the star tracker's camera mounting
  Vec3 sigma_S_rad = Vec3::Zero();     ///< its error per camera axis (1 sigma)
  double sigma_attitude0_rad = 0.01, sigma_bias0_rad_s = 1e-4;
  SignalRef rate, measurement, measurement_valid;
  std::size_t out_q_BI = 0, out_w_B = 0, out_bias_B = 0, out_sigma_attitude_B = 0, out_sigma_bias_B = 0, out_nis = 0, out_valid = 0;
  // ---- vector measurements (issue 13; spacecraft_estimation.cpp) ----
  // The star tracker is optional (measurement unwired) when both vector sensors are named.
  // sun/field: the sensor's body-axis direction and validity; position: the orbit position the
  // onboard reference models are evaluated at (wired, e.g. truth.r_I).
  SignalRef sun_B, sun_valid, field_B, field_valid, position_I;
  double sigma_sun_rad = 0.0;    ///< the Sun direction's error (1 sigma per axis)
  double sigma_field_T = 0.0;    ///< the magnetometer's error per axis; the direction's is this / |B|
  std::size_t out_nis_sun = SIZE_MAX, out_nis_field = SIZE_MAX;
  std::size_t gyro = 0;  ///< index of its rate gyro in sensors.rate_gyros (the NEES's true bias)
};

/// A body torque (and, force_free, a zero net force) allocated over a set of thrusters with
/// non-negative bounded thrusts at minimum fuel (control/thruster_allocation.hpp, on their nominal
/// geometry), then turned into on-times for one period by pulse-width modulation with the minimum
/// impulse bit (issue 14, the book's pulse mode [E10.6], F26). Each thruster reads its on-time
/// (`command_kind: on_time`).
struct ThrusterAllocationModule {
  std::string name;
  int every_ticks = 1;
  std::vector<std::size_t> thrusters;  ///< model indices, one per column
  control::AllocationProblem problem;
  control::PwmParams pwm;
  SignalRef torque;
  std::size_t out_on_time = 0, out_thrust = 0, out_achieved_torque_B = 0, out_error = 0;
};

/// B-dot detumbling (control/magnetic_unloading.hpp bdot_law): P = -(k/|B|^2) dB/dt, dB/dt by
/// differencing the field input at the module's period, or -w x B from a rate input.
struct BdotModule {
  std::string name;
  int every_ticks = 1;
  control::BdotParams params;  ///< gain k [N m s], per-axis limits (infinity: the coils saturate)
  bool use_rate = false;       ///< dB/dt = -w x B from `rate` instead of differencing
  SignalRef field, rate;
  std::size_t out_dipole_B = 0, out_field_rate_B = 0;
};

/// Magnetic unloading by the cross-product law (6.3)-(6.6): P = c (k x B)/B^2 (or c1 (k x B)), k
/// the wheels' momentum (plus J w with a rate input: k_c = J w + H), optional on/off hysteresis on
/// |k| (on above on_level, off below off_level).
struct MagneticUnloadingModule {
  std::string name;
  int every_ticks = 1;
  control::CrossProductLawParams law;
  bool hysteresis = false;
  control::HysteresisLevels levels;
  Mat3 J_B = Mat3::Identity();  ///< the spacecraft's inertia for k_c = J w + H
  SignalRef momentum, field, rate;
  std::size_t out_dipole_B = 0, out_torque_B = 0, out_active = 0;
};

/// Momentum unloading by jets (book §6.1, control/jet_unloading.hpp): per body axis a relay with
/// hysteresis on the trigger signal (the wheels' H, or k_c = J w + H with a rate input), out the
/// jets' torque sign per axis (`state`, for level thrusters), the jets' nominal torque and the
/// wheels' extra torque (closed-loop braking, feed-forward k_M u_p) for a wheel_distribution's
/// `feed_forward`.
struct JetUnloadingModule {
  std::string name;
  int every_ticks = 1;
  control::JetUnloadingParams params;
  Mat3 J_B = Mat3::Identity();  ///< the spacecraft's inertia for k_c = J w + H
  SignalRef momentum, rate;
  std::size_t out_state = 0, out_jet_torque_B = 0, out_wheel_torque_B = 0, out_active = 0;
};

/// The Meteor two-magnet relay (§6.2.4, Fig. 6.8; digest's corrected sign by default): magnets on
/// body x and z, the field's y component, hysteresis on H_x, H_z, the gate |B_y| > B_*.
struct MeteorRelayModule {
  std::string name;
  int every_ticks = 1;
  control::MeteorRelayParams params;
  SignalRef momentum, field;
  std::size_t out_dipole_B = 0, out_U = 0;
};

// ---- unloading modules (issue 16): the three-magnet system and the gravity-gradient manoeuvre ----

/// The three-electromagnet system (book §6.2.4, Fig. 6.9; control/magnetic_unloading.hpp
/// three_magnet_step): three coils on the body axes, a 3-axis field, the cross-product law; first
/// detumbling on epsilon = J w (rate input) until |J w| < detumbled_momentum, then unloading of
/// k_c = J w + H (or H alone) with on/off hysteresis on |k|.
struct ThreeMagnetModule {
  std::string name;
  int every_ticks = 1;
  control::ThreeMagnetParams params;
  Mat3 J_B = Mat3::Identity();  ///< the spacecraft's inertia for J w
  SignalRef field, rate, momentum;
  std::size_t out_dipole_B = 0, out_torque_B = 0, out_mode = 0, out_wheels_enabled = 0, out_active = 0;
};

/// The gravity-gradient unloading manoeuvre (book §6.3, digest §2.8;
/// control/gravity_gradient_unloading.hpp): when |H_z| of the wheels passes on_level it plans the
/// pitch offset about body z (F_orb-A) from the measured H_z, then outputs the offset profile: a
/// turn at the plan's constant rate, the hold for t_p, the turn back. An attitude_pd wires
/// `offset`/`offset_rate` and follows it.
struct GravityUnloadingModule {
  std::string name;
  int every_ticks = 1;
  control::GravityUnloadingRequest request;  ///< I_B, omega0, wheel limit, turn momentum, hold time (H filled at the trigger)
  double on_level_Nms = 0.0;                 ///< |H_z| above this starts a manoeuvre
  SignalRef momentum;
  std::size_t out_offset = 0, out_offset_rate = 0, out_phase = 0, out_planned_offset = 0, out_planned_hold = 0;
};

/// Which law a cmg_steering module uses (control/cmg_steering.hpp).
enum class CmgSteeringLaw : std::uint8_t { PseudoInverse, SrInverse, Weighted, Pair, Parallel, TwoPair, ThreeParallel, Vscmg };
/// CMG steering (issue 15): a body torque command u [N m, B] into gimbal-rate commands for the
/// listed CMGs (identical G and lambda*). The torque realised is the CMGs' -dh/dt = G A lambda,
/// the wheel distribution's convention: the gyroscopic term w x h belongs on the command side
/// (attitude_pd's gyroscopic_compensation). With `rate` wired the law solves the library's
/// A lambda = u/G + w x g instead, so that the whole CMG torque -dh/dt - w x h equals u.
struct CmgSteeringModule {
  std::string name;
  int every_ticks = 1;
  CmgSteeringLaw law = CmgSteeringLaw::SrInverse;
  std::vector<std::size_t> cmgs;  ///< model indices, one per column
  control::CmgCluster cluster;
  control::SrInverseParams sr;
  control::CmgVector weights;     ///< the weighted law's w_i
  double det_min = 1e-14;
  bool scale_to_limit = true;     ///< scale all rates by one factor into the rate limit (direction kept)
  SignalRef torque, angles, rate;
  std::size_t out_rates = 0, out_gram = 0, out_determinant = 0, out_singular = 0, out_scale = 0;
  /// TwoPair (the tuning law (5.15)): the Delta* selector, the tuning time constant, the output delta_star.
  control::DeltaSelector delta_selector = control::DeltaSelector::RhombusArea;
  double tau_s = 1.0;
  std::size_t out_delta_star = 0;
  // ---- three parallel CMGs (issue 15): (5.12) with the middle-vector logic; tau_s above is its
  // regulation time constant; the outputs symmetry (f of the middle vector) and middle (its index, -1 none)
  control::GroupNumbering numbering = control::GroupNumbering::CounterClockwise;
  std::size_t out_symmetry = 0, out_middle = 0;
  // ---- DGCMG / VSCMG steering (issue 15; sim/spacecraft/spacecraft_cmg_steering_ext.cpp)
  /// Double-gimbal CMGs (all listed ones): pseudo_inverse or sr_inverse over the stacked 3 x 2n Jacobian
  /// (control/dgcmg_steering.hpp) with the inner-gimbal lock guard; `rates` are the outer rates, plus
  /// the outputs inner_rates, lock_limited, lock_measure, torque_error.
  bool double_gimbal = false;
  control::DgcmgCluster dg_cluster;
  control::DgcmgLockGuard lock_guard;
  SignalRef inner_angles;  ///< every CMG of the model (truth.cmg_inner_angles)
  /// law Vscmg: the weighted velocity steering over gimbal rates and wheel accelerations
  /// (control/cmg_steering.hpp vscmg_velocity_steering); outputs wheel_accels, wheel_weight, determinant = delta.
  control::VscmgSteeringParams vscmg;
  SignalRef rotor_speeds;  ///< every CMG of the model (truth.cmg_rotor_speeds)
  std::size_t out_inner_rates = 0, out_lock_limited = 0, out_lock_measure = 0, out_torque_error = 0, out_wheel_accels = 0, out_wheel_weight = 0;
  // ---- VSCMG null motion and failures (review): law Vscmg's null motion of the rotor speeds,
  // Omega'_p = -null_gain (Omega - speed_reference) projected into the null space (control/cmg_steering.hpp
  // VscmgSteeringOptions; 0: off); a failed CMG (any CmgFailureMode) leaves the law from its failure on
  double null_gain_1_s = 0.0;
  control::CmgVector speed_reference_rad_s;  ///< one per listed CMG (default: each rotor's speed_reference)
};
/// The time-optimal switching-curve law for slews not starting at rest (book §3.5, digest F8;
/// control/jet_slew.hpp): about one body axis, torque -sign(s) with s = (phi - phi_n) +
/// phi'|phi'|/(2 eps), sampled at its period; its `state` (-1/0/+1) fires level-commanded thrusters
/// as a relay's does. A dead band around the target stops it.
struct SwitchingCurveModule {
  std::string name;
  int every_ticks = 1;
  Reference reference = Reference::Inertial;
  int axis = 0;
  control::SwitchingCurveLaw law;
  double step_time_s = 0.0;  ///< the target applies from then (before: hold 0)
  SignalRef attitude, rate, position, velocity;
  std::size_t out_state = 0, out_curve = 0, out_angle = 0;
  // ---- hand-over inputs (review; spacecraft_handover.cpp): the relay's enable. Wired, the state
  // is 0 at every tick where |enable| <= 0.5 (so it falls to 0 at the first tick the enable
  // falls); unwired: always enabled.
  SignalRef enable;
};

/// Which logic a solar_array_tracking module runs (control/solar_array_pointing.hpp).
enum class ArrayTrackingLaw : std::uint8_t { Continuous, StartStop, CommandedStartStop, MirSectors, Elektro };
/// Solar-array tracking (issue 16, book §7.3-§7.5): the array's measured angle and the Sun in body
/// axes give the misalignment alpha (tracking_misalignment); the logic runs at the module's period:
/// continuous (rate = clamp(k alpha + ff) and the PD motor torque (kp alpha + kd (ff - theta'))/N),
/// start-stop with the three-field Sun sensor, the central computer's start-stop, the Mir 16 sectors
/// or the Elektro two positions (with the drive speed profile for a planned turn).
struct SolarArrayTrackingModule {
  std::string name;
  int every_ticks = 1;
  double dt_s = 0.1;
  ArrayTrackingLaw law = ArrayTrackingLaw::Continuous;
  std::size_t array = 0;                 ///< model index of the driven array
  control::SingleAxisMount mount;        ///< the array's (copied at load)
  double signed_ratio = 1.0;             ///< N of its gear (PD torque on the motor = array torque / N)
  control::ProportionalTrackingLaw proportional;
  double kp_Nm_rad = 0.0, kd_Nms_rad = 0.0;
  double slew_rate_rad_s = 0.0;          ///< start-stop: the drive's rate while moving
  control::ThreeFieldSunSensor sensor;
  control::Hysteresis hysteresis = control::Hysteresis::Small;
  bool acquire = true;                   ///< start_stop: turn toward a Sun outside the field of view
  control::CommandedStartStop commanded;
  control::MirSectorLogic mir;
  control::ElektroLogic elektro;
  bool profile = false;                  ///< Mir / Elektro turns follow the speed profile
  control::SpeedProfileParams profile_params;
  SignalRef sun, angle, rate;
  std::size_t out_rate = 0, out_torque = 0, out_misalignment = 0, out_state = 0, out_target = 0;
};

// ---- earth acquisition (issue 13; spacecraft_acquisition.cpp) ----
/// The Earth-acquisition mode logic (control/earth_acquisition.hpp): rate damping, Sun search,
/// Sun pointing, Earth search, nadir hold on a gyro, a two-axis Sun sensor and a horizon sensor;
/// out a body torque for a wheel_distribution and the mode (0..4).
struct EarthAcquisitionModule {
  std::string name;
  int every_ticks = 1;
  control::EarthAcquisitionParams params;
  SignalRef rate, sun, sun_valid, sun_present, nadir, horizon_valid, earth_present;
  std::size_t out_torque_B = 0, out_mode = 0, out_sun_error = 0, out_nadir_error = 0;
  // ---- yaw from the Sun in nadir hold (issue 13, control/sun_earth_yaw.hpp): its Sun sensor,
  // outputs (SIZE_MAX without yaw steering) and the mode at t = 0
  static constexpr std::size_t kMaxYawSunSensors = 4;
  std::array<SignalRef, kMaxYawSunSensors> yaw_sun{}, yaw_sun_valid{};  ///< the first valid one is used
  std::size_t yaw_sun_count = 0;
  std::size_t out_yaw_error = SIZE_MAX, out_yaw_source = SIZE_MAX, out_sun_nadir_angle = SIZE_MAX;
  control::AcquisitionMode initial_mode = control::AcquisitionMode::RateDamping;
};

enum class ModuleType : std::uint8_t { AttitudePd, AxisPd, Tachometric, Distribution, CommandProfile, Mekf, ThrusterAllocation, SwitchingCurve, Bdot, MagneticUnloading, MeteorRelay, CmgSteering, JetUnloading,
                                      ThreeMagnet, GravityUnloading, SolarArrayTracking,
                                      EarthAcquisition /* issue 13 */, AxisSelect /* issue 16, F18 */ };
struct ScheduleEntry {
  ModuleType type;
  std::size_t index;  ///< into the array of its type
};

// ---- continuous relay (book A1, §3.2, §4.4) -----------------------------------------------------

/// A three-position relay evaluated in continuous time: sigma = k1 phi + k2 phi' from the true
/// angle and rate about one axis; switching on at |sigma| = sigma_on, off at |sigma| = sigma_off,
/// the actuator following after the delay h, a pulse lasting at least min_on. Every switching is a
/// located event (never a sample of a step): the relay of the book's analog electronics.
struct RelayModule {
  std::string name;
  Reference reference = Reference::Inertial;
  int axis = 0;
  double k1 = 1.0, k2 = 0.0;
  double sigma_on = 0.0, sigma_off = 0.0;  ///< sigma2 >= sigma1 > 0 (dead zone, hysteresis)
  double delay_s = 0.0, min_on_s = 0.0;
  double torque_Nm = 0.0;  ///< M0, the output level (a wheel command or a jet pair)
  std::size_t out_torque = 0, out_state = 0, out_sigma = 0;
  // ---- axis hand-over (issue 16, F18; spacecraft_handover.cpp): an optional enable input. Unwired,
  // the relay always works; wired, it works while |enable| > 0.5 (the value held from the last
  // tick) and is switched off at the first tick the value falls (idle: its RelayOn is not armed).
  SignalRef enable;
};

// ---- axis hand-over (issue 16, F18; spacecraft_handover.cpp) -----------------------------------
/// A per-axis selector between two 3-vectors of one unit (body axes): value_i = secondary_i where
/// |select_i| > 0.5, else primary_i; `selected` says which (0/1 per axis). The wiring piece that
/// hands an axis from one loop to another (book §6.1 Fig. 6.3: the wheel loop's command replaced
/// by the brake while jet_unloading's state is nonzero; the jet relay enabled by the same signal).
struct AxisSelectModule {
  std::string name;
  int every_ticks = 1;
  SignalRef primary, secondary, select;
  std::size_t out_value = 0, out_selected = 0;
};

// ---- the whole model -------------------------------------------------------------------------------

struct SpacecraftModel {
  /// The body, orbit, environment and disturbance torques (held attitude not allowed).
  OrbitAttitudeModel base;
  std::vector<WheelComponent> wheels;
  std::vector<ConstantTorqueComponent> constant_torques;
  std::vector<ThrusterComponent> thrusters;
  std::vector<TankComponent> tanks;
  // ---- variable mass properties (issue 14; spacecraft_mass.cpp, docs/derivations/variable_mass.md)
  /// With it, the tanks are placed in the body (one placement per tank, same order) and the
  /// centre of mass and the inertia follow the propellant; every position (thrusters, tanks, the
  /// dry body's centre) is then from the reference point O. base.mass_kg and base.rigid.J_B must
  /// be the totals at t = 0 (about the centre of mass at t = 0). Without it: fixed, as before.
  std::optional<models::VariableMassModel> variable_mass;
  std::vector<MagnetorquerComponent> magnetorquers;
  std::vector<CmgComponent> cmgs;
  std::vector<SolarArrayComponent> solar_arrays;  ///< issue 16
  std::vector<TruthSensor> truth_sensors;
  /// The sampled sensors with their error models (sensor_components.hpp).
  SensorSet sensors;
  std::vector<AttitudePdModule> attitude_pds;
  std::vector<AxisPdModule> axis_pds;
  std::vector<TachometricModule> tachometrics;
  std::vector<DistributionModule> distributions;
  std::vector<CommandProfileModule> command_profiles;
  std::vector<MekfModule> mekfs;
  std::vector<ThrusterAllocationModule> thruster_allocations;
  std::vector<SwitchingCurveModule> switching_curves;
  std::vector<RelayModule> relays;
  std::vector<BdotModule> bdots;
  std::vector<MagneticUnloadingModule> magnetic_unloadings;
  std::vector<JetUnloadingModule> jet_unloadings;
  std::vector<MeteorRelayModule> meteor_relays;
  std::vector<CmgSteeringModule> cmg_steerings;
  // ---- unloading modules (issue 16)
  std::vector<ThreeMagnetModule> three_magnets;
  std::vector<GravityUnloadingModule> gravity_unloadings;
  std::vector<SolarArrayTrackingModule> solar_array_trackings;  ///< issue 16
  std::vector<EarthAcquisitionModule> earth_acquisitions;       ///< issue 13
  std::vector<AxisSelectModule> axis_selects;                   ///< ---- axis hand-over (issue 16, F18)
  std::vector<ScheduleEntry> schedule;  ///< flight-software order within a tick
  std::vector<Slot> slots;
  std::size_t bus_size = 0;
  bool any_delayed_input = false;
  double base_period_s = 0.1;  ///< the flight-software clock
  bool renormalize_at_tick = true;
  bool energy_accounting = true;  ///< per-wheel electrical, motor and friction energy states
  /// false: a free body in inertial space (the rigid_body kind): no orbit states, no environment,
  /// no disturbance torques, no ground event; sensors and modules are not allowed then.
  bool orbit = true;
  /// Prefix of the body's state blocks ("sc.q_BI"; the rigid_body kind names its body).
  std::string body_name = "sc";
  /// Which signals are recorded: the assembly's, or those of the rigid_body kind
  /// ("<body>.q_BI[i]", "<body>.w_B[i]", "<body>.H_I[i]", "<body>.T", "<body>.attitude_defect",
  /// "<rotor>.Omega", "<rotor>.motor_torque").
  enum class Signals { Spacecraft, RigidBody } signal_style = Signals::Spacecraft;
};

/// Checks what the loader cannot see per field (wheel parameters, inertia with the wheels,
/// offsets inside the bus). Throws std::invalid_argument.
void validate(SpacecraftModel& m);
/// The variable mass properties against the tanks and the totals at t = 0 (spacecraft_mass.cpp).
void validate_variable_mass(const SpacecraftModel& m);

}  // namespace kosmodyn::sim::spacecraft
