#pragma once
// Small hybrid systems with closed-form answers, shared by the sim tests and benchmarks.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim::testing {

/// Base with no outputs (signals are not what these tests check).
class QuietSystem : public HybridSystem {
 public:
  std::vector<SignalDecl> signals() const override { return {}; }
  void outputs(double, const Vector&, Vector&) const override {}
};

/// One state with x' = 1 (x = t + x0): a clock for event and sampling tests.
class UnitRate : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot[0] = 1.0;
    return RhsStatus::Ok;
  }
};

/// Kepler problem, mu = 1, state (r_I, v_I) in 3-D. Orbit in the x-y plane with eccentricity
/// e, semi-major axis 1, periapsis on +x at t = 0. Closed form via Kepler's equation.
class Kepler final : public QuietSystem {
 public:
  explicit Kepler(double e) : e_(e) {}
  std::size_t state_size() const override { return 6; }
  std::string state_name(std::size_t i) const override {
    static const char* names[] = {"kepler.r_I.x", "kepler.r_I.y", "kepler.r_I.z",
                                  "kepler.v_I.x", "kepler.v_I.y", "kepler.v_I.z"};
    return names[i];
  }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    const double k = -1.0 / (r2 * std::sqrt(r2));
    xdot[0] = x[3];
    xdot[1] = x[4];
    xdot[2] = x[5];
    xdot[3] = k * x[0];
    xdot[4] = k * x[1];
    xdot[5] = k * x[2];
    return RhsStatus::Ok;
  }
  bool has_invariants() const override { return true; }
  double energy(double, const Vector& x) const override {
    return 0.5 * x.segment<3>(3).squaredNorm() - 1.0 / x.head<3>().norm();
  }
  Eigen::Vector3d angular_momentum_I(double, const Vector& x) const override {
    return Eigen::Vector3d(x.head<3>()).cross(Eigen::Vector3d(x.segment<3>(3)));
  }
  /// Exact state at time t (mean motion 1, period 2 pi).
  Vector exact(double t) const {
    double E = t;  // Kepler's equation M = E - e sin E, Newton from E = M
    for (int i = 0; i < 50; ++i) {
      const double dE = (E - e_ * std::sin(E) - t) / (1.0 - e_ * std::cos(E));
      E -= dE;
      if (std::abs(dE) < 1e-16) break;
    }
    const double b = std::sqrt(1.0 - e_ * e_);
    const double Edot = 1.0 / (1.0 - e_ * std::cos(E));
    Vector x(6);
    x << std::cos(E) - e_, b * std::sin(E), 0.0, -std::sin(E) * Edot, b * std::cos(E) * Edot, 0.0;
    return x;
  }
  Vector initial() const { return exact(0.0); }

 private:
  double e_;
};

/// Harmonic oscillator x'' = -w^2 x with an event on x = level (direction chosen).
class Oscillator final : public QuietSystem {
 public:
  Oscillator(double w, Crossing direction, double level = 0.0) : w_(w), direction_(direction), level_(level) {}
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "osc.x" : "osc.v"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -w_ * w_ * x[0];
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"osc.x_level", direction_}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0] - level_; }

 private:
  double w_;
  Crossing direction_;
  double level_;
};

/// Bouncing ball: h'' = -g; at h = 0 falling, v <- -e v. Stops after n_bounces.
class BouncingBall final : public QuietSystem {
 public:
  BouncingBall(double g, double restitution, int n_bounces) : g_(g), e_(restitution), n_(n_bounces) {}
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "ball.h" : "ball.v"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -g_;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"ball.impact", Crossing::Falling}; }
  void event_functions(double, const Vector& x, Vector& g) const override { g[0] = x[0]; }
  EventOutcome handle_event(std::size_t, double, Vector& x) override {
    x[1] = -e_ * x[1];
    return ++bounces_ >= n_ ? EventOutcome::Stop : EventOutcome::Continue;
  }
  /// Closed-form impact times from h(0) = h0, v(0) = 0: t1 = sqrt(2 h0 / g), then each flight
  /// lasts 2 e^k v1 / g with v1 = sqrt(2 g h0).
  std::vector<double> impact_times(double h0) const {
    std::vector<double> t{std::sqrt(2.0 * h0 / g_)};
    double v = std::sqrt(2.0 * g_ * h0);
    for (int k = 1; k < n_; ++k) {
      v *= e_;
      t.push_back(t.back() + 2.0 * v / g_);
    }
    return t;
  }

 private:
  double g_, e_;
  int n_;
  int bounces_ = 0;
};

/// Relay oscillator x'' = -u, u in {+1, -1}: u switches to -1 when x falls through -a and to
/// +1 when x rises through +a (hysteresis). Only the event of the current mode is armed.
class RelayOscillator final : public QuietSystem {
 public:
  explicit RelayOscillator(double a) : a_(a) {}
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "relay.x" : "relay.v"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -u_;
    return RhsStatus::Ok;
  }
  std::size_t event_count() const override { return 2; }
  EventDecl event_decl(std::size_t i) const override {
    return i == 0 ? EventDecl{"relay.off_at_minus_a", Crossing::Falling}
                  : EventDecl{"relay.on_at_plus_a", Crossing::Rising};
  }
  void event_functions(double, const Vector& x, Vector& g) const override {
    g[0] = u_ > 0.0 ? x[0] + a_ : 1.0;   // armed while u = +1
    g[1] = u_ < 0.0 ? x[0] - a_ : -1.0;  // armed while u = -1
  }
  EventOutcome handle_event(std::size_t i, double, Vector&) override {
    u_ = (i == 0) ? -1.0 : 1.0;
    return EventOutcome::Continue;
  }
  double u() const { return u_; }
  /// Closed-form switching times from x(0) = x0, v(0) = v0, u = +1: each arc is a parabola.
  std::vector<double> switching_times(double x0, double v0, int n) const {
    std::vector<double> times;
    double t = 0.0, x = x0, v = v0, u = 1.0;
    for (int k = 0; k < n; ++k) {
      const double target = u > 0.0 ? -a_ : a_;
      const double acc = -u;
      // x + v tau + acc tau^2 / 2 = target, smallest positive root.
      const double A = 0.5 * acc, B = v, C = x - target;
      const double disc = std::sqrt(B * B - 4.0 * A * C);
      const double q = -0.5 * (B + std::copysign(disc, B));
      double r1 = q / A, r2 = C / q;
      if (r1 > r2) std::swap(r1, r2);
      const double tau = r1 > 1e-14 ? r1 : r2;
      t += tau;
      v += acc * tau;
      x = target;
      u = -u;
      times.push_back(t);
    }
    return times;
  }

 private:
  double a_;
  double u_ = 1.0;
};

/// x' = u with u = -k x(t_k) held between ticks of period T: x_{k+1} = (1 - k T) x_k exactly.
class SampledIntegrator final : public QuietSystem {
 public:
  SampledIntegrator(double gain, double period) : k_(gain), T_(period) {}
  std::size_t state_size() const override { return 1; }
  std::string state_name(std::size_t) const override { return "plant.x"; }
  RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot[0] = u_;
    return RhsStatus::Ok;
  }
  std::size_t sample_clock_count() const override { return 1; }
  SampleClockDecl sample_clock(std::size_t) const override { return {"controller", T_}; }
  void on_sample(std::size_t, std::int64_t tick, double, Vector& x) override {
    u_ = -k_ * x[0];
    last_tick_ = tick;
  }
  std::int64_t last_tick() const { return last_tick_; }

 private:
  double k_, T_;
  double u_ = 0.0;
  std::int64_t last_tick_ = -1;
};

/// x' = x^2, x(0) = 1: x = 1 / (1 - t), blows up at t = 1.
class BlowUp final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 1; }
  std::string state_name(std::size_t) const override { return "blowup.x"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[0] * x[0];
    return RhsStatus::Ok;
  }
};

/// x' = -1, y' = sqrt(x) from x(0) = 0.5: the derivative of y is NaN once x < 0 (t > 0.5).
class NanAfterHalf final : public QuietSystem {
 public:
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "tank.level" : "tank.outflow"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = -1.0;
    xdot[1] = std::sqrt(x[0]);
    return RhsStatus::Ok;
  }
};

/// Stiff linear spring-damper x'' + (1 + lambda) x' + lambda x = 0: eigenvalues -1, -lambda.
class StiffDamper final : public QuietSystem {
 public:
  explicit StiffDamper(double lambda) : lambda_(lambda) {}
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "damper.x" : "damper.v"; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -(1.0 + lambda_) * x[1] - lambda_ * x[0];
    return RhsStatus::Ok;
  }
  /// From x(0) = 1, v(0) = 0: x = A e^{-t} + B e^{-lambda t}.
  double exact_x(double t) const {
    const double A = lambda_ / (lambda_ - 1.0), B = -1.0 / (lambda_ - 1.0);
    return A * std::exp(-t) + B * std::exp(-lambda_ * t);
  }

 private:
  double lambda_;
};

/// n uncoupled-in-pairs oscillators with different frequencies (a "~60 state" load for
/// benchmarks): x_i'' = -w_i^2 x_i + eps * x_{i+1} coupling to keep it non-trivial.
class OscillatorChain final : public QuietSystem {
 public:
  explicit OscillatorChain(std::size_t pairs) : pairs_(pairs) {}
  std::size_t state_size() const override { return 2 * pairs_; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    const auto n = static_cast<Eigen::Index>(pairs_);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = 1.0 + 0.1 * static_cast<double>(i);
      const double coupling = 0.01 * (x[2 * ((i + 1) % n)] - x[2 * i]);
      xdot[2 * i] = x[2 * i + 1];
      xdot[2 * i + 1] = -w * w * x[2 * i] + coupling;
    }
    return RhsStatus::Ok;
  }
  Vector initial() const {
    Vector x(static_cast<Eigen::Index>(2 * pairs_));
    for (std::size_t i = 0; i < pairs_; ++i) {
      x[static_cast<Eigen::Index>(2 * i)] = std::cos(0.3 * static_cast<double>(i));
      x[static_cast<Eigen::Index>(2 * i + 1)] = 0.0;
    }
    return x;
  }

 private:
  std::size_t pairs_;
};

/// Torque-free rigid body, 7 states (q_BI scalar first, w_B): the benchmark's small system.
class RigidBody7 final : public QuietSystem {
 public:
  RigidBody7() : J_(10.0, 20.0, 30.0) {}
  std::size_t state_size() const override { return 7; }
  RhsStatus derivatives(double, const Vector& x, Vector& xdot) const override {
    const Eigen::Vector4d q = x.head<4>();
    const Eigen::Vector3d w = x.segment<3>(4);
    xdot.head<4>() = math::quat_derivative(q, w);
    const Eigen::Vector3d H = J_.cwiseProduct(w);
    xdot.segment<3>(4) = (-w.cross(H)).cwiseQuotient(J_);
    return RhsStatus::Ok;
  }
  bool has_invariants() const override { return true; }
  double energy(double, const Vector& x) const override {
    const Eigen::Vector3d w = x.segment<3>(4);
    return 0.5 * w.dot(J_.cwiseProduct(w));
  }
  Eigen::Vector3d angular_momentum_I(double, const Vector& x) const override {
    const Eigen::Vector4d q = x.head<4>();
    return math::dcm_from_quat(q).transpose() * J_.cwiseProduct(Eigen::Vector3d(x.segment<3>(4)));
  }
  Vector initial() const {
    Vector x(7);
    x << 1.0, 0.0, 0.0, 0.0, 0.1, 0.5, 0.2;
    return x;
  }

 private:
  Eigen::Vector3d J_;
};

}  // namespace kosmodyn::sim::testing
