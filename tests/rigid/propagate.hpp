#pragma once
// Test support: run a HybridSystem with the library's hybrid loop (sim::simulate) and collect
// the state on its output grid (Initial, Grid and Final observations; duplicates at one time
// dropped). Default integrator: dop853 at rtol 1e-12 (tight tolerance for the closed-form
// comparisons). A failed run throws, so a test cannot pass on a truncated trajectory.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::test {

struct Sample {
  double t;
  sim::Vector x;
};

struct PropagateOptions {
  std::string method = "dop853";
  double rtol = 1e-12;
  double atol = 1e-14;
};

class GridCollector final : public sim::Observer {
 public:
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason != sim::OutputReason::Initial && reason != sim::OutputReason::Grid && reason != sim::OutputReason::Final) return;
    if (!samples.empty() && samples.back().t == t) return;
    samples.push_back({t, x});
  }
  std::vector<Sample> samples;
};

inline std::vector<Sample> propagate(sim::HybridSystem& system, const sim::Vector& x0, double t_final,
                                     double output_interval, const PropagateOptions& opt = {},
                                     sim::StepperStats* stats = nullptr) {
  sim::RunOptions run;
  run.t0_s = 0.0;
  run.t_final_s = t_final;
  run.output_interval_s = output_interval;
  run.integrator.method = opt.method;
  run.integrator.rtol = opt.rtol;
  run.integrator.atol = opt.atol;
  GridCollector collector;
  const sim::RunResult result = sim::simulate(system, x0, run, {&collector});
  if (!result.ok) throw std::runtime_error("propagate: simulation failed: " + result.failure);
  if (stats) *stats = result.stats;
  return std::move(collector.samples);
}

}  // namespace kosmodyn::test
