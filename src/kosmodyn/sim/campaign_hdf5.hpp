#pragma once
// The HDF5 campaign store (issue 17, "Results at scale"; docs/montecarlo.md "HDF5 store").
//
// runs.jsonl stays the source of truth (one line per finished run, appended by run_campaign).
// campaign.h5 is a derived, compact, column-oriented copy for large campaigns, readable from
// Python with h5py:
//
//   /            attributes: format, kosmodyn_version, runs, source, identity, aggregate (JSON text)
//   /runs/index         int64 [n]             run index, ascending
//   /runs/status        UTF-8 string [n]      ok | failed | error
//   /runs/success       bool [n]              (HDF5 enum FALSE/TRUE on int8: numpy bool in h5py)
//   /runs/reason        UTF-8 string [n]
//   /runs/reason_class  UTF-8 string [n]      (when the rows have one)
//   /runs/parameters/P  float64 [n]           every drawn parameter; vectors as P[0], P[1], ...
//   /runs/metrics/M     float64 [n]           every numeric metric (a bool as 0/1); or UTF-8 string
//   /series/grid        float64 [G]           the common grid (attributes name, unit)
//   /series/S           float64 [n, G]        one row per run, chunked, shuffle + deflate
//
// NaN marks a missing value (a failed run without a final error, a run whose series stopped
// early). Crash safety: the file is written to "campaign.h5.tmp", flushed to disk and renamed
// over campaign.h5 only when complete, so a killed writer leaves the old file or none, never a
// torn one; the export from runs.jsonl can always be run again and gives the same bytes
// (modification times are not stored).
//
// Everything here works without HDF5 except the writer and the reader, which then throw
// std::runtime_error saying so (hdf5_built_in() tells in advance).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace kosmodyn::sim {

/// A campaign's runs as columns, from runs.jsonl rows sorted by index.
struct CampaignColumns {
  std::vector<std::int64_t> index;
  std::vector<std::string> status;
  std::vector<std::uint8_t> success;  ///< 1 = the run met its criterion
  std::vector<std::string> reason;
  std::vector<std::string> reason_class;  ///< empty when no row has one
  /// Sorted by name; vector parameters as name[i]; NaN where a run has no value.
  std::vector<std::pair<std::string, std::vector<double>>> parameters;
  /// Numeric metrics (bool as 0/1, NaN where missing or not a number), sorted by name.
  std::vector<std::pair<std::string, std::vector<double>>> metrics;
  /// Metrics that are strings wherever present ("" where missing), sorted by name.
  std::vector<std::pair<std::string, std::vector<std::string>>> text_metrics;
  std::size_t size() const { return index.size(); }
};

/// The columns of `rows` (run_campaign's row layout, montecarlo.hpp). Rows need not be sorted;
/// the columns are by index. Throws std::invalid_argument for a row without an index or an
/// index seen twice.
CampaignColumns campaign_columns(std::vector<nlohmann::json> rows);

/// Per-run time series on one grid. The hook: a run function may add to its row
///   "series": {"grid": [t0, t1, ...], "grid_name": "t", "grid_unit": "s",
///              "signals": {"NAME": {"unit": "deg", "values": [v0, v1, ...]}, ...}}
/// (null for a missing value). The common grid is the longest one; a run whose grid is a prefix
/// of it (a run that stopped early) is padded with NaN; a run with another grid, or without
/// series, gets a NaN row and its index is listed in `off_grid` (the first case only).
struct CampaignSeries {
  struct Signal {
    std::string name;
    std::string unit;
    std::vector<double> values;  ///< runs x grid, row-major (run r, point k at r * grid.size() + k)
  };
  std::string grid_name = "t";
  std::string grid_unit = "s";
  std::vector<double> grid;
  std::vector<Signal> signals;  ///< sorted by name
  std::vector<std::int64_t> off_grid;
  bool empty() const { return signals.empty(); }
};

/// The series of `rows`, in the order of campaign_columns(rows).index.
CampaignSeries campaign_series(const std::vector<nlohmann::json>& rows);

struct Hdf5StoreOptions {
  int deflate_level = 6;                   ///< zlib level 1..9 (6: gzip's default)
  std::size_t chunk_bytes = 1u << 20;      ///< target size of one chunk of a series dataset
  std::size_t table_chunk_rows = 1u << 16; ///< chunk length of the /runs columns
  /// Called after each dataset is written, with its path ("/series/w_B.x"): progress, and the
  /// tests' way to kill a writer at a known point. May be empty.
  std::function<void(const std::string& dataset)> after_dataset;
};

/// How a dataset is stored (for checks and docs): chunked or not, the chunk shape, the filters.
struct Hdf5DatasetLayout {
  bool chunked = false;
  std::vector<std::uint64_t> dims, chunk;
  bool shuffle = false, deflate = false;
  unsigned deflate_level = 0;
  double fill_value = 0;  ///< for float64 datasets
};
Hdf5DatasetLayout hdf5_dataset_layout(const std::filesystem::path& file, const std::string& dataset);

/// True when this kosmodyn was built with HDF5 (cmake/hdf5.cmake).
bool hdf5_built_in();
/// The message given when it was not ("... built without HDF5 ...").
std::string hdf5_missing_message();

/// Writes `file` from the rows: columns and series as above, `attributes` (a JSON object) as
/// root attributes (strings as strings, numbers as int64 or float64, anything else as JSON
/// text). Written to temporary_path_for(file) and renamed over `file` when complete.
/// Throws std::runtime_error (I/O, or no HDF5) and std::invalid_argument (bad rows, options).
void write_campaign_hdf5(const std::filesystem::path& file, const std::vector<nlohmann::json>& rows,
                         const nlohmann::json& attributes, const Hdf5StoreOptions& options = {});

/// DIR/runs.jsonl -> DIR/campaign.h5: a torn last line is dropped (the journal is not touched),
/// the first row of an index is kept, rows are sorted by index; the attributes are the
/// manifest's identity (when DIR/manifest.json exists) and aggregate_rows() of the rows.
/// Returns the file written. Throws std::runtime_error when DIR has no runs.jsonl or no runs.
std::filesystem::path export_campaign_hdf5(const std::filesystem::path& dir, const Hdf5StoreOptions& options = {});

/// A campaign.h5 read back (the report page reads it; so do the tests).
struct CampaignStore {
  CampaignColumns runs;
  CampaignSeries series;
  nlohmann::json attributes = nlohmann::json::object();  ///< JSON-text attributes parsed
};
CampaignStore read_campaign_hdf5(const std::filesystem::path& file);

}  // namespace kosmodyn::sim
