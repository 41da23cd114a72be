#include "kosmodyn/sim/planar_deployment_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <utility>
#include <stdexcept>

namespace kosmodyn::sim {

namespace {
using control::DeploymentPhase;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInactive = 1.0;  // value of an event function whose event cannot fire in this mode

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("planar deployment: " + what);
}

/// A target the run must meet at one instant t_at (t2 or t_end): |value| <= limit, violated at
/// t_at; when the run ended before that instant, not evaluated and not satisfied.
ConstraintVerdict end_target_verdict(std::string name, double limit, bool reached, double value, double t_at,
                                     std::string detail, std::string detail_not_reached) {
  ConstraintVerdict v;
  v.name = std::move(name);
  v.limit = limit;
  v.evaluated = reached;
  if (reached) {
    v.worst_value = value;
    v.satisfied = std::fabs(value) <= limit;
    v.detail = std::move(detail);
    if (!v.satisfied) v.first_violation_time_s = t_at;
  } else {
    v.satisfied = false;
    v.detail = std::move(detail_not_reached);
  }
  return v;
}
}  // namespace

void validate(const PlanarDeploymentConfig& c) {
  models::validate(c.model);
  control::validate(c.program);
  require(std::isfinite(c.initial.l0_m) && c.initial.l0_m > 0.0,
          "initial length l0 must be > 0 m (the planar model is singular at l = 0: det A = J M^2 l^2), got " +
              fmt(c.initial.l0_m));
  require(std::isfinite(c.initial.separation_speed_mps) && c.initial.separation_speed_mps >= 0.0,
          "separation speed V_r must be >= 0 m/s, got " + fmt(c.initial.separation_speed_mps));
  require(std::isfinite(c.initial.omega0_radps), "omega0 must be finite");
  require(std::isfinite(c.targets.l_end_m) && c.targets.l_end_m > c.initial.l0_m,
          "l_end must be greater than l0, got " + fmt(c.targets.l_end_m));
  require(c.targets.l_end_tolerance_m > 0.0, "l_end tolerance must be > 0 m");
  require(c.targets.residual_speed_bound_mps > 0.0, "residual speed bound must be > 0 m/s");
  require(std::isfinite(c.targets.tension_min_N) && c.targets.tension_min_N >= 0.0, "F_min must be >= 0 N");
  require(c.targets.omega_end_tolerance_radps > 0.0, "omega_end tolerance must be > 0 rad/s");
}

bool PlanarDeploymentResult::all_constraints_met() const {
  if (!failure.empty()) return false;
  for (const auto& v : verdicts) {
    if (!v.satisfied) return false;
  }
  return true;
}

const ConstraintVerdict* PlanarDeploymentResult::first_violation() const {
  const ConstraintVerdict* first = nullptr;
  for (const auto& v : verdicts) {
    if (v.satisfied) continue;
    if (!first) {
      first = &v;
    } else if (std::isfinite(v.first_violation_time_s) &&
               (!std::isfinite(first->first_violation_time_s) || v.first_violation_time_s < first->first_violation_time_s)) {
      first = &v;
    }
  }
  return first;
}

PlanarDeploymentSystem::PlanarDeploymentSystem(const PlanarDeploymentConfig& config) : config_(config) {
  validate(config_);
  thrust_trig_ = models::thrust_angle_trig(config_.program.thrust_angle_rad);  // ---- issue 18 §5
  reset();
}

void PlanarDeploymentSystem::reset() {
  phase_ = config_.program.t1_s > 0.0 ? DeploymentPhase::Thrust : DeploymentPhase::Brake;
  reel_stuck_ = false;
  failed_ = false;
  for (TensionMemo& m : tension_memo_) m.valid = false;
  result_ = PlanarDeploymentResult{};
  tension_verdict_ = ConstraintVerdict{};
  tension_verdict_.name = "tension >= F_min";
  tension_verdict_.limit = config_.targets.tension_min_N;
  l_dot_verdict_ = ConstraintVerdict{};
  l_dot_verdict_.name = "l_dot >= 0 (no reel stall before t2)";
  l_dot_verdict_.limit = 0.0;
}

Vector PlanarDeploymentSystem::initial_state() const {
  Vector x(6);
  // Paper §"Simplified model": theta(0) = theta_t(0) = 0, l_dot(0) = V_r, rates omega0.
  x << config_.initial.l0_m, 0.0, 0.0, config_.initial.separation_speed_mps, config_.initial.omega0_radps,
      config_.initial.omega0_radps;
  return x;
}

std::string PlanarDeploymentSystem::state_name(std::size_t i) const {
  static const char* names[] = {"l", "theta", "theta_t", "l_dot", "theta_dot", "theta_t_dot"};
  return i < 6 ? names[i] : "x[" + std::to_string(i) + "]";
}

void PlanarDeploymentSystem::absolute_tolerance_scale(Vector& scale) const {
  scale.setOnes(6);
}

models::TetherPlanarState PlanarDeploymentSystem::unpack(const Vector& x) const {
  models::TetherPlanarState s;
  s.q = x.head<3>();
  s.q_dot = x.tail<3>();
  return s;
}

models::TetherPlanarInputs PlanarDeploymentSystem::inputs(const models::TetherPlanarState& s, bool held) const {
  const auto& p = config_.program;
  models::TetherPlanarInputs u;
  u.thrust_N = control::thrust_for_phase(p, phase_);
  u.thrust_angle_rad = p.thrust_angle_rad;
  u.thrust_trig = thrust_trig_;  // ---- issue 18 §5: cos phi, sin phi taken once
  u.hub_torque_Nm = control::hub_torque(p, s.q_dot[1], s.q_dot[2]);
  u.tension_N = held ? 0.0
                     : control::brake_force(p, config_.model.satellite_mass_kg, s.q[0], s.q_dot[0],
                                            config_.model.hub_radius_m, s.q_dot[1], s.q_dot[2]);
  return u;
}

double PlanarDeploymentSystem::tension(double /*t*/, const Vector& x) const {
  // The memo's key is the state's bits and the discrete mode (phase, stalled reel): tension()
  // depends on nothing else (the config is fixed), so a hit returns exactly what a call would.
  if (x.size() == 6)
    for (const TensionMemo& m : tension_memo_)
      if (m.valid && m.phase == phase_ && m.reel_stuck == reel_stuck_ && std::memcmp(m.x, x.data(), sizeof m.x) == 0)
        return m.tension_N;
  const double Fc = tension_uncached(x);
  if (x.size() == 6) {
    TensionMemo& m = tension_memo_[tension_memo_next_];
    tension_memo_next_ = (tension_memo_next_ + 1) % kTensionMemoSize;
    m.valid = true;
    m.phase = phase_;
    m.reel_stuck = reel_stuck_;
    std::memcpy(m.x, x.data(), sizeof m.x);
    m.tension_N = Fc;
  }
  return Fc;
}

double PlanarDeploymentSystem::tension_uncached(const Vector& x) const {
  const models::TetherPlanarState s = unpack(x);
  if (reel_locked()) {
    return models::locked_reel_accelerations(config_.model, s, inputs(s, true)).tension_N;
  }
  return inputs(s, false).tension_N;
}

RhsStatus PlanarDeploymentSystem::derivatives(double /*t*/, const Vector& x, Vector& xdot) const {
  const models::TetherPlanarState s = unpack(x);
  if (!(s.q[0] > 0.0)) return RhsStatus::Retry;  // l <= 0: outside the model's domain (det A = 0)
  xdot[1] = s.q_dot[1];
  xdot[2] = s.q_dot[2];
  if (reel_locked()) {
    const auto a = models::locked_reel_accelerations(config_.model, s, inputs(s, true));
    xdot[0] = 0.0;
    xdot[3] = 0.0;
    xdot[4] = a.theta_ddot;
    xdot[5] = a.theta_t_ddot;
  } else {
    const Eigen::Vector3d qdd = models::accelerations(config_.model, s, inputs(s, false));
    xdot[0] = s.q_dot[0];
    xdot[3] = qdd[0];
    xdot[4] = qdd[1];
    xdot[5] = qdd[2];
  }
  return RhsStatus::Ok;
}

EventDecl PlanarDeploymentSystem::event_decl(std::size_t i) const {
  switch (i) {
    case kEventT1: return {"t1", Crossing::Rising};
    case kEventT2: return {"t2.reel_lock", Crossing::Rising};
    case kEventTEnd: return {"t_end", Crossing::Either};
    case kEventTensionMin: return {"tension_below_F_min", Crossing::Falling};
    case kEventSlack: return {"tether_slack", Crossing::Falling};
    case kEventReelStall: return {"reel_stall", Crossing::Falling};
    case kEventReelRelease: return {"reel_release", Crossing::Rising};
    case kEventHubContact: return {"hub_contact", Crossing::Falling};
    default: return {};
  }
}

void PlanarDeploymentSystem::event_functions(double t, const Vector& x, Vector& g) const {
  const auto& p = config_.program;
  const models::TetherPlanarState s = unpack(x);
  const double Fc = tension(t, x);
  g[kEventT1] = phase_ == DeploymentPhase::Thrust ? t - p.t1_s : kInactive;
  g[kEventT2] = control::reel_free(phase_) ? t - p.t2_s : kInactive;
  g[kEventTEnd] = phase_ == DeploymentPhase::SpinUp ? s.q_dot[2] - p.omega_end_radps : kInactive;
  g[kEventTensionMin] = Fc - config_.targets.tension_min_N;
  g[kEventSlack] = Fc;
  g[kEventReelStall] = (control::reel_free(phase_) && !reel_stuck_) ? s.q_dot[0] : kInactive;
  if (control::reel_free(phase_) && reel_stuck_) {
    // The stopped brake holds up to the force it commands at l_dot = 0, F_in (eq. (10)).
    const double F_in = control::centrifugal_tension_estimate(config_.model.satellite_mass_kg, s.q[0],
                                                              config_.model.hub_radius_m, s.q_dot[1], s.q_dot[2]);
    g[kEventReelRelease] = Fc - F_in;
  } else {
    g[kEventReelRelease] = -kInactive;
  }
  g[kEventHubContact] = std::cos(s.q[1] - s.q[2]);
}

void PlanarDeploymentSystem::note_violation(ConstraintVerdict& v, double t, double value, const std::string& detail) {
  v.evaluated = true;
  if (v.satisfied) {
    v.satisfied = false;
    v.first_violation_time_s = t;
    v.detail = detail;
  }
  if (!std::isfinite(v.worst_value) || value < v.worst_value) v.worst_value = value;
}

void PlanarDeploymentSystem::check_mode_entry(double t, const Vector& x) {
  // A mode change can make the tension jump (brake law -> constraint reaction): a value that is
  // already past a limit on entry is no crossing, so it is checked here.
  const double Fc = tension(t, x);
  if (Fc < config_.targets.tension_min_N) {
    note_violation(tension_verdict_, t, Fc,
                   "tension " + fmt(Fc) + " N < F_min on entering phase " + control::phase_name(phase_));
  }
  if (Fc <= 0.0) {
    failed_ = true;
    result_.failure = "tether slack (tension " + fmt(Fc) + " N) at t = " + fmt(t) + " s on entering phase " +
                      control::phase_name(phase_);
  }
}

EventOutcome PlanarDeploymentSystem::handle_event(std::size_t i, double t, Vector& x) {
  const auto& p = config_.program;
  switch (i) {
    case kEventT1:
      phase_ = DeploymentPhase::Brake;
      break;
    case kEventT2: {
      result_.end_of_braking_time_s = t;
      result_.end_of_braking_length_m = x[0];
      result_.end_of_braking_speed_mps = x[3];
      const auto arrest = models::arrest_reel(config_.model, unpack(x));
      result_.arrest_impulse_Ns = arrest.impulse_Ns;
      x.head<3>() = arrest.after.q;
      x.tail<3>() = arrest.after.q_dot;
      reel_stuck_ = false;
      result_.spin_at_end_of_braking_radps = x[5];
      if (x[5] >= p.omega_end_radps) {
        // Already at or above omega_end: no spin-up arc (the thrust could only raise the spin).
        phase_ = DeploymentPhase::Done;
        result_.t_end_s = t;
        result_.theta_dot_at_t_end_radps = x[4];
        result_.theta_t_dot_at_t_end_radps = x[5];
      } else {
        phase_ = DeploymentPhase::SpinUp;
      }
      break;
    }
    case kEventTEnd:
      phase_ = DeploymentPhase::Done;
      result_.t_end_s = t;
      result_.theta_dot_at_t_end_radps = x[4];
      result_.theta_t_dot_at_t_end_radps = x[5];
      break;
    case kEventTensionMin:
      note_violation(tension_verdict_, t, tension(t, x),
                     "tension fell below F_min in phase " + control::phase_name(phase_) + " at t = " + fmt(t) + " s");
      break;
    case kEventSlack:
      failed_ = true;
      result_.failure = "tether slack (tension reached 0) at t = " + fmt(t) + " s in phase " + control::phase_name(phase_);
      return EventOutcome::Stop;
    case kEventReelStall:
      // Brake-only deployer: it cannot reel in, so the tether stops (digest §10.5).
      x[3] = 0.0;
      reel_stuck_ = true;
      ++result_.reel_stalls;
      note_violation(l_dot_verdict_, t, 0.0,
                     "deployment stalled (l_dot reached 0) at t = " + fmt(t) + " s, l = " + fmt(x[0]) + " m, phase " +
                         control::phase_name(phase_));
      break;
    case kEventReelRelease:
      reel_stuck_ = false;
      break;
    case kEventHubContact:
      failed_ = true;
      result_.failure = "hub-tether misalignment reached pi/2 (tether against the hub) at t = " + fmt(t) + " s";
      return EventOutcome::Stop;
    default:
      break;
  }
  check_mode_entry(t, x);
  if (failed_) return EventOutcome::Stop;
  if (config_.stop_at_t_end && phase_ == DeploymentPhase::Done) return EventOutcome::Stop;
  return EventOutcome::Continue;
}

std::vector<SignalDecl> PlanarDeploymentSystem::signals() const {
  return {{"l", "m"},
          {"l_dot", "m/s"},
          {"theta", "rad"},
          {"theta_t", "rad"},
          {"theta_dot", "rad/s"},
          {"theta_t_dot", "rad/s"},
          {"F_c", "N"},
          {"thrust", "N"},
          {"M_theta", "N m"},
          {"phase", "1"},
          {"reel_locked", "1"},
          {"delta", "rad"},
          {"H", "N m s"},
          {"T", "J"}};
}

void PlanarDeploymentSystem::outputs(double t, const Vector& x, Vector& y) const {
  const models::TetherPlanarState s = unpack(x);
  const models::TetherPlanarInputs u = inputs(s, reel_locked());
  y[kSigL] = x[0];
  y[kSigLDot] = x[3];
  y[kSigTheta] = x[1];
  y[kSigThetaT] = x[2];
  y[kSigThetaDot] = x[4];
  y[kSigThetaTDot] = x[5];
  y[kSigTension] = tension(t, x);
  y[kSigThrust] = u.thrust_N;
  y[kSigHubTorque] = u.hub_torque_Nm;
  y[kSigPhase] = static_cast<double>(phase_);
  y[kSigReelLocked] = reel_locked() ? 1.0 : 0.0;
  y[kSigMisalignment] = x[1] - x[2];
  y[kSigAngularMomentum] = models::angular_momentum(config_.model, s);
  y[kSigKineticEnergy] = models::kinetic_energy(config_.model, s);
}

void PlanarDeploymentSystem::monitor_sample(double t, const Vector& x) {
  const auto k = static_cast<std::size_t>(phase_);
  const double Fc = tension(t, x);
  if (!std::isfinite(result_.min_tension_N[k]) || Fc < result_.min_tension_N[k]) result_.min_tension_N[k] = Fc;
  if (Fc < tension_verdict_.limit && !tension_verdict_.satisfied) {
    tension_verdict_.worst_value = std::min(tension_verdict_.worst_value, Fc);
  }
  if (control::reel_free(phase_)) result_.min_l_dot_mps = std::min(result_.min_l_dot_mps, x[3]);
  result_.max_abs_misalignment_rad = std::max(result_.max_abs_misalignment_rad, std::fabs(x[1] - x[2]));
}

PlanarDeploymentResult PlanarDeploymentSystem::finish(const RunResult& run, const Vector& x_final) const {
  const auto& tg = config_.targets;
  const auto& p = config_.program;
  PlanarDeploymentResult r = result_;
  r.run = run;
  r.t_final_s = run.t_end_s;
  r.final_length_m = x_final[0];
  r.final_theta_dot_radps = x_final[4];
  r.final_theta_t_dot_radps = x_final[5];
  if (!run.ok && r.failure.empty()) r.failure = "integration failed: " + run.failure;

  ConstraintVerdict tv = tension_verdict_;
  tv.evaluated = true;
  double min_all = std::numeric_limits<double>::infinity();
  for (double v : r.min_tension_N) {
    if (std::isfinite(v)) min_all = std::min(min_all, v);
  }
  tv.worst_value = std::isfinite(tv.worst_value) ? std::min(tv.worst_value, min_all) : min_all;
  if (tv.satisfied) tv.detail = "minimum tension " + fmt(min_all) + " N";
  r.verdicts.push_back(tv);

  ConstraintVerdict lv = l_dot_verdict_;
  lv.evaluated = true;
  lv.worst_value = r.min_l_dot_mps;
  if (lv.satisfied) lv.detail = "minimum l_dot " + fmt(r.min_l_dot_mps) + " m/s";
  r.verdicts.push_back(lv);

  const bool braked = std::isfinite(r.end_of_braking_time_s);
  const std::string no_t2 = "end of braking t2 not reached";
  const double dl = r.end_of_braking_length_m - tg.l_end_m;
  r.verdicts.push_back(end_target_verdict(
      "l(t2) = l_end", tg.l_end_tolerance_m, braked, dl, r.end_of_braking_time_s,
      "l(t2) - l_end = " + fmt(dl) + " m (tolerance " + fmt(tg.l_end_tolerance_m) + " m)", no_t2));
  r.verdicts.push_back(end_target_verdict(
      "l_dot(t2) = 0 (residual speed within bound)", tg.residual_speed_bound_mps, braked,
      r.end_of_braking_speed_mps, r.end_of_braking_time_s,
      "l_dot(t2) = " + fmt(r.end_of_braking_speed_mps) + " m/s (bound " + fmt(tg.residual_speed_bound_mps) +
          " m/s), arrest impulse " + fmt(r.arrest_impulse_Ns) + " N s per tether",
      no_t2));

  const bool reached = std::isfinite(r.t_end_s);
  const std::string no_t_end = "omega_end not reached by the end of the run (t = " + fmt(run.t_end_s) + " s)";
  const double dwt = r.theta_t_dot_at_t_end_radps - p.omega_end_radps;
  ConstraintVerdict wt = end_target_verdict("theta_t_dot(t_end) = omega_end", tg.omega_end_tolerance_radps, reached,
                                            dwt, r.t_end_s, "theta_t_dot(t_end) - omega_end = " + fmt(dwt) + " 1/s",
                                            no_t_end);
  if (reached && !wt.satisfied) wt.detail += " (spin at the end of braking already above omega_end; arc 3 can only spin up)";
  r.verdicts.push_back(wt);
  const double dwh = r.theta_dot_at_t_end_radps - p.omega_end_radps;
  r.verdicts.push_back(end_target_verdict("theta_dot(t_end) = omega_end (hub)", tg.omega_end_tolerance_radps, reached,
                                          dwh, r.t_end_s, "theta_dot(t_end) - omega_end = " + fmt(dwh) + " 1/s",
                                          no_t_end));

  ConstraintVerdict ok;
  ok.name = "run completed (no slack, no hub contact, integration ok)";
  ok.evaluated = true;
  ok.satisfied = r.failure.empty();
  ok.detail = r.failure.empty() ? "ok" : r.failure;
  if (!ok.satisfied) ok.first_violation_time_s = run.t_end_s;
  r.verdicts.push_back(ok);

  r.completed = r.failure.empty() && reached;
  return r;
}

void PlanarDeploymentMonitor::observe(double t, const Vector& x, OutputReason /*reason*/) {
  system_.monitor_sample(t, x);
}

RunOptions default_planar_run_options(double t_final_s) {
  RunOptions o;
  o.t0_s = 0.0;
  o.t_final_s = t_final_s;
  o.output_interval_s = 0.5;
  o.event_time_tolerance_s = 1e-9;
  o.integrator.method = "dopri5";
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-10;
  return o;
}

PlanarDeploymentResult run_planar_deployment(PlanarDeploymentSystem& system, const RunOptions& options,
                                             const std::vector<Observer*>& extra_observers) {
  system.reset();
  const Vector x0 = system.initial_state();
  PlanarDeploymentMonitor monitor(system);
  std::vector<Observer*> observers{&monitor};
  observers.insert(observers.end(), extra_observers.begin(), extra_observers.end());
  const RunResult run = simulate(system, x0, options, observers);
  return system.finish(run, run.x_end.size() == 6 ? run.x_end : x0);
}

PlanarDeploymentResult run_planar_deployment(const PlanarDeploymentConfig& config, const RunOptions& options,
                                             const std::vector<Observer*>& extra_observers) {
  PlanarDeploymentSystem system(config);
  return run_planar_deployment(system, options, extra_observers);
}

void NominalTrajectoryRecorder::observe(double t, const Vector& x, OutputReason /*reason*/) {
  control::NominalTrajectorySample s;
  s.t_s = t;
  s.l_m = x[0];
  s.l_dot_mps = x[3];
  s.tension_N = system_.tension(t, x);
  s.theta_dot_radps = x[4];
  s.theta_t_dot_radps = x[5];
  s.phase = system_.phase();
  s.reel_locked = system_.reel_locked();
  const std::size_t n = samples_.size();
  if (n >= 2 && samples_[n - 1].t_s == t && samples_[n - 2].t_s == t) {
    samples_[n - 1] = s;  // a third sample at one instant: keep the first and the latest
  } else {
    samples_.push_back(s);
  }
}

NominalRun build_nominal_trajectory(const PlanarDeploymentConfig& config, const RunOptions& options) {
  PlanarDeploymentSystem system(config);
  // Room for the grid rows up to t_final and a few event samples, so that the table does not
  // reallocate (and fault in fresh pages) as it grows; capped, since a designer's t_final can be
  // far beyond t_end (the memory reserved but never written is not touched).
  const double grid_rows = (options.t_final_s - options.t0_s) / options.output_interval_s;
  constexpr double kMaxReservedRows = 1 << 16;
  NominalTrajectoryRecorder recorder(
      system, static_cast<std::size_t>(std::isfinite(grid_rows) ? std::clamp(grid_rows, 0.0, kMaxReservedRows) : 0.0) + 16);
  NominalRun out;
  out.result = run_planar_deployment(system, options, {&recorder});
  if (!out.result.failure.empty()) {
    throw std::runtime_error("nominal trajectory: the planar run failed: " + out.result.failure);
  }
  if (!std::isfinite(out.result.t_end_s)) {
    throw std::runtime_error("nominal trajectory: the planar run did not reach t_end (omega_end) by t = " +
                             fmt(out.result.t_final_s) + " s");
  }
  out.trajectory = control::NominalTrajectory(recorder.take_samples());
  return out;
}

}  // namespace kosmodyn::sim
