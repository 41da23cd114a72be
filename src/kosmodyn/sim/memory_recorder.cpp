#include "kosmodyn/sim/memory_recorder.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/sim/recorder.hpp"

namespace kosmodyn::sim {

MemoryRecorder::MemoryRecorder(const HybridSystem& system)
    : system_(system), signals_(system.signals()), columns_(signals_.size()), y_(static_cast<Eigen::Index>(signals_.size())),
      y_last_(static_cast<Eigen::Index>(signals_.size())) {}

void MemoryRecorder::reserve(std::size_t rows) {
  t_s_.reserve(rows);
  reasons_.reserve(rows);
  for (auto& c : columns_) c.reserve(rows);
}

void MemoryRecorder::reserve_for(const RunOptions& options) {
  const double span = options.t_final_s - options.t0_s;
  if (!(span > 0.0) || !(options.output_interval_s > 0.0)) return;
  const double n = std::floor(span / options.output_interval_s) + 2.0;
  // The scenario loader caps the grid at 1e8 rows; refuse to reserve absurd amounts from
  // options that did not come through it (the columns still grow on demand).
  if (n < 1e8) reserve(static_cast<std::size_t>(n));
}

void MemoryRecorder::observe(double t, const Vector& x, OutputReason reason) {
  if (reason == OutputReason::Sample) return;  // as the CSV recorder: ticks are not rows
  // After a failure the loop reports its last accepted state as Final, which can lie before
  // grid rows already taken from that step's dense output: time columns stay increasing.
  if (!t_s_.empty() && t < t_s_.back()) return;
  y_.setZero();
  system_.outputs(t, x, y_);
  check_outputs_finite(signals_, t, y_);
  if (!std::isfinite(t)) throw IntegrationError(t, "time is not finite");
  // Same row rule as CsvRecorder::observe: one row per instant, except event rows (before
  // and after the handler are both kept even when only discrete state changed).
  const bool event_row = reason == OutputReason::EventBefore || reason == OutputReason::EventAfter;
  if (!t_s_.empty() && t == t_s_.back() && (reason == OutputReason::Final || (!event_row && y_ == y_last_))) return;
  y_last_ = y_;
  t_s_.push_back(t);
  reasons_.push_back(reason);
  for (std::size_t i = 0; i < columns_.size(); ++i) columns_[i].push_back(y_[static_cast<Eigen::Index>(i)]);
}

std::size_t MemoryRecorder::find(const std::string& name) const {
  for (std::size_t i = 0; i < signals_.size(); ++i)
    if (signals_[i].name == name) return i;
  return signals_.size();
}

const std::vector<double>& MemoryRecorder::column(const std::string& name) const {
  const std::size_t i = find(name);
  if (i == signals_.size()) throw std::out_of_range("no recorded signal named '" + name + "'");
  return columns_[i];
}

void MemoryRecorder::clear() {
  t_s_.clear();
  reasons_.clear();
  for (auto& c : columns_) c.clear();
}

const char* output_reason_name(OutputReason reason) {
  switch (reason) {
    case OutputReason::Initial: return "initial";
    case OutputReason::Grid: return "grid";
    case OutputReason::EventBefore: return "event_before";
    case OutputReason::EventAfter: return "event_after";
    case OutputReason::Sample: return "sample";
    case OutputReason::Final: return "final";
  }
  return "unknown";
}

}  // namespace kosmodyn::sim
