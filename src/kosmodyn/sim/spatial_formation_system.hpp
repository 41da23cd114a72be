#pragma once
// The spatial tethered formation as one HybridSystem (paper eq. (12)-(25); docs/tether_spatial.md).
//
// Continuous state: models/tether_spatial.hpp (SpatialLayout). Discrete state, changed only at
// located events (never by an `if` on the continuous state inside the right-hand side):
//   * tether k taut/slack        event "tetherK.slack" g = d - L (taut) / "tetherK.taut" g = L - d
//   * reel k paying/stopped/held event "reelK.stop" g = L_dot (paying: brake-only stop, paper §4),
//                                "reelK.release" g = U - T (stopped: tension exceeds the brake)
//                                A slack tether also stops its reel (paper §4: T <= 0 stops it).
//   * thrust on/off              time events t1, t2, t_end of the nominal schedule (eq. (9));
//                                at t2 the reels are held for good when the law says so (§10.2)
//   * "tetherK.wraps_hub" g = cos(angle to the hub surface normal) - cos(stop angle): stops the
//                                run when a tether leans onto the hub surface (90 deg from the
//                                outward normal at its attachment), at any length (the straight
//                                tether would pass through the hub: outside the model)
//   * "satK.touches_hub" g = the gap between a rigid satellite's body and the hub, both spheres
//                                (models::hub_body_gap_m): stops the run at the collision
//   * "satI.touches_satJ" g = the gap between two rigid satellites' bodies (spheres of r_k,
//                                models::satellite_body_gap_m): stops the run at the collision
//   A tether reaching d = L while its paying reel overruns the satellite: the reel stops (paper
//   §4) and the tether stays taut at zero tension if the satellite still moves out (d' > L' = 0);
//   it is slack only when the gap then opens (docs/tether_spatial.md, "Mode logic").
//   The attitudes are quaternions read as C(q / |q|) (models::load_attitude), so there is no
//   re-orthonormalisation event (the DCMs of (18) needed one, paper §5, ref. [27]; issue 18 §5).
// Every event function is declared with a Falling crossing.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kosmodyn/control/deployer_law.hpp"
#include "kosmodyn/models/separation.hpp"
#include "kosmodyn/models/tether_spatial.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"
#include "kosmodyn/sim/tether_stage.hpp"

namespace kosmodyn::sim {

/// Everything needed to build the initial state: the orbit, the assembly before separation and
/// the separation springs (paper §1, §6, §7; digest §10.8-§10.13).
struct SpatialInitialConditions {
  // Circular orbit of the system CM (paper §7: H = 500 km). Inclination, RAAN and argument of
  // latitude are not given by the paper (digest §10.13); defaults: equatorial, u = 0.
  double earth_radius_m = 6378137.0;  ///< WGS-84 equatorial radius
  double altitude_m = 500e3;          ///< paper Table 2
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double arg_latitude_rad = 0.0;
  bool orbit = true;  ///< false: the system CM at rest at the origin (gravity must be off)
  /// Assembly angular velocity omega_0 in hub axes (paper §7: (0.05, -0.05, 0.1) for Fig. 5).
  math::Vec3 w0_B = math::Vec3(0.0, 0.0, 0.1);
  /// The hub's nominal frame: z along the orbit normal, x radial (digest §10.13). An extra
  /// rotation of the hub (and the whole assembly) away from it, as C_B_Bnominal.
  math::Mat3 hub_attitude_offset = math::Mat3::Identity();
  /// Per satellite: nominal tether direction in hub axes (unit; from the hub's geometric centre),
  /// initial gap l0 between the attachments (digest §10.1), separation velocity V_rk in hub axes.
  std::vector<math::Vec3> tether_dir_B;
  std::vector<double> l0_m;
  std::vector<math::Vec3> V_r_B;
  /// How the tethers and reels start (docs/tether_spatial.md, "Initial tether and reel state";
  /// issue 18 §1). In every case the reel starts at the tether's own opening rate, L'(0) = d'(0).
  ///  * Preloaded: each tether stretched to the pre-tension T0 (`initial_tension_N`, default the
  ///    nominal program's F_c(0) = 0.42 N for Table 1), L(0) = d(0) / (1 + T0/C). With the literal
  ///    law (16) (U(0) ~ 0) the 0.2 kg reel is then far from its equilibrium: T0 - U = m_in L''
  ///    accelerates it at ~2 m/s^2 away from the satellite (stick-slip).
  ///  * ReelEquilibrium: T0 chosen so that the stretch d - L stays constant at t = 0+: the reel's
  ///    acceleration (15), (T0 - U(T0)) / m_in, equals the opening acceleration d''(T0) of the
  ///    tether, both evaluated from the right-hand side (the relation is linear in T0, solved by
  ///    secant steps per tether; a negative root is taken as 0). Table 1, literal law: T0 =
  ///    0.013881 N; feed-forward: 0.43190 N.
  ///  * Paper: the paper's initial conditions of (5), l(0) = l0 and l'(0) = V_r, read as the
  ///    reel's: L(0) = l0 = d(0) (unstretched, T0 = 0) and L'(0) = d'(0) = V_r.
  enum class TetherStart { Preloaded, ReelEquilibrium, Paper };
  TetherStart tether_start = TetherStart::Preloaded;
  /// Initial pre-tension [N] of each tether when Preloaded (L(0) = d(0) / (1 + T0/C)), default:
  /// the nominal program's tension at t = 0. NaN: use the nominal value.
  double initial_tension_N = std::numeric_limits<double>::quiet_NaN();
};

/// Success criteria of a deployment (the Monte Carlo verdict; docs/tether_spatial.md).
struct SuccessCriteria {
  double length_tol_rel = 0.02;      ///< |L - l_end| / l_end at the end
  /// |d_dot| at the end. The thrust cut-off at t_end leaves a radial elastic oscillation of
  /// ~0.1 m/s (0.2 m amplitude at 1 km); 0.5 m/s separates that from a tether still deploying.
  double speed_tol_mps = 0.5;
  double spin_tol_rel = 0.10;        ///< |Omega_z - omega_end| / omega_end at the end
  /// Satellite spacing error about the system CM at the end (10 deg). The gravity gradient
  /// alone perturbs the undisturbed case by ~5 deg at 500 km (docs/tether_spatial.md).
  double symmetry_tol_rad = 0.1745;
  /// Angle between a tether and the hub surface normal at its attachment above which the tether
  /// touches the hub (90 deg: it lies on the surface). Not alpha_ck of eq. (21), which is
  /// measured from the CM and is 0.082 rad off for the Fig. 5 CM offset.
  double alpha_c_max_rad = 1.5707963267948966;
};

struct SpatialSystemOptions {
  /// Stop the run when the angle between a tether and the hub surface normal at its attachment
  /// (models::hub_surface_angle) reaches this: 90 deg, the tether touches the hub, at any length
  /// (a short chord past 90 deg means the satellite's attachment point is inside the hub). <= 0:
  /// never stop.
  double stop_alpha_c_rad = 1.5707963267948966;
};

class SpatialFormationSystem final : public HybridSystem {
 public:
  /// deployers: one per satellite, or one for all. Throws std::invalid_argument for an invalid
  /// model, an empty nominal program, or a size mismatch.
  /// The program is shared, not copied: every run of a Monte Carlo campaign tracks the same one
  /// (a copy per run cost 0.8 ms of page faults and copying, docs/benchmarks.md).
  SpatialFormationSystem(models::SpatialFormationModel model, std::shared_ptr<const control::NominalProgram> program,
                         std::vector<control::DeployerLawParams> deployers, SpatialSystemOptions options = {});
  SpatialFormationSystem(models::SpatialFormationModel model, control::NominalProgram program,
                         std::vector<control::DeployerLawParams> deployers, SpatialSystemOptions options = {})
      : SpatialFormationSystem(std::move(model), std::make_shared<const control::NominalProgram>(std::move(program)),
                               std::move(deployers), options) {}

  /// Initial state after separation, and the initial discrete state (all taut, paying, thrust
  /// per schedule). Also returns the separation details.
  Vector initial_state(const SpatialInitialConditions& ic, models::SeparationResult* separation = nullptr);
  /// Tether k's pre-tension at the last initial_state (C (d - L) / L at t = 0) [N].
  double initial_tension_N(std::size_t k) const { return k < initial_tension_.size() ? initial_tension_[k] : 0.0; }
  /// Opening acceleration d'' of tether k and its reel's acceleration L'' at (t, x) (the
  /// right-hand side; d'' by a central difference of d' along the flow, step 1e-5 s).
  std::pair<double, double> stretch_accelerations(double t, const Vector& x, std::size_t k) const;

  // HybridSystem
  std::size_t state_size() const override { return layout_.size; }
  std::string state_name(std::size_t i) const override;
  void absolute_tolerance_scale(Vector& scale) const override;
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override;
  /// The stiff part for imex-ark (sim/tether_stage.hpp): per satellite r_SH, v_SH, L, L_dot, and
  /// every rigid body's quaternion (its kinematics; the tethers' attachment points move with it).
  std::vector<std::size_t> implicit_components() const override;
  bool implicit_part_active() const override;
  RhsStatus split_derivatives(double t, const Vector& x, Vector& f, Vector& f_I) const override;
  RhsStatus solve_implicit(double t, double gamma, const Vector& a, Vector& z) const override;
  bool filter_implicit_error(double t, double gamma, const Vector& x, Vector& err) const override;
  // ---- tether stage residual contract (issue 18 §5)
  /// A check for tests (off by default: it costs a right-hand side per stage solve). After every
  /// accepted solve_implicit: each tether's residual evaluated afresh at the returned solution
  /// (tether_stage_residual, the solver's contract <= 1e-12), and the stage equation's residual
  /// z - a - gamma f_I(t, z) in each tether's rows through split_derivatives (the right-hand side
  /// itself), relative to 1 + max |z| of each row block (r, v, L, L_dot). Largest over the run.
  struct StageResidualCheck {
    bool enabled = false;
    std::size_t solves = 0;
    double max_relative_residual = 0.0;      ///< tether_stage_residual
    double max_rhs_relative_residual = 0.0;  ///< through split_derivatives
  };
  void enable_stage_residual_check() { residual_check_ = StageResidualCheck{true, 0, 0.0, 0.0}; }
  const StageResidualCheck& stage_residual_check() const { return residual_check_; }
  std::size_t event_count() const override;
  EventDecl event_decl(std::size_t i) const override;
  void event_functions(double t, const Vector& x, Vector& g) const override;
  EventOutcome handle_event(std::size_t i, double t, Vector& x) override;
  std::vector<SignalDecl> signals() const override;
  void outputs(double t, const Vector& x, Vector& y) const override;
  bool has_invariants() const override { return true; }
  double energy(double t, const Vector& x) const override;
  Eigen::Vector3d angular_momentum_I(double t, const Vector& x) const override;

  const models::SpatialFormationModel& model() const { return model_; }
  const models::SpatialLayout& layout() const { return layout_; }
  const models::SpatialModes& modes() const { return modes_; }
  void set_modes(const models::SpatialModes& m) { modes_ = m; }
  const control::NominalProgram& program() const { return *program_; }
  /// Brake forces U_k the deployers would command at (t, x) (the flight-software side).
  void brake_forces(double t, const Vector& x, std::vector<double>& U) const;

  // Geometry helpers for observers and verdicts.
  /// Satellite CMs relative to the system CM, OXYZ.
  std::vector<math::Vec3> satellites_about_cm(const Vector& x) const;
  /// Largest error of the angular spacing of the satellites about the system CM, projected
  /// onto the plane normal to the formation spin axis (2 pi / N nominal) [rad].
  double symmetry_error_rad(const Vector& x) const;
  /// Recorded quantities for satellite k (updates an internal workspace; not thread-safe).
  struct TetherState {
    double L, L_dot, d, d_dot, tension, alpha_sat, alpha_hub;
    double alpha_surface;  ///< angle to the hub surface normal (models::hub_surface_angle)
  };
  TetherState tether_state(const Vector& x, std::size_t k) const;
  // ---- every tether at once (issue 18 §5): one kinematics evaluation for all k, not one per k
  /// out[k] = tether_state(x, k) for every satellite k (out is resized; no allocation once sized).
  void tether_states(const Vector& x, std::vector<TetherState>& out) const;
  /// Axes of the initial orbital plane (x radial, y along-track at t0), OXYZ: the non-rotating
  /// frame of the satellites' trajectories about the system CM (paper Fig. 5d).
  const math::Vec3& plane_x_I() const { return plane_x_I_; }
  const math::Vec3& plane_y_I() const { return plane_y_I_; }

 private:
  std::size_t n_sat() const { return model_.satellites.size(); }
  /// tether_state's part after the kinematics (ws_ already filled for x; issue 18 §5).
  TetherState tether_state_from_kinematics(const Vector& x, std::size_t k) const;
  /// Tether k's stage problem with its known part read from x (the a of the stage, or the
  /// point the error filter linearises at) and the attitudes given (C_sat unused for a point mass).
  TetherStageProblem tether_stage_problem(std::size_t k, const double* x, const math::Mat3& C_hub_BI,
                                          const math::Mat3& C_sat_BI, double gamma) const;
  void time_events(double& t1, double& t2, double& tend) const;

  models::SpatialFormationModel model_;
  std::shared_ptr<const control::NominalProgram> program_;  // never null
  std::vector<control::DeployerLawParams> deployers_;
  SpatialSystemOptions options_;
  models::SpatialLayout layout_;
  models::SpatialModes modes_;
  std::vector<std::size_t> rigid_q_offsets_;    // attitude quaternions: hub first, then rigid satellites
  std::vector<std::size_t> rigid_w_offsets_;    // their rates, same order
  std::vector<std::size_t> rigid_index_;        // satellite k -> its entry above (rigid only)
  mutable std::vector<math::Quat> quat_stage_;  // solve_implicit's attitudes
  mutable std::size_t program_hint_ = 0;        // the nominal program's last segment
  std::vector<double> initial_tension_;  // per tether, at the last initial_state
  // The finite brake at t2 (DeployerLawParams::lock_time_s): per reel, ramping from t2 on, the
  // speed at t2 and the tension fed forward; the brake law is then a rate loop on the ramp.
  struct LockRamp {
    bool active = false;
    double v2 = 0.0, T2 = 0.0;
  };
  std::vector<LockRamp> ramp_;
  std::vector<control::DeployerLawParams> lock_law_;  // per reel: the ramp's rate loop
  /// The law and nominal sample reel k's brake uses at t (the ramp's while it is active).
  const control::DeployerLawParams& law_at(std::size_t k, double t, const control::NominalSample& nom,
                                          control::NominalSample& out) const;
  std::vector<std::pair<std::size_t, std::size_t>> body_pairs_;  // rigid satellites with a size, i < j
  math::Vec3 plane_x_I_ = math::Vec3::UnitX(), plane_y_I_ = math::Vec3::UnitY();  // orbital plane at t0
  // Preallocated workspace (one system per thread).
  mutable models::SpatialWorkspace ws_;
  mutable std::vector<double> brake_;
  mutable std::vector<TetherStageSolution> stage_;  // solve_implicit's per-tether results
  // ---- tether stage residual contract (issue 18 §5)
  void check_stage_residual(double t, double gamma, const Vector& a, const Vector& z) const;
  mutable StageResidualCheck residual_check_;
  // ---- the per-row workspace of outputs and symmetry_error_rad (issue 18 §5): sized at the first
  // row, so a row allocates nothing after it (SpatialOutputsNoAllocation, tests/spatial)
  void satellites_about_cm_into(const Vector& x, std::vector<math::Vec3>& rho) const;
  mutable Vector outputs_xdot_;                  // outputs: the right-hand side (ws_ filled as a side effect)
  mutable std::vector<math::Vec3> outputs_rho_;  // outputs: satellites about the system CM
  mutable std::vector<math::Vec3> symmetry_rho_; // symmetry_error_rad: the same, its own copy
  mutable std::vector<double> symmetry_angle_;   // symmetry_error_rad: the projections' angles
};

/// What one deployment run achieved (a Monte Carlo summary row, docs/montecarlo.md).
struct SpatialRunSummary {
  bool success = false;
  std::string reason;                  ///< why not, or "ok" (with the names, times and numbers)
  /// The reason's kind, the same for every run that failed the same way ("ok", "tether touches
  /// the hub", "satellite collides with the hub", ...): what a campaign counts (by_reason).
  std::string reason_class;
  double final_length_error_m = 0;     ///< max_k |L_k - l_end| at the end
  double final_speed_error_mps = 0;    ///< max_k |d_dot_k| at the end
  double max_tracking_error_m = 0;     ///< max over t <= t2 and k of |L_k - l(t)|
  double max_alpha_sat_rad = 0;        ///< max alpha_k (rigid satellites), eq. (21)
  double max_alpha_hub_rad = 0;        ///< max alpha_ck, eq. (21), at every length
  double max_alpha_surface_rad = 0;    ///< max angle to the hub surface normal (contact at 90 deg)
  double final_alpha_sat_rad = 0;      ///< max_k alpha_k at the end
  double min_tension_N = 0;            ///< over the recorded samples after t = 1 s
  /// Smallest tension after the reels lock at t2 (all tethers), located between output samples
  /// by the parabola through the three samples around the smallest one (the undamped elastic
  /// oscillation after the arrest; docs/tether_spatial.md, "The lock at t2"), and when, after t2
  /// (both 0 if the run ends before t2).
  double min_tension_after_lock_N = 0;
  double min_tension_after_lock_dt_s = 0;
  /// Formation spin rate at the end about the formation's angular momentum (the criterion):
  /// Omega . H_hat, Omega = H_sat / sum m rho^2 (models::formation_spin_rate_I), H the system's
  /// angular momentum about its CM (models::angular_momentum_cm_I). Until issue 18 this key was
  /// the orbit-normal component, now final_spin_rate_normal_radps.
  double final_spin_rate_radps = 0;
  double final_spin_rate_normal_radps = 0;  ///< Omega . (orbit normal) at the end
  double final_spin_axis_tilt_rad = 0;      ///< angle between H and the orbit normal at the end
  double final_spin_error_rel = 0;     ///< |Omega . H_hat - omega_end| / omega_end
  double max_symmetry_error_rad = 0;
  double final_symmetry_error_rad = 0;
  long slack_events = 0;               ///< taut -> slack transitions, all tethers
  double t_end_s = 0;
};

/// Observer that tracks the summary quantities on the output grid and at every event, and
/// gives the verdict against SuccessCriteria at the end.
class SpatialRunMonitor final : public Observer {
 public:
  SpatialRunMonitor(const SpatialFormationSystem& system, SuccessCriteria criteria);
  void observe(double t, const Vector& x, OutputReason reason) override;
  /// Summary after the run (uses the last observed state and the result's failure, if any).
  SpatialRunSummary summary(const RunResult& result) const;
  void reset();

 private:
  const SpatialFormationSystem* sys_;
  SuccessCriteria criteria_;
  SpatialRunSummary s_;
  Vector x_last_;
  std::vector<std::uint8_t> taut_last_;  // modes seen at the previous observation
  std::vector<SpatialFormationSystem::TetherState> tethers_;  // observe's buffer (no allocation per sample)
  struct TensionSample { double t, T; bool taut; };
  std::vector<std::array<TensionSample, 2>> lock_samples_;  // per tether: the two previous samples after t2
  std::vector<int> lock_count_;
  void track_lock_minimum(std::size_t k, double t, double T, bool taut);
  double t_last_ = 0;
  bool any_ = false;
};

}  // namespace kosmodyn::sim
