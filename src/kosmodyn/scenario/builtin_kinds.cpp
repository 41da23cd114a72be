// The one place where scenario kinds are registered: explicit, in order, no static
// initialisers. Each kind lives in its own files (scenario/<kind>_scenario.{hpp,cpp}) and adds
// one include and one line here.
#include "kosmodyn/scenario/orbit_scenario.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/rigid_body_scenario.hpp"
#include "kosmodyn/scenario/spacecraft_scenario.hpp"
#include "kosmodyn/scenario/tether_planar_scenario.hpp"
#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

namespace kosmodyn::scenario {

void register_builtin_kinds(Registry& registry) {
  registry.add(rigid_body_kind());
  registry.add(orbit_attitude_kind());
  registry.add(tether_planar_kind());
  registry.add(tether_spatial_kind());
  registry.add(spacecraft_kind());
}

}  // namespace kosmodyn::scenario
