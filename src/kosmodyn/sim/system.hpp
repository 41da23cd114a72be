#pragma once
// The one interface every simulated system presents to the integrators and the hybrid loop.
//
// A system is assembled once (from a const Model) and integrated as ONE state vector: all
// bodies, tethers, deployers and rotors together, never body after body with forces frozen.
//
// Rules (design.md, "conventions worth taking" 2, 3, 7, 8, 10):
//  * derivatives() is const and must not change any discrete state (relay on/off, reel
//    locked, controller memory). Discrete state changes only in handle_event() (a located
//    zero crossing) or on_sample() (a sampled component's tick).
//  * derivatives() must not allocate; it may use a mutable, preallocated workspace that the
//    system owns (one system object per thread).
//  * A right-hand side that meets a state outside its domain returns RhsStatus::Retry (the
//    integrator shrinks the step) or throws IntegrationError (fatal, with the component named).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace kosmodyn::sim {

using Vector = Eigen::VectorXd;

/// A failed integration: the time, and which state or component failed.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(double t, const std::string& what_failed)
      : std::runtime_error(what_failed), t_(t) {}
  double time() const { return t_; }

 private:
  double t_;
};

enum class RhsStatus { Ok, Retry };

/// Direction of a zero crossing that triggers an event.
enum class Crossing { Rising, Falling, Either };

struct EventDecl {
  std::string name;  ///< e.g. "tether1.slack", "relay_x.on", "t_end"
  Crossing direction = Crossing::Either;
};

/// What the loop does after an event handler has run.
enum class EventOutcome { Continue, Stop };

/// A recorded signal: name and SI unit (written into the CSV header as "name [unit]").
struct SignalDecl {
  std::string name;
  std::string unit;
};

/// A sampled (flight-software) clock: the component runs at t0 + k * period, k = 0, 1, ...
/// (integer counts, so no drift accumulates). Its outputs are held (zero-order hold) in the
/// system's discrete state between ticks.
struct SampleClockDecl {
  std::string name;
  double period_s = 0.0;
};

class HybridSystem {
 public:
  virtual ~HybridSystem() = default;

  // ---- continuous part -----------------------------------------------------------------
  virtual std::size_t state_size() const = 0;
  /// Names of the state components (for error messages: "state 7 (sat2.L) is NaN").
  virtual std::string state_name(std::size_t i) const { return "x[" + std::to_string(i) + "]"; }
  /// Per-component absolute tolerance scale; the integrator uses atol * scale[i].
  /// Default: all ones.
  virtual void absolute_tolerance_scale(Vector& scale) const { scale.setOnes(state_size()); }
  virtual RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const = 0;

  // ---- implicit part (the IMEX integrator, sim/steppers/imex_ark.cpp) ------------------
  /// An additive split f = f_E + f_I for "imex-ark": f_I holds the stiff terms and is nonzero
  /// only on implicit_components(); f_E = derivatives() - f_I. Default: no implicit part
  /// (imex-ark is then its explicit table alone).
  virtual std::vector<std::size_t> implicit_components() const { return {}; }
  /// Whether f_I is nonzero under the current discrete state (e.g. a deployer still paying
  /// out). The "auto" integrator uses imex-ark while it is, an explicit method otherwise.
  virtual bool implicit_part_active() const { return false; }
  /// f = derivatives(t, x) and its implicit part f_I in one evaluation.
  virtual RhsStatus split_derivatives(double t, const Vector& x, Vector& f, Vector& f_I) const {
    f_I.setZero(static_cast<Eigen::Index>(state_size()));
    return derivatives(t, x, f);
  }
  /// Solve z = a + gamma f_I(t, z), gamma = h a_ii >= 0. On entry z holds a guess (the
  /// integrator's predictor); on return z equals a outside the implicit components (f_I
  /// vanishes there). Returns Retry when it cannot (the step is shrunk).
  virtual RhsStatus solve_implicit(double /*t*/, double /*gamma*/, const Vector& a, Vector& z) const {
    z = a;
    return RhsStatus::Ok;
  }

  /// Optional: Shampine's error filter err <- (I - gamma J_I)^-1 err at (t, x) in closed form.
  /// Returns false when not provided (the integrator then takes the difference of two stage
  /// solves, which has the same derivative).
  virtual bool filter_implicit_error(double /*t*/, double /*gamma*/, const Vector& /*x*/, Vector& /*err*/) const {
    return false;
  }

  // ---- events (zero crossings) ---------------------------------------------------------
  virtual std::size_t event_count() const { return 0; }
  virtual EventDecl event_decl(std::size_t /*i*/) const { return {}; }
  /// g[i](t, x): an event fires when g[i] crosses zero in the declared direction.
  /// g is preallocated to event_count().
  virtual void event_functions(double /*t*/, const Vector& /*x*/, Vector& /*g*/) const {}
  /// Called at the located event time with the state there; may change discrete state and
  /// the continuous state x (e.g. an impulsive arrest). Integration restarts afterwards.
  virtual EventOutcome handle_event(std::size_t /*i*/, double /*t*/, Vector& /*x*/) { return EventOutcome::Continue; }

  // ---- sampled components --------------------------------------------------------------
  virtual std::size_t sample_clock_count() const { return 0; }
  virtual SampleClockDecl sample_clock(std::size_t /*k*/) const { return {}; }
  /// Tick `tick` of clock k at time t. May read x (through the component's sensor model),
  /// change discrete state (held commands) and, rarely, x.
  virtual void on_sample(std::size_t /*k*/, std::int64_t /*tick*/, double /*t*/, Vector& /*x*/) {}

  // ---- outputs -------------------------------------------------------------------------
  virtual std::vector<SignalDecl> signals() const = 0;
  /// y is preallocated to signals().size().
  virtual void outputs(double t, const Vector& x, Vector& y) const = 0;

  // ---- audit (energy and angular momentum) ---------------------------------------------
  /// True when energy() and angular_momentum_I() are meaningful for this system.
  virtual bool has_invariants() const { return false; }
  /// Total mechanical energy [J] (kinetic + potential where modelled).
  virtual double energy(double /*t*/, const Vector& /*x*/) const { return 0.0; }
  /// Total angular momentum about the inertial origin or system centre of mass, inertial axes [N m s].
  virtual Eigen::Vector3d angular_momentum_I(double /*t*/, const Vector& /*x*/) const { return Eigen::Vector3d::Zero(); }
  /// Work done by external (non-conservative) forces and torques since t0 is not tracked
  /// here; a system with external inputs reports has_invariants() == false or documents it.
};

}  // namespace kosmodyn::sim
