#pragma once
// Tether deployer control for the spatial formation model (paper eq. (15)-(16)) and the
// nominal-program input that the deployers track.
//
// The nominal program is produced by part 1 (the planar model, the "tether" module). The
// spatial model only needs it as a table of the nominal tether length l(t), rate l_dot(t) and
// tension (the planar brake force F_c, paper eq. (10)), plus the thrust schedule (9). That is
// NominalProgram below: a small, self-contained interface, fed either from the planar
// integration or from the closed form of the aligned motion (aligned_nominal_program).
#include <cstddef>
#include <string>
#include <vector>

#include "kosmodyn/control/nominal_trajectory.hpp"

namespace kosmodyn::control {

/// One instant of the nominal program (per tether; the nominal motion is symmetric).
struct NominalSample {
  double l_m = 0.0;        ///< nominal tether length l
  double l_dot_mps = 0.0;  ///< nominal deployment rate l_dot
  double tension_N = 0.0;  ///< nominal tension = planar brake force F_c (paper eq. (10))
};

/// Thrust schedule of the nominal program, paper eq. (9): on for t < t1, off on [t1, t2],
/// on on (t2, t_end), off afterwards. The reels are held from t2 on (digest §10.2).
struct ThrustSchedule {
  double t1_s = 0.0;
  double t2_s = 0.0;
  double t_end_s = 0.0;
  bool on(double t_s) const { return t_s < t1_s || (t_s > t2_s && t_s < t_end_s); }
};

/// Tabulated nominal program on a uniform time grid t_k = t0 + k dt. Length is interpolated
/// by cubic Hermite (with l_dot as its slope, so l and l_dot stay consistent), rate and tension
/// linearly. Outside the table the end values are held (l_dot = 0 after the program ends only if
/// the table says so). Lookup is O(1) and allocation-free (safe inside a right-hand side).
class NominalProgram {
 public:
  NominalProgram() = default;
  /// Throws std::invalid_argument unless dt > 0, all columns have the same size >= 2, and all
  /// values are finite.
  NominalProgram(double t0_s, double dt_s, std::vector<double> l_m, std::vector<double> l_dot_mps,
                 std::vector<double> tension_N, std::vector<double> spin_rate_radps,
                 ThrustSchedule schedule, std::string source);
  /// The program of a planar run (sim::build_nominal_trajectory), evaluated directly: at() and
  /// spin_rate() call NominalTrajectory::at (binary search, allocation-free), so the jumps of the
  /// planar run (l_dot -> 0 at the reel arrest t2) stay exact instead of being smeared over a
  /// table cell. spin_rate() is the planar tether rate theta_t dot. Throws
  /// std::invalid_argument for an empty trajectory or a schedule with t1 <= t2 <= t_end violated.
  NominalProgram(NominalTrajectory trajectory, ThrustSchedule schedule, std::string source);

  NominalSample at(double t_s) const { return at(t_s, nullptr); }
  /// The same with the caller's search hint (NominalTrajectory::at).
  NominalSample at(double t_s, std::size_t* segment_hint) const;
  /// Nominal formation spin rate (planar theta_t dot), for reports.
  double spin_rate(double t_s) const;
  const ThrustSchedule& schedule() const { return schedule_; }
  double t0_s() const { return trajectory_.empty() ? t0_ : trajectory_.t_first_s(); }
  double t_last_s() const {
    return trajectory_.empty() ? t0_ + dt_ * static_cast<double>(l_.size() - 1) : trajectory_.t_last_s();
  }
  /// Number of samples (table rows, or samples of the planar trajectory).
  std::size_t size() const { return trajectory_.empty() ? l_.size() : trajectory_.samples().size(); }
  bool empty() const { return l_.empty() && trajectory_.empty(); }
  /// Where the table came from ("aligned closed form", "planar model ..."), for the manifest.
  const std::string& source() const { return source_; }

 private:
  double t0_ = 0.0, dt_ = 1.0;
  std::vector<double> l_, l_dot_, tension_, spin_;
  NominalTrajectory trajectory_;  ///< non-empty: evaluated instead of the uniform table
  ThrustSchedule schedule_;
  std::string source_;
};

/// Parameters of the aligned closed form (paper Table 1 symbols).
struct AlignedProgramParams {
  int satellites = 3;              ///< N (the paper: 3)
  double hub_inertia_kgm2 = 320;   ///< J, paper Table 1
  double satellite_mass_kg = 20;   ///< m, paper Table 1
  double hub_radius_m = 2;         ///< r, paper Table 1
  double thrust_N = 2;             ///< F_0, paper Table 1
  double thrust_angle_rad = 1.0471975511965976;  ///< phi = pi/3, paper Table 1
  double brake_gain_kgps = 0.202;  ///< k_v, paper Table 1
  double separation_speed_mps = 0.1;  ///< V_r, paper Table 1
  double spin_rate0_radps = 0.1;   ///< omega_0, paper Table 1
  double spin_rate_end_radps = 0.1;  ///< omega_end, paper Table 1
  double l0_m = 0.01;              ///< l_0: not given by the paper (digest §10.1)
  double t1_s = 200;               ///< tau_1 / omega_0, paper Table 1
  double t2_s = 600;               ///< tau_2 / omega_0, paper Table 1
  double dt_s = 0.5;               ///< table spacing
  double t_final_s = 3000;         ///< table end (> t_end); <= 0: t_end + 10 dt
};

/// The nominal program of part 1 in the limit of perfect hub alignment (theta == theta_t, which
/// the hub torque (11) with k_theta = -100 enforces to ~4e-8 rad/s, digest §10.4). Then (digest
/// §11) the brake law (10) cancels the centrifugal term exactly and per tether
///   l'' = F cos(phi)/m - (k_v/m) l'            (arcs 1 and 2, F = F_0 or 0)
/// which integrates in closed form; the spin follows from the angular momentum about the centre,
///   H = (J + N m (l + r)^2) w,   H' = N F sin(phi) (l + r),
/// also in closed form (the integral of l is analytic). Arc 3 (reel held at l(t2)) spins up
/// linearly in H until w = omega_end, which defines t_end (digest §10.4). The nominal tension is
/// F_c = m (l + r) w^2 + k_v l' on arcs 1-2 (eq. (10) with theta' = theta_t' = w) and
/// m (l + r) w^2 + F cos(phi) with the reel held (the locked-reel reaction, digest §11).
/// Throws std::invalid_argument for non-physical parameters or if omega_end is not reached.
NominalProgram aligned_nominal_program(const AlignedProgramParams& p);

// ---- deployer brake law (paper eq. (16)) ------------------------------------------------------

/// Which form of the brake law (16) a deployer uses (docs/tether_spatial.md compares them).
enum class BrakeLawForm {
  /// U = K_l (L - l) + K_v (L' - l'), exactly as printed (paper eq. (16)).
  Literal,
  /// U = F_c,nom(t) + K_l (L - l) + K_v (L' - l'): the nominal tension fed forward
  /// (YES2 practice, digest §10.6). The default.
  NominalTensionFeedForward,
};

struct DeployerLawParams {
  double K_l_Npm = 0.2;    ///< paper Table 2 (kg/s^2)
  double K_v_Nspm = 7.8;   ///< paper Table 2 (kg/s)
  BrakeLawForm form = BrakeLawForm::NominalTensionFeedForward;
  /// Hold (lock) the reel from t2 on, as the planar program does (digest §10.2); with false the
  /// literal paper rule applies after t2 too and the reel pays out under the spin-up tension.
  bool hold_after_t2 = true;
  double min_brake_N = 0.0;  ///< a brake only brakes: U >= this (>= 0)
  /// A stopped reel releases when the tension exceeds the commanded brake force by this
  /// margin. Without it a brake commanding U = 0 would sit exactly on its release threshold
  /// (g = U - T = 0) from the moment the tether becomes taut, and the crossing could not be
  /// located. 1 mN is 0.3 % of the smallest nominal tension (0.3 N, digest §10.6).
  double release_margin_N = 1e-3;
  /// The lock at t2 (hold_after_t2) as a finite brake (issue 18 §3): > 0, the brake ramps the
  /// reel's speed down linearly from L'(t2) to zero over this time (a rate loop of gain
  /// lock_gain_Nspm tracking the ramp, the tension at t2 fed forward), then holds it; 0: the reel
  /// stops at t2 at once (digest §10.2). docs/tether_spatial.md, "The lock at t2".
  double lock_time_s = 0.0;
  double lock_gain_Nspm = 1e4;  ///< the ramp's tracking error is (T - T(t2)) / gain: 0.3 mm/s per 3 N
};

/// Brake force U >= min_brake_N of a brake-only deployer (paper eq. (16), the paper's
/// "deployers only brake", §4). L, L_dot: the reel's unstretched length and rate.
double deployer_brake_force(const DeployerLawParams& law, double L_m, double L_dot_mps, const NominalSample& nominal);

/// The brake force with its partial derivatives in L and L_dot (for an implicit integrator):
/// K_l and K_v where the law is active, zero where U is held at min_brake_N.
struct BrakeForceSlopes {
  double U_N = 0.0;
  double dU_dL_Npm = 0.0;
  double dU_dLdot_Nspm = 0.0;
};
BrakeForceSlopes deployer_brake_force_slopes(const DeployerLawParams& law, double L_m, double L_dot_mps,
                                             const NominalSample& nominal);

const char* to_string(BrakeLawForm f);
/// Throws std::invalid_argument naming the accepted values.
BrakeLawForm brake_law_form_from_string(const std::string& s);

}  // namespace kosmodyn::control
