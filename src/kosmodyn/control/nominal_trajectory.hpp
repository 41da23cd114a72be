#pragma once
// The nominal deployment trajectory as a function of time, tabulated from a planar run
// (sim::build_nominal_trajectory) and interpolated. This is what the spatial model's deployers
// follow (paper eq. (16): U = K_l (L - l) + K_v (L_dot - l_dot) with l, l_dot "from integrating
// (5)") and what decides when its thrusters fire.
//
// Interpolation, inside each run of samples between jumps: l_dot, the tension and the rates are
// natural cubic splines (C^2), and l is the quintic Hermite interpolant of l, l_dot and the
// spline's l_ddot (C^2, its derivative agrees with l_dot at the samples). C^2 matters: the
// deployers feed these into the reel's acceleration, and a kink at every sample (linear
// interpolation) cuts an integrator's steps to the sample spacing's error scale.
// A jump (phase change, reel arrest at t2) is stored as two samples with the same time; the
// trajectory is right-continuous there (at(t_jump) gives the value after the jump).
// Outside [t_first, t_last] the end samples are held.
#include <vector>

#include "kosmodyn/control/nominal_program.hpp"

namespace kosmodyn::control {

struct NominalTrajectorySample {
  double t_s = 0.0;
  double l_m = 0.0;
  double l_dot_mps = 0.0;
  double tension_N = 0.0;          ///< F_c of each tether (brake force, or reaction when locked)
  double theta_dot_radps = 0.0;    ///< hub rate
  double theta_t_dot_radps = 0.0;  ///< tether rate
  DeploymentPhase phase = DeploymentPhase::Thrust;
  bool reel_locked = false;
};

struct NominalTrajectoryPoint {
  double l_m = 0.0;
  double l_dot_mps = 0.0;
  double tension_N = 0.0;
  double theta_dot_radps = 0.0;
  double theta_t_dot_radps = 0.0;
  DeploymentPhase phase = DeploymentPhase::Thrust;
  bool thrust_on = false;
  bool reel_locked = false;
};

class NominalTrajectory {
 public:
  NominalTrajectory() = default;
  /// Throws std::invalid_argument unless there are >= 2 samples with non-decreasing times (at
  /// most two samples at one time) and finite values.
  explicit NominalTrajectory(std::vector<NominalTrajectorySample> samples);

  /// The nominal values at time t (no allocation; binary search).
  NominalTrajectoryPoint at(double t_s) const { return at(t_s, nullptr); }
  /// The same, starting the search at *segment_hint (the caller's, updated): an integrator
  /// asks for nearby times, so the segment is usually the last one or the next.
  NominalTrajectoryPoint at(double t_s, std::size_t* segment_hint) const;
  double t_first_s() const { return samples_.front().t_s; }
  double t_last_s() const { return samples_.back().t_s; }
  const std::vector<NominalTrajectorySample>& samples() const { return samples_; }
  bool empty() const { return samples_.empty(); }

 private:
  void fit_run(std::size_t begin, std::size_t end);
  std::vector<NominalTrajectorySample> samples_;
  /// Spline second derivatives at each sample (l_dot, tension, theta_dot, theta_t_dot) and the
  /// spline's l_ddot at each sample, computed once per run of samples.
  struct Curvature {
    double l_dot = 0, tension = 0, theta_dot = 0, theta_t_dot = 0, l_ddot = 0;
  };
  std::vector<Curvature> curvature_;
};

}  // namespace kosmodyn::control
