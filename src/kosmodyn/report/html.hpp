#pragma once
// report.html: one self-contained page (plots, summary, formation playback) that opens offline.
// The data are embedded as JSON; the page's script, style and the plotting library are
// compiled into kosmodyn (assets.hpp). docs/report.md describes what the page shows.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/report/timeseries.hpp"

namespace kosmodyn::report {

struct ReportOptions {
  std::size_t max_plot_points = 5000;  ///< rows per plot beyond which plot_rows() thins a series
  std::size_t max_frames = 2000;       ///< playback frames
};

/// What one report is made from.
struct RunData {
  std::string title;                    ///< shown as the page title (the run folder's name)
  TimeSeries series;
  std::optional<nlohmann::ordered_json> summary;  ///< summary.json, if the run has one
  std::string summary_source;           ///< its path, for the page header
  std::vector<std::string> notes;       ///< remarks for the reader (e.g. "no summary.json")
};

/// Reads RUN_DIR/timeseries.csv (required) and RUN_DIR/summary.json (optional). Throws
/// InputError naming the file (and line) on bad input.
RunData read_run(const std::filesystem::path& run_dir);

/// Parses summary.json text; a syntax error becomes an InputError with file, line and column.
nlohmann::ordered_json parse_summary_json(const std::string& text, const std::string& source);

/// The JSON the page reads: inputs, notes, summary, plot groups (thinned), playback, and for
/// spacecraft runs the attitude-control section (attitude.hpp; null otherwise).
nlohmann::ordered_json report_data(const RunData& run, const ReportOptions& options);

/// The complete page. Throws std::runtime_error if this kosmodyn was built without uPlot.
std::string render_report_html(const RunData& run, const ReportOptions& options);

/// read_run + render_report_html, written to RUN_DIR/report.html (via a temporary file, so a
/// failed run never leaves half a page). Returns the path written.
std::filesystem::path write_report(const std::filesystem::path& run_dir, const ReportOptions& options = {});

}  // namespace kosmodyn::report
