#pragma once
// Scenario kind `rigid_body`: one rigid body or gyrostat (sim/rigid_body_system), torque-free
// or under a constant torque. Keys: docs/scenario-reference.md ("Kind `rigid_body`"); example:
// scenarios/default.yaml (the intermediate-axis flip).
#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::scenario {

KindInfo rigid_body_kind();

}  // namespace kosmodyn::scenario
