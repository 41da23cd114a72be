#pragma once
// Reading a run's recorded time series (RUN_DIR/timeseries.csv) for the report.
//
// Format (written by the recorder, docs/report.md): a header line `t [s],name [unit],...`, then one
// row per output time with every value at full precision. Component signals use dots
// (`sat2.r_x [m]`). An empty field is a missing value (NaN here, a gap in the plots). Rows are in
// time order; two rows with the same time are the two sides of an event (kept by the report).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kosmodyn::report {

/// Bad report input: the message names the file and, where there is one, the line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One column of the CSV: header field "name [unit]" (unit empty when the field has none).
struct SignalInfo {
  std::string name;
  std::string unit;
};

/// A run's time series (or any numeric table), stored column by column: for a time series,
/// column 0 is time in seconds.
struct TimeSeries {
  std::string source;  ///< where it was read from, for error messages
  std::vector<SignalInfo> columns;
  std::vector<std::vector<double>> values;  ///< values[column][row]; NaN marks a missing value

  std::size_t row_count() const { return values.empty() ? 0 : values.front().size(); }
  std::size_t column_count() const { return columns.size(); }
  /// Index of the column with this exact name, or npos.
  std::size_t find(std::string_view name) const;
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
};

/// "l [m]" -> {"l", "m"}; "body.q_BI[0] [-]" -> {"body.q_BI[0]", "-"}; "count" -> {"count", ""}.
/// The unit is the bracketed group ending the field after a space. Throws std::invalid_argument
/// on a malformed field (empty name, unbalanced brackets).
SignalInfo parse_signal_header(std::string_view field);

/// Checks run by parse_csv_table: on the header (after the names are split) and on each row
/// (after its values are appended). `where` is "file:line". They throw InputError.
struct TableChecks {
  std::function<void(const TimeSeries&, const std::string& where, const std::vector<std::string>& header)> header;
  std::function<void(const TimeSeries&, const std::string& where, const std::vector<std::string>& fields)> row;
};

/// Any numeric CSV table with a `name [unit]` header (a time series, a campaign's run table).
/// Values: C-format numbers, `nan`/`inf`, `true`/`false` (1/0); empty = missing (NaN).
/// `expected_header` is shown when the file is empty.
TimeSeries parse_csv_table(std::istream& in, const std::string& source, const std::string& expected_header,
                           const TableChecks& checks);

/// Parses CSV text. `source` names the input in error messages ("RUN/timeseries.csv").
TimeSeries parse_timeseries_csv(std::istream& in, const std::string& source);

/// Reads and parses a CSV file; throws InputError if it cannot be opened or is malformed.
TimeSeries read_timeseries_csv(const std::filesystem::path& file);

}  // namespace kosmodyn::report
