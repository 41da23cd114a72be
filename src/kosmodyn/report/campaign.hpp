#pragma once
// Monte Carlo campaign report: CAMPAIGN_DIR/campaign.csv (one row per run: run index,
// parameters, success, metrics) becomes CAMPAIGN_DIR/report.html with the success rate and its
// confidence interval, histograms of every parameter and metric split by success, a scatter
// plot of any two columns, and the failed runs. docs/report.md describes the format.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/report/html.hpp"
#include "kosmodyn/report/timeseries.hpp"

namespace kosmodyn::report {

/// A campaign's run table with the role of each column.
struct CampaignTable {
  TimeSeries table;                     ///< all columns as read (no time column)
  std::optional<std::size_t> run_column;  ///< `run`, `run_index` or `index` as first column
  std::size_t success_column = 0;       ///< `success`: 1 = the run met its checks, 0 = not
  std::vector<std::size_t> parameters;  ///< columns between the run index and `success`
  std::vector<std::size_t> metrics;     ///< columns after `success`
};

/// Parses campaign.csv; errors name the file and line (e.g. a success value that is not 0/1).
CampaignTable parse_campaign_csv(std::istream& in, const std::string& source);
CampaignTable read_campaign_csv(const std::filesystem::path& file);

/// A success rate with its two-sided Wilson score interval (Wilson 1927; Newcombe 1998,
/// method 3): the p for which |p̂ − p| = z √(p(1−p)/n). Unlike p̂ ± z√(p̂(1−p̂)/n) it stays
/// inside [0, 1] and does not collapse to zero width at 0 or n successes.
struct Proportion {
  std::size_t successes = 0;
  std::size_t runs = 0;
  double rate = 0.0;
  double low = 0.0;
  double high = 0.0;
};
/// z = 1.959963984540054 is the standard normal 97.5 % quantile (95 % two-sided).
Proportion wilson_interval(std::size_t successes, std::size_t runs, double z = 1.959963984540054);

/// Equal-width histogram of the finite values, counted separately for successful and failed
/// runs. `bins` edges span [min, max]; the maximum falls in the last bin. Constant data get one
/// bin of width 1 centred on the value.
struct Histogram {
  std::vector<double> edges;          ///< bins + 1 edges
  std::vector<std::size_t> success;   ///< per bin
  std::vector<std::size_t> failure;   ///< per bin
  std::size_t missing = 0;            ///< NaN values, not counted
};
Histogram histogram(const std::vector<double>& values, const std::vector<bool>& success, std::size_t bins);

/// Bins for n values: ⌈√n⌉ clamped to [5, 40] (the square-root rule, bounded for readability).
std::size_t histogram_bins(std::size_t n);

/// Above this many runs the page is "compact" (issue 17: 10,000 runs load in under 2 s): the
/// histograms are binned here as always, and the per-run values the scatter plot needs travel
/// as a column store of 16-bit codes (base64), not as JSON numbers; the failed-runs table gets
/// its first 200 rows exactly. At or below it the page is what it always was.
inline constexpr std::size_t kCompactCampaignRuns = 2000;

/// The JSON the campaign page reads.
nlohmann::ordered_json campaign_data(const CampaignTable& campaign, const std::string& title,
                             const std::optional<nlohmann::ordered_json>& summary,
                             std::size_t compact_above = kCompactCampaignRuns);

/// The complete campaign page (throws std::runtime_error without uPlot, as for runs).
std::string render_campaign_html(const CampaignTable& campaign, const std::string& title,
                                 const std::optional<nlohmann::ordered_json>& summary,
                                 std::size_t compact_above = kCompactCampaignRuns);

/// Column i of a compact page: code k in 0..65534 stands for lo + k (hi − lo) / 65534, 65535
/// for a missing value; little-endian bytes. The round-off is at most (hi − lo) / 131068.
std::vector<std::uint16_t> quantise_column(const std::vector<double>& values, double& lo, double& hi);
/// RFC 4648 base64 with padding.
std::string base64(const void* data, std::size_t bytes);

/// The run table from runs.jsonl rows (run_campaign's layout) or from a campaign.h5: run index,
/// the parameters (vectors as name[i]), success, the numeric metrics; as campaign.csv has them.
CampaignTable campaign_table_from_rows(const std::vector<nlohmann::json>& rows, const std::string& source);
CampaignTable read_campaign_hdf5_table(const std::filesystem::path& file);

/// Reads the campaign's run table from CAMPAIGN_DIR, whichever store it holds: campaign.csv,
/// else campaign.h5 (when built with HDF5), else runs.jsonl; then summary.json if present, and
/// writes report.html.
std::filesystem::path write_campaign_report(const std::filesystem::path& dir);

/// `kosmodyn report DIR`: a run folder (timeseries.csv) or a campaign folder (campaign.csv,
/// campaign.h5 or runs.jsonl).
std::filesystem::path write_folder_report(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace kosmodyn::report
