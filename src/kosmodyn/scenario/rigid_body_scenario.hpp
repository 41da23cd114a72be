#pragma once
// Scenario kind `rigid_body`: one rigid body or gyrostat (sim/rigid_body_system), torque-free
// or under a constant torque. Keys: docs/scenario-reference.md ("Kind `rigid_body`"); example:
// scenarios/default.yaml (the intermediate-axis flip).
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/rigid_body_system.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"

namespace kosmodyn::scenario {

KindInfo rigid_body_kind();

/// The rigid_body kind as a preset of the spacecraft assembly: the model for a body
/// configuration (as the former RigidBodySystem took it) with initial rotor speeds.
sim::spacecraft::SpacecraftModel rigid_body_preset_model(const sim::RigidBodySystemConfig& config, const std::vector<double>& rotor_speeds);

}  // namespace kosmodyn::scenario
