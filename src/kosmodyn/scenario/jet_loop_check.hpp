#pragma once
// The phase-plane check of a spacecraft scenario's jet relay (issue 14; `kosmodyn phase-plane
// SCENARIO`): the request of control/jet_slew.hpp read off the assembly (the relay's gains and
// thresholds, the thrusters its state fires, the inertia about its axis, the constant disturbance
// torques about it), and the cycle the simulation settles into, measured from the located
// switchings over the second half of the run.
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/control/jet_slew.hpp"
#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::sim::spacecraft {
struct SpacecraftModel;
}

namespace kosmodyn::scenario {

/// What the run shows over its second half (t > t_end / 2).
struct MeasuredJetCycle {
  double t_from_s = 0.0, t_to_s = 0.0;
  int pulses_positive = 0, pulses_negative = 0;   ///< switch-ons giving +M and -M
  double period_s = 0.0;           ///< mean time between every second switch-on (two pulses a period)
  double period_spread_s = 0.0;    ///< max - min of those
  double rate_left_rad_s = 0.0;    ///< |phi'| at the +M switch-ons (coasting leftward), mean
  double rate_right_rad_s = 0.0;   ///< phi' at the -M switch-ons, mean
  double mean_fuel_rate_kg_s = 0.0;  ///< from the tanks' propellant over the window
};

struct JetLoopCheck {
  control::JetLoopRequest request;   ///< from the scenario (cycle_rate: the measured one, when two-sided)
  std::string relay;
  std::vector<std::string> notes;    ///< what the reading assumed or could not use
  std::optional<MeasuredJetCycle> measured;  ///< after the run (at least 3 switch-ons in the window)
};

/// The request for relay k of a spacecraft model: its gains and thresholds, the thrusters its
/// state fires (an equivalent single thruster with the same torque and mass flow), the inertia
/// about its axis with the rotors free, the constant disturbance torques about it; `notes` gets
/// what the reading neglects. Throws std::invalid_argument when the relay fires no thrusters or
/// fires unequal ones.
control::JetLoopRequest jet_loop_request(const sim::spacecraft::SpacecraftModel& m, std::size_t relay, std::vector<std::string>& notes);

/// The predicted cycle as a closed curve on the phase plane (phi [rad], phi' [rad/s]), for the
/// report: the symmetric two-sided finite-pulse cycle without a disturbance, the one-sided one with
/// it; empty when none exists. `label` says which.
struct PhasePlaneCurve {
  std::string label;
  double period_s = 0.0, mean_fuel_rate_kg_s = 0.0;
  std::vector<double> phi_rad, rate_rad_s;
};
PhasePlaneCurve predicted_cycle_curve(const control::JetLoopRequest& request);

/// Reads the request from a loaded spacecraft scenario (relay: its name; empty: the only relay)
/// and, with simulate, runs the scenario and measures the cycle. Throws std::invalid_argument
/// naming what is missing (no relay, no thruster fired by its state, unequal thrusters on a side).
JetLoopCheck check_jet_loop(LoadedScenario& loaded, const std::string& relay, bool simulate);

}  // namespace kosmodyn::scenario
