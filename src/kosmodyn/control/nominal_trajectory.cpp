#include "kosmodyn/control/nominal_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kosmodyn::control {

NominalTrajectory::NominalTrajectory(std::vector<NominalTrajectorySample> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) throw std::invalid_argument("nominal trajectory: need at least 2 samples, got " + std::to_string(samples_.size()));
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const auto& s = samples_[i];
    if (!std::isfinite(s.t_s) || !std::isfinite(s.l_m) || !std::isfinite(s.l_dot_mps) || !std::isfinite(s.tension_N) ||
        !std::isfinite(s.theta_dot_radps) || !std::isfinite(s.theta_t_dot_radps)) {
      throw std::invalid_argument("nominal trajectory: sample " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && s.t_s < samples_[i - 1].t_s) {
      throw std::invalid_argument("nominal trajectory: times must be non-decreasing (sample " + std::to_string(i) + ")");
    }
    if (i > 1 && s.t_s == samples_[i - 1].t_s && s.t_s == samples_[i - 2].t_s) {
      throw std::invalid_argument("nominal trajectory: more than two samples at t = " + std::to_string(s.t_s) + " s");
    }
  }
}

NominalTrajectoryPoint NominalTrajectory::at(double t) const {
  NominalTrajectoryPoint p;
  auto fill = [&p](const NominalTrajectorySample& s) {
    p.l_m = s.l_m;
    p.l_dot_mps = s.l_dot_mps;
    p.tension_N = s.tension_N;
    p.theta_dot_radps = s.theta_dot_radps;
    p.theta_t_dot_radps = s.theta_t_dot_radps;
    p.phase = s.phase;
    p.reel_locked = s.reel_locked;
  };
  if (samples_.empty()) throw std::logic_error("nominal trajectory: empty");
  if (t <= samples_.front().t_s) {
    fill(samples_.front());
  } else if (t >= samples_.back().t_s) {
    fill(samples_.back());
  } else {
    // First sample with time > t; the segment [i-1, i] has t0 <= t < t1 and t0 < t1, and at a
    // jump time this picks the sample after the jump (right-continuity).
    const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                     [](double v, const NominalTrajectorySample& s) { return v < s.t_s; });
    const NominalTrajectorySample& b = *it;
    const NominalTrajectorySample& a = *(it - 1);
    const double h = b.t_s - a.t_s;
    const double s = (t - a.t_s) / h;
    // Cubic Hermite basis for l with derivatives l_dot.
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    p.l_m = h00 * a.l_m + h10 * h * a.l_dot_mps + h01 * b.l_m + h11 * h * b.l_dot_mps;
    auto lin = [s](double x0, double x1) { return x0 + s * (x1 - x0); };
    p.l_dot_mps = lin(a.l_dot_mps, b.l_dot_mps);
    p.tension_N = lin(a.tension_N, b.tension_N);
    p.theta_dot_radps = lin(a.theta_dot_radps, b.theta_dot_radps);
    p.theta_t_dot_radps = lin(a.theta_t_dot_radps, b.theta_t_dot_radps);
    p.phase = a.phase;
    p.reel_locked = a.reel_locked;
  }
  p.thrust_on = thrust_on(p.phase);
  return p;
}

}  // namespace kosmodyn::control
