// The checked YAML reader: every error kind gives the exact one-line message with the right
// file, line and key path. Files are written into a temporary directory so that the file name
// path appears in messages exactly as a user would see it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "kosmodyn/scenario/fields.hpp"
#include "kosmodyn/scenario/node.hpp"

namespace ks = kosmodyn::scenario;
namespace dim = kosmodyn::scenario::dim;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("kosmodyn_test_node_" + std::to_string(::getpid()) +
                                         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ks::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

ks::Node parse(const std::string& text) { return ks::Node::load_string(text, "t.yaml"); }

// A small table for the tests.
struct Wheel {
  double spin_rate = 0;
  Eigen::Vector3d axis{};
};
struct Body {
  double mass = 0;
  double length = 0;
  long long count = 0;
  bool enabled = false;
  std::string label, shape;
  std::optional<double> damping;
  Eigen::Vector3d w0{};
  Wheel main;
  std::vector<Wheel> wheels;
};
const ks::FieldTable<Wheel>& wheel_table() {
  static const ks::FieldTable<Wheel> t{"wheel", "A wheel.", {
      ks::quantity(&Wheel::spin_rate, "spin_rate", dim::angular_rate, ks::required, ks::Range::non_negative(), "Spin rate"),
      ks::vec3(&Wheel::axis, "axis", dim::none, Eigen::Vector3d(0, 0, 1), "Spin axis"),
  }};
  return t;
}
const ks::FieldTable<Body>& body_table() {
  static const ks::FieldTable<Body> t{"body", "A body.", {
      ks::quantity(&Body::mass, "mass", dim::mass, ks::required, ks::Range::positive(), "Mass"),
      ks::quantity(&Body::length, "length", dim::length, 2.0, ks::Range::closed(0.0, 10.0), "Length"),
      ks::integer(&Body::count, "count", 3, ks::Range::at_least(1), "Count"),
      ks::boolean(&Body::enabled, "enabled", true, "Enabled"),
      ks::text(&Body::label, "label", "none", "Label"),
      ks::choice(&Body::shape, "shape", {"box", "cylinder", "sphere"}, "box", "Shape"),
      ks::optional_quantity(&Body::damping, "damping", dim::damping, ks::Range::non_negative(), "Damping"),
      ks::vec3(&Body::w0, "initial_rate", dim::angular_rate, Eigen::Vector3d::Zero(), "Initial rate"),
      ks::section(&Body::main, "main_wheel", wheel_table(), "Main wheel"),
      ks::section_list(&Body::wheels, "wheels", wheel_table(), "Other wheels"),
  },
  [](const ks::Node& node, Body& b) {
    if (b.count > 1 && !b.enabled) node.child("count").fail("count 1 when enabled is false", std::to_string(b.count));
  }};
  return t;
}
Body read_body(const std::string& text) { return body_table().read(parse(text).child("body")); }
std::string body_error(const std::string& text) {
  return error_of([&] { read_body(text); });
}
}  // namespace

TEST(Node, FileNameAndLineFromAFile) {
  TempDir dir;
  const std::string path = dir.write("s.yaml", "# comment\norbit:\n  altitude: 500 km\n  inclination: 10 kg\n");
  const ks::Node root = ks::Node::load_file(path);
  EXPECT_EQ(root.child("orbit").quantity("altitude", dim::length), 500e3);
  EXPECT_EQ(error_of([&] { root.child("orbit").quantity("inclination", dim::angle); }),
            path + ":4: orbit.inclination: expected an angle (rad, deg), got \"10 kg\" (a mass)");
}

TEST(Node, MissingFileAndSyntaxError) {
  TempDir dir;
  const std::string missing = dir.write("x.yaml", "") + ".nope";
  EXPECT_EQ(error_of([&] { ks::Node::load_file(missing); }),
            missing + ": expected a readable scenario file, got an error opening it (No such file or directory)");
  const std::string bad = dir.write("bad.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  const std::string msg = error_of([&] { ks::Node::load_file(bad); });
  EXPECT_EQ(msg.rfind(bad + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find(": (top level): expected valid YAML, got "), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(Node, ReadsATableWithDefaults) {
  const Body b = read_body("body:\n  mass: 12 kg\n  main_wheel: {spin_rate: 3000 rpm}\n");
  EXPECT_EQ(b.mass, 12.0);
  EXPECT_EQ(b.length, 2.0);
  EXPECT_EQ(b.count, 3);
  EXPECT_TRUE(b.enabled);
  EXPECT_EQ(b.label, "none");
  EXPECT_EQ(b.shape, "box");
  EXPECT_FALSE(b.damping.has_value());
  EXPECT_EQ(b.w0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(b.main.spin_rate, 100.0 * kPi, 1e-12);
  EXPECT_EQ(b.main.axis, Eigen::Vector3d(0, 0, 1));
  EXPECT_TRUE(b.wheels.empty());
}

TEST(Node, ReadsEveryFieldKind) {
  const Body b = read_body(
      "body:\n"
      "  mass: {value: 250, unit: g}\n"
      "  length: 30 cm\n"
      "  count: 2\n"
      "  enabled: true\n"
      "  label: probe\n"
      "  shape: sphere\n"
      "  damping: 0.5 N s/m\n"
      "  initial_rate: [1 deg/s, 0, -0.5]\n"
      "  main_wheel: {spin_rate: 1, axis: [1, 0, 0]}\n"
      "  wheels:\n"
      "    - {spin_rate: 2 rad/s}\n"
      "    - spin_rate: {value: 60, unit: rpm}\n"
      "      axis: {value: [0, 1, 0], unit: \"1\"}\n");
  EXPECT_EQ(b.mass, 0.25);
  EXPECT_NEAR(b.length, 0.3, 1e-16);
  EXPECT_EQ(b.count, 2);
  EXPECT_EQ(b.label, "probe");
  EXPECT_EQ(b.shape, "sphere");
  EXPECT_EQ(*b.damping, 0.5);
  EXPECT_NEAR(b.w0[0], kPi / 180.0, 1e-18);
  EXPECT_EQ(b.w0[2], -0.5);
  ASSERT_EQ(b.wheels.size(), 2u);
  EXPECT_EQ(b.wheels[0].spin_rate, 2.0);
  EXPECT_NEAR(b.wheels[1].spin_rate, 2.0 * kPi, 1e-15);
  EXPECT_EQ(b.wheels[1].axis, Eigen::Vector3d(0, 1, 0));
}

TEST(Node, RequiredKeyMissing) {
  EXPECT_EQ(body_error("body:\n  length: 1\n"), "t.yaml:1: body.mass: expected a mass (kg, g), got nothing (key missing)");
  // A missing section reads as empty, so its first required key is reported under its path.
  EXPECT_EQ(body_error("body:\n  mass: 1\n"),
            "t.yaml:1: body.main_wheel.spin_rate: expected an angular rate (rad/s, deg/s, rpm), got nothing (key missing)");
}

TEST(Node, UnknownKeyWithSuggestion) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  lenght: 2\n"), "t.yaml:3: body.lenght: expected a known key (did you mean 'length'?), got 'lenght'");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel:\n    spin_rate: 1\n    axes: [1, 0, 0]\n"),
            "t.yaml:5: body.main_wheel.axes: expected a known key (did you mean 'axis'?), got 'axes'");
}

TEST(Node, UnknownKeyWithoutSuggestionListsKeys) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel: {spin_rate: 1, colour: red}\n"),
            "t.yaml:3: body.main_wheel.colour: expected one of the keys axis, spin_rate, got 'colour'");
}

TEST(Node, DuplicateKey) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  mass: 2\n"), "t.yaml:3: body.mass: expected each key once, got 'mass' again (first on line 2)");
}

TEST(Node, Ranges) {
  EXPECT_EQ(body_error("body:\n  mass: -3 kg\n"), "t.yaml:2: body.mass: expected a mass > 0 kg, got \"-3 kg\"");
  EXPECT_EQ(body_error("body:\n  mass: 0\n"), "t.yaml:2: body.mass: expected a mass > 0 kg, got \"0\"");
  EXPECT_EQ(body_error("body:\n  mass: -3000 g\n"), "t.yaml:2: body.mass: expected a mass > 0 kg, got \"-3000 g\" (= -3 kg)");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  length: 11 m\n"), "t.yaml:3: body.length: expected a length in [0, 10] m, got \"11 m\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  count: 0\n"), "t.yaml:3: body.count: expected an integer >= 1, got \"0\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel: {spin_rate: -1 rpm}\n"),
            "t.yaml:3: body.main_wheel.spin_rate: expected an angular rate >= 0 rad/s, got \"-1 rpm\" (= -0.10471975511965977 rad/s)");
}

TEST(Node, TypeErrors) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  count: 2.5\n"), "t.yaml:3: body.count: expected an integer, got \"2.5\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  enabled: yes\n"), "t.yaml:3: body.enabled: expected true or false, got \"yes\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  label: [a]\n"), "t.yaml:3: body.label: expected a string, got a list of 1 element");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  shape: cilinder\n"),
            "t.yaml:3: body.shape: expected one of box, cylinder, sphere (did you mean 'cylinder'?), got \"cilinder\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  shape: cone\n"), "t.yaml:3: body.shape: expected one of box, cylinder, sphere, got \"cone\"");
  EXPECT_EQ(body_error("body: 5\n"), "t.yaml:1: body: expected a mapping of keys of body, got \"5\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel: {spin_rate: 1}\n  wheels: {spin_rate: 1}\n"), "t.yaml:4: body.wheels: expected a list of wheel sections, got a mapping");
}

TEST(Node, VectorErrors) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  initial_rate: [1, 2]\n"),
            "t.yaml:3: body.initial_rate: expected a list of 3 values of an angular rate (rad/s, deg/s, rpm), got a list of 2 elements");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  initial_rate: [1, 2, 3 m]\n"),
            "t.yaml:3: body.initial_rate[2]: expected an angular rate (rad/s, deg/s, rpm), got \"3 m\" (a length)");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  initial_rate:\n    - 1\n    - 2\n    - x\n"),
            "t.yaml:6: body.initial_rate[2]: expected an angular rate (rad/s, deg/s, rpm), got \"x\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  initial_rate: {value: [1, 2, 3 rpm], unit: deg/s}\n"),
            "t.yaml:3: body.initial_rate.value[2]: expected a bare number (the unit is given once), got \"3 rpm\"");
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel: {spin_rate: 1}\n  wheels:\n    - {spin_rate: 1}\n    - {spin_rate: 2 m}\n"),
            "t.yaml:6: body.wheels[1].spin_rate: expected an angular rate (rad/s, deg/s, rpm), got \"2 m\" (a length)");
}

TEST(Node, TableCheck) {
  EXPECT_EQ(body_error("body:\n  mass: 1\n  main_wheel: {spin_rate: 1}\n  enabled: false\n  count: 2\n"),
            "t.yaml:5: body.count: expected count 1 when enabled is false, got 2");
}

TEST(Node, Matrices) {
  const auto root = parse(
      "a: [[100, 1, 0], [1, 150, 0], [0, 0, 200 kg m^2]]\n"
      "b: {value: [[1, 0, 0], [0, 2, 0], [0, 0, 3]], unit: g cm^2}\n"
      "c: [[1, 0], [0, 1], [0, 0]]\n");
  const Eigen::Matrix3d a = root.mat3("a", dim::inertia);
  EXPECT_EQ(a(0, 1), 1.0);
  EXPECT_EQ(a(1, 0), 1.0);
  EXPECT_EQ(a(2, 2), 200.0);
  const Eigen::Matrix3d b = root.mat3("b", dim::inertia);
  EXPECT_NEAR(b(2, 2), 3e-7, 1e-22);
  EXPECT_EQ(error_of([&] { root.mat3("c", dim::inertia); }), "t.yaml:3: c[0]: expected a row of 3 values, got a list of 2 elements");
}

TEST(Node, QuantityLists) {
  const auto root = parse("a: [1 km, 2 m]\nb: {value: [1, 2], unit: min}\nc: [1, -1]\n");
  EXPECT_EQ(root.child("a").as_quantity_list(dim::length), (std::vector<double>{1000.0, 2.0}));
  EXPECT_EQ(root.child("b").as_quantity_list(dim::time), (std::vector<double>{60.0, 120.0}));
  EXPECT_EQ(error_of([&] { root.child("c").as_quantity_list(dim::length, ks::Range::positive()); }),
            "t.yaml:3: c[1]: expected a length > 0 m, got \"-1\"");
}

TEST(Node, WithKnownKeysAcceptsAndSuggests) {
  const auto root = parse("mass: 1\nname: x\nintegrater: {}\n");
  const ks::Node view = root.with_known_keys({"name", "integrator"});
  EXPECT_EQ(error_of([&] { view.reject_unknown_keys({"mass"}); }),
            "t.yaml:3: integrater: expected a known key (did you mean 'integrator'?), got 'integrater'");
  const auto ok = parse("mass: 1\nname: x\n");
  EXPECT_NO_THROW(ok.with_known_keys({"name"}).reject_unknown_keys({"mass"}));
}

TEST(Node, ClosestMatch) {
  EXPECT_EQ(ks::closest_match("altitud", {"altitude", "inclination"}), "altitude");
  EXPECT_EQ(ks::closest_match("xyz", {"altitude", "inclination"}), std::nullopt);
  EXPECT_EQ(ks::closest_match("Mass", {"mass"}), "mass");
}

TEST(Node, RangeText) {
  EXPECT_EQ(ks::Range::positive().text("kg"), "> 0 kg");
  EXPECT_EQ(ks::Range::non_negative().text(), ">= 0");
  EXPECT_EQ(ks::Range::closed(0, 1).text(), "in [0, 1]");
  EXPECT_EQ(ks::Range::half_open(0, 360).text("deg"), "in [0, 360) deg");
  EXPECT_TRUE(ks::Range::half_open(0, 1).contains(0.0));
  EXPECT_FALSE(ks::Range::half_open(0, 1).contains(1.0));
  EXPECT_FALSE(ks::Range::positive().contains(std::nan("")));
}

TEST(Node, FieldDocsComeFromTheTable) {
  const auto docs = body_table().field_docs();
  ASSERT_EQ(docs.size(), 10u);
  EXPECT_EQ(docs[0].key, "mass");
  EXPECT_EQ(docs[0].type, "mass");
  EXPECT_EQ(docs[0].unit, "kg");
  EXPECT_EQ(docs[0].range, "> 0");
  EXPECT_EQ(docs[0].default_text, "required");
  EXPECT_EQ(docs[1].default_text, "2 m");
  EXPECT_EQ(docs[5].type, "one of: box, cylinder, sphere");
  EXPECT_EQ(docs[7].default_text, "[0, 0, 0] rad/s");
  EXPECT_EQ(docs[8].child, &wheel_table());
}

TEST(Node, AssigningAViewDoesNotChangeTheDocument) {
  // yaml-cpp's own YAML::Node::operator= writes through to the referenced node; a Node view
  // must rebind instead, or reading a key could silently rewrite the scenario in memory.
  const ks::Node root = parse("a: {value: [1, 2, 3], unit: m}\nb: 5\n");
  ks::Node view = root.child("a");
  view = root.child("b");
  EXPECT_EQ(view.as_number(), 5.0);
  EXPECT_TRUE(root.child("a").is_map());
  EXPECT_EQ(root.child("a").as_vec3(dim::length), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.child("b").as_number(), 5.0);
}

// ---- text and documents (issue 19) ------------------------------------------------------

TEST(NodeText, SecondDocumentIsRefused) {
  EXPECT_EQ(error_of([] { parse("a: 1\n---\nb: 2\n"); }),
            "t.yaml:2: (top level): expected one YAML document per scenario file, got a second document (after '---')");
  EXPECT_NE(error_of([] { parse("a: 1\n---\n"); }).find("expected one YAML document"), std::string::npos);
  EXPECT_EQ(error_of([] { parse("---\na: 1\n...\n"); }), "(no error)");
}

TEST(NodeText, TagsAreRefusedWithTheirKey) {
  EXPECT_EQ(error_of([] { parse("body:\n  mass: !foo 2\n"); }),
            "t.yaml:2: body.mass: expected a value without a YAML tag (kosmodyn reads no tags; write the value "
            "plainly), got the tag '!foo'");
  EXPECT_EQ(error_of([] { parse("body:\n  list: [1, !!str 2]\n"); }),
            "t.yaml:2: body.list[1]: expected a value without a YAML tag (kosmodyn reads no tags; write the value "
            "plainly), got the tag '!!str'");
  EXPECT_NE(error_of([] { parse("body: !!map\n  a: 1\n"); }).find("t.yaml:1: body: expected a value without a YAML tag"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse("!!str key: 1\n"); }).find("t.yaml:1: key: expected a value without"), std::string::npos);
  // Quoted and plain values, anchors and aliases are not tags.
  EXPECT_EQ(error_of([] { parse("a: &x 'q'\nb: *x\nc: \"2\"\n"); }), "(no error)");
}

TEST(NodeText, NonUtf8IsRefusedWithLineAndKey) {
  EXPECT_EQ(error_of([] { parse("name: ok\ndescription: caf\xe9 au lait\n"); }),
            "t.yaml:2: description: expected text in UTF-8, got the byte \\xe9 that is not UTF-8 (\"caf\\xe9 au lait\")");
  EXPECT_EQ(error_of([] { parse("body:\n  - {x: 1}\n  - {x: \"\xff\"}\n"); }),
            "t.yaml:3: body[1].x: expected text in UTF-8, got the byte \\xff that is not UTF-8 (\"\\xff\")");
  EXPECT_NE(error_of([] { parse("body:\n  n\xc3\x28: 1\n"); }).find("t.yaml:2: body.n\\xc3(: expected a key in UTF-8"),
            std::string::npos);
  // A comment has no key: the line is still named.
  EXPECT_NE(error_of([] { parse("a: 1\n# \xed\xa0\x80 surrogate\n"); }).find("t.yaml:2: (top level): expected text in UTF-8"),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse("description: \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x80\n"); }), "(no error)");
  EXPECT_TRUE(ks::is_utf8("\xf4\x8f\xbf\xbf"));
  EXPECT_FALSE(ks::is_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(ks::is_utf8("\xc0\xaf"));          // overlong
  EXPECT_FALSE(ks::is_utf8("\xe2\x82"));          // truncated
}

TEST(NodeText, NonUtf8FileNameIsRefused) {
  TempDir dir;
  const std::string path = dir.write("bad\xff.yaml", "a: 1\n");
  const std::string msg = error_of([&] { ks::Node::load_file(path); });
  EXPECT_NE(msg.find("bad\\xff.yaml: expected a file name in UTF-8"), std::string::npos) << msg;
  EXPECT_TRUE(ks::is_utf8(msg));
}

TEST(NodeText, SizeLimit) {
  TempDir dir;
  const std::string big(ks::kMaxScenarioBytes + 10, '#');
  const std::string path = dir.write("big.yaml", big);
  EXPECT_EQ(error_of([&] { ks::Node::load_file(path); }),
            path + ":1: (top level): expected a scenario file of at most 4 MiB, got a larger file");
  EXPECT_EQ(error_of([&] { ks::Node::load_string(big, "s.yaml"); }),
            "s.yaml:1: (top level): expected a scenario text of at most 4 MiB, got " + std::to_string(big.size()) +
                " bytes");
}

TEST(NodeText, AliasBombIsCheap) {
  // The event walk sees each alias once; expanding this would visit 9^9 nodes.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  EXPECT_EQ(error_of([&] { parse(text); }), "(no error)");
}

// Issue 19: a subnormal double is refused in a unit-once list and in a matrix given with one unit,
// as it is for a scalar (Registry.SubnormalNumbersAreRefusedAtEveryKey).
TEST(Node, SubnormalNumbersAreRefusedInListsAndMatrices) {
  const auto root = parse("a: {value: [1, 4.9e-324], unit: m}\nb: {value: [[1, 0, 0], [0, 1e-310, 0], [0, 0, 1]], unit: kg m^2}\n");
  const std::string refused = "expected a number that is 0 or of magnitude at least 2.2e-308 (a subnormal double has lost precision)";
  EXPECT_EQ(error_of([&] { root.child("a").as_quantity_list(dim::length); }), "t.yaml:1: a.value[1]: " + refused + ", got \"4.9e-324\"");
  EXPECT_EQ(error_of([&] { root.mat3("b", dim::inertia); }), "t.yaml:2: b.value[1][1]: " + refused + ", got \"1e-310\"");
}
