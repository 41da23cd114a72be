#include "kosmodyn/models/actuators/thruster_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kosmodyn::models::actuators {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
[[noreturn]] void fail(const std::string& thruster, const std::string& what) {
  throw std::invalid_argument("thruster '" + thruster + "': ramp: " + what);
}
}  // namespace

void validate(const ThrusterRamp& r, const std::string& thruster) {
  for (const auto& [v, n] : {std::pair{r.rise_time_s, "rise_time"}, {r.fall_time_s, "fall_time"}, {r.tail_time_constant_s, "tail_time_constant"}})
    if (!(std::isfinite(v) && v >= 0.0)) fail(thruster, std::string(n) + " must be finite and >= 0 s");
  if (!(r.tail_fraction >= 0.0 && r.tail_fraction < 1.0)) fail(thruster, "tail_fraction must be in [0, 1)");
  if (r.tail_fraction > 0.0 && !(r.tail_time_constant_s > 0.0)) fail(thruster, "a tail_fraction > 0 needs a tail_time_constant > 0 s");
  if (r.tail_fraction > 0.0 && r.tail_fraction <= kTailCutoff) fail(thruster, "tail_fraction must exceed the cut-off 1e-6 (or be 0)");
}

double ramp_level(const ThrusterRamp& r, const RampState& s, double t) {
  const double dt = t - s.t_start_s;
  switch (s.phase) {
    case RampPhase::Off: return 0.0;
    case RampPhase::Open: return 1.0;
    case RampPhase::Rising: return std::min(1.0, s.level_start + dt / r.rise_time_s);
    case RampPhase::Falling: return std::max(r.tail_fraction, s.level_start - dt / r.fall_time_s);
    case RampPhase::Tail: return s.level_start * std::exp(-dt / r.tail_time_constant_s);
  }
  return 0.0;
}

double ramp_phase_end_s(const ThrusterRamp& r, const RampState& s) {
  switch (s.phase) {
    case RampPhase::Rising: return s.t_start_s + (1.0 - s.level_start) * r.rise_time_s;
    case RampPhase::Falling: return s.t_start_s + (s.level_start - r.tail_fraction) * r.fall_time_s;
    case RampPhase::Tail: return s.t_start_s + r.tail_time_constant_s * std::log(s.level_start / kTailCutoff);
    default: return kInf;
  }
}

RampState ramp_valve(const ThrusterRamp& r, const RampState& s, double t, bool open) {
  const double f = ramp_level(r, s, t);
  if (open) {
    if (r.rise_time_s > 0.0 && f < 1.0) return {RampPhase::Rising, t, f};
    return {RampPhase::Open, t, 1.0};
  }
  // closing: the linear fall to the tail level, then the tail-off; a level already in the tail
  // (a reopen that closed again before it rose past it) goes straight to the tail-off
  if (r.fall_time_s > 0.0 && f > r.tail_fraction) return {RampPhase::Falling, t, f};
  if (r.tail_fraction > 0.0 && f > kTailCutoff) return {RampPhase::Tail, t, std::min(f, r.tail_fraction)};
  return {RampPhase::Off, t, 0.0};
}

RampState ramp_next(const ThrusterRamp& r, const RampState& s, double t) {
  switch (s.phase) {
    case RampPhase::Rising: return {RampPhase::Open, t, 1.0};
    case RampPhase::Falling:
      if (r.tail_fraction > 0.0) return {RampPhase::Tail, t, r.tail_fraction};
      return {RampPhase::Off, t, 0.0};
    case RampPhase::Tail: return {RampPhase::Off, t, 0.0};
    default: return s;
  }
}

double ramp_integral_s(const ThrusterRamp& r, const RampState& s, double t0, double t1) {
  if (!(t1 > t0)) return 0.0;
  switch (s.phase) {
    case RampPhase::Off: return 0.0;
    case RampPhase::Open: return t1 - t0;
    case RampPhase::Rising:
    case RampPhase::Falling: return 0.5 * (ramp_level(r, s, t0) + ramp_level(r, s, t1)) * (t1 - t0);  // linear inside the phase
    case RampPhase::Tail: return r.tail_time_constant_s * (ramp_level(r, s, t0) - ramp_level(r, s, t1));
  }
  return 0.0;
}

}  // namespace kosmodyn::models::actuators
