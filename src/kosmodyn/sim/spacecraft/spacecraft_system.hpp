#pragma once
// The spacecraft assembly as one HybridSystem (sim/system.hpp).
//
// State blocks: "sc.r_I", "sc.v_I", "sc.q_BI" (or "sc.C_BI"), "sc.w_B", then per wheel <w>:
// "<w>.Omega" (speed relative to the body), "<w>.gamma" (rotor angle, with cogging or imbalance),
// "<w>.torque_lag" (the drive's lagged torque, with a lag), "<w>.energy" (electrical energy drawn,
// motor work on the rotor, friction work; with energy accounting).
//
// Right-hand side, one fixed pipeline over the component arrays (no virtual call, no allocation):
//   kinematics (C_BI) -> environment -> disturbance torques -> wheels' drive and friction torques
//   -> body (w_dot, with the free wheels' axial inertia removed) -> wheels' derivatives
//   -> attitude kinematics and orbit.
// A wheel is free (Omega integrated) or locked to the body (stuck by dry friction at Omega = 0, or
// held at its speed limit): a locked wheel's rotor is part of the body until a located event frees it.
//
// One flight-software clock (period base_period_s). At each tick, in this documented order:
//   1. the attitude is renormalised (a handling point, never inside the right-hand side);
//   2. the bus is copied to the previous-tick buffer (for inputs with a declared one-tick delay);
//   3. sensors due at this tick sample the truth;
//   4. modules due at this tick run in the order of `flight_software`;
//   5. the wheels latch their commands (limits applied at the latch) and their modes settle.
// Relays are continuous: their switchings and delays are located events (typed ids below).
#include <array>
#include <string>
#include <vector>

#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"
#include "kosmodyn/sim/state_layout.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim::spacecraft {

/// How a wheel moves relative to the body.
enum class WheelMode : std::uint8_t { Free, Stuck, SaturatedPositive, SaturatedNegative, HeldSpeed, Seized };

/// Events, dispatched by these ids (never by name).
enum class EventKind : std::uint8_t {
  Ground,          ///< altitude 0: the run stops
  /// Dry friction: a free wheel reaches Omega = 0 (it sticks or reverses), or a stuck wheel's
  /// drive torque exceeds the breakaway torque. One function per wheel, chosen by its mode.
  WheelStiction,
  /// The speed limit: a free wheel reaches it, or a wheel held there is asked to slow down.
  WheelSpeedLimit,
  RelayOn,         ///< |sigma| reaches sigma_on (relay off)
  RelayOff,        ///< |sigma| falls to sigma_off (relay on)
  RelayMinOn,      ///< the minimum on-time has elapsed
  RelayApply,      ///< a switching reaches the actuator after the delay
  WheelFailure,    ///< a wheel's failure time (WheelComponent::failure)
  CmgFailure,      ///< a CMG's failure time (CmgComponent::failure; issue 15)
  ThrusterValve,   ///< a thruster's valve reaches its next scheduled opening or closing (the delays)
  ThrusterMaxOn,   ///< a thruster has fired for its maximum on-time: the valve closes
  ThrusterFailure, ///< a thruster's failure time (ThrusterComponent::failure)
  TankEmpty,       ///< a tank's propellant reaches zero: its thrusters stop
  ThrusterRamp,    ///< a thruster's thrust ramp (rise, fall, tail-off) reaches its end
  ArrayLimitSwitch,  ///< a solar array reaches its cable drum's limit switch (issue 16, book §7.6)
};
struct EventId {
  EventKind kind;
  std::uint32_t index;  ///< wheel, relay, thruster or tank index
};

/// What one evaluation computes (derivatives, outputs and events use the same function).
struct SpacecraftEvaluation {
  Vec3 r_I = Vec3::Zero(), v_I = Vec3::Zero(), w_B = Vec3::Zero(), w_dot_B = Vec3::Zero(), a_I = Vec3::Zero();
  Mat3 C_BI = Mat3::Identity();
  models::environment::EnvironmentSample env;
  models::disturbances::DisturbanceBreakdown disturbance;
  Vec3 h_wheels_B = Vec3::Zero();       ///< wheels' momentum relative to the body
  Vec3 wheel_torque_B = Vec3::Zero();   ///< sum of the wheels' torques on the body
  Vec3 jitter_torque_B = Vec3::Zero(), jitter_force_B = Vec3::Zero();
  /// With magnetorquers (issue 16): the field at r_I in body axes and M = P x B_B of the coils.
  Vec3 magnetorquer_field_B = Vec3::Zero(), magnetorquer_torque_B = Vec3::Zero();
  /// With CMGs (issue 15): their momentum G sum g_i and its rate dh/dt = G sum beta_i' h_i x g_i
  /// (body axes; the body gets -dh/dt and carries h in its gyroscopic term).
  Vec3 h_cmg_B = Vec3::Zero(), cmg_momentum_rate_B = Vec3::Zero();
  // ---- variable mass properties (issue 14; spacecraft_mass.cpp): filled only with placed tanks
  Vec3 com_B = Vec3::Zero();                  ///< the current centre of mass C from the reference point O
  Mat3 J_now_B = Mat3::Zero();                ///< the inertia about C
  Mat3 J_reduced_inv_now_B = Mat3::Zero();    ///< (J_now - sum_free I_a a a^T)^-1
  Vec3 jet_torque_com_B = Vec3::Zero();       ///< the jets' moment about C (their arms from the current centre)
  Vec3 exhaust_torque_B = Vec3::Zero();       ///< -D w: the exhaust's jet damping
  Vec3 variable_mass_torque_B = Vec3::Zero(); ///< added to the moment about O: (tau_C - tau_O) - (J' + D) w
  double variable_mass_power_W = 0.0;         ///< w.(tau_C - (J'/2 + D) w): the rotational energy's rate from the jets
};

/// Per-wheel results of an evaluation.
struct WheelEvaluation {
  double Omega = 0, gamma = 0;
  double demand_Nm = 0;      ///< M(u) on the rotor (before the lag)
  double lagged_Nm = 0;      ///< the torque after the lag (= demand without lag)
  double electromagnetic_Nm = 0;  ///< M_e on the rotor
  double friction_Nm = 0;    ///< M_f opposing the rotor (for a stuck wheel: what friction holds)
  double rotor_torque_Nm = 0;  ///< M_m = M_e - M_f on the rotor; the body gets -M_m a
  double Omega_dot = 0;
  double power_W = 0;
};

/// The body's attitude and rate errors relative to a reference frame (C_RI, turning at w_RI_I):
/// e = 2 q_vec of the error, de = w_B - C_BI w_RI_I. Every channel law reads its angle and rate so.
struct ChannelError {
  Vec3 angle, rate;
};

class SpacecraftSystem final : public HybridSystem {
 public:
  explicit SpacecraftSystem(SpacecraftModel model);

  const SpacecraftModel& model() const { return model_; }
  const StateLayout& layout() const { return layout_; }

  /// Initial state from an orbit state, attitude q_BI and body rate w_B (wheels at their
  /// initial speeds). Also resets the discrete state (bus, modes, memories).
  Vector initial_state(const models::orbit::CartesianState& orbit, const math::Quat& q_BI, const Vec3& w_B);

  std::size_t state_size() const override { return layout_.size(); }
  std::string state_name(std::size_t i) const override { return layout_.state_name(i); }
  void absolute_tolerance_scale(Vector& scale) const override { layout_.absolute_tolerance_scale(scale); }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override;

  std::size_t event_count() const override { return events_.size(); }
  EventDecl event_decl(std::size_t i) const override;
  void event_functions(double t, const Vector& x, Vector& g) const override;
  EventOutcome handle_event(std::size_t i, double t, Vector& x) override;
  const std::vector<EventId>& event_ids() const { return events_; }

  std::size_t sample_clock_count() const override { return has_clock_ ? 1u : 0u; }
  SampleClockDecl sample_clock(std::size_t) const override { return {"fsw", model_.base_period_s}; }
  void on_sample(std::size_t k, std::int64_t tick, double t, Vector& x) override;

  std::vector<SignalDecl> signals() const override { return signals_; }
  void outputs(double t, const Vector& x, Vector& y) const override;

  /// Invariants hold with no torque from outside (no disturbance, no J2, no surface force) and no
  /// friction: then E = m (v^2/2 - mu/r) + T_rot - W_motor (kinetic energy less the motors' work,
  /// when energy accounting is on) and H_I = m r x v + C_IB (J w + h).
  bool has_invariants() const override;
  double energy(double t, const Vector& x) const override;
  Eigen::Vector3d angular_momentum_I(double t, const Vector& x) const override;

  // ---- views ---------------------------------------------------------------------------------
  math::Mat3 attitude_dcm(const Vector& x) const;
  /// w_B at state x (the orbital frame's rate when the attitude is held).
  Vec3 body_rate_B(const Vector& x) const;
  /// The body relative to the book's orbital frame F_orb-A as Krylov angles (book §2.2).
  math::KrylovAngles attitude_book_a(const Vector& x) const;
  /// Where the body's blocks are (attitude and w_B of size 0 when held).
  const OrbitAttitudeBlocks& body_blocks() const { return body_; }
  /// The body's rotational kinetic energy with the wheels: 0.5 w.J w + w.h + 0.5 sum I_a Omega^2.
  double rotational_kinetic_energy(const Vector& x) const;
  /// H_I = C_IB (J w + h) about the centre of mass [N m s].
  Vec3 attitude_momentum_I(const Vector& x) const;
  WheelMode wheel_mode(std::size_t k) const { return wheel_state_[k].mode; }
  const std::vector<double>& bus() const { return bus_; }
  /// Relay k: total time the actuator was on up to t, and the number of pulses applied.
  double relay_on_time_s(std::size_t k, double t) const;
  long relay_pulses(std::size_t k) const { return relay_state_[k].pulses; }
  /// Wheel k's mode changes so far: stops (stuck at 0), breakaways, limit reached, limit left.
  struct WheelTransitions {
    long stops = 0, breakaways = 0, reversals = 0, limit_reached = 0, limit_left = 0;
    double failed_at_s = -1.0;  ///< when the wheel failed (-1: it did not)
  };
  bool wheel_failed(std::size_t k) const { return wheel_state_[k].failed; }
  /// The momentum envelope of distribution module d's working wheels (recomputed at a failure).
  const control::Envelope& distribution_envelope(std::size_t d) const { return dist_envelope_[d]; }
  const WheelTransitions& wheel_transitions(std::size_t k) const { return wheel_state_[k].transitions; }
  /// Thruster k's firing record up to t: pulses (valve openings), time open [s], impulse [N s].
  struct ThrusterRecord {
    long pulses = 0;
    double on_time_s = 0.0;
    double failed_at_s = -1.0;  ///< -1: it did not fail
    /// The integral of the thrust level: the impulse is P times it, the propellant m_c times it
    /// (equal to on_time_s without a ramp; with one, the transients of Fig. 1.43 counted) [s].
    double full_thrust_time_s = 0.0;
  };
  ThrusterRecord thruster_record(std::size_t k, double t) const;
  bool thruster_open(std::size_t k) const { return thruster_state_[k].open; }
  /// Propellant left in tank k at state x [kg], and when it ran dry (-1: it did not).
  double tank_propellant_kg(const Vector& x, std::size_t k) const { return x[static_cast<Eigen::Index>(tank_blocks_[k])]; }
  double tank_empty_at_s(std::size_t k) const { return tank_empty_at_[k]; }
  /// The spacecraft's mass at x: dry mass plus every tank's propellant [kg].
  double mass_kg(const Vector& x) const;
  /// What the jets have taken out of the system up to x: the angular momentum about the Earth's
  /// centre (the moment of the thrust and of the expelled propellant's momentum) [N m s], and
  /// the energy (work of the thrust, and the expelled propellant's orbital energy) [J]. With
  /// them, H_I and E stay invariants of a spacecraft that fires its jets.
  Vec3 jets_angular_impulse_I(const Vector& x) const;
  double jets_work_J(const Vector& x) const;
  /// Their shares in the body's rotation: the moment of the thrust about the centre of mass in
  /// inertial axes, integrated [N m s], and its work on the rotation [J]. The body's momentum
  /// C_IB (J w + h) less the first, and its kinetic energy less the motors' and this work, are
  /// invariants without other torques.
  Vec3 jets_body_angular_impulse_I(const Vector& x) const;
  double jets_body_work_J(const Vector& x) const;

  // ---- variable mass properties (issue 14; spacecraft_mass.cpp)
  /// Whether the centre of mass and inertia follow the propellant (SpacecraftModel::variable_mass).
  bool variable_mass() const { return variable_mass_; }
  /// The current mass properties at x: mass, centre of mass from O, inertia about it (the fixed
  /// ones, centre at O, without variable mass).
  models::MassSnapshot mass_properties(const Vector& x) const;
  /// The inertia about the current centre of mass at x (base.rigid.J_B without variable mass).
  Mat3 body_inertia_B(const Vector& x) const;
  /// The angular momentum the exhaust has carried away from the body's rotation up to x, int C_IB D w dt
  /// [N m s, inertial axes] (zero without variable mass). The thrust's moments about the moving centre of
  /// mass are jets_body_angular_impulse_I(x) + this.
  Vec3 exhaust_angular_momentum_I(const Vector& x) const;

  /// MEKF module k's filter state (for tests and the NEES check).
  const control::MekfState& mekf_state(std::size_t k) const { return mekf_state_[k].s; }
  bool mekf_started(std::size_t k) const { return mekf_state_[k].started; }
  // ---- the MEKF over a campaign (issue 13; spacecraft_estimation.cpp)
  /// NEES of MEKF k at (t, x): attitude (the estimate carried to t with its rate estimate) and
  /// gyro bias (the true bias: the gyro's bias + Gauss-Markov + random-walk terms, body axes).
  /// False before the filter has started.
  bool mekf_nees(std::size_t k, double t, const Vector& x, double& attitude, double& bias) const;
  /// A Monte Carlo run's index for the sensors' random streams (0: a single run); the sensors'
  /// States restart on the new streams (call before the run).
  void set_sensor_run_index(std::uint32_t index) {
    model_.sensors.run_index = index;
    reset_sensor_states();
  }
  /// Magnetorquer k (issue 16): the latched coil moments [A m^2], their dipole (coils only) and
  /// the commanded dipole in body axes, whether the last latch saturated, and the coils'
  /// electrical energy so far (power held over each tick) [J].
  const Eigen::VectorXd& magnetorquer_moments(std::size_t k) const { return mtq_state_[k].moments; }
  Vec3 magnetorquer_dipole_B(std::size_t k) const { return mtq_state_[k].dipole_B; }
  Vec3 magnetorquer_commanded_B(std::size_t k) const { return mtq_state_[k].commanded_B; }
  bool magnetorquer_saturated(std::size_t k) const { return mtq_state_[k].saturated; }
  struct MagnetorquerRecord {
    double energy_J = 0.0;
    long latches = 0, saturated_latches = 0;
    double max_dipole_norm_Am2 = 0.0;
  };
  const MagnetorquerRecord& magnetorquer_record(std::size_t k) const { return mtq_state_[k].record; }
  /// The whole dipole acting now: every magnetorquer's coils and residual [A m^2].
  Vec3 magnetorquers_dipole_B() const { return mtq_total_dipole_B_; }

  // ---- unloading modules (issue 16; spacecraft_unloading.cpp)
  /// Three-magnet module k: its mode and hysteresis state now.
  const control::ThreeMagnetState& three_magnet_state(std::size_t k) const { return three_magnet_state_[k]; }
  /// Gravity-unloading module k: the manoeuvres started so far, the plan of the last one and when
  /// it started (-1: none yet).
  struct GravityUnloadingRecord {
    long manoeuvres = 0;
    double started_at_s = -1.0;
    double stored_momentum_Nms = 0.0;  ///< H_z measured at the trigger
    control::GravityUnloadingPlan plan;
  };
  const GravityUnloadingRecord& gravity_unloading_record(std::size_t k) const { return gravity_unloading_state_[k]; }

  /// CMG k (issue 15): its gimbal angle at x [rad], the latched gimbal rate [rad/s], and the CMGs'
  /// momentum at x [N m s, B]; the gimbal and rotor-loop motors' work so far [J] (the audit state
  /// that keeps the energy invariant: d/dt = w_dot . h_cmg, spacecraft_cmgs.cpp).
  double cmg_angle_rad(const Vector& x, std::size_t k) const { return x[static_cast<Eigen::Index>(cmg_blocks_[k])]; }
  double cmg_rate_rad_s(std::size_t k) const { return cmg_rate_[k]; }
  /// ---- double gimbal (issue 15, G29): the inner gimbal angle gamma of CMG k (0 for a single gimbal)
  double cmg_inner_angle_rad(const Vector& x, std::size_t k) const { return cmg_dyn_blocks_[k].inner >= 0 ? x[cmg_dyn_blocks_[k].inner] : 0.0; }
  /// The gimbal rate beta' at x [rad/s]: the state of a dynamic gimbal (drive rate_loop or book),
  /// otherwise the latched rate (0 once stopped); whether CMG k has failed (issue 15).
  double cmg_gimbal_rate(const Vector& x, std::size_t k) const;
  /// CMG k's rotor momentum G at x: J_s Omega for a variable-speed rotor, else the constant G [N m s].
  double cmg_rotor_momentum_Nms(const Vector& x, std::size_t k) const;
  bool cmg_failed(std::size_t k) const { return cmg_failed_[k] != 0; }
  // ---- DGCMG drives and failures (review; spacecraft_dgcmg_drive.cpp): for a double gimbal cmg_failed is the outer
  // gimbal's; the inner gimbal's failure, and its rate gamma' at x (the state with a drive, else the latched rate)
  bool cmg_inner_failed(std::size_t k) const { return cmg_inner_failed_[k] != 0; }
  double cmg_inner_gimbal_rate(const Vector& x, std::size_t k) const;
  Vec3 cmg_momentum_B(const Vector& x) const;
  double cmg_work_J(const Vector& x) const { return cmg_work_ < 0 ? 0.0 : x[cmg_work_]; }
  /// The last output of cmg_steering module k: the largest |rate| asked before scaling [rad/s].
  double cmg_steering_peak_rate(std::size_t k) const { return cmg_steer_peak_[k]; }

  // ---- solar arrays (issue 16, spacecraft_solar_arrays.cpp) ----
  /// Array k's drive state at x (theta, theta', phi, phi', Omega_f).
  models::actuators::SolarArrayDriveState solar_array_state(const Vector& x, std::size_t k) const;
  /// The arrays' inertia in the composite at x: the constant parallel-axis share (centres of mass
  /// about the composite's) plus each array's C J_c C^T [kg m^2, B]; the body's is J_B + this.
  Mat3 solar_array_inertia_B(const Vector& x) const;
  /// The arrays' momentum beyond (J_B + their inertia) w: sum b_k theta'_k + (J_m phi'_k + J_f Omega_k) a_k [N m s, B].
  Vec3 solar_array_momentum_B(const Vector& x) const;
  /// The latched command of array k (motor torque [N m] or output rate [rad/s]).
  double solar_array_command(std::size_t k) const { return array_command_[k]; }
  /// Array k's limit switch (issue 16): -1 tripped at the upper end, +1 at the lower, 0 released;
  /// and how many times it has tripped since reset.
  int solar_array_reversal(std::size_t k) const { return array_reversal_[k]; }
  int solar_array_switch_trips(std::size_t k) const { return array_switch_trips_[k]; }
  /// Array k's power at (t, x), for summary.json (issue 16): the angle, the power factor
  /// illumination x max(0, cos sun_angle), the best factor a one-axis drive can reach (the normal at
  /// theta*: illumination x sqrt(1 - (a.s)^2)), and the power [W] of each (0 without area or power).
  struct ArrayPowerSample {
    double angle_rad = 0.0, power_factor = 0.0, best_power_factor = 0.0, power_W = 0.0, best_power_W = 0.0;
  };
  void solar_array_power_samples(double t, const Vector& x, std::vector<ArrayPowerSample>& out) const;
  /// How many times solar_array_tracking module k has started the drive (0 -> +-1, start-stop laws).
  int solar_array_tracking_starts(std::size_t k) const { return array_tracking_[k].starts; }

  /// Per-wheel energy states (electrical, motor work, friction work) [J]; zeros without accounting.
  std::array<double, 3> wheel_energy(const Vector& x, std::size_t k) const;

  /// The pipeline as a function (for tests). `wheels` must have one entry per wheel.
  void evaluate(double t, const Vector& x, SpacecraftEvaluation& e, std::vector<WheelEvaluation>& wheels) const;

 private:
  struct WheelBlocks {
    std::size_t Omega = 0;
    int gamma = -1, lag = -1, energy = -1;
  };
  struct WheelDiscrete {
    WheelMode mode = WheelMode::Free;
    int direction = 1;       ///< sign of the motion for Coulomb friction while free
    double command = 0.0;    ///< latched command
    bool failed = false;     ///< the failure happened (WheelComponent::failure)
    WheelTransitions transitions;
  };
  struct RelayDiscrete {
    int logical = 0;          ///< relay output r in {-1, 0, +1} (torque opposite to sigma)
    int applied = 0;          ///< what the actuator sees (after the delay)
    double t_on = -1e300;     ///< when the current pulse started
    bool off_wanted = false;  ///< sigma asked for off before the minimum on-time
    bool min_on_done = true;  ///< the current pulse's minimum on-time has elapsed
    // pending applications (switchings in the delay line), FIFO
    std::array<double, 8> pending_t{};
    std::array<int, 8> pending_value{};
    int pending_head = 0, pending_count = 0;
    double applied_since = 0.0;  ///< when `applied` last changed
    double on_time_s = 0.0;      ///< total time with the actuator on, up to applied_since
    long pulses = 0;             ///< applications of +-1
  };

  struct ThrusterDiscrete {
    bool commanded = false;     ///< what the command asks for (Level), or a pulse in progress (OnTime)
    double t_commanded = -1e300;  ///< when the current command began (for the minimum on-time)
    bool open = false;          ///< the valve
    double t_opened = 0.0;
    bool tripped = false;       ///< closed by the maximum on-time; reopens after the command drops
    bool failed = false;
    // scheduled valve transitions (the delays), FIFO in increasing time
    std::array<double, 8> pending_t{};
    std::array<char, 8> pending_open{};
    int pending_head = 0, pending_count = 0;
    long pulses = 0;
    double on_time_s = 0.0;     ///< time open up to t_opened's last closing
    double failed_at_s = -1.0;
    models::actuators::RampState ramp;  ///< the thrust level's phase (thruster_ramp.hpp)
    double full_thrust_time_s = 0.0;   ///< integral of the level over the phases before `ramp`
  };

  struct MagnetorquerDiscrete {
    Eigen::VectorXd moments;           ///< latched per coil [A m^2]
    Vec3 commanded_B = Vec3::Zero();   ///< the command's dipole (per coil: sum m_k a_k unclipped)
    Vec3 dipole_B = Vec3::Zero();      ///< the coils' dipole after saturation
    bool saturated = false;
    MagnetorquerRecord record;
  };

  void build_layout_and_signals();
  // magnetorquers and magnetic flight software (spacecraft_magnetics.cpp)
  void add_magnetorquer_signals();
  void magnetorquer_outputs(Vector& y, Eigen::Index& k) const;
  /// The field at (t, r_I) in inertial axes [T]: the environment's model (the disturbance
  /// sample's when it has one, else the tilted dipole or a field-only sample).
  Vec3 field_I(double t, const Vec3& r_I, const Vec3& v_I) const;
  /// In the right-hand side: e.magnetorquer_field_B and M = P x B_B.
  void magnetorquer_torque(double t, SpacecraftEvaluation& e) const;
  /// At a tick: every magnetorquer reads its command, allocates and saturates it.
  void latch_magnetorquers(double t);
  void reset_magnetics();
  void run_magnetic_module(const ScheduleEntry& e, double t);
  // unloading modules (spacecraft_unloading.cpp): three_magnet, gravity_unloading
  void reset_unloading_modules();
  void run_unloading_module(const ScheduleEntry& e, double t);
  // ---- earth acquisition (issue 13; spacecraft_acquisition.cpp)
  void reset_acquisition_modules();
  void run_earth_acquisition(std::size_t k, double t);
  // ---- axis hand-over (issue 16, F18; spacecraft_handover.cpp)
  void run_axis_select(std::size_t k);
  /// Relay k works now: no `enable` wired, or its held value |enable| > 0.5.
  bool relay_enabled(std::size_t k) const;
  // ---- hand-over inputs (review; spacecraft_handover.cpp)
  /// Switching curve k may fire now: no `enable` wired, or |enable| > 0.5 at this tick.
  bool switching_curve_enabled(std::size_t k) const;
  /// Tachometric k's integral is frozen now: `hold` wired and |hold| > 0.5 at this tick.
  bool tachometric_held(std::size_t k) const;
  // ---- bumpless hand-back (review; spacecraft_handover.cpp)
  /// Tachometric k with hold_mode bumpless: at the first held tick keep S_held and Omega_at_hold;
  /// while held and at the release tick set integral = S_held + T R (Omega - Omega_at_hold).
  void rereference_tachometric(std::size_t k, double Omega, double& integral);
  // control moment gyros (spacecraft_cmgs.cpp)
  void add_cmg_blocks();
  void add_cmg_signals();
  void cmg_outputs(const Vector& x, Vector& y, Eigen::Index& k) const;
  /// In the right-hand side: e.h_cmg_B and e.cmg_momentum_rate_B at x with the latched rates.
  void cmg_momentum(const Vector& x, SpacecraftEvaluation& e) const;
  void cmg_derivatives(const SpacecraftEvaluation& e, Vector& xdot) const;
  /// Step 5: every CMG reads its gimbal-rate command, clipped to its rate limit.
  void latch_cmgs();
  void run_cmg_steering(std::size_t k, double t);
  // ---- DGCMG / VSCMG steering (issue 15; spacecraft_cmg_steering_ext.cpp)
  void run_dgcmg_steering(std::size_t k, double t);
  void run_vscmg_steering(std::size_t k);
  // ---- DGCMG drives and failures (review; spacecraft_dgcmg_drive.cpp): a DGCMG's h and dh/dt with its drives, the
  // failure event (one per CMG, for the next pending gimbal), the failed columns run_dgcmg_steering leaves out
  void dgcmg_drive_momentum(const Vector& x, std::size_t i, Vec3& h_B, Vec3& h_dot_B) const;
  double cmg_failure_event_g(std::size_t k, double t) const;
  void apply_dgcmg_failure(std::size_t k, Vector& x);
  unsigned dgcmg_failed_columns(std::size_t k) const;
  void reset_cmgs(Vector& x);
  // ---- solar arrays (issue 16, spacecraft_solar_arrays.cpp) ----
  void add_solar_array_blocks();
  void add_solar_array_signals();
  void solar_array_outputs(const Vector& x, const Vec3& w_B, const Vec3& sun_B, double illumination, Vector& y, Eigen::Index& k) const;
  /// In the right-hand side before the body: every drive's torques at x (ArrayHot).
  void solar_array_prepare(const Vector& x, const Vec3& w_B) const;
  /// The body's w_dot with the arrays: M_net is body_acceleration_B's torque without them.
  Vec3 solar_array_body_acceleration(const Vec3& w_B, const Vec3& M_net) const;
  void solar_array_derivatives(const Vec3& w_dot_B, Vector& xdot) const;
  void latch_solar_arrays();
  void reset_solar_arrays(Vector& x);
  void run_solar_array_tracking(std::size_t k, double t);
  // ---- cable-drum limit switch (issue 16, spacecraft_solar_arrays.cpp)
  double solar_array_switch_function(std::size_t k, const Vector& x) const;
  void handle_solar_array_switch(std::size_t k, const Vector& x);
  void apply_limit_switch(std::size_t k);
  // ---- CMG gimbal dynamics and failures (issue 15, spacecraft_cmgs.cpp)
  /// sum I_g h h^T over the gimbals whose beta'' takes the body's w' (the free-wheeling ones)
  Mat3 cmg_coupled_inertia_B() const;
  void apply_cmg_failure(std::size_t k, double t, Vector& x);
  struct CmgScratch;
  double cmg_gimbal_accel(std::size_t i, const Vector& x, const Vec3& w_B, const Vec3& h_rotor_B, CmgScratch& sc) const;
  // thrusters (spacecraft_thrusters.cpp)
  void add_thruster_blocks_and_events();
  void add_thruster_signals();
  /// After a valve changes: the jets' force, torque and each tank's mass flow.
  void refresh_jets();
  /// Reads every thruster's command (at a latch) and schedules its valve.
  /// tick: a tick's latch (OnTime commands start their pulses only then).
  void latch_thrusters(double t, bool tick);
  /// Schedules thruster k's valve to `open` at time at (now: at once); a later-scheduled
  /// transition is superseded.
  void schedule_valve(std::size_t k, double at, bool open, double now);
  void set_valve(std::size_t k, bool open, double t);
  void thruster_event_function(const EventId& id, double t, const Vector& x, double& g) const;
  void handle_thruster_event(const EventId& id, double t, Vector& x);
  void thruster_derivatives(const SpacecraftEvaluation& e, const Vector& x, Vector& xdot) const;
  void thruster_outputs(double t, const Vector& x, Vector& y, Eigen::Index& k) const;
  /// The jets' force, torque and flows at t: the steady sums of refresh_jets plus every thruster
  /// in a ramp at its level now (nothing to add, and no loop, when none is ramping).
  void jets_at(double t) const;
  /// Ends thruster k's thrust phase at t (its integral into full_thrust_time_s) and starts `next`.
  void set_ramp(std::size_t k, const models::actuators::RampState& next, double t);
  void build_rigid_body_signals();
  void rigid_body_outputs(const Vector& x, Vector& y) const;
  /// Kinematics, environment, disturbances, orbit: the head of the pipeline.
  void evaluate_body_and_environment(double t, const Vector& x, SpacecraftEvaluation& e) const;
  void evaluate_wheels_and_body(const Vector& x, SpacecraftEvaluation& e, std::vector<WheelEvaluation>& we) const;
  /// The body's angular acceleration from the torque M_B (the constant torques are added here)
  /// and the free wheels' reaction sum a M_m.
  Vec3 body_acceleration_B(const SpacecraftEvaluation& e, const Vec3& M_B, const Vec3& free_reaction_B) const;
  /// derivatives() with every wheel plain and free (plain_wheels_only_).
  void plain_wheel_derivatives(const Vector& x, Vector& xdot) const;
  /// After a mode changes: the reduced inertia, which wheels take the fast path, their torques.
  void refresh_discrete_caches();
  /// After the commands change (the latch): the fast-path wheels' held rotor torques.
  void refresh_plain_torques();
  void latch_commands();
  /// Wheel k fails now (its WheelComponent::failure); the distributions re-solve without it.
  void apply_failure(std::size_t k, double t, Vector& x);
  /// Distribution d over its working wheels: the pseudo-inverse and the momentum envelope.
  void solve_distribution(std::size_t d);
  void run_distribution(std::size_t d);
  void settle_wheel_modes(double t, const Vector& x);
  void run_truth_sensor(const TruthSensor& s, double t, const Vector& x);
  /// Step 3 for the sensors with error models (spacecraft_sensors.cpp): each due sensor sampled
  /// from the truth at x, its outputs written to the bus.
  void run_sensors(std::int64_t tick, double t, const Vector& x);
  /// Every sensor's State at the start of a run, with its stream (seed, run index, list index).
  void reset_sensor_states();
  void run_module(const ScheduleEntry& e, std::int64_t tick, double t);
  void run_mekf(std::size_t k, double t);
  // ---- vector measurements in the mekf (issue 13; spacecraft_estimation.cpp)
  /// The onboard reference directions at t: the Sun (spacecraft to Sun) and the field, inertial axes.
  Vec3 onboard_sun_I(const MekfModule& m, double t) const;
  Vec3 onboard_field_I(const MekfModule& m, double t) const;
  /// Starts the filter from TRIAD on a new valid Sun and field pair (no star tracker); true if started.
  bool start_mekf_from_vectors(std::size_t k, double t);
  /// Updates with each new valid Sun and field sample; writes their NIS.
  void mekf_vector_updates(std::size_t k, double t);
  void run_thruster_allocation(std::size_t k);
  double read(const SignalRef& r, std::size_t i = 0) const { return r.delayed ? bus_prev_[r.offset + i] : bus_[r.offset + i]; }
  Vec3 read3(const SignalRef& r) const { return {read(r, 0), read(r, 1), read(r, 2)}; }
  math::Quat read_quat(const SignalRef& r) const { return {read(r, 0), read(r, 1), read(r, 2), read(r, 3)}; }
  /// Reference frame C_RI and its rate in inertial axes from the position and velocity inputs.
  void reference_frame(Reference ref, const SignalRef& pos, const SignalRef& vel, Mat3& C_RI, Vec3& w_RI_I) const;
  /// A single-axis module's measured angle and rate errors from its attitude and rate inputs,
  /// against its reference frame (axis_pd, switching_curve).
  ChannelError measured_channel(Reference ref, const SignalRef& attitude, const SignalRef& rate, const SignalRef& pos,
                                const SignalRef& vel) const;
  /// Relay signal sigma and the angle, rate from the true state.
  double relay_sigma(const RelayModule& r, const Vector& x) const;
  void relay_switch(std::size_t k, int logical, double t);
  /// After a switch-off on the threshold: on again at once if sigma moves outward.
  void relay_retrigger(std::size_t k, double t, const Vector& x);
  void relay_apply(std::size_t k, int value, double t);
  double wheel_rotor_demand(std::size_t k, double Omega) const {
    const auto& p = model_.wheels[k].params;
    const double c = wheel_state_[k].command;
    // a dead drive, or a seized bearing: no motor torque
    if (wheel_state_[k].failed && model_.wheels[k].failure.mode != WheelFailureMode::StuckCommand) return 0.0;
    if (p.mode == models::actuators::WheelCommandMode::Speed)
      return models::actuators::input_characteristic_Nm(p.drive, p.drive.speed_loop_gain_Nm_s * (c - Omega));
    return models::actuators::input_characteristic_Nm(p.drive, -c);  // the command is the torque on the body: the rotor gets its opposite
  }

  // ---- variable mass properties (issue 14; spacecraft_mass.cpp)
  void add_mass_blocks();
  void add_mass_signals();
  void mass_outputs(const Vector& x, Vector& y, Eigen::Index& k) const;
  /// In the right-hand side (after jets_at): the e fields of the variable mass properties at (t, x).
  void variable_mass_at(double t, const Vector& x, SpacecraftEvaluation& e) const;
  /// The jets' audit rates with the arms from the current centre and the mass-flow terms.
  void variable_mass_audit_derivatives(const SpacecraftEvaluation& e, Vector& xdot) const;
  bool variable_mass_ = false;
  int exhaust_L_ = -1;  ///< the exhaust's carried-away momentum state (inertial axes)

  SpacecraftModel model_;
  StateLayout layout_;
  OrbitAttitudeBlocks body_;
  std::vector<WheelBlocks> wheel_blocks_;
  std::vector<SignalDecl> signals_;
  std::vector<EventId> events_;
  bool has_clock_ = false;

  // discrete state (changes at ticks and events only)
  std::vector<double> bus_, bus_prev_;
  std::vector<WheelDiscrete> wheel_state_;
  std::vector<RelayDiscrete> relay_state_;
  std::vector<double> tacho_integral_;
  // ---- bumpless hand-back (review): per tachometric, held at the previous tick, S and Omega at the hold
  struct TachoHold {
    bool held = false;
    double S_held = 0.0, Omega_at_hold = 0.0;
  };
  std::vector<TachoHold> tacho_hold_;
  std::vector<ThrusterDiscrete> thruster_state_;
  /// Per MEKF module: the filter's state, whether it has started, the gyro rate held over the
  /// next interval and the last measurement used (a new sample differs from it).
  struct MekfRuntime {
    control::MekfState s;
    bool started = false;
    Vec3 held_rate_B = Vec3::Zero();
    math::Quat last_measurement = math::Quat::Zero();
    // ---- vector measurements (issue 13): the last samples used (a new one differs)
    Vec3 last_sun_B = Vec3::Zero(), last_field_B = Vec3::Zero();
  };
  std::vector<MekfRuntime> mekf_state_;
  std::vector<control::PwmCarry> pwm_carry_;
  std::vector<control::JetUnloadingState> jet_unloading_state_;  ///< per jet_unloading module  ///< per thruster_allocation module
  std::vector<std::size_t> tank_blocks_;  ///< offset of each tank's propellant state
  std::vector<double> tank_empty_at_;     ///< -1 while the tank has propellant
  int jets_L_ = -1, jets_W_ = -1;         ///< the jets' audit states (angular impulse, work)
  double dry_mass_kg_ = 0.0;
  // refreshed at every valve change (refresh_jets): what the open valves give
  Vec3 jet_force_B_ = Vec3::Zero(), jet_torque_B_ = Vec3::Zero();
  std::vector<std::size_t> ramping_;      ///< thrusters in a ramp phase (capacity: every thruster)
  // the jets at the time of the last jets_at (the steady sums while no thruster ramps)
  mutable Vec3 jet_force_now_B_ = Vec3::Zero(), jet_torque_now_B_ = Vec3::Zero();
  mutable double jet_flow_now_kg_s_ = 0.0;
  mutable std::vector<double> tank_flow_now_kg_s_;
  std::vector<double> tank_flow_kg_s_;    ///< per tank, while its valves are as they are
  double jet_flow_kg_s_ = 0.0;            ///< total
  // magnetorquers (changed at ticks only) and the magnetic modules' memories
  std::vector<MagnetorquerDiscrete> mtq_state_;
  Vec3 mtq_total_dipole_B_ = Vec3::Zero();  ///< coils + residual dipoles of every magnetorquer
  std::vector<Vec3> bdot_prev_B_;           ///< per B-dot module: the previous field sample
  std::vector<char> bdot_have_prev_;
  std::vector<int> unloading_state_;         ///< per unloading module: hysteresis state (0/1)
  std::vector<control::MeteorRelayState> meteor_state_;
  std::vector<control::ThreeMagnetState> three_magnet_state_;       ///< per three_magnet module
  std::vector<GravityUnloadingRecord> gravity_unloading_state_;    ///< per gravity_unloading module
  std::vector<control::EarthAcquisitionState> acquisition_state_;  ///< per earth_acquisition module (issue 13)
  // control moment gyros: the gimbal-angle state offsets, the latched rates, the work state
  std::vector<std::size_t> cmg_blocks_;
  std::vector<double> cmg_rate_;
  int cmg_work_ = -1;
  std::vector<double> cmg_steer_peak_;  ///< per cmg_steering module
  std::vector<double> cmg_rotor_accel_;  ///< ---- VSCMG steering (issue 15): the latched rotor-acceleration commands
  // ---- solar arrays (issue 16): state offsets, latched commands, the tracking modules' memories,
  // and the right-hand side's per-array workspace (sized once; solar_array_prepare fills it)
  struct ArrayBlocks {
    Eigen::Index theta = 0, flywheel = -1;  ///< theta, theta', phi, phi' contiguous from theta
  };
  struct ArrayHot {
    Vec3 b_B = Vec3::Zero();      ///< X a: the array's momentum per unit theta'
    Mat3 X_B = Mat3::Zero();      ///< C J_c C^T
    double J_a = 0, J_m = 0, J_f = 0;
    double R = 0;                 ///< J_a theta''(w_dot = 0): Q_a - a.(w x X w)
    double Q_m = 0, Q_f = 0;
    double theta_dot = 0, motor_rate = 0, flywheel_rate = 0, motor_torque = 0, flywheel_torque = 0, gear_torque = 0;
    double theta_ddot = 0, motor_ddot = 0, flywheel_dot = 0;
  };
  struct ArrayTrackingMemory {
    control::StartStopState start_stop;
    control::MirSectorState mir;
    int elektro_position = -1;     ///< -1: not yet chosen
    bool moving = false;           ///< Elektro: a turn in progress
    control::SpeedProfilePlan plan;
    control::SpeedProfileState profile;
    bool profiled = false;         ///< a planned turn in progress
    double start_angle_rad = 0.0;  ///< where the planned turn started
    double last_target_rad = 0.0;
    double last_ideal_rad = 0.0;
    bool have_last_ideal = false;
    int starts = 0;                ///< start-stop laws: drive starts (0 -> +-1; issue 16 summary)
    double last_state = 0.0;
  };
  std::vector<ArrayBlocks> array_blocks_;
  std::vector<double> array_command_;
  std::vector<ArrayTrackingMemory> array_tracking_;
  std::vector<double> array_raw_command_;  ///< the wired command before the limit switch
  std::vector<int> array_reversal_, array_switch_trips_;  ///< the limit switch's latch and trip count
  Mat3 array_inertia_const_B_ = Mat3::Zero();  ///< the centres of mass' share of the composite inertia
  Mat3 J_reduced_B_ = Mat3::Identity();        ///< J - sum_free I_a a a^T (refresh_discrete_caches)
  Mat3 cmg_coupled_B_ = Mat3::Zero();          ///< cmg_coupled_inertia_B(), changed only at a CMG failure (refresh_discrete_caches)
  mutable std::vector<ArrayHot> array_hot_;
  // ---- CMG gimbal dynamics and failures (issue 15)
  struct CmgBlocks {
    int rate = -1, drive = -1;  ///< beta' (a dynamic gimbal), the Book drive's (w, gamma, gamma')
    int speed = -1;             ///< a variable-speed rotor's Omega
    int inner = -1;             ///< ---- double gimbal (issue 15, G29): the inner gimbal angle gamma
    int tilt = -1;              ///< ---- rotor suspension (issue 15, G17/G18): the rotor's tilt state (4)
    int inner_rate = -1;        ///< ---- DGCMG drives and failures (review): gamma' of a driven inner gimbal
  };
  struct CmgScratch {
    double rate = 0.0;     ///< beta' at the evaluated x [rad/s]
    double speed_dot = 0.0;  ///< a variable-speed rotor's Omega' [rad/s^2]
    double accel = 0.0;    ///< a_i: beta'' less -h.w' where coupled [rad/s^2]
    bool coupled = false;
    Eigen::Matrix<double, 5, 1> drive_dot = Eigen::Matrix<double, 5, 1>::Zero();
    // ---- rotor suspension (issue 15, G17/G18)
    Eigen::Vector4d tilt_dot = Eigen::Vector4d::Zero();
    double suspension_load = 0.0;  ///< the rotor's torque on the gimbal about h [N m]
    double inner_rate = 0.0, inner_accel = 0.0;  ///< ---- DGCMG drives and failures (review): gamma', gamma''
  };
  std::vector<CmgBlocks> cmg_dyn_blocks_;
  std::vector<std::uint8_t> cmg_failed_;  ///< 1 after the failure time
  std::vector<double> cmg_inner_rate_;    ///< ---- double gimbal (issue 15, G29): the latched inner rates [rad/s]
  std::vector<std::uint8_t> cmg_inner_failed_;  ///< ---- DGCMG drives and failures (review): 1 after the inner gimbal's failure
  mutable std::vector<CmgScratch> cmg_scratch_;
  // the sensors' States, one per sensor of each type (model_.sensors), changed only at ticks
  std::vector<models::sensors::RateGyroState> gyro_state_;
  std::vector<models::sensors::MagnetometerState> magnetometer_state_;
  std::vector<models::sensors::SunSensorState> sun_two_axis_state_, sun_slit_state_;
  std::vector<models::sensors::StarTrackerState> star_tracker_state_;
  std::vector<models::sensors::HorizonSensorState> horizon_state_;
  std::vector<models::sensors::WheelTachometerState> tachometer_state_;
  // ---- sun coordinator (issue 13): its States, reset and sampled in spacecraft_sun_coordinator.cpp
  std::vector<models::sensors::SunCoordinatorState> sun_coordinator_state_;
  void reset_sun_coordinator_states();
  void run_sun_coordinators(std::int64_t tick, double t, const Vector& x);
  Mat3 J_reduced_inv_B_ = Mat3::Identity();  ///< (J - sum_free I_a a a^T)^-1
  Vec3 dipole_axis_E_ = Vec3::UnitZ();       ///< the tilted dipole's axis, Earth-fixed (constant)
  bool any_imbalance_ = false;               ///< some wheel has an imbalance (jitter signals recorded)
  std::vector<char> plain_wheel_;            ///< per wheel: torque command and nothing else (the fast path)
  /// What the right-hand side reads of wheel k, contiguous (built once).
  struct WheelHot {
    Vec3 axis_B, Ia_axis_B;  ///< a and I_a a
    double inv_I_a;
    Eigen::Index Omega;      ///< offset of the speed state
  };
  std::vector<WheelHot> wheel_hot_;
  // refreshed at every change of a command or a mode (refresh_discrete_caches)
  std::vector<std::uint32_t> plain_free_, general_;  ///< wheels on the fast path, and the others
  std::vector<double> plain_torque_;                ///< a plain free wheel's rotor torque M_m
  Vec3 plain_reaction_B_ = Vec3::Zero();            ///< sum over plain free wheels of a M_m
  bool speed_states_only_ = false;                  ///< no wheel has a rotor angle, lag or energy state
  /// Every wheel plain and free, speed states only, a quaternion attitude, a free body:
  /// derivatives() takes plain_wheel_derivatives (refreshed with the modes).
  bool plain_wheels_only_ = false;

  // workspace (one system per thread)
  mutable SpacecraftEvaluation eval_;
  mutable std::vector<WheelEvaluation> wheel_eval_;
  mutable Eigen::VectorXd dist_work_, dist_null_, dist_limit_;
  // per distribution module: the pseudo-inverse over its working wheels (n x 3), the axes with the
  // failed wheels' columns zeroed, and the working wheels' momentum envelope (faces for the margin)
  std::vector<Eigen::MatrixXd> dist_pinv_, dist_A_;
  std::vector<control::Envelope> dist_envelope_;
  mutable bool power_wanted_ = false;  ///< outputs() wants the wheels' power without energy states
};

}  // namespace kosmodyn::sim::spacecraft
