#include "kosmodyn/control/nominal_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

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
  curvature_.assign(samples_.size(), Curvature{});
  // Runs of strictly increasing times; a repeated time (a jump) starts a new run.
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= samples_.size(); ++i) {
    if (i == samples_.size() || samples_[i].t_s == samples_[i - 1].t_s) {
      fit_run(begin, i);
      begin = i;
    }
  }
}

namespace {

/// Second derivatives M of the natural cubic spline through (t[i], y(i)) for i in [b, e)
/// (the tridiagonal system of e.g. de Boor, A Practical Guide to Splines, ch. IV; Thomas
/// algorithm). Fewer than 3 points: M = 0 (the spline is linear).
template <class Y, class Out>
void natural_spline(const std::vector<NominalTrajectorySample>& s, std::size_t b, std::size_t e, Y y, Out out) {
  const std::size_t n = e - b;
  for (std::size_t i = b; i < e; ++i) out(i) = 0.0;
  if (n < 3) return;
  std::vector<double> c(n, 0.0), d(n, 0.0);  // forward-eliminated super-diagonal and rhs
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const std::size_t i = b + j;
    const double h0 = s[i].t_s - s[i - 1].t_s, h1 = s[i + 1].t_s - s[i].t_s;
    const double rhs = 6.0 * ((y(i + 1) - y(i)) / h1 - (y(i) - y(i - 1)) / h0);
    const double diag = 2.0 * (h0 + h1) - h0 * c[j - 1];
    c[j] = h1 / diag;
    d[j] = (rhs - h0 * d[j - 1]) / diag;
  }
  double next = 0.0;  // M at the run's end (natural)
  for (std::size_t j = n - 2; j >= 1; --j) {
    next = d[j] - c[j] * next;
    out(b + j) = next;
  }
}

}  // namespace

void NominalTrajectory::fit_run(std::size_t b, std::size_t e) {
  using S = NominalTrajectorySample;
  auto fit = [&](double S::*field, double Curvature::*m) {
    natural_spline(samples_, b, e, [&](std::size_t i) { return samples_[i].*field; },
                   [&](std::size_t i) -> double& { return curvature_[i].*m; });
  };
  fit(&S::l_dot_mps, &Curvature::l_dot);
  fit(&S::tension_N, &Curvature::tension);
  fit(&S::theta_dot_radps, &Curvature::theta_dot);
  fit(&S::theta_t_dot_radps, &Curvature::theta_t_dot);
  // The spline's slope of l_dot at each sample: l_ddot for the quintic Hermite of l.
  for (std::size_t i = b; i < e; ++i) {
    double l_ddot = 0.0;
    if (e - b >= 2) {
      if (i + 1 < e) {
        const double h = samples_[i + 1].t_s - samples_[i].t_s;
        l_ddot = (samples_[i + 1].l_dot_mps - samples_[i].l_dot_mps) / h -
                 h / 6.0 * (2.0 * curvature_[i].l_dot + curvature_[i + 1].l_dot);
      } else {
        const double h = samples_[i].t_s - samples_[i - 1].t_s;
        l_ddot = (samples_[i].l_dot_mps - samples_[i - 1].l_dot_mps) / h +
                 h / 6.0 * (curvature_[i - 1].l_dot + 2.0 * curvature_[i].l_dot);
      }
    }
    curvature_[i].l_ddot = l_ddot;
  }
}

NominalTrajectoryPoint NominalTrajectory::at(double t, std::size_t* segment_hint) const {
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
    // (With a hint: the same index when the hinted segment, or the next one, holds t.)
    auto holds = [&](std::size_t i) { return i >= 1 && i < samples_.size() && samples_[i - 1].t_s <= t && t < samples_[i].t_s; };
    std::size_t i = segment_hint != nullptr ? *segment_hint : 0;
    if (!holds(i)) {
      if (holds(i + 1)) {
        ++i;
      } else {
        i = static_cast<std::size_t>(std::upper_bound(samples_.begin(), samples_.end(), t,
                                                      [](double v, const NominalTrajectorySample& s) { return v < s.t_s; }) -
                                     samples_.begin());
      }
    }
    if (segment_hint != nullptr) *segment_hint = i;
    const auto it = samples_.begin() + static_cast<std::ptrdiff_t>(i);
    const NominalTrajectorySample& b = *it;
    const NominalTrajectorySample& a = *(it - 1);
    const double h = b.t_s - a.t_s;
    const double s = (t - a.t_s) / h;
    const Curvature& ka = curvature_[static_cast<std::size_t>(it - samples_.begin()) - 1];
    const Curvature& kb = curvature_[static_cast<std::size_t>(it - samples_.begin())];
    // Quintic Hermite basis for l with l_dot and l_ddot at both ends.
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    const double H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, H1 = s - 6 * s3 + 8 * s4 - 3 * s5;
    const double H2 = 0.5 * (s2 - 3 * s3 + 3 * s4 - s5), H3 = 0.5 * (s3 - 2 * s4 + s5);
    const double H4 = -4 * s3 + 7 * s4 - 3 * s5, H5 = 10 * s3 - 15 * s4 + 6 * s5;
    p.l_m = H0 * a.l_m + h * H1 * a.l_dot_mps + h * h * H2 * ka.l_ddot + H5 * b.l_m + h * H4 * b.l_dot_mps +
            h * h * H3 * kb.l_ddot;
    // Cubic spline between the samples from the second derivatives at both ends.
    const double u = 1 - s, cu = h * h / 6 * (u * u * u - u), cs = h * h / 6 * (s3 - s);
    auto spline = [&](double y0, double y1, double m0, double m1) { return u * y0 + s * y1 + cu * m0 + cs * m1; };
    p.l_dot_mps = spline(a.l_dot_mps, b.l_dot_mps, ka.l_dot, kb.l_dot);
    p.tension_N = spline(a.tension_N, b.tension_N, ka.tension, kb.tension);
    p.theta_dot_radps = spline(a.theta_dot_radps, b.theta_dot_radps, ka.theta_dot, kb.theta_dot);
    p.theta_t_dot_radps = spline(a.theta_t_dot_radps, b.theta_t_dot_radps, ka.theta_t_dot, kb.theta_t_dot);
    p.phase = a.phase;
    p.reel_locked = a.reel_locked;
  }
  p.thrust_on = thrust_on(p.phase);
  return p;
}

}  // namespace kosmodyn::control
