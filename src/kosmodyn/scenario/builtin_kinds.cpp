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

// Each kind is built (its key tables with it) only when a scenario of that kind is loaded or
// the schema asks for every kind (Registry::add_lazy; issue 18 §5: building all five at start
// was ~1.75 % of a fig5 run). The name must be the one the kind's KindInfo carries (checked
// at its first use).
void register_builtin_kinds(Registry& registry) {
  registry.add_lazy("rigid_body", rigid_body_kind);
  registry.add_lazy("orbit_attitude", orbit_attitude_kind);
  registry.add_lazy("tether_planar", tether_planar_kind);
  registry.add_lazy("tether_spatial", tether_spatial_kind);
  registry.add_lazy("spacecraft", spacecraft_kind);
}

}  // namespace kosmodyn::scenario
