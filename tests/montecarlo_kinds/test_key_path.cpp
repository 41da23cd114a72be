// The one key-path walker (scenario/key_path.hpp): parsing, lists by index and by name, [*],
// missing keys, set, and the file:line:key of every error.
#include <gtest/gtest.h>

#include "kosmodyn/scenario/key_path.hpp"
#include "kosmodyn/scenario/node.hpp"

namespace kosmodyn::scenario {
namespace {

const char* kDoc =
    "name: t\n"                                                          // 1
    "spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}\n"  // 2
    "actuators:\n"                                                       // 3
    "  - {name: rw1, inertia: 0.02, friction: {coulomb: 1e-4 N m}}\n"    // 4
    "  - {name: rw2, inertia: 0.03, friction: {coulomb: 2e-4 N m}}\n"    // 5
    "  - {inertia: 0.04}\n"                                              // 6
    "sensors: []\n";                                                     // 7

YAML::Node doc() { return YAML::Load(kDoc); }

std::string error_of(const std::string& path) {
  try {
    (void)resolve_key_path(doc(), path, "f.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(KeyPath, ParsesKeysIndicesNamesAndAll) {
  const auto s = parse_key_path("a.b[2].c[rw1].d[*]");
  ASSERT_EQ(s.size(), 7u);
  EXPECT_TRUE(s[0].is_key());
  EXPECT_EQ(s[1].key, "b");
  EXPECT_EQ(s[2].kind, KeyStep::Kind::index);
  EXPECT_EQ(s[2].index, 2u);
  EXPECT_EQ(s[4].kind, KeyStep::Kind::name);
  EXPECT_EQ(s[4].key, "rw1");
  EXPECT_EQ(s[6].kind, KeyStep::Kind::all);
  EXPECT_EQ(key_path_text(s), "a.b[2].c[rw1].d[*]");
  EXPECT_THROW(parse_key_path("run..x"), std::invalid_argument);
  EXPECT_THROW(parse_key_path("a["), std::invalid_argument);
  EXPECT_THROW(parse_key_path("a[]"), std::invalid_argument);
  EXPECT_THROW(parse_key_path(""), std::invalid_argument);
  EXPECT_THROW(parse_key_path("a[1234567890]"), std::invalid_argument);
}

TEST(KeyPath, FindsAListElementByNameAndByIndex) {
  const auto by_name = resolve_key_path(doc(), "actuators[rw2].friction.coulomb", "f.yaml");
  ASSERT_EQ(by_name.size(), 1u);
  EXPECT_TRUE(by_name[0].exists);
  EXPECT_EQ(by_name[0].value.Scalar(), "2e-4 N m");
  EXPECT_EQ(by_name[0].path, "actuators[rw2].friction.coulomb");
  EXPECT_EQ(by_name[0].line, 5);
  ASSERT_EQ(by_name[0].steps.size(), 4u);
  EXPECT_EQ(by_name[0].steps[1].index, 1u);  // the name resolved to its index
  const auto by_index = resolve_key_path(doc(), "actuators[1].inertia", "f.yaml");
  ASSERT_EQ(by_index.size(), 1u);
  EXPECT_EQ(by_index[0].value.Scalar(), "0.03");
  EXPECT_EQ(by_index[0].path, "actuators[rw2].inertia");  // shown by name where the element has one
}

TEST(KeyPath, AllElementsInListOrderWithMissingKeys) {
  const auto t = resolve_key_path(doc(), "actuators[*].inertia", "f.yaml");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].path, "actuators[rw1].inertia");
  EXPECT_EQ(t[1].path, "actuators[rw2].inertia");
  EXPECT_EQ(t[2].path, "actuators[2].inertia");  // no name: by index
  EXPECT_EQ(t[2].value.Scalar(), "0.04");
  // the third element has no friction: a missing key (and section) is a target that does not exist
  const auto f = resolve_key_path(doc(), "actuators[*].friction.coulomb", "f.yaml");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_TRUE(f[0].exists);
  EXPECT_TRUE(f[1].exists);
  EXPECT_FALSE(f[2].exists);
  EXPECT_EQ(f[2].path, "actuators[2].friction.coulomb");
  EXPECT_EQ(f[2].line, 6);
}

TEST(KeyPath, ErrorsNameTheFileLineAndKey) {
  // a block list starts at its first "- " (line 4), a flow list or scalar where it is written
  EXPECT_EQ(error_of("actuators[rw9].inertia"),
            "f.yaml:4: actuators[rw9]: expected the name of an element of the list (rw1, rw2); did you mean 'rw1'?, got 'rw9'");
  EXPECT_EQ(error_of("actuators[3].inertia"), "f.yaml:4: actuators[3]: expected an index below 3 (the list's length), got 3");
  EXPECT_EQ(error_of("name.x"), "f.yaml:1: name: expected a mapping that can hold the key 'x', got \"t\"");
  EXPECT_EQ(error_of("sensors[*].bias"), "f.yaml:7: sensors[*]: expected a list with at least one element, got an empty list");
  EXPECT_EQ(error_of("spacecraft.mass[0]"), "f.yaml:2: spacecraft.mass: expected a list to index with [0], got \"500 kg\"");
  EXPECT_EQ(error_of("missing[0].x"), "f.yaml:1: missing: expected a list that exists (to index into it), got nothing (key missing)");
  EXPECT_EQ(error_of("a..b"), "f.yaml: key path 'a..b': expected a key between separators");
}

TEST(KeyPath, WalkStopsAtAMissingKeyAndRefusesAll) {
  const YAML::Node d = doc();
  const KeyWalk w = walk_key_path(d, parse_key_path("actuators[rw1].friction.viscous"), "f.yaml");
  EXPECT_EQ(w.found, 3u);
  ASSERT_EQ(w.resolved.size(), 3u);
  EXPECT_EQ(w.resolved[1].index, 0u);
  EXPECT_THROW(walk_key_path(d, parse_key_path("actuators[*].inertia"), "f.yaml"), ScenarioError);
}

TEST(KeyPath, SetWritesTheValueAndCreatesMissingSections) {
  YAML::Node d = doc();
  set_key_path(d, resolve_key_path(d, "actuators[rw2].friction.coulomb", "f.yaml")[0].steps, YAML::Node("3e-4"));
  EXPECT_EQ(resolve_key_path(d, "actuators[rw2].friction.coulomb", "f.yaml")[0].value.Scalar(), "3e-4");
  const auto miss = resolve_key_path(d, "actuators[2].friction.coulomb", "f.yaml")[0];
  set_key_path(d, miss.steps, YAML::Node("5e-4"));
  const auto now = resolve_key_path(d, "actuators[2].friction.coulomb", "f.yaml")[0];
  EXPECT_TRUE(now.exists);
  EXPECT_EQ(now.value.Scalar(), "5e-4");
  // the other nodes keep their place in the file (the line of rw1's friction)
  EXPECT_EQ(resolve_key_path(d, "actuators[rw1].friction.coulomb", "f.yaml")[0].line, 4);
  // and the Node view of the edited tree reads the new value in SI
  const Node n = Node::load_string(kDoc, "f.yaml");
  YAML::Node nd = n.yaml();
  set_key_path(nd, parse_key_path("spacecraft.mass"), YAML::Node("600"));
  EXPECT_DOUBLE_EQ(n.child("spacecraft").quantity("mass", dim::mass), 600.0);
}

}  // namespace
}  // namespace kosmodyn::scenario
