#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/QR>

#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"

namespace kosmodyn::sim::spacecraft {

namespace env = models::environment;
namespace dist = models::disturbances;
namespace orb = models::orbit;
namespace act = models::actuators;

namespace {
/// Below this height above the equatorial radius the ground event uses the ellipsoid's altitude.
constexpr double kGroundWatchAltitude_m = 100e3;
int sign_of(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }
bool locked(WheelMode m) { return m != WheelMode::Free; }
}  // namespace

/// CMGs and their steering (issue 15), spacecraft_cmgs.cpp.
void validate_cmgs(SpacecraftModel& m);
/// Solar arrays and their tracking modules (issue 16), spacecraft_solar_arrays.cpp.
void validate_solar_arrays(SpacecraftModel& m);

namespace {
/// Magnetorquers and the magnetic modules (issue 16): the coils by their model's validate(), the
/// command's size, an orbit (the field), and each module's law parameters.
void validate_magnetics(SpacecraftModel& m) {
  if (!m.magnetorquers.empty() && (!m.orbit || m.base.held_C_BA))
    throw std::invalid_argument("spacecraft: magnetorquers need an orbit (the field) and a free attitude");
  for (MagnetorquerComponent& q : m.magnetorquers) {
    try {
      act::validate(q.coils);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument("magnetorquer '" + q.name + "': " + err.what());
    }
    const auto n = static_cast<Eigen::Index>(q.coils.coils.size());
    const std::size_t want = q.command_kind == MagnetorquerCommandKind::PerCoil ? static_cast<std::size_t>(n) : 3u;
    if (q.command.wired() && q.command.size != want)
      throw std::invalid_argument("magnetorquer '" + q.name + "': the command must have " + std::to_string(want) + " values");
    Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, n);
    for (Eigen::Index k = 0; k < n; ++k) A.col(k) = q.coils.coils[static_cast<std::size_t>(k)].axis_B;
    q.allocation = A.completeOrthogonalDecomposition().pseudoInverse();  // minimum-norm least squares, as allocate_dipole
  }
  for (const BdotModule& b : m.bdots) control::validate(b.params);
  for (const JetUnloadingModule& u : m.jet_unloadings) control::validate(u.params);
  for (const MagneticUnloadingModule& u : m.magnetic_unloadings) {
    control::validate(u.law);
    if (u.hysteresis) control::validate(u.levels, "magnetic_unloading");
  }
  for (const MeteorRelayModule& r : m.meteor_relays) control::validate(r.params);
  // ---- unloading modules (issue 16)
  for (const ThreeMagnetModule& u : m.three_magnets) control::validate(u.params);
  for (const GravityUnloadingModule& g : m.gravity_unloadings) {
    control::GravityUnloadingRequest r = g.request;
    r.stored_momentum_Nms = g.on_level_Nms;  // a plan at the trigger level must exist
    try {
      (void)control::plan_gravity_gradient_unloading(r);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument("gravity_unloading '" + g.name + "': " + err.what());
    }
  }
}

/// The sensors' parameters by their models' validate() (std::invalid_argument naming the sensor).
void validate_sensors(const SpacecraftModel& m) {
  namespace sen = models::sensors;
  for (const auto& s : m.sensors.rate_gyros) sen::validate(s.params);
  for (const auto& s : m.sensors.magnetometers) sen::validate(s.params);
  for (const auto& s : m.sensors.sun_two_axis) sen::validate(s.params);
  for (const auto& s : m.sensors.sun_slit) sen::validate(s.params);
  for (const auto& s : m.sensors.star_trackers) sen::validate(s.params);
  for (const auto& s : m.sensors.horizon_sensors) sen::validate(s.params);
  for (const auto& s : m.sensors.tachometers) {
    sen::validate(s.params);
    if (s.wheel >= m.wheels.size()) throw std::invalid_argument("wheel tachometer '" + s.params.name + "': no such wheel");
  }
  for (const auto& s : m.sensors.sun_coordinators) sen::validate(s.params);  // ---- sun coordinator (issue 13)
}
}  // namespace

void validate(SpacecraftModel& m) {
  if (m.base.held_C_BA && (!m.wheels.empty() || !m.constant_torques.empty() || !m.truth_sensors.empty() || !m.sensors.empty() || !m.schedule.empty() ||
                           !m.relays.empty() || !m.thrusters.empty()))
    throw std::invalid_argument("spacecraft: a held attitude (ideal stabilisation) takes no actuators, sensors or flight software");
  if (!m.orbit) {
    if (!m.truth_sensors.empty() || !m.sensors.empty() || !m.schedule.empty() || !m.relays.empty() || m.base.held_C_BA)
      throw std::invalid_argument("spacecraft: a body without an orbit takes no sensors, flight software or held attitude");
    const auto& on = m.base.torques;
    if (on.gravity_gradient || on.aerodynamic || on.solar_pressure || on.magnetic || m.base.j2 || m.base.surface_forces_on_orbit)
      throw std::invalid_argument("spacecraft: a body without an orbit has no environment torques or forces");
  }
  sim::validate(m.base);
  if (!(std::isfinite(m.base_period_s) && m.base_period_s > 0.0)) throw std::invalid_argument("spacecraft: the base period must be finite and > 0 s");
  Mat3 J_free = m.base.rigid.J_B;
  for (WheelComponent& w : m.wheels) {
    act::validate(w.params);
    if (!std::isfinite(w.initial_speed_rad_s) || std::abs(w.initial_speed_rad_s) > w.params.max_speed_rad_s)
      throw std::invalid_argument("reaction wheel '" + w.params.name + "': the initial speed must be within the speed limit");
    J_free -= w.params.inertia_kgm2 * w.params.axis_B * w.params.axis_B.transpose();
  }
  // The wheels' axial inertia is part of J (rotors counted as locked); without it the body would
  // have a non-positive inertia about some axis.
  Eigen::SelfAdjointEigenSolver<Mat3> es(J_free);
  if (es.eigenvalues().minCoeff() <= 0.0)
    throw std::invalid_argument("spacecraft: the wheels' axial inertia exceeds the spacecraft's inertia (moments_of_inertia include the wheels)");
  validate_sensors(m);
  double propellant = 0.0;
  for (const TankComponent& tk : m.tanks) {
    if (!(std::isfinite(tk.propellant_kg) && tk.propellant_kg >= 0.0)) throw std::invalid_argument("tank '" + tk.name + "': the propellant must be finite and >= 0 kg");
    propellant += tk.propellant_kg;
  }
  if (!m.tanks.empty() && !(m.base.mass_kg - propellant > 0.0))
    throw std::invalid_argument("spacecraft: the tanks' propellant must be less than the spacecraft's mass (mass is the initial total)");
  for (const ThrusterComponent& th : m.thrusters) {
    act::validate(th.params);
    if (th.tank >= m.tanks.size()) throw std::invalid_argument("thruster '" + th.params.name + "': no such tank");
    if (th.fire_when != 1 && th.fire_when != -1) throw std::invalid_argument("thruster '" + th.params.name + "': fire_when must be +1 or -1");
  }
  validate_magnetics(m);
  validate_cmgs(m);
  validate_solar_arrays(m);
  validate_variable_mass(m);  // issue 14 (spacecraft_mass.cpp)
  for (const Slot& s : m.slots)
    if (s.offset + s.size > m.bus_size) throw std::invalid_argument("spacecraft: bus slot '" + s.name + "' lies outside the bus");
}

SpacecraftSystem::SpacecraftSystem(SpacecraftModel model) : model_(std::move(model)) {
  validate(model_);
  build_layout_and_signals();
  bus_.assign(model_.bus_size, 0.0);
  bus_prev_.assign(model_.bus_size, 0.0);
  wheel_state_.assign(model_.wheels.size(), WheelDiscrete{});
  relay_state_.assign(model_.relays.size(), RelayDiscrete{});
  thruster_state_.assign(model_.thrusters.size(), ThrusterDiscrete{});
  mekf_state_.assign(model_.mekfs.size(), MekfRuntime{});
  for (const ThrusterAllocationModule& a : model_.thruster_allocations)
    pwm_carry_.push_back(control::pwm_initial_carry(static_cast<int>(a.thrusters.size())));
  reset_magnetics();
  tank_empty_at_.assign(model_.tanks.size(), -1.0);
  tank_flow_kg_s_.assign(model_.tanks.size(), 0.0);
  tank_flow_now_kg_s_.assign(model_.tanks.size(), 0.0);
  ramping_.reserve(model_.thrusters.size());
  dry_mass_kg_ = model_.base.mass_kg;
  for (const TankComponent& tk : model_.tanks) dry_mass_kg_ -= tk.propellant_kg;
  tacho_integral_.assign(model_.tachometrics.size(), 0.0);
  tacho_hold_.assign(model_.tachometrics.size(), TachoHold{});  // ---- bumpless hand-back (review)
  reset_sensor_states();
  wheel_eval_.assign(model_.wheels.size(), WheelEvaluation{});
  std::size_t n_dist = 0;
  for (const DistributionModule& d : model_.distributions) n_dist = std::max(n_dist, d.wheel_count);
  dist_work_.setZero(static_cast<Eigen::Index>(n_dist));
  dist_null_.setZero(static_cast<Eigen::Index>(n_dist));
  dist_limit_.setZero(static_cast<Eigen::Index>(n_dist));
  for (const DistributionModule& d : model_.distributions) {
    dist_pinv_.push_back(d.pinv);
    dist_A_.push_back(d.A);
  }
  dist_envelope_.resize(model_.distributions.size());
  bool wired_wheel = false;
  for (const WheelComponent& w : model_.wheels) wired_wheel = wired_wheel || w.command.wired();
  for (const ThrusterComponent& th : model_.thrusters) wired_wheel = wired_wheel || th.command.wired();
  for (const MagnetorquerComponent& q : model_.magnetorquers) wired_wheel = wired_wheel || q.command.wired();
  for (const CmgComponent& c : model_.cmgs) wired_wheel = wired_wheel || c.command.wired();
  for (const SolarArrayComponent& c : model_.solar_arrays) wired_wheel = wired_wheel || c.command.wired();
  has_clock_ = !model_.truth_sensors.empty() || !model_.sensors.empty() || !model_.schedule.empty() || wired_wheel || model_.renormalize_at_tick;
  dipole_axis_E_ = env::dipole_axis_E(model_.base.environment.dipole);
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const WheelComponent& w = model_.wheels[k];
    const auto& p = w.params;
    plain_wheel_.push_back(p.mode == act::WheelCommandMode::Torque && !p.has_lag() && p.cogging.amplitude == 0.0 &&
                           p.drive.curve == act::TorqueSpeedCurve::None && !p.friction.has_dry() && p.friction.viscous_Nm_s == 0.0 &&
                           !p.imbalance.any() && !w.held_speed);
    wheel_hot_.push_back({p.axis_B, p.inertia_kgm2 * p.axis_B, 1.0 / p.inertia_kgm2, static_cast<Eigen::Index>(wheel_blocks_[k].Omega)});
  }
  // the caches' capacity once: refreshing them at a tick or an event does not allocate
  plain_free_.reserve(model_.wheels.size());
  general_.reserve(model_.wheels.size());
  plain_torque_.assign(model_.wheels.size(), 0.0);
  speed_states_only_ = std::all_of(wheel_blocks_.begin(), wheel_blocks_.end(),
                                   [](const WheelBlocks& b) { return b.gamma < 0 && b.lag < 0 && b.energy < 0; });
  refresh_discrete_caches();
}

void SpacecraftSystem::build_layout_and_signals() {
  const std::string& b = model_.body_name;
  if (model_.orbit) {
    body_.r_I = layout_.add_fixed_block<3>(b + ".r_I", 1e6);
    body_.v_I = layout_.add_fixed_block<3>(b + ".v_I", 1e3);
  }
  if (!model_.base.held_C_BA) {
    body_.attitude = layout_.add_block(b + "." + models::attitude_block_suffix(model_.base.attitude), models::attitude_state_size(model_.base.attitude));
    body_.w_B = layout_.add_fixed_block<3>(b + ".w_B");
  }
  for (const WheelComponent& w : model_.wheels) {
    const auto& p = w.params;
    WheelBlocks b;
    b.Omega = layout_.add_block(p.name + ".Omega", 1).offset;
    if (p.needs_angle()) b.gamma = static_cast<int>(layout_.add_block(p.name + ".gamma", 1, 1e3).offset);
    if (p.has_lag()) b.lag = static_cast<int>(layout_.add_block(p.name + ".torque_lag", 1).offset);
    if (model_.energy_accounting) b.energy = static_cast<int>(layout_.add_block(p.name + ".energy", 3, 1e3).offset);
    wheel_blocks_.push_back(b);
  }

  // events, by typed id
  if (model_.orbit) events_.push_back({EventKind::Ground, 0});
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const auto& p = model_.wheels[k].params;
    const auto i = static_cast<std::uint32_t>(k);
    if (p.friction.has_dry()) events_.push_back({EventKind::WheelStiction, i});
    if (std::isfinite(p.max_speed_rad_s)) events_.push_back({EventKind::WheelSpeedLimit, i});
    // a failure at t = 0 is applied by initial_state (a function starting at zero fires no event)
    if (model_.wheels[k].failure.mode != WheelFailureMode::None && model_.wheels[k].failure.time_s > 0.0)
      events_.push_back({EventKind::WheelFailure, i});
  }
  for (std::size_t k = 0; k < model_.relays.size(); ++k) {
    const auto i = static_cast<std::uint32_t>(k);
    for (EventKind kind : {EventKind::RelayOn, EventKind::RelayOff, EventKind::RelayMinOn, EventKind::RelayApply}) events_.push_back({kind, i});
  }
  add_thruster_blocks_and_events();
  add_cmg_blocks();
  add_solar_array_blocks();

  if (model_.signal_style == SpacecraftModel::Signals::RigidBody) {
    build_rigid_body_signals();
    return;
  }
  // signals
  auto vec = [&](const std::string& n, const std::string& unit) {
    for (const char* c : {"x", "y", "z"}) signals_.push_back({n + "." + c, unit});
  };
  vec("r_I", "m");
  vec("v_I", "m/s");
  signals_.push_back({"altitude", "m"});
  for (const char* c : {"q0", "q1", "q2", "q3"}) signals_.push_back({std::string("q_BI.") + c, "1"});
  vec("w_B", "rad/s");
  signals_.push_back({"book_a.roll", "rad"});
  signals_.push_back({"book_a.yaw", "rad"});
  signals_.push_back({"book_a.pitch", "rad"});
  // the signals of orbit_attitude, in its order, so that its scenarios record the same columns
  for (const char* t : {"torque.gravity_gradient", "torque.aerodynamic", "torque.solar_pressure", "torque.magnetic", "torque.total"}) {
    vec(std::string(t) + "_B", "N m");
    signals_.push_back({std::string(t) + ".norm", "N m"});
  }
  vec("B_B", "T");
  signals_.push_back({"density", "kg/m^3"});
  signals_.push_back({"illumination", "1"});
  vec("sun_B", "1");
  // then the assembly's
  vec("H_I", "N m s");
  signals_.push_back({"H.norm", "N m s"});
  signals_.push_back({"kinetic_energy", "J"});
  if (!model_.wheels.empty()) {
    vec("torque.wheels_B", "N m");
    vec("h_wheels_B", "N m s");
    signals_.push_back({"power", "W"});
  }
  for (const WheelComponent& w : model_.wheels) any_imbalance_ = any_imbalance_ || w.params.imbalance.any();
  if (any_imbalance_) {
    vec("torque.jitter_B", "N m");
    vec("force.jitter_B", "N");
  }
  for (const WheelComponent& w : model_.wheels) {
    const std::string& n = w.params.name;
    signals_.push_back({n + ".Omega", "rad/s"});
    signals_.push_back({n + ".momentum", "N m s"});
    signals_.push_back({n + ".torque", "N m"});        // on the body along +axis
    signals_.push_back({n + ".command", w.params.mode == act::WheelCommandMode::Speed ? "rad/s" : "N m"});
    signals_.push_back({n + ".motor_torque", "N m"});  // electromagnetic, on the rotor
    signals_.push_back({n + ".friction", "N m"});
    signals_.push_back({n + ".power", "W"});
    signals_.push_back({n + ".mode", "1"});
    if (model_.energy_accounting) {
      signals_.push_back({n + ".electrical_energy", "J"});
      signals_.push_back({n + ".motor_work", "J"});
      signals_.push_back({n + ".friction_work", "J"});
    }
  }
  for (const RelayModule& r : model_.relays) {
    signals_.push_back({r.name + ".sigma", "1"});
    signals_.push_back({r.name + ".angle", "rad"});
    signals_.push_back({r.name + ".rate", "rad/s"});
  }
  add_thruster_signals();
  // an estimator's error against the truth (for plots beside its 3-sigma outputs; never on the bus)
  for (const MekfModule& mk : model_.mekfs) {
    vec(mk.name + ".attitude_error_B", "rad");
    vec(mk.name + ".three_sigma_B", "rad");        // +-3 sqrt(diag P11): the bounds to plot the error in
    vec(mk.name + ".minus_three_sigma_B", "rad");
  }
  add_magnetorquer_signals();
  add_cmg_signals();
  add_solar_array_signals();
  for (const Slot& s : model_.slots) {
    if (s.size == 1) {
      signals_.push_back({s.name, s.unit});
    } else if (s.size == 4 && s.frame == "BI") {
      for (const char* c : {"q0", "q1", "q2", "q3"}) signals_.push_back({s.name + "." + c, s.unit});
    } else if (s.size == 3 && !s.frame.empty()) {
      vec(s.name, s.unit);
    } else {
      for (std::size_t i = 0; i < s.size; ++i) signals_.push_back({s.name + "[" + std::to_string(i) + "]", s.unit});
    }
  }
}

void SpacecraftSystem::build_rigid_body_signals() {
  // The rigid_body kind's names and order (those of the retired hand-written RigidBodySystem;
  // this is now the only copy of the list).
  const std::string& b = model_.body_name;
  for (int i = 0; i < 4; ++i) signals_.push_back({b + ".q_BI[" + std::to_string(i) + "]", "-"});
  for (int i = 0; i < 3; ++i) signals_.push_back({b + ".w_B[" + std::to_string(i) + "]", "rad/s"});
  for (int i = 0; i < 3; ++i) signals_.push_back({b + ".H_I[" + std::to_string(i) + "]", "N m s"});
  signals_.push_back({b + ".T", "J"});
  signals_.push_back({b + ".attitude_defect", "-"});
  for (const WheelComponent& w : model_.wheels) {
    signals_.push_back({w.params.name + ".Omega", "rad/s"});
    signals_.push_back({w.params.name + ".motor_torque", "N m"});
  }
}

void SpacecraftSystem::rigid_body_outputs(const Vector& x, Vector& y) const {
  y.segment<4>(0) = models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x));
  y.segment<3>(4) = body_.w_B.of(x);
  y.segment<3>(7) = attitude_momentum_I(x);
  y[10] = rotational_kinetic_energy(x);
  y[11] = models::attitude_defect(model_.base.attitude, body_.attitude.of(x));
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(12 + 2 * k);
    y[i] = wheel_eval_[k].Omega;
    y[i + 1] = wheel_eval_[k].rotor_torque_Nm;  // the motor's torque on the rotor, as evaluated at x
  }
}

void SpacecraftSystem::refresh_discrete_caches() {
  Mat3 J = model_.base.rigid.J_B;
  plain_free_.clear();
  general_.clear();
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const auto& p = model_.wheels[k].params;
    const bool free = !locked(wheel_state_[k].mode);
    if (free) J -= p.inertia_kgm2 * p.axis_B * p.axis_B.transpose();
    // a torque-commanded wheel with no lag, cogging, torque-speed curve, friction or imbalance
    // takes the fast path while it is free
    (free && plain_wheel_[k] ? plain_free_ : general_).push_back(static_cast<std::uint32_t>(k));
  }
  cmg_coupled_B_ = cmg_coupled_inertia_B();  // ---- CMG gimbals whose beta'' takes w' (issue 15, spacecraft_cmgs.cpp)
  J -= cmg_coupled_B_;
  J_reduced_inv_B_ = J.inverse();
  J_reduced_B_ = J;
  plain_wheels_only_ = general_.empty() && speed_states_only_ && !model_.base.held_C_BA &&
                       model_.base.attitude == models::AttitudeRepresentation::Quaternion;
  refresh_plain_torques();
}

void SpacecraftSystem::refresh_plain_torques() {
  // a plain wheel's rotor torque is the input characteristic of its command, held to the next tick
  plain_reaction_B_.setZero();
  for (const std::uint32_t k : plain_free_) {
    plain_torque_[k] = wheel_rotor_demand(k, 0.0);
    plain_reaction_B_ += plain_torque_[k] * model_.wheels[k].params.axis_B;
  }
}

Vector SpacecraftSystem::initial_state(const orb::CartesianState& s, const math::Quat& q_BI, const Vec3& w_B) {
  Vector x = Vector::Zero(static_cast<Eigen::Index>(layout_.size()));
  if (model_.orbit) {
    body_.r_I.of(x) = s.r_I;
    body_.v_I.of(x) = s.v_I;
  }
  if (!model_.base.held_C_BA) {
    auto att = body_.attitude.of(x);
    models::set_attitude(model_.base.attitude, q_BI, att);
    body_.w_B.of(x) = w_B;
  }
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)] = model_.wheels[k].initial_speed_rad_s;
    wheel_state_[k] = WheelDiscrete{};
    wheel_state_[k].direction = model_.wheels[k].initial_speed_rad_s < 0.0 ? -1 : 1;
    if (model_.wheels[k].held_speed) wheel_state_[k].mode = WheelMode::HeldSpeed;
    if (model_.wheels[k].fixed_command) wheel_state_[k].command = *model_.wheels[k].fixed_command;
  }
  std::fill(bus_.begin(), bus_.end(), 0.0);
  std::fill(bus_prev_.begin(), bus_prev_.end(), 0.0);
  std::fill(tacho_integral_.begin(), tacho_integral_.end(), 0.0);
  std::fill(tacho_hold_.begin(), tacho_hold_.end(), TachoHold{});  // ---- bumpless hand-back (review)
  for (RelayDiscrete& r : relay_state_) r = RelayDiscrete{};
  for (ThrusterDiscrete& ts : thruster_state_) ts = ThrusterDiscrete{};
  for (MekfRuntime& mr : mekf_state_) mr = MekfRuntime{};
  jet_unloading_state_.assign(model_.jet_unloadings.size(), control::JetUnloadingState{});
  for (std::size_t k = 0; k < pwm_carry_.size(); ++k)
    pwm_carry_[k] = control::pwm_initial_carry(static_cast<int>(model_.thruster_allocations[k].thrusters.size()));
  std::fill(tank_empty_at_.begin(), tank_empty_at_.end(), -1.0);
  for (std::size_t k = 0; k < model_.tanks.size(); ++k) x[static_cast<Eigen::Index>(tank_blocks_[k])] = model_.tanks[k].propellant_kg;
  for (std::size_t k = 0; k < model_.thrusters.size(); ++k) {
    const ThrusterFailure& f = model_.thrusters[k].failure;
    if (f.mode != ThrusterFailureMode::None && f.time_s == 0.0) {
      thruster_state_[k].failed = true;
      thruster_state_[k].failed_at_s = 0.0;
      thruster_state_[k].open = f.mode == ThrusterFailureMode::StuckOn;
      if (thruster_state_[k].open) thruster_state_[k].ramp = {models::actuators::RampPhase::Open, 0.0, 1.0};
    }
  }
  for (std::size_t k = 0; k < model_.tanks.size(); ++k)
    if (model_.tanks[k].propellant_kg == 0.0) tank_empty_at_[k] = 0.0;
  refresh_jets();
  reset_magnetics();
  reset_unloading_modules();  // issue 16
  reset_acquisition_modules();  // issue 13
  reset_cmgs(x);
  reset_solar_arrays(x);
  reset_sensor_states();
  refresh_discrete_caches();
  for (std::size_t d = 0; d < model_.distributions.size(); ++d) solve_distribution(d);
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const WheelFailure& f = model_.wheels[k].failure;
    if (f.mode != WheelFailureMode::None && f.time_s == 0.0) apply_failure(k, 0.0, x);
  }
  return x;
}


// inline: called only by evaluate()
inline void SpacecraftSystem::evaluate_wheels_and_body(const Vector& x, SpacecraftEvaluation& e, std::vector<WheelEvaluation>& we) const {
  const OrbitAttitudeModel& m = model_.base;
  e.h_wheels_B.setZero();
  e.jitter_torque_B.setZero();
  e.jitter_force_B.setZero();
  // Plain free wheels first: their rotor torque is held between ticks (refresh_discrete_caches),
  // so only their momentum depends on the state.
  Vec3 free_reaction_B = plain_reaction_B_;  // sum over free wheels of a M_m
  for (const std::uint32_t k : plain_free_) {
    const WheelHot& hot = wheel_hot_[k];
    WheelEvaluation& w = we[k];
    w.Omega = x[hot.Omega];
    e.h_wheels_B += w.Omega * hot.Ia_axis_B;
    w.gamma = 0.0;
    w.demand_Nm = w.lagged_Nm = w.electromagnetic_Nm = w.rotor_torque_Nm = plain_torque_[k];
    w.friction_Nm = 0.0;
  }
  // The others: drive, lag, torque-speed curve, cogging, friction, imbalance, locked modes.
  for (const std::uint32_t k : general_) {
    const auto& p = model_.wheels[k].params;
    const WheelBlocks& blk = wheel_blocks_[k];
    WheelEvaluation& w = we[k];
    w.Omega = x[static_cast<Eigen::Index>(blk.Omega)];
    e.h_wheels_B += w.Omega * wheel_hot_[k].Ia_axis_B;
    w.gamma = blk.gamma >= 0 ? x[blk.gamma] : 0.0;
    w.demand_Nm = wheel_rotor_demand(k, w.Omega);
    w.lagged_Nm = blk.lag >= 0 ? x[blk.lag] : w.demand_Nm;
    w.electromagnetic_Nm = act::cogging_factor(p.cogging, w.gamma) * act::torque_speed_factor(p, w.Omega, w.lagged_Nm) * w.lagged_Nm;
    const WheelDiscrete& ws = wheel_state_[k];
    if (!locked(ws.mode)) {
      w.friction_Nm = p.friction.has_dry() ? act::sliding_friction_Nm(p.friction, w.Omega, ws.direction) : p.friction.viscous_Nm_s * w.Omega;
      w.rotor_torque_Nm = w.electromagnetic_Nm - w.friction_Nm;
      free_reaction_B += w.rotor_torque_Nm * p.axis_B;
    }
    if (p.imbalance.any()) {
      const act::ImbalanceLoad l = act::imbalance_load_B(p, w.Omega, w.gamma);
      e.jitter_torque_B += l.torque_B;
      e.jitter_force_B += l.force_B;
    }
  }
  e.w_dot_B = m.held_C_BA ? Vec3::Zero() : body_acceleration_B(e, e.disturbance.total_B + e.jitter_torque_B, free_reaction_B);
  const bool power = model_.energy_accounting || power_wanted_;
  e.wheel_torque_B = -plain_reaction_B_;
  for (const std::uint32_t k : plain_free_) {
    const WheelHot& hot = wheel_hot_[k];
    WheelEvaluation& w = we[k];
    w.Omega_dot = w.rotor_torque_Nm * hot.inv_I_a - hot.axis_B.dot(e.w_dot_B);
    w.power_W = power ? act::electrical_power_W(model_.wheels[k].params.power, w.electromagnetic_Nm, w.Omega) : 0.0;
  }
  for (const std::uint32_t k : general_) {
    const auto& p = model_.wheels[k].params;
    WheelEvaluation& w = we[k];
    const WheelDiscrete& ws = wheel_state_[k];
    if (locked(ws.mode)) {
      // The rotor turns with the body: the stator supplies I_a a.w_dot (Omega_dot = 0).
      w.rotor_torque_Nm = p.inertia_kgm2 * p.axis_B.dot(e.w_dot_B);
      w.Omega_dot = 0.0;
      if (ws.mode == WheelMode::Stuck || ws.mode == WheelMode::Seized) {
        w.friction_Nm = w.electromagnetic_Nm - w.rotor_torque_Nm;  // what static friction (or the seized bearing) holds
      } else if (ws.mode == WheelMode::HeldSpeed) {
        w.friction_Nm = 0.0;  // the ideal loop's torque is the whole of it
        w.electromagnetic_Nm = w.rotor_torque_Nm;
      } else {
        // Held at the limit: the drive gives what holding needs against friction.
        w.friction_Nm = p.friction.has_dry() ? act::sliding_friction_Nm(p.friction, w.Omega, sign_of(w.Omega))
                                             : p.friction.viscous_Nm_s * w.Omega;
        w.electromagnetic_Nm = w.rotor_torque_Nm + w.friction_Nm;
      }
    } else {
      w.Omega_dot = w.rotor_torque_Nm / p.inertia_kgm2 - p.axis_B.dot(e.w_dot_B);
    }
    // electrical power: for the energy states, or when outputs() asks (power_wanted_)
    w.power_W = power ? act::electrical_power_W(p.power, w.electromagnetic_Nm, w.Omega) : 0.0;
    e.wheel_torque_B -= w.rotor_torque_Nm * p.axis_B;
  }
}

inline Vec3 SpacecraftSystem::body_acceleration_B(const SpacecraftEvaluation& e, const Vec3& M_B, const Vec3& free_reaction_B) const {
  // (J - sum_free I_a a a^T) w_dot = M - w x (J w + h) - sum_free a M_m, M with the constant torques
  Vec3 M = M_B;
  for (const ConstantTorqueComponent& c : model_.constant_torques) M += c.torque_B + e.C_BI * c.torque_I;
  M += jet_torque_now_B_;  // the jets' moment (zero without thrusters; jets_at of this evaluation)
  M += e.magnetorquer_torque_B;  // P x B of the coils (zero without magnetorquers)
  M -= e.cmg_momentum_rate_B;    // the CMGs' reaction -dh/dt (zero without CMGs)
  // solar arrays (issue 16): their inertia moves with their angles, so the body's is solved anew
  if (!array_blocks_.empty())
    return solar_array_body_acceleration(e.w_B, M - e.w_B.cross(model_.base.rigid.J_B * e.w_B + e.h_wheels_B + e.h_cmg_B) - free_reaction_B);
  // ---- variable mass properties (issue 14): J about the moving centre of mass, the jets' arms from it, J' and jet damping
  if (variable_mass_)
    return e.J_reduced_inv_now_B * (M + e.variable_mass_torque_B - e.w_B.cross(e.J_now_B * e.w_B + e.h_wheels_B + e.h_cmg_B) - free_reaction_B);
  return J_reduced_inv_B_ * (M - e.w_B.cross(model_.base.rigid.J_B * e.w_B + e.h_wheels_B + e.h_cmg_B) - free_reaction_B);
}

void SpacecraftSystem::evaluate(double t, const Vector& x, SpacecraftEvaluation& e, std::vector<WheelEvaluation>& we) const {
  evaluate_body_and_environment(t, x, e);
  evaluate_wheels_and_body(x, e, we);
}

inline void SpacecraftSystem::evaluate_body_and_environment(double t, const Vector& x, SpacecraftEvaluation& e) const {
  const OrbitAttitudeModel& m = model_.base;
  if (!ramping_.empty()) jets_at(t);
  if (model_.orbit) {
    e.r_I = body_.r_I.of(x);
    e.v_I = body_.v_I.of(x);
  }
  if (m.held_C_BA) {
    // ideal stabilisation: the body turns with the book's orbital frame F_orb-A
    e.C_BI = *m.held_C_BA * orb::book_a_from_inertial(e.r_I, e.v_I);
    e.w_B = e.C_BI * orb::orbital_frame_rate_I(e.r_I, e.v_I);
  } else if (m.attitude == models::AttitudeRepresentation::Quaternion) {
    e.w_B = body_.w_B.of(x);
    // models::dcm_from_attitude_state's quaternion branch, written here for the hot path
    const math::Quat q = x.segment<4>(static_cast<Eigen::Index>(body_.attitude.offset));
    const double n2 = q.squaredNorm();
    // A zero quaternion is no attitude; a non-finite one is left to propagate, so that the
    // stepper names the state component that went NaN or infinite.
    if (n2 == 0.0) throw std::domain_error("quaternion of zero norm");
    e.C_BI = math::dcm_from_quat(q) * (1.0 / n2);
  } else {
    e.w_B = body_.w_B.of(x);
    e.C_BI = models::dcm_from_attitude_state(m.attitude, body_.attitude.of(x));
  }
  if (model_.orbit) orbit_environment_and_forces(m, t, e.r_I, e.v_I, e.C_BI, e.env, e.disturbance, e.a_I);
  if (!model_.magnetorquers.empty()) magnetorquer_torque(t, e);  // the field at r_I now (it turns along the orbit)
  if (!model_.cmgs.empty()) cmg_momentum(x, e);
  if (!array_blocks_.empty()) solar_array_prepare(x, e.w_B);  // the drives' torques at x (issue 16)
  if (variable_mass_) variable_mass_at(t, x, e);  // issue 14: after jets_at (the flows now) and w_B
}

inline void SpacecraftSystem::plain_wheel_derivatives(const Vector& x, Vector& xdot) const {
  // evaluate_wheels_and_body for wheels that are all plain and free, with nothing recorded per
  // wheel: the same equations, written straight into xdot
  SpacecraftEvaluation& e = eval_;
  e.h_wheels_B.setZero();
  for (const WheelHot& hot : wheel_hot_) e.h_wheels_B += x[hot.Omega] * hot.Ia_axis_B;
  e.w_dot_B = body_acceleration_B(e, e.disturbance.total_B, plain_reaction_B_);
  body_.w_B.of(xdot) = e.w_dot_B;
  for (std::size_t k = 0; k < wheel_hot_.size(); ++k) {
    const WheelHot& hot = wheel_hot_[k];
    xdot[hot.Omega] = plain_torque_[k] * hot.inv_I_a - hot.axis_B.dot(e.w_dot_B);
  }
}

RhsStatus SpacecraftSystem::derivatives(double t, const Vector& x, Vector& xdot) const {
  try {
    evaluate_body_and_environment(t, x, eval_);
  } catch (const std::domain_error& err) {
    throw IntegrationError(t, std::string("spacecraft: ") + err.what());
  }
  const SpacecraftEvaluation& e = eval_;
  if (model_.orbit) {
    body_.r_I.of(xdot) = e.v_I;
    body_.v_I.of(xdot) = e.a_I;
  }
  if (plain_wheels_only_) {
    // the common case (ideal torque wheels, a quaternion, a free body) without the per-wheel record
    const auto off = static_cast<Eigen::Index>(body_.attitude.offset);
    xdot.segment<4>(off) = math::quat_derivative(x.segment<4>(off), e.w_B);
    plain_wheel_derivatives(x, xdot);
    if (!tank_blocks_.empty() || jets_L_ >= 0) thruster_derivatives(e, x, xdot);
    if (!cmg_blocks_.empty()) cmg_derivatives(e, xdot);
    if (!array_blocks_.empty()) solar_array_derivatives(e.w_dot_B, xdot);
    return RhsStatus::Ok;
  }
  evaluate_wheels_and_body(x, eval_, wheel_eval_);
  if (!tank_blocks_.empty() || jets_L_ >= 0) thruster_derivatives(e, x, xdot);
  if (model_.base.held_C_BA) return RhsStatus::Ok;
  if (model_.base.attitude == models::AttitudeRepresentation::Quaternion) {
    const auto off = static_cast<Eigen::Index>(body_.attitude.offset);
    xdot.segment<4>(off) = math::quat_derivative(x.segment<4>(off), e.w_B);
  } else {
    auto att_dot = body_.attitude.of(xdot);
    models::attitude_derivative(model_.base.attitude, body_.attitude.of(x), e.w_B, att_dot);
  }
  body_.w_B.of(xdot) = e.w_dot_B;
  if (!cmg_blocks_.empty()) cmg_derivatives(e, xdot);
  if (!array_blocks_.empty()) solar_array_derivatives(e.w_dot_B, xdot);
  if (speed_states_only_) {
    // every wheel has its speed as its only state
    for (std::size_t k = 0; k < wheel_hot_.size(); ++k) xdot[wheel_hot_[k].Omega] = wheel_eval_[k].Omega_dot;
    return RhsStatus::Ok;
  }
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const WheelBlocks& blk = wheel_blocks_[k];
    const WheelEvaluation& w = wheel_eval_[k];
    xdot[static_cast<Eigen::Index>(blk.Omega)] = w.Omega_dot;
    if (blk.gamma >= 0) xdot[blk.gamma] = w.Omega;
    if (blk.lag >= 0) xdot[blk.lag] = (w.demand_Nm - w.lagged_Nm) / model_.wheels[k].params.drive.lag_s;
    if (blk.energy >= 0) {
      xdot[blk.energy] = w.power_W;
      xdot[blk.energy + 1] = w.electromagnetic_Nm * w.Omega;
      xdot[blk.energy + 2] = w.friction_Nm * w.Omega;
    }
  }
  return RhsStatus::Ok;
}

// ---- events ------------------------------------------------------------------------------------

EventDecl SpacecraftSystem::event_decl(std::size_t i) const {
  const EventId id = events_[i];
  const bool wheel_event = id.kind == EventKind::WheelStiction || id.kind == EventKind::WheelSpeedLimit || id.kind == EventKind::WheelFailure;
  const std::string wn = wheel_event ? model_.wheels[id.index].params.name : "";
  const bool relay_event = id.kind == EventKind::RelayOn || id.kind == EventKind::RelayOff || id.kind == EventKind::RelayMinOn ||
                           id.kind == EventKind::RelayApply;
  const std::string rn = relay_event ? model_.relays[id.index].name : "";
  const bool thruster_event = id.kind == EventKind::ThrusterValve || id.kind == EventKind::ThrusterMaxOn || id.kind == EventKind::ThrusterFailure ||
                              id.kind == EventKind::ThrusterRamp;
  const std::string tn = thruster_event ? model_.thrusters[id.index].params.name : "";
  switch (id.kind) {
    case EventKind::Ground: return {"sc.ground", Crossing::Falling};
    case EventKind::WheelStiction: return {wn + ".stiction", Crossing::Falling};
    case EventKind::WheelSpeedLimit: return {wn + ".speed_limit", Crossing::Falling};
    case EventKind::RelayOn: return {rn + ".on", Crossing::Rising};
    case EventKind::RelayOff: return {rn + ".off", Crossing::Either};
    case EventKind::RelayMinOn: return {rn + ".min_on_elapsed", Crossing::Rising};
    case EventKind::RelayApply: return {rn + ".applied", Crossing::Rising};
    case EventKind::WheelFailure: return {wn + ".failure", Crossing::Rising};
    case EventKind::CmgFailure: return {model_.cmgs[id.index].name + ".failure", Crossing::Rising};  // issue 15
    case EventKind::ThrusterValve: return {tn + ".valve", Crossing::Rising};
    case EventKind::ThrusterMaxOn: return {tn + ".max_on", Crossing::Rising};
    case EventKind::ThrusterFailure: return {tn + ".failure", Crossing::Rising};
    case EventKind::TankEmpty: return {model_.tanks[id.index].name + ".empty", Crossing::Falling};
    case EventKind::ThrusterRamp: return {tn + ".ramp", Crossing::Rising};
    case EventKind::ArrayLimitSwitch: return {model_.solar_arrays[id.index].name + ".limit_switch", Crossing::Falling};  // issue 16
  }
  return {};
}

namespace {
ChannelError channel_error(const Mat3& C_BI, const Vec3& w_B, const Mat3& C_RI, const Vec3& w_RI_I) {
  return {control::attitude_error_B(C_BI, C_RI), w_B - C_BI * w_RI_I};
}
/// The reference frame from a position and velocity (identity and no rate when inertial).
void reference_from_orbit(Reference ref, const Vec3& r, const Vec3& v, Mat3& C_RI, Vec3& w_RI_I) {
  if (ref == Reference::Inertial) {
    C_RI.setIdentity();
    w_RI_I.setZero();
    return;
  }
  C_RI = orb::book_a_from_inertial(r, v);
  w_RI_I = orb::orbital_frame_rate_I(r, v);
}
}  // namespace

/// The relay's channel from the true state (the relay is continuous: it reads no bus).
static ChannelError relay_channel_of(const RelayModule& r, const Mat3& C_BI, const Vec3& w_B, const Vec3& r_I, const Vec3& v_I) {
  Mat3 C_RI;
  Vec3 w_RI_I;
  reference_from_orbit(r.reference, r_I, v_I, C_RI, w_RI_I);
  return channel_error(C_BI, w_B, C_RI, w_RI_I);
}

double SpacecraftSystem::relay_sigma(const RelayModule& r, const Vector& x) const {
  const ChannelError c = relay_channel_of(r, attitude_dcm(x), body_.w_B.of(x), body_.r_I.of(x), body_.v_I.of(x));
  return r.k1 * c.angle[r.axis] + r.k2 * c.rate[r.axis];
}

void SpacecraftSystem::event_functions(double t, const Vector& x, Vector& g) const {
  bool evaluated = false;
  auto ensure = [&]() {
    if (!evaluated) evaluate(t, x, eval_, wheel_eval_);
    evaluated = true;
  };
  for (std::size_t i = 0; i < events_.size(); ++i) {
    const EventId id = events_[i];
    const auto ii = static_cast<Eigen::Index>(i);
    switch (id.kind) {
      case EventKind::Ground: {
        // The altitude above the ellipsoid near the ground; far above it the cheaper |r| - R_eq,
        // which is positive there too, so the switch between the two never makes a crossing.
        const orb::CentralBody& b = model_.base.environment.body;
        const Vec3 r = body_.r_I.of(x);
        const double rn = r.norm();
        g[ii] = rn > b.radius_m + kGroundWatchAltitude_m
                    ? rn - b.radius_m
                    : env::altitude_above_ellipsoid(r, model_.base.environment.earth.pole_I, b.radius_m, b.flattening);
        break;
      }
      case EventKind::WheelStiction: {
        const WheelDiscrete& ws = wheel_state_[id.index];
        if (ws.mode == WheelMode::Free) {
          g[ii] = x[static_cast<Eigen::Index>(wheel_blocks_[id.index].Omega)] * ws.direction;  // falls to 0 at the stop
        } else if (ws.mode == WheelMode::Stuck) {
          ensure();
          const auto& f = model_.wheels[id.index].params.friction;
          g[ii] = act::breakaway_torque_Nm(f) - std::abs(wheel_eval_[id.index].friction_Nm);  // falls to 0 at breakaway
        } else {
          g[ii] = 1.0;
        }
        break;
      }
      case EventKind::WheelSpeedLimit: {
        const WheelMode mode = wheel_state_[id.index].mode;
        if (mode == WheelMode::Free) {
          g[ii] = model_.wheels[id.index].params.max_speed_rad_s - std::abs(x[static_cast<Eigen::Index>(wheel_blocks_[id.index].Omega)]);
        } else if (mode == WheelMode::SaturatedPositive || mode == WheelMode::SaturatedNegative) {
          ensure();
          const double s = mode == WheelMode::SaturatedPositive ? 1.0 : -1.0;
          g[ii] = s * wheel_eval_[id.index].lagged_Nm;
          // a demand of exactly zero keeps the wheel at the limit; only a braking demand frees it
          if (g[ii] == 0.0) g[ii] = 1e-300;
        } else {
          g[ii] = 1.0;
        }
        break;
      }
      case EventKind::RelayOn: {
        const RelayModule& r = model_.relays[id.index];
        // ---- axis hand-over (issue 16, F18): a disabled relay is not armed
        g[ii] = relay_state_[id.index].logical == 0 && relay_enabled(id.index) ? std::abs(relay_sigma(r, x)) - r.sigma_on : -1.0;
        break;
      }
      case EventKind::RelayOff: {
        const RelayModule& r = model_.relays[id.index];
        const RelayDiscrete& rs = relay_state_[id.index];
        g[ii] = rs.logical != 0 ? r.sigma_off + rs.logical * relay_sigma(r, x) : -1.0;
        break;
      }
      case EventKind::RelayMinOn: {
        const RelayModule& r = model_.relays[id.index];
        const RelayDiscrete& rs = relay_state_[id.index];
        // rises through zero once per pulse (a guard on t would hide the crossing inside a step)
        g[ii] = (rs.logical != 0 && r.min_on_s > 0.0 && !rs.min_on_done) ? t - (rs.t_on + r.min_on_s) : -1.0;
        break;
      }
      case EventKind::RelayApply: {
        const RelayDiscrete& rs = relay_state_[id.index];
        g[ii] = rs.pending_count > 0 ? t - rs.pending_t[static_cast<std::size_t>(rs.pending_head)] : -1.0;
        break;
      }
      case EventKind::WheelFailure:
        g[ii] = wheel_state_[id.index].failed ? 1.0 : t - model_.wheels[id.index].failure.time_s;
        break;
      case EventKind::CmgFailure:  // issue 15
        g[ii] = cmg_failure_event_g(id.index, t);  // ---- DGCMG drives and failures (review): the next pending gimbal
        break;
      case EventKind::ThrusterValve:
      case EventKind::ThrusterMaxOn:
      case EventKind::ThrusterFailure:
      case EventKind::TankEmpty:
      case EventKind::ThrusterRamp:
        thruster_event_function(id, t, x, g[ii]);
        break;
      case EventKind::ArrayLimitSwitch:  // issue 16
        g[ii] = solar_array_switch_function(id.index, x);
        break;
    }
  }
}

void SpacecraftSystem::relay_retrigger(std::size_t k, double t, const Vector& x) {
  // Just switched off on the on threshold (sigma_off = sigma_on): the RelayOn function starts at
  // zero, so a crossing cannot show whether sigma now moves out again. It does when the coasting
  // motion carries sigma outward (sigma sigma_dot > 0, sigma_dot = k1 phi' + k2 phi'' with the relay
  // off): the relay switches on again at once, the sliding mode of book §3.2 (Fig. 3.9). Each pulse
  // lasts min_on, so this cannot repeat without time passing.
  const RelayModule& r = model_.relays[k];
  if (r.min_on_s <= 0.0 || relay_state_[k].logical != 0) return;
  if (!relay_enabled(k)) return;  // ---- axis hand-over (issue 16, F18)
  const double sigma = relay_sigma(r, x);
  if (std::abs(sigma) < r.sigma_on * (1.0 - 1e-12)) return;
  evaluate(t, x, eval_, wheel_eval_);
  const ChannelError c = relay_channel_of(r, eval_.C_BI, eval_.w_B, eval_.r_I, eval_.v_I);
  const double sigma_dot = r.k1 * c.rate[r.axis] + r.k2 * eval_.w_dot_B[r.axis];
  if (sigma * sigma_dot > 0.0) relay_switch(k, sigma > 0.0 ? -1 : 1, t);
}

void SpacecraftSystem::relay_switch(std::size_t k, int logical, double t) {
  const RelayModule& r = model_.relays[k];
  RelayDiscrete& rs = relay_state_[k];
  rs.logical = logical;
  rs.off_wanted = false;
  if (logical != 0) {
    rs.t_on = t;
    rs.min_on_done = false;
  }
  if (r.delay_s <= 0.0) {
    relay_apply(k, logical, t);
    return;
  }
  if (rs.pending_count == static_cast<int>(rs.pending_t.size()))
    throw IntegrationError(t, "relay '" + r.name + "': more than 8 switchings inside its delay of " + std::to_string(r.delay_s) + " s");
  const auto slot = static_cast<std::size_t>((rs.pending_head + rs.pending_count) % static_cast<int>(rs.pending_t.size()));
  rs.pending_t[slot] = t + r.delay_s;
  rs.pending_value[slot] = logical;
  ++rs.pending_count;
}

void SpacecraftSystem::relay_apply(std::size_t k, int value, double t) {
  const RelayModule& r = model_.relays[k];
  RelayDiscrete& rs = relay_state_[k];
  if (rs.applied != 0) rs.on_time_s += t - rs.applied_since;
  if (value != 0 && value != rs.applied) ++rs.pulses;
  rs.applied = value;
  rs.applied_since = t;
  bus_[r.out_torque] = r.torque_Nm * value;
  bus_[r.out_state] = value;
  latch_commands();
  latch_thrusters(t, false);
}

double SpacecraftSystem::relay_on_time_s(std::size_t k, double t) const {
  const RelayDiscrete& rs = relay_state_[k];
  return rs.on_time_s + (rs.applied != 0 ? t - rs.applied_since : 0.0);
}

EventOutcome SpacecraftSystem::handle_event(std::size_t i, double t, Vector& x) {
  const EventId id = events_[i];
  switch (id.kind) {
    case EventKind::Ground: return EventOutcome::Stop;
    case EventKind::WheelStiction: {
      WheelDiscrete& ws = wheel_state_[id.index];
      if (ws.mode == WheelMode::Free) {  // the wheel stops: it sticks unless the drive overcomes breakaway
        x[static_cast<Eigen::Index>(wheel_blocks_[id.index].Omega)] = 0.0;
        ws.mode = WheelMode::Stuck;
        refresh_discrete_caches();
        evaluate(t, x, eval_, wheel_eval_);
        const double held = wheel_eval_[id.index].friction_Nm;  // friction needed to hold it
        if (std::abs(held) > act::breakaway_torque_Nm(model_.wheels[id.index].params.friction)) {
          ws.mode = WheelMode::Free;
          ws.direction = sign_of(held) != 0 ? sign_of(held) : -ws.direction;
          ++ws.transitions.reversals;
          refresh_discrete_caches();
        } else {
          ++ws.transitions.stops;
        }
      } else if (ws.mode == WheelMode::Stuck) {  // breakaway
        evaluate(t, x, eval_, wheel_eval_);
        const int sgn = sign_of(wheel_eval_[id.index].friction_Nm);
        ws.mode = WheelMode::Free;
        ws.direction = sgn != 0 ? sgn : 1;
        ++ws.transitions.breakaways;
        refresh_discrete_caches();
      }
      return EventOutcome::Continue;
    }
    case EventKind::WheelSpeedLimit: {
      WheelDiscrete& ws = wheel_state_[id.index];
      if (ws.mode == WheelMode::Free) {  // the limit is reached: held there
        const double lim = model_.wheels[id.index].params.max_speed_rad_s;
        double& Om = x[static_cast<Eigen::Index>(wheel_blocks_[id.index].Omega)];
        const bool positive = Om > 0.0;
        Om = positive ? lim : -lim;
        ws.mode = positive ? WheelMode::SaturatedPositive : WheelMode::SaturatedNegative;
        ++ws.transitions.limit_reached;
      } else if (ws.mode == WheelMode::SaturatedPositive || ws.mode == WheelMode::SaturatedNegative) {  // asked to slow down
        ws.direction = ws.mode == WheelMode::SaturatedPositive ? 1 : -1;
        ws.mode = WheelMode::Free;
        ++ws.transitions.limit_left;
      }
      refresh_discrete_caches();
      return EventOutcome::Continue;
    }
    case EventKind::WheelFailure:
      apply_failure(id.index, t, x);
      return EventOutcome::Continue;
    case EventKind::CmgFailure:  // issue 15
      apply_cmg_failure(id.index, t, x);
      return EventOutcome::Continue;
    case EventKind::RelayOn: {
      const double sigma = relay_sigma(model_.relays[id.index], x);
      relay_switch(id.index, sigma > 0.0 ? -1 : 1, t);  // torque opposite to sigma (A1 step 2)
      return EventOutcome::Continue;
    }
    case EventKind::RelayOff: {
      const RelayModule& r = model_.relays[id.index];
      RelayDiscrete& rs = relay_state_[id.index];
      if (rs.off_wanted) {  // back above the off threshold before the minimum on-time elapsed
        rs.off_wanted = false;
      } else if (t >= rs.t_on + r.min_on_s - 1e-9) {
        relay_switch(id.index, 0, t);
        relay_retrigger(id.index, t, x);
      } else {
        rs.off_wanted = true;
      }
      return EventOutcome::Continue;
    }
    case EventKind::RelayMinOn: {
      // Off if sigma asked for it during the pulse, or if it is inside the off threshold now: with
      // sigma_off = sigma_on (the book's two-sided cycle, §3.3) the off condition holds from the
      // switch-on instant, where the RelayOff function starts at zero and shows no crossing.
      const RelayModule& r = model_.relays[id.index];
      RelayDiscrete& rs = relay_state_[id.index];
      rs.min_on_done = true;
      if (rs.logical != 0 && (rs.off_wanted || r.sigma_off + rs.logical * relay_sigma(r, x) >= 0.0)) {
        relay_switch(id.index, 0, t);
        relay_retrigger(id.index, t, x);
      }
      return EventOutcome::Continue;
    }
    case EventKind::RelayApply: {
      const RelayModule& r = model_.relays[id.index];
      RelayDiscrete& rs = relay_state_[id.index];
      const auto head = static_cast<std::size_t>(rs.pending_head);
      const int value = rs.pending_value[head];
      rs.pending_head = (rs.pending_head + 1) % static_cast<int>(rs.pending_t.size());
      --rs.pending_count;
      (void)r;
      relay_apply(id.index, value, t);
      return EventOutcome::Continue;
    }
    case EventKind::ThrusterValve:
    case EventKind::ThrusterMaxOn:
    case EventKind::ThrusterFailure:
    case EventKind::TankEmpty:
    case EventKind::ThrusterRamp:
      handle_thruster_event(id, t, x);
      return EventOutcome::Continue;
    case EventKind::ArrayLimitSwitch:  // issue 16
      handle_solar_array_switch(id.index, x);
      return EventOutcome::Continue;
  }
  return EventOutcome::Continue;
}

// ---- ticks -------------------------------------------------------------------------------------


void SpacecraftSystem::reference_frame(Reference ref, const SignalRef& pos, const SignalRef& vel, Mat3& C_RI, Vec3& w_RI_I) const {
  if (ref == Reference::Inertial) {
    reference_from_orbit(ref, Vec3::Zero(), Vec3::Zero(), C_RI, w_RI_I);
    return;
  }
  reference_from_orbit(ref, read3(pos), read3(vel), C_RI, w_RI_I);
}

ChannelError SpacecraftSystem::measured_channel(Reference ref, const SignalRef& attitude, const SignalRef& rate, const SignalRef& pos,
                                                const SignalRef& vel) const {
  Mat3 C_RI;
  Vec3 w_RI_I;
  reference_frame(ref, pos, vel, C_RI, w_RI_I);
  return channel_error(math::dcm_from_quat(read_quat(attitude)), read3(rate), C_RI, w_RI_I);
}

void SpacecraftSystem::run_truth_sensor(const TruthSensor& s, double t, const Vector& x) {
  const Vec3 r = body_.r_I.of(x), v = body_.v_I.of(x);
  // At a tick the attitude was just renormalised (step 1): read it as it is.
  const math::Quat q = model_.renormalize_at_tick && model_.base.attitude == models::AttitudeRepresentation::Quaternion
                           ? math::Quat(x.segment<4>(static_cast<Eigen::Index>(body_.attitude.offset)))
                           : models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x));
  const Mat3 C_BI = math::dcm_from_quat(q);
  // The Sun direction and the field (the Sun's occultation is a sensor's business, part 3).
  const env::EnvironmentModel& em = model_.base.environment;
  Vec3 B_I;
  if (em.field_model == env::FieldModel::TiltedDipole) {
    // the tilted dipole with its axis computed once (environment.cpp recomputes it per call)
    B_I = env::dipole_field(r, env::earth_fixed_from_inertial(em.earth, t).transpose() * dipole_axis_E_, em.dipole.P3_T_m3);
  } else {
    const env::EnvironmentNeeds needs{false, false, true};
    B_I = env::sample_environment(em, needs, t, r, v).B_I;
  }
  const Vec3 r_sun_I = em.sun_model == env::SunModel::Erfa ? env::sun_position_erfa_I(em.earth.epoch, t) : env::sun_position_low_precision_I(em.sun, t);
  const Vec3 s_I = (r_sun_I - r).normalized();
  auto put = [&](std::size_t off, const auto& vecv) {
    for (Eigen::Index i = 0; i < vecv.size(); ++i) bus_[off + static_cast<std::size_t>(i)] = vecv[i];
  };
  put(s.q_BI, q);
  put(s.w_B, Vec3(body_.w_B.of(x)));
  put(s.r_I, r);
  put(s.v_I, v);
  put(s.sun_B, Vec3(C_BI * s_I));
  put(s.B_B, Vec3(C_BI * B_I));
  Vec3 h = Vec3::Zero();
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const double Om = x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)];
    bus_[s.wheel_speed + k] = Om;
    h += (model_.wheels[k].params.inertia_kgm2 * Om) * model_.wheels[k].params.axis_B;
  }
  put(s.h_wheels_B, h);
  if (!model_.cmgs.empty()) {
    for (std::size_t k = 0; k < model_.cmgs.size(); ++k) bus_[s.cmg_angles + k] = cmg_angle_rad(x, k);
    put(s.h_cmg_B, cmg_momentum_B(x));
    // ---- DGCMG / VSCMG steering (issue 15)
    for (std::size_t k = 0; k < model_.cmgs.size() && s.cmg_inner_angles > 0; ++k) bus_[s.cmg_inner_angles + k] = cmg_inner_angle_rad(x, k);
    for (std::size_t k = 0; k < model_.cmgs.size() && s.cmg_rotor_speeds > 0; ++k)
      bus_[s.cmg_rotor_speeds + k] = cmg_dyn_blocks_[k].speed >= 0 ? x[cmg_dyn_blocks_[k].speed] : 0.0;
  }
  for (std::size_t k = 0; k < model_.solar_arrays.size(); ++k) {  // issue 16
    const auto st = solar_array_state(x, k);
    bus_[s.array_angles + k] = st.theta_rad;
    bus_[s.array_rates + k] = st.theta_dot_rad_s;
  }
}

void SpacecraftSystem::run_module(const ScheduleEntry& entry, std::int64_t /*tick*/, double t) {
  switch (entry.type) {
    case ModuleType::AttitudePd: {
      const AttitudePdModule& m = model_.attitude_pds[entry.index];
      const Mat3 C_BI = math::dcm_from_quat(read_quat(m.attitude));
      const Vec3 w_B = read3(m.rate);
      Mat3 C_RI;
      Vec3 w_RI_I;
      reference_frame(m.reference, m.position, m.velocity, C_RI, w_RI_I);
      Mat3 C_CI = m.C_TR * C_RI;
      Vec3 w_CT_C = Vec3::Zero(), a_CT_C = Vec3::Zero();
      if (m.slew) {
        const control::SlewSample s = control::slew_sample(m.slew_profile, t - m.slew_start_s);
        C_CI = math::dcm_from_quat(math::quat_from_axis_angle(m.slew_axis_T, s.angle)) * C_CI;
        w_CT_C = s.rate * m.slew_axis_T;
        a_CT_C = s.accel * m.slew_axis_T;
      }
      if (m.offset.wired()) {  // an attitude offset from the bus (issue 16: gravity_unloading), after the slew
        const Vec3 th = read3(m.offset);
        const double a = th.norm();
        if (a > 0.0) C_CI = math::dcm_from_quat(math::quat_from_axis_angle(th / a, a)) * C_CI;
        if (m.offset_rate.wired()) w_CT_C += read3(m.offset_rate);
      }
      const Vec3 e = control::attitude_error_B(C_BI, C_CI);
      const Mat3 C_BC = C_BI * C_CI.transpose();
      const Vec3 w_C_B = C_BC * (C_CI * w_RI_I + w_CT_C);
      Vec3 ff = Vec3::Zero();
      if (m.gyroscopic_compensation) ff += w_B.cross(read3(m.wheel_momentum));
      if (m.slew) ff += m.J_B * (C_BC * a_CT_C);
      const Vec3 M = control::quaternion_pd_torque_B(m.kp, m.kd, e, w_B - w_C_B, ff);
      for (int i = 0; i < 3; ++i) {
        bus_[m.out_torque_B + static_cast<std::size_t>(i)] = M[i];
        bus_[m.out_error_B + static_cast<std::size_t>(i)] = e[i];
        bus_[m.out_rate_error_B + static_cast<std::size_t>(i)] = w_B[i] - w_C_B[i];
      }
      return;
    }
    case ModuleType::AxisPd: {
      const AxisPdModule& m = model_.axis_pds[entry.index];
      const ChannelError c = measured_channel(m.reference, m.attitude, m.rate, m.position, m.velocity);
      const double phi_n = t >= m.step_time_s - 1e-12 ? m.commanded_angle_rad : 0.0;
      const double M = -m.k1 * (c.angle[m.axis] - phi_n) - m.k2 * c.rate[m.axis];  // book §4.5.1
      bus_[m.out_torque] = M;
      for (int i = 0; i < 3; ++i) bus_[m.out_torque_B + static_cast<std::size_t>(i)] = i == m.axis ? M : 0.0;
      bus_[m.out_angle] = c.angle[m.axis];
      return;
    }
    case ModuleType::Tachometric: {
      const TachometricModule& m = model_.tachometrics[entry.index];
      const Mat3 C_BI = math::dcm_from_quat(read_quat(m.attitude));
      Mat3 C_RI;
      Vec3 w_RI_I;
      reference_frame(m.reference, m.position, m.velocity, C_RI, w_RI_I);
      const double phi = control::attitude_error_B(C_BI, C_RI)[m.axis];
      double& integral = tacho_integral_[entry.index];
      // ---- bumpless hand-back (review): S re-referenced to the wheel speed while held (spacecraft_handover.cpp)
      if (m.hold_mode == TachometricModule::HoldMode::Bumpless) rereference_tachometric(entry.index, read(m.wheel_speed), integral);
      const double M = control::tachometric_torque(m.k, m.T_s, m.R_s, phi, integral, read(m.wheel_speed));
      // ---- hand-over inputs (review): conditional integration while held (spacecraft_handover.cpp)
      if (!tachometric_held(entry.index))
        integral += phi * model_.base_period_s * m.every_ticks;  // rectangle rule over the module's period
      for (int i = 0; i < 3; ++i) bus_[m.out_torque_B + static_cast<std::size_t>(i)] = i == m.axis ? M : 0.0;
      bus_[m.out_torque] = M;
      bus_[m.out_angle] = phi;
      bus_[m.out_integral] = integral;
      return;
    }
    case ModuleType::CommandProfile: {
      const CommandProfileModule& m = model_.command_profiles[entry.index];
      double v = t >= m.step_time_s - 1e-12 ? m.final : m.initial;
      for (const auto& [t_step, value] : m.steps)
        if (t >= t_step - 1e-12) v = value;
      bus_[m.out_value] = v;
      return;
    }
    case ModuleType::Distribution:
      run_distribution(entry.index);
      return;
    case ModuleType::Mekf:
      run_mekf(entry.index, t);
      return;
    case ModuleType::ThrusterAllocation:
      run_thruster_allocation(entry.index);
      return;
    case ModuleType::SwitchingCurve: {
      const SwitchingCurveModule& m = model_.switching_curves[entry.index];
      const ChannelError c = measured_channel(m.reference, m.attitude, m.rate, m.position, m.velocity);
      control::SwitchingCurveLaw law = m.law;
      if (t < m.step_time_s - 1e-12) law.target_rad = 0.0;
      const double phi = c.angle[m.axis], rate = c.rate[m.axis];
      bus_[m.out_state] = control::switching_curve_torque_sign(law, phi, rate);
      if (!switching_curve_enabled(entry.index)) bus_[m.out_state] = 0.0;  // ---- hand-over inputs (review)
      bus_[m.out_curve] = control::switching_curve_value(law, phi, rate);
      bus_[m.out_angle] = phi;
      return;
    }
    case ModuleType::Bdot:
    case ModuleType::MagneticUnloading:
    case ModuleType::MeteorRelay:
      run_magnetic_module(entry, t);
      return;
    case ModuleType::CmgSteering:
      run_cmg_steering(entry.index, t);
      return;
    case ModuleType::ThreeMagnet:
    case ModuleType::GravityUnloading:
      run_unloading_module(entry, t);  // issue 16, spacecraft_unloading.cpp
      return;
    case ModuleType::JetUnloading: {
      const JetUnloadingModule& m = model_.jet_unloadings[entry.index];
      const Vec3 H = read3(m.momentum);
      const Vec3 k = m.rate.wired() ? control::jet_unloading_trigger_B(control::JetUnloadingTrigger::TotalMomentum, H, m.J_B, read3(m.rate)) : H;
      const control::JetUnloadingCommand c = control::jet_unloading_step(m.params, jet_unloading_state_[entry.index], k);
      for (int i = 0; i < 3; ++i) bus_[m.out_state + static_cast<std::size_t>(i)] = c.thrusters[static_cast<std::size_t>(i)];
      for (int i = 0; i < 3; ++i) {
        bus_[m.out_jet_torque_B + static_cast<std::size_t>(i)] = c.jet_torque_B_Nm[i];
        bus_[m.out_wheel_torque_B + static_cast<std::size_t>(i)] = c.wheel_torque_B_Nm[i];
      }
      bus_[m.out_active] = c.active ? 1.0 : 0.0;
      return;
    }
    case ModuleType::SolarArrayTracking:  // issue 16, spacecraft_solar_arrays.cpp
      run_solar_array_tracking(entry.index, t);
      return;
    case ModuleType::AxisSelect:  // ---- axis hand-over (issue 16, F18), spacecraft_handover.cpp
      run_axis_select(entry.index);
      return;
    case ModuleType::EarthAcquisition:  // issue 13, spacecraft_acquisition.cpp
      run_earth_acquisition(entry.index, t);
      return;
  }
}

void SpacecraftSystem::run_mekf(std::size_t k, double t) {
  const MekfModule& m = model_.mekfs[k];
  MekfRuntime& r = mekf_state_[k];
  const math::Quat q_meas = m.measurement.wired() ? read_quat(m.measurement) : math::Quat::Zero();  // none: vectors only (issue 13)
  const bool valid = m.measurement.wired() && read(m.measurement_valid) > 0.5 && q_meas.squaredNorm() > 0.0;
  const bool fresh = valid && q_meas != r.last_measurement;
  double nis = 0.0;
  if (!r.started) {
    if (fresh) {  // starts at the first valid measurement
      r.s = control::mekf_initialize(q_meas.normalized(), Vec3::Zero(), m.sigma_attitude0_rad, m.sigma_bias0_rad_s, t);
      r.started = true;
      r.last_measurement = q_meas;
    } else if (!m.measurement.wired()) {
      start_mekf_from_vectors(k, t);  // no star tracker: TRIAD on the Sun and the field (issue 13)
    }
  } else {
    // over the interval since the last tick: the mean of the previous and the new gyro sample (the
    // new one is on the bus: sensors sample before the modules). Holding the previous sample
    // alone would lag the rate by half a period; in closed loop that lag correlates with the
    // estimate and biases the gyro-bias estimate (seen as a bias NEES of 8 instead of 3).
    control::mekf_propagate(m.noise, r.s, 0.5 * (r.held_rate_B + read3(m.rate)), m.dt_s);
    if (fresh) {
      nis = control::mekf_update_star_tracker(r.s, q_meas.normalized(), m.C_SB, m.sigma_S_rad).nis;
      r.last_measurement = q_meas;
    }
  }
  mekf_vector_updates(k, t);  // the Sun sensor and the magnetometer (issue 13; spacecraft_estimation.cpp)
  r.held_rate_B = read3(m.rate);
  const Vec3 w_hat = control::mekf_rate_estimate_B(r.s, r.held_rate_B);
  for (int i = 0; i < 4; ++i) bus_[m.out_q_BI + static_cast<std::size_t>(i)] = r.started ? r.s.q_BI[i] : (i == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 3; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    bus_[m.out_w_B + ii] = r.started ? w_hat[i] : r.held_rate_B[i];
    bus_[m.out_bias_B + ii] = r.s.bias_B[i];
    bus_[m.out_sigma_attitude_B + ii] = r.started ? std::sqrt(r.s.P(i, i)) : 0.0;
    bus_[m.out_sigma_bias_B + ii] = r.started ? std::sqrt(r.s.P(i + 3, i + 3)) : 0.0;
  }
  bus_[m.out_nis] = nis;
  bus_[m.out_valid] = r.started ? 1.0 : 0.0;
}

void SpacecraftSystem::run_thruster_allocation(std::size_t k) {
  const ThrusterAllocationModule& m = model_.thruster_allocations[k];
  control::AllocationOptions opt;
  opt.on_iteration_limit = control::IterationLimitPolicy::ReturnBest;  // never throw inside the loop
  const control::AllocationResult a = control::allocate_thrusts(m.problem, read3(m.torque), Vec3::Zero(), opt);
  const control::PwmOutput pw = control::pwm_on_times(m.pwm, a.thrust_N, m.problem.max_thrust_N, pwm_carry_[k]);
  pwm_carry_[k] = pw.carry;
  for (std::size_t i = 0; i < m.thrusters.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    bus_[m.out_on_time + i] = pw.on_time_s[ii];
    bus_[m.out_thrust + i] = a.thrust_N[ii];
  }
  for (int i = 0; i < 3; ++i) bus_[m.out_achieved_torque_B + static_cast<std::size_t>(i)] = a.achieved[i];
  bus_[m.out_error] = a.error_norm;
}

void SpacecraftSystem::run_distribution(std::size_t d) {
  const DistributionModule& m = model_.distributions[d];
  const auto n = static_cast<Eigen::Index>(m.wheel_count);
  const Eigen::MatrixXd& P = dist_pinv_[d];
  const Vec3 M = m.feed_forward.wired() ? Vec3(read3(m.torque) + read3(m.feed_forward)) : read3(m.torque);
  auto out = dist_work_.head(n);
  if (!m.wheel_speeds.wired()) {
    control::distribute_minimum_norm(P, M, m.limit_Nm, out);
  } else {
    // Per-wheel torque caps for this period: the drive's limit and, with momentum_limits, what
    // keeps the wheel inside its speed limit until the next run (the body torque m_i turns the
    // rotor at -m_i / I_a). The whole vector is then scaled by the worst wheel: direction kept.
    auto cap = dist_limit_.head(n);
    const double period_s = model_.base_period_s * m.every_ticks;
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::size_t k = m.wheels[static_cast<std::size_t>(i)];
      cap[i] = m.limit_Nm[i];
      if (!m.momentum_limits) continue;
      const auto& p = model_.wheels[k].params;
      const double Om = read(m.wheel_speeds, k);
      const double m_i = P(i, 0) * M[0] + P(i, 1) * M[1] + P(i, 2) * M[2];
      const double room_rad_s = m_i < 0.0 ? p.max_speed_rad_s - Om : p.max_speed_rad_s + Om;
      cap[i] = std::min(cap[i], std::max(0.0, p.inertia_kgm2 * room_rad_s / period_s));
    }
    control::distribute_minimum_norm(P, M, cap, out);
    if (m.null_gain_per_s > 0.0) {
      // Null motion (digest §2.9: the null space of A): n_i = -k I_a (Omega_target - Omega) on the
      // body moves wheel i toward its target; its projection n - P A n puts no torque on the body.
      // It takes what the caps leave: the largest s in [0, 1] with |m + s n_null| <= cap.
      auto nul = dist_null_.head(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t k = m.wheels[static_cast<std::size_t>(i)];
        nul[i] = wheel_state_[k].failed ? 0.0
                                        : -m.null_gain_per_s * model_.wheels[k].params.inertia_kgm2 *
                                              (m.target_speed_rad_s[i] - read(m.wheel_speeds, k));
      }
      const Eigen::MatrixXd& A = dist_A_[d];
      Vec3 An = Vec3::Zero();
      for (Eigen::Index i = 0; i < n; ++i) An += nul[i] * A.col(i);
      double s = 1.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        nul[i] -= P(i, 0) * An[0] + P(i, 1) * An[1] + P(i, 2) * An[2];
        if (nul[i] > 0.0) s = std::min(s, std::max(0.0, (cap[i] - out[i]) / nul[i]));
        if (nul[i] < 0.0) s = std::min(s, std::max(0.0, (-cap[i] - out[i]) / nul[i]));
      }
      out += s * nul;
    }
    // how far the working wheels' momentum is from the envelope's boundary
    const control::Envelope& env = dist_envelope_[d];
    double margin = 0.0;
    if (!env.faces.empty()) {
      Vec3 h_B = Vec3::Zero();
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t k = m.wheels[static_cast<std::size_t>(i)];
        if (!wheel_state_[k].failed) h_B += (model_.wheels[k].params.inertia_kgm2 * read(m.wheel_speeds, k)) * m.A.col(i);
      }
      margin = std::numeric_limits<double>::infinity();
      for (const control::EnvelopeFace& f : env.faces) margin = std::min(margin, f.support - f.normal_B.dot(h_B));
    }
    bus_[m.out_envelope_margin] = margin;
  }
  for (Eigen::Index i = 0; i < n; ++i) bus_[m.out_wheel_torque + static_cast<std::size_t>(i)] = out[i];
}

void SpacecraftSystem::solve_distribution(std::size_t d) {
  // Runs at the start and at a failure only (it may allocate: the envelope's faces).
  const DistributionModule& m = model_.distributions[d];
  Eigen::MatrixXd& A = dist_A_[d];
  A = m.A;
  Eigen::VectorXd limits_Nms(static_cast<Eigen::Index>(m.wheel_count));
  for (std::size_t i = 0; i < m.wheel_count; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const std::size_t k = m.wheels[i];
    const auto& p = model_.wheels[k].params;
    const bool failed = wheel_state_[k].failed;
    if (failed) A.col(ii).setZero();
    limits_Nms[ii] = failed ? 0.0 : p.inertia_kgm2 * p.max_speed_rad_s;
  }
  // m = A'^T (A' A'^T)^+ M over the working wheels A' (a failed wheel's column is zero, so its
  // torque is zero); with fewer than three independent axes left, the pseudo-inverse of A' A'^T
  // gives the least-squares torque of smallest norm.
  const Mat3 AAt = A * A.transpose();
  const Eigen::JacobiSVD<Mat3> svd(AAt, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();
  Vec3 inv = Vec3::Zero();
  for (int i = 0; i < 3; ++i) inv[i] = sv[i] > 1e-12 * sv[0] ? 1.0 / sv[i] : 0.0;
  dist_pinv_[d] = A.transpose() * (svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose());
  dist_envelope_[d] = control::Envelope{};
  if (m.wheel_speeds.wired()) {
    try {
      dist_envelope_[d] = control::compute_envelope(m.A, limits_Nms, control::EnvelopeQuantity::Momentum);
    } catch (const std::invalid_argument&) {
      // the working wheels no longer span three axes: the envelope is flat, its margin 0
    }
  }
}

void SpacecraftSystem::apply_failure(std::size_t k, double t, Vector& x) {
  WheelDiscrete& ws = wheel_state_[k];
  if (ws.failed) return;
  ws.failed = true;
  ws.transitions.failed_at_s = t;
  const WheelComponent& w = model_.wheels[k];
  if (w.failure.mode == WheelFailureMode::Seized) {
    // The rotor locks to the body at once: H = J w + h is kept (J counts the rotor as locked), so
    // the body takes the rotor's relative momentum, J dw = I_a Omega a.
    double& Om = x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)];
    if (!model_.base.held_C_BA) {
      auto w_B = body_.w_B.of(x);
      w_B += model_.base.rigid.J_B.inverse() * ((w.params.inertia_kgm2 * Om) * w.params.axis_B);
    }
    Om = 0.0;
    ws.mode = WheelMode::Seized;
  }
  refresh_discrete_caches();
  for (std::size_t d = 0; d < model_.distributions.size(); ++d) {
    const auto& wl = model_.distributions[d].wheels;
    if (std::find(wl.begin(), wl.end(), k) != wl.end()) solve_distribution(d);
  }
}

void SpacecraftSystem::latch_commands() {
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const WheelComponent& w = model_.wheels[k];
    if (!w.command.wired()) continue;
    if (wheel_state_[k].failed) continue;  // a failed drive takes no new command (stuck_command keeps its last)
    double c = read(w.command);
    // limits at the latch: the drive cannot be asked for more than it has
    if (w.params.mode == act::WheelCommandMode::Speed) {
      c = std::clamp(c, -w.params.max_speed_rad_s, w.params.max_speed_rad_s);
    } else {
      const double lim = w.params.drive.max_torque_Nm / w.params.drive.gain;
      c = std::clamp(c, -lim, lim);
    }
    wheel_state_[k].command = c;
  }
  refresh_plain_torques();
}

void SpacecraftSystem::settle_wheel_modes(double t, const Vector& x) {
  // Only a wheel that is locked, or at rest with dry friction, can change its mode at a tick; the
  // evaluation below is skipped otherwise (it would cost a right-hand side per tick).
  bool any = false;
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const WheelDiscrete& ws = wheel_state_[k];
    any = any || (locked(ws.mode) && ws.mode != WheelMode::HeldSpeed && ws.mode != WheelMode::Seized) ||
          (model_.wheels[k].params.friction.has_dry() && x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)] == 0.0);
  }
  if (!any) return;
  bool changed = false;
  for (int pass = 0; pass < 2; ++pass) {
    evaluate(t, x, eval_, wheel_eval_);
    changed = false;
    for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
      const auto& p = model_.wheels[k].params;
      WheelDiscrete& ws = wheel_state_[k];
      const WheelEvaluation& w = wheel_eval_[k];
      if (ws.mode == WheelMode::Free && p.friction.has_dry() && w.Omega == 0.0) {
        // at rest with dry friction: stuck unless the drive overcomes breakaway
        ws.mode = WheelMode::Stuck;
        ++ws.transitions.stops;
        changed = true;
      } else if (ws.mode == WheelMode::Stuck) {
        if (std::abs(w.friction_Nm) > act::breakaway_torque_Nm(p.friction)) {
          ws.mode = WheelMode::Free;
          ws.direction = sign_of(w.friction_Nm) != 0 ? sign_of(w.friction_Nm) : 1;
          ++ws.transitions.breakaways;
          changed = true;
        }
      } else if (ws.mode == WheelMode::SaturatedPositive || ws.mode == WheelMode::SaturatedNegative) {
        const double s = ws.mode == WheelMode::SaturatedPositive ? 1.0 : -1.0;
        if (s * w.lagged_Nm < 0.0) {
          ws.direction = static_cast<int>(s);
          ws.mode = WheelMode::Free;
          ++ws.transitions.limit_left;
          changed = true;
        }
      }
    }
    if (changed) refresh_discrete_caches();
    if (!changed) break;
  }
}

void SpacecraftSystem::on_sample(std::size_t, std::int64_t tick, double t, Vector& x) {
  // 1. renormalise the attitude (a handling point)
  if (model_.renormalize_at_tick && !model_.base.held_C_BA) {
    auto att = body_.attitude.of(x);
    models::normalize_attitude(model_.base.attitude, att);
  }
  // 2. previous-tick values for declared one-tick delays
  if (model_.any_delayed_input) std::copy(bus_.begin(), bus_.end(), bus_prev_.begin());
  // 3. sensors
  for (const TruthSensor& s : model_.truth_sensors)
    if (tick % s.every_ticks == 0) run_truth_sensor(s, t, x);
  if (!model_.sensors.empty()) run_sensors(tick, t, x);
  // 4. flight software in the declared order
  for (const ScheduleEntry& e : model_.schedule) {
    int every = 1;
    switch (e.type) {
      case ModuleType::AttitudePd: every = model_.attitude_pds[e.index].every_ticks; break;
      case ModuleType::AxisPd: every = model_.axis_pds[e.index].every_ticks; break;
      case ModuleType::Tachometric: every = model_.tachometrics[e.index].every_ticks; break;
      case ModuleType::Distribution: every = model_.distributions[e.index].every_ticks; break;
      case ModuleType::CommandProfile: every = model_.command_profiles[e.index].every_ticks; break;
      case ModuleType::Mekf: every = model_.mekfs[e.index].every_ticks; break;
      case ModuleType::ThrusterAllocation: every = model_.thruster_allocations[e.index].every_ticks; break;
      case ModuleType::SwitchingCurve: every = model_.switching_curves[e.index].every_ticks; break;
      case ModuleType::Bdot: every = model_.bdots[e.index].every_ticks; break;
      case ModuleType::MagneticUnloading: every = model_.magnetic_unloadings[e.index].every_ticks; break;
      case ModuleType::MeteorRelay: every = model_.meteor_relays[e.index].every_ticks; break;
      case ModuleType::CmgSteering: every = model_.cmg_steerings[e.index].every_ticks; break;
      case ModuleType::JetUnloading: every = model_.jet_unloadings[e.index].every_ticks; break;
      case ModuleType::ThreeMagnet: every = model_.three_magnets[e.index].every_ticks; break;
      case ModuleType::GravityUnloading: every = model_.gravity_unloadings[e.index].every_ticks; break;
      case ModuleType::SolarArrayTracking: every = model_.solar_array_trackings[e.index].every_ticks; break;
      case ModuleType::EarthAcquisition: every = model_.earth_acquisitions[e.index].every_ticks; break;  // issue 13
      case ModuleType::AxisSelect: every = model_.axis_selects[e.index].every_ticks; break;  // ---- axis hand-over (issue 16, F18)
    }
    if (tick % every == 0) run_module(e, tick, t);
  }
  // 5. commands latched (wheels, then thrusters), wheel modes settled
  latch_commands();
  latch_thrusters(t, true);
  latch_magnetorquers(t);
  latch_cmgs();
  latch_solar_arrays();
  settle_wheel_modes(t, x);
  // 6. a relay already past its threshold (at the start) switches now: a crossing cannot show it
  for (std::size_t k = 0; k < model_.relays.size(); ++k) {
    const RelayModule& r = model_.relays[k];
    // ---- axis hand-over (issue 16, F18): a relay whose enable fell is switched off (through its delay)
    if (!relay_enabled(k)) {
      if (relay_state_[k].logical != 0) relay_switch(k, 0, t);
      continue;
    }
    if (relay_state_[k].logical != 0) continue;
    const double sigma = relay_sigma(r, x);
    if (std::abs(sigma) >= r.sigma_on) relay_switch(k, sigma > 0.0 ? -1 : 1, t);
  }
}

// ---- outputs and invariants ----------------------------------------------------------------------

Mat3 SpacecraftSystem::attitude_dcm(const Vector& x) const {
  if (model_.base.held_C_BA) return *model_.base.held_C_BA * orb::book_a_from_inertial(body_.r_I.of(x), body_.v_I.of(x));
  return models::dcm_from_attitude_state(model_.base.attitude, body_.attitude.of(x));
}

Vec3 SpacecraftSystem::body_rate_B(const Vector& x) const {
  if (model_.base.held_C_BA) return attitude_dcm(x) * orb::orbital_frame_rate_I(body_.r_I.of(x), body_.v_I.of(x));
  return body_.w_B.of(x);
}

math::KrylovAngles SpacecraftSystem::attitude_book_a(const Vector& x) const {
  const Mat3 C_AI = orb::book_a_from_inertial(body_.r_I.of(x), body_.v_I.of(x));
  return math::krylov_from_dcm(attitude_dcm(x) * C_AI.transpose());
}

double SpacecraftSystem::rotational_kinetic_energy(const Vector& x) const {
  const Vec3 w = body_rate_B(x);
  double T = 0.5 * w.dot(body_inertia_B(x) * w);  // J about the current centre of mass (issue 14)
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const auto& p = model_.wheels[k].params;
    const double Om = x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)];
    T += p.inertia_kgm2 * Om * (p.axis_B.dot(w) + 0.5 * Om);
  }
  // the CMGs' rotors: w.h (their spin energy G^2/(2 I_s) is constant and left out)
  if (!model_.cmgs.empty()) T += w.dot(cmg_momentum_B(x));
  // solar arrays (issue 16): 0.5 w.I_arr w + w.h_arr + the drives' own relative motion
  if (!array_blocks_.empty()) {
    T += 0.5 * w.dot(solar_array_inertia_B(x) * w) + w.dot(solar_array_momentum_B(x));
    for (std::size_t k = 0; k < model_.solar_arrays.size(); ++k) {
      const auto& p = model_.solar_arrays[k].params;
      const auto st = solar_array_state(x, k);
      T += 0.5 * (act::array_inertia_about_hinge_axis(p.array) * st.theta_dot_rad_s * st.theta_dot_rad_s +
                  (p.rotor_inertia_kgm2 + p.shaft_flywheel_inertia_kgm2) * st.motor_rate_rad_s * st.motor_rate_rad_s +
                  p.flywheel_inertia_kgm2 * st.flywheel_rate_rad_s * st.flywheel_rate_rad_s);
    }
  }
  return T;
}

Vec3 SpacecraftSystem::attitude_momentum_I(const Vector& x) const {
  const Vec3 w = body_rate_B(x);
  Vec3 H = body_inertia_B(x) * w;  // J about the current centre of mass (issue 14)
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    const auto& p = model_.wheels[k].params;
    H += (p.inertia_kgm2 * x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)]) * p.axis_B;
  }
  if (!model_.cmgs.empty()) H += cmg_momentum_B(x);
  if (!array_blocks_.empty()) H += solar_array_inertia_B(x) * w + solar_array_momentum_B(x);  // issue 16
  return attitude_dcm(x).transpose() * H;
}

std::array<double, 3> SpacecraftSystem::wheel_energy(const Vector& x, std::size_t k) const {
  const int e = wheel_blocks_[k].energy;
  if (e < 0) return {0.0, 0.0, 0.0};
  return {x[e], x[e + 1], x[e + 2]};
}

bool SpacecraftSystem::has_invariants() const {
  const auto& s = model_.base.torques;
  if (s.gravity_gradient || s.aerodynamic || s.solar_pressure || s.magnetic || model_.base.j2 || model_.base.surface_forces_on_orbit ||
      model_.base.held_C_BA)
    return false;
  if (!model_.constant_torques.empty()) return false;
  if (!model_.magnetorquers.empty()) return false;  // P x B is an external torque
  if (!model_.solar_arrays.empty()) return false;   // the drives' motor work is not audited (H_I still holds)
  for (const WheelComponent& w : model_.wheels) {
    if (w.params.imbalance.any()) return false;
    // without the energy states the motors' work is known only for ideal speed loops and for
    // free-spinning rotors without friction
    const bool work_free = w.fixed_command && *w.fixed_command == 0.0 && !w.command.wired() && !w.params.friction.has_dry() &&
                           w.params.friction.viscous_Nm_s == 0.0;
    if (!model_.energy_accounting && !w.held_speed && !work_free) return false;
  }
  return true;
}

double SpacecraftSystem::energy(double, const Vector& x) const {
  double E = rotational_kinetic_energy(x);
  if (model_.orbit) {
    const Vec3 r = body_.r_I.of(x), v = body_.v_I.of(x);
    E += mass_kg(x) * (0.5 * v.squaredNorm() - model_.base.environment.body.mu_m3_s2 / r.norm());
  }
  E -= jets_work_J(x);  // what the jets did (zero without thrusters)
  E -= cmg_work_J(x);   // what the CMGs' gimbal and rotor motors did (zero without CMGs)
  const Vec3 w = body_rate_B(x);
  for (std::size_t k = 0; k < model_.wheels.size(); ++k) {
    if (model_.energy_accounting) {
      const auto en = wheel_energy(x, k);
      E += -en[1] + en[2];  // less the motors' work, plus what friction dissipated
    } else if (model_.wheels[k].held_speed) {
      // without energy states: the gyrostat's energy integral T - h.w for ideal speed loops
      // (their work u Omega = Omega I_a a.w_dot integrates to I_a Omega a.w, book §2.7.2)
      const auto& p = model_.wheels[k].params;
      E -= p.inertia_kgm2 * x[static_cast<Eigen::Index>(wheel_blocks_[k].Omega)] * p.axis_B.dot(w);
    }
  }
  return E;
}

Eigen::Vector3d SpacecraftSystem::angular_momentum_I(double, const Vector& x) const {
  // less what the jets have given (zero without thrusters): the invariant of body + expelled propellant
  if (!model_.orbit) return attitude_momentum_I(x) - jets_angular_impulse_I(x);
  const Vec3 r = body_.r_I.of(x), v = body_.v_I.of(x);
  return mass_kg(x) * r.cross(v) + attitude_momentum_I(x) - jets_angular_impulse_I(x);
}

void SpacecraftSystem::outputs(double t, const Vector& x, Vector& y) const {
  power_wanted_ = true;
  evaluate(t, x, eval_, wheel_eval_);
  power_wanted_ = false;
  if (model_.signal_style == SpacecraftModel::Signals::RigidBody) {
    rigid_body_outputs(x, y);
    return;
  }
  const SpacecraftEvaluation& e = eval_;
  Eigen::Index k = 0;
  auto put3 = [&](const Vec3& v) {
    y.segment<3>(k) = v;
    k += 3;
  };
  put3(e.r_I);
  put3(e.v_I);
  const orb::CentralBody& b = model_.base.environment.body;
  y[k++] = env::altitude_above_ellipsoid(e.r_I, model_.base.environment.earth.pole_I, b.radius_m, b.flattening);
  y.segment<4>(k) = model_.base.held_C_BA ? math::quat_from_dcm(e.C_BI)
                                           : models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x));
  k += 4;
  put3(e.w_B);
  const Mat3 C_AI = orb::book_a_from_inertial(e.r_I, e.v_I);
  const math::KrylovAngles a = math::krylov_from_dcm(e.C_BI * C_AI.transpose());
  y[k++] = a.roll_phi;
  y[k++] = a.yaw_psi;
  y[k++] = a.pitch_theta;
  // the environment as orbit_attitude records it (the disturbances' own sample when they need one)
  env::EnvironmentNeeds needs = dist::needs_of(model_.base.torques);
  needs.sun = needs.field = true;
  const env::EnvironmentSample es = env::sample_environment(model_.base.environment, needs, t, e.r_I, e.v_I);
  for (const Vec3* v : {&e.disturbance.gravity_gradient_B, &e.disturbance.aerodynamic_B, &e.disturbance.solar_pressure_B,
                        &e.disturbance.magnetic_B, &e.disturbance.total_B}) {
    put3(*v);
    y[k++] = v->norm();
  }
  put3(e.C_BI * es.B_I);
  y[k++] = es.density_kg_m3;
  y[k++] = es.illumination;
  put3(e.C_BI * es.s_I);
  const Vec3 H_I = attitude_momentum_I(x);
  put3(H_I);
  y[k++] = H_I.norm();
  y[k++] = rotational_kinetic_energy(x);
  if (!model_.wheels.empty()) {
    put3(e.wheel_torque_B);
    put3(e.h_wheels_B);
    double P = 0.0;
    for (const WheelEvaluation& w : wheel_eval_) P += w.power_W;
    y[k++] = P;
  }
  if (any_imbalance_) {
    put3(e.jitter_torque_B);
    put3(e.jitter_force_B);
  }
  for (std::size_t i = 0; i < model_.wheels.size(); ++i) {
    const auto& p = model_.wheels[i].params;
    const WheelEvaluation& w = wheel_eval_[i];
    y[k++] = w.Omega;
    y[k++] = p.inertia_kgm2 * w.Omega;
    y[k++] = -w.rotor_torque_Nm;
    y[k++] = wheel_state_[i].command;
    y[k++] = w.electromagnetic_Nm;
    y[k++] = w.friction_Nm;
    y[k++] = w.power_W;
    y[k++] = static_cast<double>(wheel_state_[i].mode);
    if (model_.energy_accounting) {
      const auto en = wheel_energy(x, i);
      for (double v : en) y[k++] = v;
    }
  }
  for (const RelayModule& r : model_.relays) {
    // sigma and its parts, the angle and the rate
    const ChannelError c = relay_channel_of(r, attitude_dcm(x), e.w_B, e.r_I, e.v_I);
    y[k++] = r.k1 * c.angle[r.axis] + r.k2 * c.rate[r.axis];
    y[k++] = c.angle[r.axis];
    y[k++] = c.rate[r.axis];
  }
  thruster_outputs(t, x, y, k);
  if (!model_.mekfs.empty()) {
    const math::Quat q_true = models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x)).normalized();
    for (std::size_t i = 0; i < model_.mekfs.size(); ++i) {
      // the rotation vector of q_hat^* (x) q_true in body axes (the filter's error convention), the
      // estimate carried from its tick to t with its rate estimate (a row at a tick's time is
      // recorded before that tick runs: compared raw, the error would include w dt)
      const MekfRuntime& mr = mekf_state_[i];
      Vec3 err = Vec3::Zero();
      if (mr.started) {
        const math::Quat q_hat =
            control::propagate_quat_constant_rate(mr.s.q_BI, control::mekf_rate_estimate_B(mr.s, mr.held_rate_B), t - mr.s.t_s);
        err = math::rotation_vector_from_quat(math::quat_multiply(math::quat_conjugate(q_hat), q_true));
      }
      put3(err);
      const Vec3 three_sigma = mr.started ? Vec3(3.0 * mr.s.P.diagonal().head<3>().cwiseSqrt()) : Vec3::Zero();
      put3(three_sigma);
      put3(-three_sigma);
    }
  }
  magnetorquer_outputs(y, k);
  cmg_outputs(x, y, k);
  solar_array_outputs(x, e.w_B, e.C_BI * es.s_I, es.illumination, y, k);
  for (const Slot& s : model_.slots)
    for (std::size_t i = 0; i < s.size; ++i) y[k++] = bus_[s.offset + i];
}

}  // namespace kosmodyn::sim::spacecraft
