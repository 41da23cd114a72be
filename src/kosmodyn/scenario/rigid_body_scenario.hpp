#pragma once
// Scenario kind `rigid_body`: one rigid body or gyrostat (a preset of the spacecraft assembly, sim/rigid_body_config.hpp), torque-free
// or under a constant torque. Keys: docs/scenario-reference.md ("Kind `rigid_body`"); example:
// scenarios/default.yaml (the intermediate-axis flip).
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/rigid_body_config.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"

namespace kosmodyn::scenario {

KindInfo rigid_body_kind();

/// The rigid_body kind as a preset of the spacecraft assembly: the model for a body
/// configuration (sim/rigid_body_config.hpp) with initial rotor speeds.
sim::spacecraft::SpacecraftModel rigid_body_preset_model(const sim::RigidBodySystemConfig& config, const std::vector<double>& rotor_speeds);

}  // namespace kosmodyn::scenario
