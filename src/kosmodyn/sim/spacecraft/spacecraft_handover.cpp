// Axis hand-over (issue 16, F18; book §6.1, Fig. 6.3; digest book_ch6_8 §2.2): the two wiring
// pieces that let an attitude axis pass from one loop to another and back, per body axis.
//
//   axis_select   value_i = secondary_i where |select_i| > 0.5, else primary_i (a 3-vector of one
//                 unit, body axes), and selected_i in {0, 1}. Closed-loop jet unloading wires the
//                 wheel loop's torque as primary, jet_unloading's wheel_torque_B (the brake
//                 +M_brake s_i) as secondary and jet_unloading's state as select: on a handed axis
//                 the wheel gets the brake alone.
//   relay enable  a relay with `enable` wired is armed only while |enable| > 0.5 (held from the
//                 tick) and is switched off at the first tick the value falls (spacecraft_system.cpp,
//                 RelayOn and step 6 of on_sample). Wired to jet_unloading.state[i], the jet relay
//                 of axis i holds the attitude while the wheel brakes and is idle otherwise.
//
// Why two small pieces instead of a special case inside jet_unloading: the hand-over is wiring,
// not a law. The same selector hands an axis to any loop (a wheel failure to the jets, book §6.1
// item 4; an acquisition mode to a fine loop) and the same enable gates any relay; jet_unloading
// keeps to its own job (the hysteresis, the brake and the sign), and the modules on either side of
// the switch need not know of each other. docs/unloading.md, "Closed-loop jet unloading in the
// assembly".
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace {
/// A 0/1 or -1/0/+1 signal is "on" above one half in magnitude (a relay's state, a mode flag).
constexpr double kOnLevel = 0.5;
}  // namespace

void SpacecraftSystem::run_axis_select(std::size_t k) {
  const AxisSelectModule& m = model_.axis_selects[k];
  for (std::size_t i = 0; i < 3; ++i) {
    const bool second = std::abs(read(m.select, i)) > kOnLevel;
    bus_[m.out_value + i] = second ? read(m.secondary, i) : read(m.primary, i);
    bus_[m.out_selected + i] = second ? 1.0 : 0.0;
  }
}

bool SpacecraftSystem::relay_enabled(std::size_t k) const {
  const RelayModule& r = model_.relays[k];
  return !r.enable.wired() || std::abs(read(r.enable)) > kOnLevel;
}

// ---- hand-over inputs on the control loops (review of issue 16; docs/unloading.md) ----------------
//
//   switching_curve enable  the relay's semantics for the sampled phase-plane jet law (book §3.5,
//                 control/jet_slew.hpp): its state is forced to 0 at every tick where the enable
//                 is 0, so the jets it drives cannot fire while another loop holds the axis and are
//                 switched off at the first tick the enable falls. The law itself has no memory:
//                 re-enabled, it resumes the time-optimal switching from wherever the axis is.
//   tachometric hold  conditional integration, the standard anti-windup (book §4.5.3, M = -k (phi
//                 + (1/T) int phi dt - R Omega)): while |hold| > 0.5 the integral of phi is
//                 frozen at its value, so a loop whose output is ignored behind an axis_select does
//                 not wind up; at the hand-back it resumes from the held integral. The PD laws
//                 (axis_pd, attitude_pd) need no hold: their output is a function of the present
//                 error alone, so there is nothing to wind up.

bool SpacecraftSystem::switching_curve_enabled(std::size_t k) const {
  const SwitchingCurveModule& m = model_.switching_curves[k];
  return !m.enable.wired() || std::abs(read(m.enable)) > kOnLevel;
}

bool SpacecraftSystem::tachometric_held(std::size_t k) const {
  const TachometricModule& m = model_.tachometrics[k];
  return m.hold.wired() && std::abs(read(m.hold)) > kOnLevel;
}

// ---- bumpless hand-back (review; docs/unloading.md, "Bumpless hand-back") ---------------------------
//
// The freeze keeps S, but an unloading moves the wheel speed by Delta H / I_M while the loop is held,
// and the loop reads R Delta Omega as pseudo-rate error: its torque at the hand-back steps by
// k R Delta Omega. Bumpless keeps the wheel-speed part S/T - R Omega of the law instead: S follows
// S_held + T R (Omega - Omega_at_hold) at every held tick and at the release tick (the first tick
// not held, before the law), so the release torque is -k (phi_release + S_held/T - R Omega_at_hold),
// the torque at the hold plus -k (phi_release - phi_hold). At the first held tick the added term is
// T R (Omega - Omega) = 0 exactly, so the loop's torque there is the freeze's.
void SpacecraftSystem::rereference_tachometric(std::size_t k, double Omega, double& integral) {
  const TachometricModule& m = model_.tachometrics[k];
  TachoHold& h = tacho_hold_[k];
  const bool held = tachometric_held(k);
  if (held && !h.held) {
    h.S_held = integral;
    h.Omega_at_hold = Omega;
  }
  if (held || h.held) integral = h.S_held + m.T_s * m.R_s * (Omega - h.Omega_at_hold);
  h.held = held;
}

}  // namespace kosmodyn::sim::spacecraft
