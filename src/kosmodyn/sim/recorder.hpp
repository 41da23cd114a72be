#pragma once
// The CSV recorder: an Observer that writes timeseries.csv.
//
//   t [s],w_x [rad/s],w_y [rad/s],...          header from HybridSystem::signals()
//   0,0.1,0,...                                  one row per grid point, per event (before and
//                                                after the handler), and at the end
//
// Numbers are written in the shortest form that reads back as the same double
// (std::to_chars), so a round trip through the file is exact. A non-finite output never
// reaches the file: observe() throws IntegrationError naming the signal and the time, and the
// row is not written.
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

/// "name [unit]" for each signal, preceded by "t [s]" (the CSV header cells).
std::vector<std::string> csv_header_cells(const std::vector<SignalDecl>& signals);
/// Shortest round-trip decimal text of a double.
std::string format_double(double v);

/// Throws IntegrationError(t, "output 'name [unit]' is NaN") for the first
/// non-finite entry of y.
void check_outputs_finite(const std::vector<SignalDecl>& signals, double t, const Vector& y);

class CsvRecorder final : public Observer {
 public:
  /// Opens (truncates) `path` and writes the header. Throws std::runtime_error if the file
  /// cannot be written.
  CsvRecorder(const HybridSystem& system, const std::string& path);
  void observe(double t, const Vector& x, OutputReason reason) override;
  /// Flushes and closes; throws std::runtime_error on a write error. Called by the destructor
  /// too (which swallows errors).
  void close();
  ~CsvRecorder() override;
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  std::size_t rows() const { return rows_; }
  bool has_row() const { return rows_ > 0; }
  double last_time() const { return last_t_; }
  const Vector& last_outputs() const { return y_last_; }

 private:
  const HybridSystem& system_;
  std::vector<SignalDecl> signals_;
  std::string path_;
  std::ofstream out_;
  Vector y_, y_last_;
  double last_t_ = 0.0;
  std::size_t rows_ = 0;
  std::string line_, line_prev_;
  // cell_begin_[i]: where output i's text starts in line_prev_ (after its comma); the last
  // entry is the end of the row (its newline + 1), so cell i is [begin_i, begin_{i+1} - 1).
  std::vector<std::size_t> cell_begin_, cell_begin_next_;
};

}  // namespace kosmodyn::sim
