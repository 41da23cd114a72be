#include "kosmodyn/sim/recorder.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::sim {

std::vector<std::string> csv_header_cells(const std::vector<SignalDecl>& signals) {
  std::vector<std::string> cells{"t [s]"};
  for (const auto& s : signals) cells.push_back(s.name + " [" + s.unit + "]");
  return cells;
}

std::string format_double(double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip (C++17)
  if (ec != std::errc()) throw std::logic_error("format_double: buffer too small");
  return std::string(buf, p);
}

namespace {
void append_double(std::string& s, double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) throw std::logic_error("format_double: buffer too small");
  s.append(buf, p);
}
}  // namespace

void check_outputs_finite(const std::vector<SignalDecl>& signals, double t, const Vector& y) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      const auto k = static_cast<std::size_t>(i);
      const std::string name = k < signals.size() ? signals[k].name + " [" + signals[k].unit + "]" : "y[" + std::to_string(i) + "]";
      throw IntegrationError(t, "output '" + name + "' is " + (std::isnan(y[i]) ? "NaN" : "infinite"));
    }
  }
}

CsvRecorder::CsvRecorder(const HybridSystem& system, const std::string& path)
    : system_(system), signals_(system.signals()), path_(path), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  const auto cells = csv_header_cells(signals_);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    // Names and units come from code, not from users; a comma would break the format.
    if (cells[i].find_first_of(",\"\n") != std::string::npos) throw std::logic_error("signal name with a comma or quote: " + cells[i]);
    out_ << (i ? "," : "") << cells[i];
  }
  out_ << '\n';
  y_.resize(static_cast<Eigen::Index>(signals_.size()));
  y_last_.resize(y_.size());
  cell_begin_.assign(signals_.size() + 1, 0);
  cell_begin_next_.assign(signals_.size() + 1, 0);
}

void CsvRecorder::observe(double t, const Vector& x, OutputReason reason) {
  if (reason == OutputReason::Sample) return;  // sampled-component ticks are not output rows
  system_.outputs(t, x, y_);
  check_outputs_finite(signals_, t, y_);
  if (!std::isfinite(t)) throw IntegrationError(t, "time is not finite");
  // The loop may report the same instant twice (the initial point and grid point 0, the last
  // grid point and the final state); an identical row carries no information. Event rows are
  // always written, before and after, even when the handler changed only discrete state.
  // The final state at the time of the last row is that row again, up to a sampled
  // component's tick at the same instant (e.g. a re-normalisation); one row per instant.
  const bool event_row = reason == OutputReason::EventBefore || reason == OutputReason::EventAfter;
  if (rows_ > 0 && t == last_t_ && (reason == OutputReason::Final || (!event_row && y_ == y_last_))) return;
  // Formatted in place (std::to_chars, shortest round trip): format_double's string per cell
  // was a heap allocation for most of the 20-odd-digit cells (issue 18 §5, docs/benchmarks.md).
  // A cell whose value has the same bits as in the previous row (half of fig5's cells: the
  // point masses' attitude, the flags, the locked lengths after t2) is copied from the previous
  // row's text instead of converted again: the same double gives the same text. Bits, not ==,
  // so that -0 and 0 (equal, written differently) are never confused.
  line_prev_.swap(line_);
  line_.clear();
  append_double(line_, t);
  const bool have_prev = rows_ > 0;
  for (Eigen::Index i = 0; i < y_.size(); ++i) {
    line_ += ',';
    const auto k = static_cast<std::size_t>(i);
    const std::size_t begin = line_.size();
    if (have_prev && std::bit_cast<std::uint64_t>(y_[i]) == std::bit_cast<std::uint64_t>(y_last_[i])) {
      line_.append(line_prev_, cell_begin_[k], cell_begin_[k + 1] - cell_begin_[k] - 1);
    } else {
      append_double(line_, y_[i]);
    }
    cell_begin_next_[k] = begin;
  }
  line_ += '\n';
  cell_begin_next_[y_.size()] = line_.size();
  cell_begin_.swap(cell_begin_next_);
  out_ << line_;
  if (!out_) throw std::runtime_error("write error on " + path_);
  y_last_ = y_;
  last_t_ = t;
  ++rows_;
}

void CsvRecorder::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write error on " + path_);
}

CsvRecorder::~CsvRecorder() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() is called explicitly on the good path
  }
}

}  // namespace kosmodyn::sim
