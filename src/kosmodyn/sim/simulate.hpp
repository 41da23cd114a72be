#pragma once
// The hybrid loop: integrate, locate events, run sampled components, record.
#include <functional>
#include <string>
#include <vector>

#include "kosmodyn/sim/integrator.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct RunOptions {
  double t0_s = 0.0;
  double t_final_s = 1.0;
  double output_interval_s = 0.1;  ///< recorder grid t0 + k * interval (integer counts)
  double event_time_tolerance_s = 1e-10;  ///< located event times are within this of the root
  /// More than this many events in a row, each within event_time_tolerance_s of the previous
  /// one, is reported as a failure (Zeno behaviour, e.g. a chattering relay) instead of a hang.
  int max_events_at_one_time = 100;
  IntegratorOptions integrator;
};

/// Why a sample of the state reaches an observer.
enum class OutputReason { Initial, Grid, EventBefore, EventAfter, Sample, Final };

struct EventRecord {
  double t_s;
  std::size_t index;
  std::string name;
};

struct RunResult {
  bool ok = true;
  std::string failure;       ///< one line: time and component, when !ok
  double t_end_s = 0.0;      ///< time the run ended (t_final or a Stop event or the failure)
  Vector x_end;
  StepperStats stats;
  std::vector<EventRecord> events;
  double wall_time_s = 0.0;
};

/// Receives the state at the output grid, at every event (before and after the handler) and
/// at the end. Recorders, audits and progress bars are observers.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void observe(double t, const Vector& x, OutputReason reason) = 0;
};

/// Runs `system` from x0. Never throws for an integration failure: it returns ok == false
/// with the failure message (the time and what failed). Throws std::invalid_argument for
/// inconsistent options.
RunResult simulate(HybridSystem& system, const Vector& x0, const RunOptions& options,
                   const std::vector<Observer*>& observers);

}  // namespace kosmodyn::sim
