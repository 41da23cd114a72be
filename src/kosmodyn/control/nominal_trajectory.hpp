#pragma once
// The nominal deployment trajectory as a function of time, tabulated from a planar run
// (sim::build_nominal_trajectory) and interpolated. This is what the spatial model's deployers
// follow (paper eq. (16): U = K_l (L - l) + K_v (L_dot - l_dot) with l, l_dot "from integrating
// (5)") and what decides when its thrusters fire.
//
// Interpolation: l is cubic Hermite with l_dot as its derivative (l is C^1 inside a phase, so
// the error is O(h^4) for sample spacing h); l_dot, the tension and the rates are linear.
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
  NominalTrajectoryPoint at(double t_s) const;
  double t_first_s() const { return samples_.front().t_s; }
  double t_last_s() const { return samples_.back().t_s; }
  const std::vector<NominalTrajectorySample>& samples() const { return samples_; }
  bool empty() const { return samples_.empty(); }

 private:
  std::vector<NominalTrajectorySample> samples_;
};

}  // namespace kosmodyn::control
