// Scenario kinds and the common keys: selection by `kind:`, the exact error lines, defaults.
#include <gtest/gtest.h>

#include <limits>

#include "kosmodyn/scenario/registry.hpp"
#include "oscillator_kind.hpp"

namespace ks = kosmodyn::scenario;

namespace {

const char* kGood =
    "name: osc\n"
    "description: a test oscillator\n"
    "kind: oscillator\n"
    "integrator: {method: rk4, fixed_step: 1 ms}\n"
    "run:\n"
    "  t_final: 2 s\n"
    "  output_interval: 100 ms\n"
    "omega: 1 rad/s\n";

std::string load_error(const std::string& text) {
  try {
    ks::load_scenario_text(text, "s.yaml", kosmodyn::test::test_registry());
  } catch (const ks::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(Registry, LoadsAScenario) {
  const auto s = ks::load_scenario_text(kGood, "s.yaml", kosmodyn::test::test_registry());
  EXPECT_EQ(s.common.name, "osc");
  EXPECT_EQ(s.common.description, "a test oscillator");
  EXPECT_EQ(s.common.kind, "oscillator");
  const auto& o = s.job->run_options();
  EXPECT_EQ(o.t0_s, 0.0);
  EXPECT_EQ(o.t_final_s, 2.0);
  EXPECT_EQ(o.output_interval_s, 0.1);
  EXPECT_EQ(o.integrator.method, "rk4");
  EXPECT_EQ(o.integrator.fixed_step_s, 1e-3);
  // Defaults documented in the integrator table.
  EXPECT_EQ(o.integrator.rtol, 1e-9);
  EXPECT_EQ(o.integrator.atol, 1e-12);
  EXPECT_EQ(o.integrator.max_step_s, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.job->initial_state(), (kosmodyn::sim::Vector(2) << 1.0, 0.0).finished());
  // FIPS 180-2 has no vector for this text; check the digest against an independent value
  // for a known text below and here only its form.
  EXPECT_EQ(s.sha256.size(), 64u);
  EXPECT_EQ(s.sha256, ks::sha256_hex(kGood));
}

TEST(Registry, Sha256KnownVectors) {
  // FIPS 180-2, Appendix B.1 ("abc") and the empty message.
  EXPECT_EQ(ks::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(ks::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Registry, KindErrors) {
  EXPECT_EQ(load_error(replace(kGood, "kind: oscillator\n", "")), "s.yaml:1: kind: expected one of oscillator, got nothing (key missing)");
  EXPECT_EQ(load_error(replace(kGood, "kind: oscillator", "kind: oscilator")),
            "s.yaml:3: kind: expected one of oscillator (did you mean 'oscillator'?), got \"oscilator\"");
  EXPECT_EQ(load_error(""), "s.yaml:1: (top level): expected a mapping of scenario keys (name, kind, run, ...), got an empty value");
  EXPECT_EQ(load_error("- a\n- b\n"), "s.yaml:1: (top level): expected a mapping of scenario keys (name, kind, run, ...), got a list of 2 elements");
}

TEST(Registry, CommonKeyErrors) {
  EXPECT_EQ(load_error(replace(kGood, "name: osc\n", "")), "s.yaml:1: name: expected a string, got nothing (key missing)");
  EXPECT_EQ(load_error(replace(kGood, "name: osc", "name: a/b")), "s.yaml:1: name: expected a name of letters, digits, '_', '-' and '.', got \"a/b\"");
  EXPECT_EQ(load_error(replace(kGood, "method: rk4", "method: rk45")),
            "s.yaml:4: integrator.method: expected one of rk4, dopri5, dop853, cvode, arkode-erk, imex-ark, imex-dop853 (did you mean 'rk4'?), got \"rk45\"");
  EXPECT_EQ(load_error(replace(kGood, "fixed_step: 1 ms", "fixed_step: 1 mm")),
            "s.yaml:4: integrator.fixed_step: expected a time (s, min, h, day), got \"1 mm\" (a length)");
  EXPECT_EQ(load_error(replace(kGood, "fixed_step: 1 ms", "fixed_step: 1 ms, rtol: -1")),
            "s.yaml:4: integrator.rtol: expected a number in [1e-14, 0.1], got \"-1\"");
  EXPECT_EQ(load_error(replace(kGood, "  t_final: 2 s\n", "")), "s.yaml:5: run.t_final: expected a time (s, min, h, day), got nothing (key missing)");
  EXPECT_EQ(load_error(replace(kGood, "  t_final: 2 s", "  t_final: 0")), "s.yaml:6: run.t_final: expected a time > 0 s, got \"0\"");
  EXPECT_EQ(load_error(replace(kGood, "run:\n  t_final: 2 s\n  output_interval: 100 ms\n", "")),
            "s.yaml:1: run.t_final: expected a time (s, min, h, day), got nothing (key missing)");
  EXPECT_EQ(load_error(replace(kGood, "  output_interval: 100 ms", "  output_interval: 1 ns")),
            "s.yaml:7: run.output_interval: expected a time (s, min, h, day), got \"1 ns\" (unknown unit 'ns')");
  EXPECT_EQ(load_error(replace(kGood, "  output_interval: 100 ms", "  output_interval: 1e-9")),
            "s.yaml:7: run.output_interval: expected at most 1e8 output rows (t_final / output_interval), got 2000000000 rows");
}

TEST(Registry, UnknownTopLevelKeysAreRejectedWithSuggestionsFromBothTables) {
  // A typo of a common key, of a kind key, and an unrelated key.
  EXPECT_EQ(load_error(std::string(kGood) + "integrater: {}\n"),
            "s.yaml:9: integrater: expected a known key (did you mean 'integrator'?), got 'integrater'");
  EXPECT_EQ(load_error(std::string(kGood) + "omgea: 1\n"), "s.yaml:9: omgea: expected a known key (did you mean 'omega'?), got 'omgea'");
  EXPECT_EQ(load_error(std::string(kGood) + "colour: red\n"),
            "s.yaml:9: colour: expected one of the keys description, integrator, kind, name, nan_after, omega, run, v0, x0, got 'colour'");
}

TEST(Registry, KindKeyErrors) {
  EXPECT_EQ(load_error(replace(kGood, "omega: 1 rad/s", "omega: 1 Hz")),
            "s.yaml:8: omega: expected an angular rate (rad/s, deg/s, rpm), got \"1 Hz\" (a rate)");
  EXPECT_EQ(load_error(replace(kGood, "omega: 1 rad/s\n", "")),
            "s.yaml:1: omega: expected an angular rate (rad/s, deg/s, rpm), got nothing (key missing)");
}

TEST(Registry, DuplicateKindIsAProgrammingError) {
  ks::Registry r;
  r.add(kosmodyn::test::oscillator_kind());
  EXPECT_THROW(r.add(kosmodyn::test::oscillator_kind()), std::invalid_argument);
  EXPECT_EQ(r.names(), std::vector<std::string>{"oscillator"});
}

TEST(Registry, AModelConstructorRefusalIsStillOneScenarioLine) {
  // A kind whose model rejects a value its table let through (std::invalid_argument): the
  // loader still reports one ScenarioError line with the file, never a crash.
  ks::Registry r;
  r.add({"picky", "Rejects everything.", &kosmodyn::test::oscillator_table(),
         [](const ks::Node&, const ks::CommonSpec&) -> std::unique_ptr<ks::Job> {
           throw std::invalid_argument("PickyModel: omega must be rational");
         }});
  const std::string text = replace(kGood, "kind: oscillator", "kind: picky");
  try {
    ks::load_scenario_text(text, "s.yaml", r);
    ADD_FAILURE() << "no exception";
  } catch (const ks::ScenarioError& e) {
    // No name in the message is a key of the file: the top level is all that can be said.
    EXPECT_EQ(std::string(e.what()), "s.yaml:1: (top level): expected a consistent picky scenario, got PickyModel: omega must be rational");
  }
}

// ---- integrator ranges and the step budget (issue 19): check refuses what run would ----------

TEST(Registry, EveryIntegratorSettingHasARange) {
  const auto integ = [](const std::string& keys) {
    return load_error(replace(kGood, "integrator: {method: rk4, fixed_step: 1 ms}", "integrator: {" + keys + "}"));
  };
  EXPECT_EQ(integ("method: dopri5, max_step: 1e-300"),
            "s.yaml:4: integrator.max_step: expected a time >= 1e-09 s, got \"1e-300\"");
  EXPECT_EQ(integ("method: dopri5, rtol: 1e308"), "s.yaml:4: integrator.rtol: expected a number in [1e-14, 0.1], got \"1e308\"");
  EXPECT_EQ(integ("method: dopri5, atol: 1e308"), "s.yaml:4: integrator.atol: expected a number in [1e-20, 1], got \"1e308\"");
  EXPECT_EQ(integ("method: dopri5, rtol: 1e-300"), "s.yaml:4: integrator.rtol: expected a number in [1e-14, 0.1], got \"1e-300\"");
  EXPECT_EQ(integ("method: dopri5, atol: 1e-300"), "s.yaml:4: integrator.atol: expected a number in [1e-20, 1], got \"1e-300\"");
  EXPECT_EQ(integ("method: rk4, fixed_step: 1e-300"), "s.yaml:4: integrator.fixed_step: expected a time >= 1e-09 s, got \"1e-300\"");
  EXPECT_EQ(integ("method: rk4, max_steps: 0"), "s.yaml:4: integrator.max_steps: expected an integer in [1, 1e+10], got \"0\"");
  EXPECT_EQ(integ("method: dopri5, rtol: 1e-12, atol: 1e-14, max_step: 1 s"), "(no error)");
}

TEST(Registry, StepBudgetIsCheckedAtLoad) {
  const auto integ = [](const std::string& keys, const std::string& t_final = "2 s") {
    std::string text = replace(kGood, "integrator: {method: rk4, fixed_step: 1 ms}", "integrator: {" + keys + "}");
    if (t_final != "2 s") text = replace(text, "output_interval: 100 ms", "output_interval: 100 s");
    return load_error(replace(text, "t_final: 2 s", "t_final: " + t_final));
  };
  EXPECT_EQ(integ("method: rk4, fixed_step: 1e-9, max_steps: 1000000"),
            "s.yaml:4: integrator.fixed_step: expected a step of at least t_final / max_steps = 2e-06 s "
            "(integrator.max_steps = 1000000), got 1e-09 s, 2000000000 steps for t_final 2 s");
  EXPECT_EQ(integ("method: rk4", "1e9 s"),
            "s.yaml:4: integrator: expected a step of at least t_final / max_steps = 10 s (integrator.max_steps = "
            "100000000), got 0.01 s (the default), 100000000000 steps for t_final 1e+09 s");
  EXPECT_EQ(integ("method: dopri5, max_step: 1 ms, max_steps: 1000"),
            "s.yaml:4: integrator.max_step: expected a step of at least t_final / max_steps = 0.002 s "
            "(integrator.max_steps = 1000), got 0.001 s, 2000 steps for t_final 2 s");
  EXPECT_EQ(integ("method: rk4, fixed_step: 1 ms, max_steps: 2000"), "(no error)");
  const auto s = ks::load_scenario_text(replace(kGood, "fixed_step: 1 ms", "fixed_step: 1 ms, max_steps: 5000"), "s.yaml",
                                        kosmodyn::test::test_registry());
  EXPECT_EQ(s.job->run_options().integrator.max_steps, 5000);
}

TEST(Registry, RowCountMessageDoesNotOverflow) {
  const std::string msg = load_error(replace(replace(kGood, "t_final: 2 s", "t_final: 1e300 s"), "fixed_step: 1 ms", "fixed_step: 1e290 s"));
  EXPECT_EQ(msg, "s.yaml:7: run.output_interval: expected at most 1e8 output rows (t_final / output_interval), got 1e+301 rows");
}

TEST(Registry, AModelConstructorRefusalNamesTheKeyItIsAbout) {
  // Model messages name their parameter in their own words; the loader finds it in the file.
  const ks::Node root = ks::Node::load_string(
      "name: x\nkind: k\nhub:\n  mass: 1 kg\n  inertia: [1, 2, 3]\nmodel:\n  hub_radius: 2 m\n  satellite_mass: 0 kg\n"
      "satellites:\n  count: 3\n  overrides:\n    - {index: 1}\n    - {index: 2, mass: 0}\n",
      "m.yaml");
  const auto msg = [&](const std::string& model_message) {
    try {
      ks::throw_model_error(root, "a consistent k scenario", model_message);
    } catch (const ks::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(msg("hub.inertia: expected positive moments"),
            "m.yaml:5: hub.inertia: expected a consistent k scenario, got hub.inertia: expected positive moments");
  EXPECT_EQ(msg("tether_planar: satellite_mass (m) must be a finite positive number, got 0"),
            "m.yaml:8: model.satellite_mass: expected a consistent k scenario, got tether_planar: satellite_mass (m) must be "
            "a finite positive number, got 0");
  EXPECT_EQ(msg("satellites.overrides[1].mass: expected > 0 kg"),
            "m.yaml:13: satellites.overrides[1].mass: expected a consistent k scenario, got satellites.overrides[1].mass: "
            "expected > 0 kg");
  // The longest part that is in the file: satellites[0] is the model's numbering, not a key.
  EXPECT_EQ(msg("satellites[0].stiffness: expected C = ES > 0 N"),
            "m.yaml:9: satellites: expected a consistent k scenario, got satellites[0].stiffness: expected C = ES > 0 N");
  // A component named in quotes: the list element with that name, at the key that follows.
  const ks::Node wheels = ks::Node::load_string("name: x\nrotors:\n  - name: a\n    axis: [1, 0, 0]\n  - name: wheel_y\n    axis: [0, 1e308, 0]\n", "w.yaml");
  try {
    ks::throw_model_error(wheels, "a consistent k scenario", "reaction wheel 'wheel_y': axis must be a finite non-zero vector");
  } catch (const ks::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "w.yaml:6: rotors[1].axis: expected a consistent k scenario, got reaction wheel 'wheel_y': axis "
                                     "must be a finite non-zero vector");
  }
  // A plain word inside the sentence is not taken for a key ("the run ends ..." is not run:).
  EXPECT_EQ(msg("the name of the hub is wrong"), "m.yaml:1: (top level): expected a consistent k scenario, got the name of the hub is wrong");
}

// Issue 19: `t_final: 4.9e-324 s` loaded because it is > 0. A subnormal double is refused for
// every key (scalars, unit-once lists and matrices), whatever the key's own range; 0 and the
// smallest normal double still load.
TEST(Registry, SubnormalNumbersAreRefusedAtEveryKey) {
  const std::string refused = "expected a number that is 0 or of magnitude at least 2.2e-308 (a subnormal double has lost precision)";
  EXPECT_EQ(load_error(replace(kGood, "t_final: 2 s", "t_final: 4.9e-324 s")), "s.yaml:6: run.t_final: " + refused + ", got \"4.9e-324 s\"");
  EXPECT_EQ(load_error(replace(kGood, "t_final: 2 s", "t_final: {value: -1e-310, unit: s}")),
            "s.yaml:6: run.t_final: " + refused + ", got \"-1e-310 s\"");
  // 2.2250738585072014e-308 is the smallest normal double: it passes this rule, and t_final's own
  // range then speaks (the step budget).
  EXPECT_EQ(load_error(replace(kGood, "t_final: 2 s", "t_final: 2.2250738585072014e-308 s")).find("subnormal"), std::string::npos);
}
