#pragma once
// Helpers for the tests of the report's spacecraft plots (src/kosmodyn/report/attitude.cpp): a
// time series whose columns are a loaded system's recorded signals (the recorder's own names, so
// that they cannot drift), and the plots' columns by name.
#include <string>
#include <vector>

#include "kosmodyn/report/attitude.hpp"
#include "kosmodyn/report/timeseries.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::testing {

/// A time series with the system's signals as columns (time first) and two rows (0 and 1 in every column).
inline report::TimeSeries columns_of(const sim::HybridSystem& sys) {
  report::TimeSeries ts;
  ts.columns.push_back({"t", "s"});
  for (const auto& d : sys.signals()) ts.columns.push_back({d.name, d.unit});
  ts.values.assign(ts.columns.size(), std::vector<double>{0.0, 1.0});
  return ts;
}

/// The names of the columns `cols` of `ts`.
inline std::vector<std::string> names(const report::TimeSeries& ts, const std::vector<std::size_t>& cols) {
  std::vector<std::string> out;
  for (std::size_t c : cols) out.push_back(ts.columns[c].name);
  return out;
}

/// The plot `id` of `s` (the first one), or nullptr.
inline const report::AttitudePlot* plot(const report::AttitudeSection& s, const std::string& id) {
  for (const auto& p : s.plots)
    if (p.id == id) return &p;
  return nullptr;
}

/// The names of the columns of every plot `id` of `s`, in order (none when there is no such plot).
inline std::vector<std::string> plot_columns(const report::AttitudeSection& s, const report::TimeSeries& ts, const std::string& id) {
  std::vector<std::string> out;
  for (const auto& p : s.plots)
    if (p.id == id)
      for (std::size_t c : p.columns) out.push_back(ts.columns[c].name);
  return out;
}

}  // namespace kosmodyn::testing
