#pragma once
// summary.json: what a run did, in one JSON document.
//
//   {
//     "kosmodyn_version": "0.1.0",
//     "scenario": {"file", "sha256", "name", "kind", "description"},
//     "integrator": {"method", "rtol", "atol", "fixed_step_s", "max_step_s" (null = unlimited)},
//     "run": {"ok", "failure" (only when !ok), "t0_s", "t_final_s", "t_end_s",
//             "output_interval_s", "wall_time_s", "steps", "rejected_steps",
//             "rhs_evaluations", "jacobian_evaluations", "output_rows"},
//     "events": [{"t_s", "name", "index"}],
//     "final": {"<signal>": {"value", "unit"}},              (absent when the end state is not finite)
//     "invariants": {...}                                     (when the system has them)
//     "results": {...kind-specific...},
//     "warnings": ["..."]
//   }
//
// Every number is finite: a non-finite value is refused (IntegrationError / std::domain_error)
// rather than written as null.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct RunMetadata {
  std::string scenario_file;
  std::string scenario_sha256;
  std::string scenario_name;
  std::string kind;
  std::string description;
};

struct SummaryInputs {
  const HybridSystem* system = nullptr;
  const RunOptions* options = nullptr;
  const RunResult* result = nullptr;
  const Vector* x0 = nullptr;       ///< initial state, for the invariant audit
  RunMetadata metadata;
  std::size_t output_rows = 0;
  nlohmann::json results = nlohmann::json::object();  ///< kind-specific
  std::vector<std::string> warnings;
};

/// Builds the summary. Final values and invariants are computed from result.x_end (when the
/// run ended with a finite state). Throws IntegrationError if a final output is not finite.
nlohmann::json make_summary(const SummaryInputs& in);

/// Writes `summary` (pretty-printed) to `path`; throws std::runtime_error on an I/O error and
/// std::domain_error if any number in it is not finite.
void write_summary(const nlohmann::json& summary, const std::string& path);

/// True when every number in j is finite.
bool all_numbers_finite(const nlohmann::json& j);

}  // namespace kosmodyn::sim
