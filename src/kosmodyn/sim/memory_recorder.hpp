#pragma once
// The in-memory recorder: an Observer that keeps every observation of a system's signals in
// a column store (one contiguous column per signal, plus the time column and the reason).
//
// It keeps the same rows as the CSV recorder (recorder.hpp): grid points, events before and
// after the handler, the end; sampled-component ticks are not rows; one row per instant
// unless an event row; so a run held in memory and the run written to timeseries.csv agree.
// Columns grow geometrically (std::vector) from an initial reservation made from the run
// options (t_final / output_interval + 2 rows), so a plain run reallocates at most when
// events add rows. Used by the Python bindings and Monte Carlo drivers that want results
// without files.
//
// The time column never decreases: a row earlier than the last kept one (the Final state of
// a failed run, taken at the loop's last accepted step, which may precede grid rows already
// produced from that step's dense output) is not kept.
//
// Like the CSV recorder, a non-finite output is refused: observe() throws IntegrationError
// naming the signal and the time (sim::check_outputs_finite), and the row is not kept.
#include <cstddef>
#include <string>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

class MemoryRecorder final : public Observer {
 public:
  /// Records the signals of `system` (signals() is read once here). The system must outlive
  /// the recorder's observe() calls; the recorded columns do not refer to it.
  explicit MemoryRecorder(const HybridSystem& system);

  /// Reserves room for `rows` rows in every column.
  void reserve(std::size_t rows);
  /// Reserves the grid rows of a run: floor((t_final - t0) / interval) + 2 (initial and final).
  void reserve_for(const RunOptions& options);

  void observe(double t, const Vector& x, OutputReason reason) override;

  std::size_t rows() const { return t_s_.size(); }
  const std::vector<SignalDecl>& signals() const { return signals_; }
  /// Time column [s].
  const std::vector<double>& time() const { return t_s_; }
  /// Why each row was recorded.
  const std::vector<OutputReason>& reasons() const { return reasons_; }
  /// Column of signal i (in signals() order).
  const std::vector<double>& column(std::size_t i) const { return columns_.at(i); }
  /// Column of the signal named `name`; throws std::out_of_range naming the signal otherwise.
  const std::vector<double>& column(const std::string& name) const;
  /// Index of the signal named `name`, or signals().size() when absent.
  std::size_t find(const std::string& name) const;

  /// Drops every row (keeps the signal list and the reserved capacity), for reuse in a loop.
  void clear();

 private:
  const HybridSystem& system_;
  std::vector<SignalDecl> signals_;
  std::vector<double> t_s_;
  std::vector<OutputReason> reasons_;
  std::vector<std::vector<double>> columns_;
  Vector y_;       ///< output workspace, size signals().size()
  Vector y_last_;  ///< outputs of the last kept row
};

/// Short lower-case name of a reason ("initial", "grid", "event_before", "event_after",
/// "sample", "final").
const char* output_reason_name(OutputReason reason);

}  // namespace kosmodyn::sim
