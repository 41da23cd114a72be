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
            "s.yaml:4: integrator.rtol: expected a number > 0, got \"-1\"");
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
    EXPECT_EQ(std::string(e.what()), "s.yaml:1: (top level): expected a consistent picky scenario, got PickyModel: omega must be rational");
  }
}
