#pragma once
// Force/torque allocation over a set of on/off thrusters and its pulse-width modulation (book §3.1
// Fig. 3.1, §1.10 [E10.6], digest book_ch3_4 §1.1, F3, F26; issue 14 "a general force/torque
// allocation for any layout (least squares with non-negative thrusts)" and "a pulse-width-modulated
// mode as a second law"). Doc: docs/thrusters.md.
//
// The allocation: given the command c (torque, or torque and force, body axes) and the influence
// matrix B (models/actuators/thruster_layouts: column i = the torque (and force) per newton of
// thruster i about the centre of mass), find thrust levels f with 0 <= f_i <= P_i that
//   1. minimise the weighted error || W (B f - c) ||_2  (W = diag(row_weight)), and then,
//   2. among the f that reach that error (the minimiser B f* is unique: the projection of c onto
//      the convex attainable set {B f : 0 <= f <= P}), minimise the fuel sum_i w_i f_i
//      (w_i = fuel_weight, 1 by default: total thrust; 1/q_i: propellant mass flow times g).
// Stage 1 is a bounded-variable least-squares problem, solved by an active-set method (Lawson and
// Hanson's NNLS, "Solving Least Squares Problems" 1974 ch. 23, with upper bounds as in Stark and
// Parker's BVLS, 1995). Stage 2 is a linear programme, solved by a bounded-variable primal simplex
// (two phases, Bland's rule, so it cannot cycle). Both are written here by hand because Eigen 3.4
// (the Debian package the project builds on) has no NNLS/BVLS and no LP solver, and a dependency
// for a 6 x 32 problem is not worth it; both have iteration caps and say so when they hit them.
//
// A pure-couple layout (Fig. 3.1) has a closed form, the fast path allocate_pure_couples: per axis
// the pairs of the command's sign, at level |M|/L (clipped to P). On Fig. 3.1 it is the answer of
// both stages for the torque with zero force, whatever the centre of mass (each pair's couple does
// not depend on it; docs/thrusters.md derives the fuel bound 2 sum |M_i| / L_i it reaches).
//
// The PWM law (F26; digest book_ch1 §2.6 [E10.6], "a mean thrust below P0 is obtained in pulse
// mode"): over a control period T thruster i is on for t_i = f_i / P_i T, with the minimum impulse
// bit (on-times below t_min dropped or rounded up to t_min) and a maximum on-time; the part of the
// on-time that the minimum impulse bit removed or added can be carried to the next period, which
// keeps the mean impulse (docs/thrusters.md).
//
// No allocation in the per-call path: every vector and matrix here has a fixed maximum size
// (kMaxThrusters columns, 6 rows), so Eigen keeps them on the stack; a problem is built once per
// layout and centre of mass (make_allocation_problem and make_pure_couple_table are set-up calls
// and may allocate; allocate_thrusts, allocate_pure_couples, relay_pair_thrusts and pwm_on_times
// do not, tested). Arguments are checked; bad ones throw std::invalid_argument naming the argument.
#include <Eigen/Core>
#include <vector>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/actuators/thruster_layouts.hpp"

namespace kosmodyn::control {

using math::Vec3;

/// The most thrusters one allocation handles (fixed-size storage; 32 covers the book's 12 and the
/// 16-24 of usual redundant layouts).
inline constexpr int kMaxThrusters = 32;
using ThrustVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxThrusters, 1>;
using CommandVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
using InfluenceMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxThrusters>;

/// What the command holds.
enum class AllocationAxes {
  Torque,          ///< 3 rows: torque [N m]; the net force is left free
  TorqueAndForce,  ///< 6 rows: torque [N m], then force [N] (a zero force command: pure couples)
};

/// One layout about one centre of mass (build it again when the centre of mass moves).
struct AllocationProblem {
  AllocationAxes axes = AllocationAxes::Torque;
  InfluenceMatrix B;          ///< rows x n, per newton: torque rows [m], force rows [-]
  ThrustVector max_thrust_N;  ///< P_i > 0
  ThrustVector fuel_weight;   ///< w_i >= 0: the stage-2 cost per newton (default 1)
  CommandVector row_weight;   ///< > 0: W of the error norm (default 1: N m and N added as numbers)
};

/// B from the geometry (torque_influence / wrench_influence), P_i from thrust_N, weights 1.
/// At most kMaxThrusters thrusters.
AllocationProblem make_allocation_problem(const std::vector<models::actuators::ThrusterGeometry>& set,
                                          const Vec3& com_B, AllocationAxes axes);
/// Checks sizes, finiteness and signs; throws std::invalid_argument naming the field.
void validate_allocation_problem(const AllocationProblem& p);

/// What to do when a solver reaches its iteration cap (a sign of a degenerate problem or a bug,
/// never expected: the caps are several times the counts the tests see).
enum class IterationLimitPolicy {
  Throw,       ///< std::runtime_error naming the stage, the cap and the problem size
  ReturnBest,  ///< return the last iterate (always within bounds), iteration_limit_hit = true
};

struct AllocationOptions {
  int max_iterations = 0;           ///< per stage; 0: automatic, 10 (n + rows) + 50
  double attainable_tol = 1e-12;    ///< error <= tol * max(|W c|, s) counts as exact (s: the largest
                                    ///< |W column| * P, the torque scale of one thruster)
  bool minimise_fuel = true;        ///< run stage 2 (false: the stage-1 solution as it comes)
  IterationLimitPolicy on_iteration_limit = IterationLimitPolicy::Throw;
};

struct AllocationResult {
  ThrustVector thrust_N;       ///< f_i in [0, P_i]
  CommandVector achieved;      ///< B f (torque [N m] and, for TorqueAndForce, force [N])
  double error_norm = 0.0;     ///< || W (B f - c) ||
  bool exact = false;          ///< c is attainable (error within attainable_tol)
  bool fuel_minimised = false; ///< stage 2 ran and converged
  int ls_iterations = 0;       ///< stage-1 active-set changes
  int lp_iterations = 0;       ///< stage-2 simplex steps (both phases)
  bool iteration_limit_hit = false;
};

/// The allocation (stages 1 and 2 above). force_B_N must be zero for an AllocationAxes::Torque
/// problem (refused otherwise: a force it would ignore is a wiring mistake). NaN or infinite
/// commands are refused.
AllocationResult allocate_thrusts(const AllocationProblem& p, const Vec3& torque_B_Nm,
                                  const Vec3& force_B_N = Vec3::Zero(), const AllocationOptions& opt = {});

// ---- the two solvers, exposed for tests and for other bounded problems ---------------------------

struct BoundedSolveResult {
  ThrustVector x;            ///< 0 <= x <= upper
  int iterations = 0;
  bool converged = false;
  bool iteration_limit_hit = false;  ///< stopped by the cap (else: converged, or infeasible)
};
/// Stage 1: min || A x - b || over 0 <= x_i <= upper_i (active set; A is rows x n, rows <= 6).
BoundedSolveResult bounded_least_squares(const InfluenceMatrix& A, const CommandVector& b,
                                         const ThrustVector& upper, int max_iterations);
/// Stage 2: min cost . x over A x = b, 0 <= x <= upper (bounded two-phase simplex). converged is
/// false if phase 1 does not reach A x = b within feasibility_tol * (|b| + max|A_ij| upper_j).
BoundedSolveResult min_cost_exact(const InfluenceMatrix& A, const CommandVector& b, const ThrustVector& upper,
                                  const ThrustVector& cost, int max_iterations, double feasibility_tol = 1e-10);

// ---- the pure-couple fast path ---------------------------------------------------------------------

/// Checked pairs of a pure-couple layout (built once).
struct PureCoupleTable {
  int n_thrusters = 0;
  std::vector<models::actuators::CouplePair> pairs;
  std::vector<double> max_level_N;  ///< per pair: min(P_first, P_second)
};
/// Checks each pair against the geometry: a pure couple (net force <= 1e-9 P), torque
/// sign * P * arm along its axis (within 1e-9 relative, nothing about the other axes), each
/// thruster in at most one pair, indices in range. Throws std::invalid_argument otherwise.
PureCoupleTable make_pure_couple_table(const std::vector<models::actuators::ThrusterGeometry>& set,
                                       const std::vector<models::actuators::CouplePair>& pairs);
/// Per axis the pairs of the command's sign, each filled in table order up to its max level
/// (|M| / L per pair); thrusters of other pairs stay off. exact says whether |M_axis| was reached
/// on all three axes; achieved is the torque (3 rows; the pairs' net force is 0). fuel_minimised is
/// false: no stage 2 ran (on Fig. 3.1 the result is nevertheless the minimum-fuel zero-force one).
/// No allocation.
AllocationResult allocate_pure_couples(const PureCoupleTable& table, const Vec3& torque_B_Nm);

/// The three-axis relay with the pairs (book §3.2-3.4, A1: per axis a three-position relay, -1, 0
/// or +1): every pair of the relay's sign on its axis fully on (both thrusters at the pair's max
/// level), the others off. relay_state entries must be -1, 0 or +1. No allocation.
ThrustVector relay_pair_thrusts(const PureCoupleTable& table, const Eigen::Vector3i& relay_state);

// ---- pulse-width modulation (F26) -------------------------------------------------------------------

enum class MinimumImpulseRule {
  Drop,     ///< an on-time in (0, t_min) becomes 0
  RoundUp,  ///< an on-time in (0, t_min) becomes t_min
};

struct PwmParams {
  double period_s = 0.1;       ///< T > 0: the control period
  double min_on_time_s = 0.0;  ///< t_min >= 0: the minimum impulse bit P t_min (book [E10.6])
  double max_on_time_s = 0.0;  ///< t_min <= t_max <= T; 0 means T
  MinimumImpulseRule rule = MinimumImpulseRule::Drop;
  bool carry_remainder = true; ///< carry what the minimum impulse rule removed/added to the next period
};

/// The caller-owned carry between periods: per thruster the on-time (at full thrust) still owed
/// (> 0) or delivered in advance (< 0) [s]. Start with zeros of the thruster count.
struct PwmCarry {
  ThrustVector owed_on_time_s;
};
PwmCarry pwm_initial_carry(int n_thrusters);

struct PwmOutput {
  ThrustVector on_time_s;       ///< t_i in {0} U [t_min, t_max], from the start of the period
  ThrustVector impulse_Ns;      ///< P_i t_i
  PwmCarry carry;               ///< to pass to the next period
  ThrustVector lost_on_time_s;  ///< demand above t_max, not carried (saturation, no wind-up)
};

/// One period: demanded d_i = f_i / P_i T + owed_i; s_i = min(d_i, t_max) (the excess is lost);
/// t_i = the minimum impulse rule applied to s_i (s_i <= 1e-12 T counts as 0); owed_i' = s_i - t_i
/// if carry_remainder, else 0. Requires 0 <= f_i <= P_i (f from an allocation).
PwmOutput pwm_on_times(const PwmParams& params, const ThrustVector& thrust_N, const ThrustVector& max_thrust_N,
                       const PwmCarry& carry);

}  // namespace kosmodyn::control
