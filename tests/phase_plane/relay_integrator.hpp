#pragma once
// An independent reference for the phase-plane library: J phi'' = M(t) + M_B integrated exactly
// (the acceleration is constant between events, so the motion is a polynomial of degree 2), with
// the relay of digest A1 (book_ch3_4.md): sigma = k1 phi + k2 phi'; from r = 0 fire r = -1 at
// sigma >= sigma2 and r = +1 at sigma <= -sigma2; from r = -1 return to 0 when sigma < sigma1 and
// from r = +1 when sigma > -sigma1, never before Delta t after the switch-on; the torque is
// r(t - h) eps J (a pure delay h on both edges). Every switching is located as the root of a
// quadratic (no time step). It knows nothing of kosmodyn's library; the tests compare the two.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <limits>
#include <vector>

namespace kosmodyn::testing {

struct RelayPlant {
  double eps = 0.0;        ///< M/J of the jets
  double eps_dist = 0.0;   ///< M_B/J (signed)
  double k1 = 1.0, k2 = 0.0, sigma_on = 0.0, sigma_off = 0.0;
  double min_on = 0.0, delay = 0.0;  ///< Delta t; h0 (and h1 unless closing_delay >= 0)
  double closing_delay = -1.0;       ///< h1 (< 0: = delay)
};

struct RelayEvent {
  double t;
  int r;         ///< the relay's new command
  double phi, w; ///< state at the command
};

class RelaySim {
 public:
  RelaySim(const RelayPlant& p, double phi0, double w0) : p_(p), phi_(phi0), w_(w0) {}

  /// Runs until t_end, recording the relay's commands, the on-time of the applied torque and the
  /// extremes of phi.
  void run(double t_end) {
    // a start beyond an on-line fires at once (A1 is level-triggered); later switchings are crossings
    if (events.empty() && r_ == 0) {
      if (sigma() >= p_.sigma_on) command(-1);
      else if (sigma() <= -p_.sigma_on) command(+1);
    }
    while (t_ < t_end) {
      const double a = p_.eps * applied_ + p_.eps_dist;
      double dt = t_end - t_;
      int kind = 0;  // 0: end, 1: applied change, 2: min-on end, 3: sigma root
      if (!pending_.empty() && pending_.front().first - t_ < dt) {
        dt = std::max(0.0, pending_.front().first - t_);
        kind = 1;
      }
      if (r_ != 0 && !min_on_done_ && t_on_ + p_.min_on - t_ <= dt) {
        dt = std::max(0.0, t_on_ + p_.min_on - t_);
        kind = 2;
      }
      int next_r = 0;
      double root = root_sigma(a, next_r);
      if (root < dt) {
        dt = root;
        kind = 3;
      }
      advance(a, dt);
      if (kind == 1) {
        applied_ = pending_.front().second;
        pending_.pop_front();
      } else if (kind == 2) {
        min_on_done_ = true;
        const double s = sigma();
        if ((r_ == -1 && s < p_.sigma_off) || (r_ == +1 && s > -p_.sigma_off)) command(0);
      } else if (kind == 3) {
        command(next_r);
      }
    }
  }

  std::vector<RelayEvent> events;  ///< relay commands
  double on_time = 0.0;            ///< integral of |applied|
  double phi_max = -std::numeric_limits<double>::infinity(), phi_min = std::numeric_limits<double>::infinity();
  double t() const { return t_; }
  double phi() const { return phi_; }
  double w() const { return w_; }
  void reset_stats() {
    on_time = 0.0;
    phi_max = -std::numeric_limits<double>::infinity();
    phi_min = std::numeric_limits<double>::infinity();
  }

 private:
  double sigma() const { return p_.k1 * phi_ + p_.k2 * w_; }

  void command(int r) {
    events.push_back({t_, r, phi_, w_});
    r_ = r;
    if (r != 0) {
      t_on_ = t_;
      min_on_done_ = false;
    }
    const double h = (r == 0 && p_.closing_delay >= 0.0) ? p_.closing_delay : p_.delay;
    if (h == 0.0) {
      applied_ = r;
      return;
    }
    // keep the queue in time order (a closing delay shorter than the opening one may overtake)
    auto it = pending_.end();
    while (it != pending_.begin() && std::prev(it)->first > t_ + h) --it;
    pending_.insert(it, {t_ + h, r});
  }

  void advance(double a, double dt) {
    // the vertex of phi inside the segment (w = 0)
    if (a != 0.0) {
      const double tv = -w_ / a;
      if (tv > 0.0 && tv < dt) {
        const double pv = phi_ + w_ * tv + 0.5 * a * tv * tv;
        phi_max = std::max(phi_max, pv);
        phi_min = std::min(phi_min, pv);
      }
    }
    phi_ += w_ * dt + 0.5 * a * dt * dt;
    w_ += a * dt;
    t_ += dt;
    on_time += std::abs(applied_) * dt;
    phi_max = std::max(phi_max, phi_);
    phi_min = std::min(phi_min, phi_);
  }

  /// Smallest t > 0 with c2 t^2 + c1 t + c0 = 0 crossing in direction dir (+1 up, -1 down).
  static double first_crossing(double c2, double c1, double c0, int dir) {
    double roots[2];
    int n = 0;
    if (c2 == 0.0) {
      if (c1 != 0.0) roots[n++] = -c0 / c1;
    } else {
      const double disc = c1 * c1 - 4.0 * c2 * c0;
      if (disc >= 0.0) {
        const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
        if (q != 0.0) {
          roots[n++] = q / c2;
          roots[n++] = c0 / q;
        } else {
          roots[n++] = 0.0;
        }
      }
    }
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double t = roots[i];
      const double slope = 2.0 * c2 * t + c1;  // d/dt of the polynomial at the root
      // a root a rounding error before now is now (the crossing was not yet taken)
      if (t > -1e-12 && slope * dir > 0.0) best = std::min(best, std::max(t, 0.0));
    }
    return best;
  }

  /// The next relay switching by a threshold crossing of sigma(t) under acceleration a.
  double root_sigma(double a, int& next_r) const {
    // sigma(t) = k1 (phi + w t + a t^2/2) + k2 (w + a t)
    const double c2 = 0.5 * p_.k1 * a, c1 = p_.k1 * w_ + p_.k2 * a, c0 = sigma();
    double best = std::numeric_limits<double>::infinity();
    if (r_ == 0) {
      const double up = first_crossing(c2, c1, c0 - p_.sigma_on, +1);
      const double dn = first_crossing(c2, c1, c0 + p_.sigma_on, -1);
      if (up < best) best = up, next_r = -1;
      if (dn < best) best = dn, next_r = +1;
    } else if (min_on_done_) {
      if (r_ == -1) best = first_crossing(c2, c1, c0 - p_.sigma_off, -1);
      if (r_ == +1) best = first_crossing(c2, c1, c0 + p_.sigma_off, +1);
      next_r = 0;
    }
    return best;
  }

  RelayPlant p_;
  double t_ = 0.0, phi_ = 0.0, w_ = 0.0;
  int r_ = 0, applied_ = 0;
  double t_on_ = 0.0;
  bool min_on_done_ = true;
  std::deque<std::pair<double, int>> pending_;
};

}  // namespace kosmodyn::testing
