#pragma once
// Deployment of the planar tethered constellation under the paper's nominal program, as a
// HybridSystem: the planar Lagrange model (models/tether_planar.hpp) driven by the thrust
// schedule, brake law and hub torque of control/nominal_program.hpp.
//
// Continuous state x = (l, theta, theta_t, l_dot, theta_dot, theta_t_dot)   [m, rad, rad, m/s, rad/s, rad/s]
// Discrete state (changed only in handle_event, at located events):
//   phase        Thrust -> Brake (event t1) -> SpinUp (event t2, reel locked) -> Done (event t_end)
//   reel_stuck   the brake-only reel stopped before t2 because l_dot fell to 0 (constraint
//                l_dot >= 0 reached); it holds the tether while the needed reaction is below the
//                commanded brake force F_in and pays out again when it exceeds it (digest §10.5)
// Reel hold at t2 (docs/tether_planar.md): the deployer locks the reel; the residual speed is
// arrested impulsively, conserving p_theta and p_theta_t; the impulse is reported. With the reel
// locked F_c is the constraint reaction (models::locked_reel_accelerations).
// t_end is the first time theta_t_dot reaches omega_end in arc 3. If theta_t_dot >= omega_end
// already at t2 there is no spin-up arc: t_end = t2 and the omega_end verdict reports the excess.
//
// Constraints (paper §"Nominal program"): F_c >= F_min, l_dot >= 0, l(t2) = l_end and
// l_dot(t2) = 0 (to the user's tolerances), theta_dot = theta_t_dot = omega_end at t_end. Each is
// monitored; the first violation is a located event, so its time is exact; the extreme value is
// tracked over the recorded samples. Tether slack (F_c <= 0) and hub contact (|delta| >= pi/2)
// end the run as failures (the inextensible planar model no longer applies).
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "kosmodyn/control/nominal_program.hpp"
#include "kosmodyn/control/nominal_trajectory.hpp"
#include "kosmodyn/models/tether_planar.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

/// Initial conditions after separation (paper: l(0) = l0, theta(0) = theta_t(0) = 0,
/// l_dot(0) = V_r, theta_dot(0) = theta_t_dot(0) = omega0).
struct PlanarDeploymentInitial {
  double l0_m = 0.2;                  ///< not given by the paper (digest §10.1); docs/tether_planar.md
  double separation_speed_mps = 0.1;  ///< V_r (paper Table 1)
  double omega0_radps = 0.1;          ///< omega0 (paper Table 1)
};

/// Targets and constraint limits of the deployment (paper §"Nominal program").
struct PlanarDeploymentTargets {
  double l_end_m = 1000.0;                   ///< required length (paper text: 1 km)
  double l_end_tolerance_m = 0.01;           ///< |l(t2) - l_end| allowed
  double residual_speed_bound_mps = 0.08;    ///< l_dot(t2) allowed (the brake law never reaches 0)
  double tension_min_N = 0.2;                ///< F_min (paper Table 1)
  double omega_end_tolerance_radps = 1e-6;   ///< |theta_dot(t_end) - omega_end| allowed
};

struct PlanarDeploymentConfig {
  models::TetherPlanarModel model;
  control::DeploymentProgram program;
  PlanarDeploymentInitial initial;
  PlanarDeploymentTargets targets;
  bool stop_at_t_end = false;  ///< end the run at t_end (the designer) instead of t_final
};

/// Throws std::invalid_argument naming the bad field.
void validate(const PlanarDeploymentConfig& config);

/// One constraint verdict: whether it holds, and if not, when it was first violated and the
/// worst value seen.
struct ConstraintVerdict {
  std::string name;         ///< "tension >= F_min", "l_dot >= 0", "l(t2) = l_end", ...
  bool satisfied = true;
  bool evaluated = false;   ///< false when the run ended before the constraint could be checked
  double first_violation_time_s = std::numeric_limits<double>::quiet_NaN();
  double worst_value = std::numeric_limits<double>::quiet_NaN();  ///< SI unit of the quantity
  double limit = std::numeric_limits<double>::quiet_NaN();
  std::string detail;       ///< one line for reports
};

/// What a planar deployment run produced (filled by the system's event handlers and the monitor).
struct PlanarDeploymentResult {
  bool completed = false;        ///< reached t_end (and t_final unless stop_at_t_end) without failure
  std::string failure;           ///< slack / hub contact / integration failure
  double end_of_braking_time_s = std::numeric_limits<double>::quiet_NaN();  ///< t2
  double end_of_braking_length_m = std::numeric_limits<double>::quiet_NaN();
  double end_of_braking_speed_mps = std::numeric_limits<double>::quiet_NaN();  ///< just before the arrest
  double arrest_impulse_Ns = std::numeric_limits<double>::quiet_NaN();  ///< per tether, at t2
  double spin_at_end_of_braking_radps = std::numeric_limits<double>::quiet_NaN();  ///< theta_t_dot(t2+)
  double t_end_s = std::numeric_limits<double>::quiet_NaN();
  double theta_dot_at_t_end_radps = std::numeric_limits<double>::quiet_NaN();
  double theta_t_dot_at_t_end_radps = std::numeric_limits<double>::quiet_NaN();
  double final_theta_dot_radps = std::numeric_limits<double>::quiet_NaN();
  double final_theta_t_dot_radps = std::numeric_limits<double>::quiet_NaN();
  double final_length_m = std::numeric_limits<double>::quiet_NaN();
  double t_final_s = std::numeric_limits<double>::quiet_NaN();
  /// Minimum tension per phase (index = DeploymentPhase), NaN for a phase never entered.
  double min_tension_N[4] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double min_l_dot_mps = std::numeric_limits<double>::infinity();  ///< over the free-reel arcs
  double max_abs_misalignment_rad = 0.0;                           ///< max |theta - theta_t|
  int reel_stalls = 0;          ///< times l_dot fell to 0 before t2
  std::vector<ConstraintVerdict> verdicts;
  RunResult run;                ///< the hybrid loop's own result (events, stats)

  bool all_constraints_met() const;
  /// The first violated verdict, or nullptr.
  const ConstraintVerdict* first_violation() const;
};

class PlanarDeploymentSystem final : public HybridSystem {
 public:
  explicit PlanarDeploymentSystem(const PlanarDeploymentConfig& config);

  /// x(0) from the initial conditions.
  Vector initial_state() const;
  /// Back to the start: phase from t1, reel free, no verdicts yet (the constructor calls it).
  void reset();

  std::size_t state_size() const override { return 6; }
  std::string state_name(std::size_t i) const override;
  void absolute_tolerance_scale(Vector& scale) const override;
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override;

  std::size_t event_count() const override { return kEventCount; }
  EventDecl event_decl(std::size_t i) const override;
  void event_functions(double t, const Vector& x, Vector& g) const override;
  EventOutcome handle_event(std::size_t i, double t, Vector& x) override;

  std::vector<SignalDecl> signals() const override;
  void outputs(double t, const Vector& x, Vector& y) const override;

  // ---- for the monitor, the runner and tests -------------------------------------------
  const PlanarDeploymentConfig& config() const { return config_; }
  control::DeploymentPhase phase() const { return phase_; }
  bool reel_locked() const { return !control::reel_free(phase_) || reel_stuck_; }
  /// Tension F_c in the current discrete mode (brake law when the reel pays out, constraint
  /// reaction when it is held) [N]. Keeps a memo of its last states (not thread-safe; one run
  /// per system at a time, as for the other members).
  double tension(double t, const Vector& x) const;
  /// Called by the monitor at every recorded sample (grid, events, end).
  void monitor_sample(double t, const Vector& x);
  /// The verdicts and final values of the run that just ended (the system keeps its state).
  PlanarDeploymentResult finish(const RunResult& run, const Vector& x_final) const;

  enum Event : std::size_t {
    kEventT1 = 0,
    kEventT2,
    kEventTEnd,
    kEventTensionMin,
    kEventSlack,
    kEventReelStall,
    kEventReelRelease,
    kEventHubContact,
    kEventCount
  };
  /// Index of each signal in outputs().
  enum Signal : std::size_t {
    kSigL = 0, kSigLDot, kSigTheta, kSigThetaT, kSigThetaDot, kSigThetaTDot, kSigTension, kSigThrust,
    kSigHubTorque, kSigPhase, kSigReelLocked, kSigMisalignment, kSigAngularMomentum, kSigKineticEnergy,
    kSigCount
  };

 private:
  models::TetherPlanarState unpack(const Vector& x) const;
  models::TetherPlanarInputs inputs(const models::TetherPlanarState& s, bool held) const;
  void note_violation(ConstraintVerdict& v, double t, double value, const std::string& detail);
  void check_mode_entry(double t, const Vector& x);

  /// tension() at the last states it was asked for, each with the discrete mode it was computed
  /// in. At each output time the loop's event check (all grid times of a step first), then the
  /// monitor and the table recorder ask for the same state, and with the reel locked each
  /// evaluation is a constraint solve (models::locked_reel_accelerations): the memo gives the
  /// same bits without it (issue 18 §5). A ring of kTensionMemoSize entries covers the grid
  /// times of one step (0.5 s table, steps of ~1.7 s on average).
  struct TensionMemo {
    control::DeploymentPhase phase = control::DeploymentPhase::Thrust;
    bool reel_stuck = false;
    bool valid = false;
    double x[6] = {};
    double tension_N = 0.0;
  };
  static constexpr std::size_t kTensionMemoSize = 8;
  double tension_uncached(const Vector& x) const;

  PlanarDeploymentConfig config_;
  // ---- the thrust angle's cos and sin, once per system (issue 18 §5; config_ is fixed)
  models::ThrustAngleTrig thrust_trig_;
  mutable TensionMemo tension_memo_[kTensionMemoSize];
  mutable std::size_t tension_memo_next_ = 0;
  control::DeploymentPhase phase_ = control::DeploymentPhase::Thrust;
  bool reel_stuck_ = false;
  bool failed_ = false;
  PlanarDeploymentResult result_;
  ConstraintVerdict tension_verdict_;
  ConstraintVerdict l_dot_verdict_;
};

/// Observer that feeds every recorded sample to PlanarDeploymentSystem::monitor_sample.
class PlanarDeploymentMonitor final : public Observer {
 public:
  explicit PlanarDeploymentMonitor(PlanarDeploymentSystem& system) : system_(system) {}
  void observe(double t, const Vector& x, OutputReason reason) override;

 private:
  PlanarDeploymentSystem& system_;
};

/// Default run options for a planar deployment: dopri5, rtol 1e-10, 0.5 s output grid, until
/// t_final (the designer uses stop_at_t_end with a large t_final).
RunOptions default_planar_run_options(double t_final_s);

/// Runs one deployment: builds the system, the monitor, simulates, returns the result.
/// `extra_observers` (recorders) see every sample too.
PlanarDeploymentResult run_planar_deployment(const PlanarDeploymentConfig& config, const RunOptions& options,
                                             const std::vector<Observer*>& extra_observers = {});
/// The same on a system the caller owns (a recorder that reads its outputs needs it).
PlanarDeploymentResult run_planar_deployment(PlanarDeploymentSystem& system, const RunOptions& options,
                                             const std::vector<Observer*>& extra_observers = {});

/// Observer that tabulates the nominal trajectory from every sample the loop reports (grid,
/// both sides of each event, end). Several events at one instant keep the first and the last
/// sample there, so a jump is two samples with equal times.
class NominalTrajectoryRecorder final : public Observer {
 public:
  explicit NominalTrajectoryRecorder(const PlanarDeploymentSystem& system) : system_(system) {}
  /// The same, with room for `expected_samples` (the table grows without reallocating up to there).
  NominalTrajectoryRecorder(const PlanarDeploymentSystem& system, std::size_t expected_samples) : system_(system) {
    samples_.reserve(expected_samples);
  }
  void observe(double t, const Vector& x, OutputReason reason) override;
  const std::vector<control::NominalTrajectorySample>& samples() const { return samples_; }
  /// Hands the table over (the recorder is empty afterwards).
  std::vector<control::NominalTrajectorySample> take_samples() { return std::move(samples_); }

 private:
  const PlanarDeploymentSystem& system_;
  std::vector<control::NominalTrajectorySample> samples_;
};

struct NominalRun {
  control::NominalTrajectory trajectory;
  PlanarDeploymentResult result;
};

/// Runs the planar program and returns its trajectory as a function of time (for the spatial
/// model's deployers and thrusters). `options.output_interval_s` sets the table spacing.
/// Throws std::runtime_error when the run fails or does not reach t_end: a nominal program
/// must be a completed one.
NominalRun build_nominal_trajectory(const PlanarDeploymentConfig& config, const RunOptions& options);

}  // namespace kosmodyn::sim
