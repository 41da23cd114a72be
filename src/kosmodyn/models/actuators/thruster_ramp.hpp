#pragma once
// The thrust profile of a valve that takes time to open and close: the solid line of the book's
// Fig. 1.43 (digest book_ch1 [E10.4], feature A3), as an option beside the simplified profile of
// the dashed line ([E10.5], ThrusterRamp all zero: the thrust jumps between 0 and P).
//
//   opening   t1 -> t2: the thrust rises linearly at 1/rise_time (of P per second);
//   open      t2 -> t4: P;
//   closing   t4 -> t5: it falls linearly at 1/fall_time down to tail_fraction P;
//   tail-off  t5 ->   : the gas trapped behind the valve keeps flowing, tail_fraction P
//                       exp(-(t - t5) / tail_time_constant), until it falls below
//                       kTailCutoff P, where the thrust ends (a jump of at most 1e-6 P).
// The delays tau0 and tau1 (t0 -> t1, t3 -> t4) stay the valve's (thruster.hpp). A valve that
// reverses mid-ramp starts the new ramp from the level it has reached, so the thrust is
// continuous at every valve change. The book gives the shape, not numbers: every time is a
// scenario parameter.
//
// The level f(t) in [0, 1] is a function of the phase, its start time and its start level only,
// so the assembly keeps three numbers per thruster and locates the phase ends as events (each
// phase is smooth; the integrator never steps across a corner). Mass flow follows the thrust
// (f m_c): the specific impulse holds through the transients.
#include <limits>

#include "kosmodyn/models/actuators/thruster.hpp"

namespace kosmodyn::models::actuators {

struct ThrusterRamp {
  double rise_time_s = 0.0;            ///< 0 -> P takes this long (0: at once)
  double fall_time_s = 0.0;            ///< P -> 0 would take this long (0: at once)
  double tail_fraction = 0.0;          ///< level where the tail-off takes over, in [0, 1)
  double tail_time_constant_s = 0.0;   ///< of the exponential tail-off (> 0 when tail_fraction > 0)
  bool any() const { return rise_time_s > 0.0 || fall_time_s > 0.0 || tail_fraction > 0.0; }
};

/// The tail-off ends when its level falls below this fraction of P.
inline constexpr double kTailCutoff = 1e-6;

enum class RampPhase : unsigned char { Off, Rising, Open, Falling, Tail };

struct RampState {
  RampPhase phase = RampPhase::Off;
  double t_start_s = 0.0;   ///< when the phase began
  double level_start = 0.0; ///< f at t_start_s
};

/// Throws std::invalid_argument naming the field (times finite and >= 0, tail_fraction in [0, 1),
/// a tail time constant > 0 with a tail).
void validate(const ThrusterRamp& r, const std::string& thruster);

/// f(t) within the current phase (t >= t_start_s).
double ramp_level(const ThrusterRamp& r, const RampState& s, double t);
/// When the current phase ends by itself (Rising, Falling, Tail), +infinity otherwise.
double ramp_phase_end_s(const ThrusterRamp& r, const RampState& s);
/// The state after the valve opens (open = true) or closes at t, from whatever the level is.
RampState ramp_valve(const ThrusterRamp& r, const RampState& s, double t, bool open);
/// The state after the current phase ends at t = ramp_phase_end_s.
RampState ramp_next(const ThrusterRamp& r, const RampState& s, double t);
/// Integral of f over [t0, t1] inside the current phase (t_start_s <= t0 <= t1 <= phase end) [s]:
/// the full-thrust-equivalent time, so the impulse is P times it and the propellant m_c times it.
double ramp_integral_s(const ThrusterRamp& r, const RampState& s, double t0, double t1);

}  // namespace kosmodyn::models::actuators
