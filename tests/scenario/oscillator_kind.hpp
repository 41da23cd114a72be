#pragma once
// Test-only scenario kind "oscillator": x'' = -omega^2 x, with an optional output that turns
// NaN after a given time (to test that a non-finite output fails the run). Used to exercise
// the registry, the recorder and the runner; not part of the library.
#include <cmath>

#include "kosmodyn/scenario/registry.hpp"

namespace kosmodyn::test {

class OscillatorSystem final : public sim::HybridSystem {
 public:
  OscillatorSystem(double omega, double nan_after_s) : omega_(omega), nan_after_s_(nan_after_s) {}
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t i) const override { return i == 0 ? "x" : "v"; }
  sim::RhsStatus derivatives(double, const sim::Vector& x, sim::Vector& xdot) const override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
    return sim::RhsStatus::Ok;
  }
  std::vector<sim::SignalDecl> signals() const override { return {{"x", "m"}, {"v", "m/s"}, {"probe", "1"}}; }
  void outputs(double t, const sim::Vector& x, sim::Vector& y) const override {
    y[0] = x[0];
    y[1] = x[1];
    y[2] = t > nan_after_s_ ? std::nan("") : 1.0;
  }
  bool has_invariants() const override { return true; }
  double energy(double, const sim::Vector& x) const override { return 0.5 * x[1] * x[1] + 0.5 * omega_ * omega_ * x[0] * x[0]; }

 private:
  double omega_, nan_after_s_;
};

struct OscillatorSpec {
  double omega = 0, x0 = 0, v0 = 0, nan_after = 0;
};

inline const scenario::FieldTable<OscillatorSpec>& oscillator_table() {
  using namespace scenario;
  static const FieldTable<OscillatorSpec> t{
      "oscillator", "Top-level keys of the test kind `oscillator`.",
      {
          quantity(&OscillatorSpec::omega, "omega", dim::angular_rate, required, Range::positive(), "Natural frequency"),
          quantity(&OscillatorSpec::x0, "x0", dim::length, 1.0, Range{}, "Initial position"),
          quantity(&OscillatorSpec::v0, "v0", dim::velocity, 0.0, Range{}, "Initial velocity"),
          quantity(&OscillatorSpec::nan_after, "nan_after", dim::time, 1e300, Range{}, "Output 'probe' is NaN after this time"),
      }};
  return t;
}

class OscillatorJob final : public scenario::Job {
 public:
  OscillatorJob(const OscillatorSpec& s, const scenario::CommonSpec& c) : Job(c), spec_(s), system_(s.omega, s.nan_after) {}
  sim::HybridSystem& system() override { return system_; }
  sim::Vector initial_state() const override { return (sim::Vector(2) << spec_.x0, spec_.v0).finished(); }
  void add_results(const sim::RunResult& r, nlohmann::json& results, std::vector<std::string>& warnings) const override {
    results["periods"] = r.t_end_s * spec_.omega / (2.0 * 3.14159265358979323846);
    if (spec_.x0 == 0.0 && spec_.v0 == 0.0) warnings.push_back("oscillator at rest: nothing moves");
  }

 private:
  OscillatorSpec spec_;
  OscillatorSystem system_;
};

inline scenario::KindInfo oscillator_kind() {
  return {"oscillator", "Test-only harmonic oscillator.", &oscillator_table(),
          [](const scenario::Node& root, const scenario::CommonSpec& common) -> std::unique_ptr<scenario::Job> {
            return std::make_unique<OscillatorJob>(oscillator_table().read(root), common);
          }};
}

inline scenario::Registry test_registry() {
  scenario::Registry r;
  r.add(oscillator_kind());
  return r;
}

}  // namespace kosmodyn::test
