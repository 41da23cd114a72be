#pragma once
// The scenario reference (docs/scenario-reference.md), generated from the same field tables
// that read the files, so the two cannot drift apart. `kosmodyn schema` prints it; a test
// compares the committed file with this text.
#include <string>

#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::scenario {

std::string scenario_reference_markdown(const Registry& registry);

}  // namespace kosmodyn::scenario
