#include "kosmodyn/report/timeseries.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <set>
#include <sstream>

namespace kosmodyn::report {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Splits one CSV line into fields. Quoted fields ("a,b", "" for a quote) are accepted so that a
// header written by a spreadsheet still reads; the recorder itself never quotes.
std::vector<std::string> split_csv_line(std::string_view line, const std::string& where) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty() && !was_quoted) {
      field.clear();
      quoted = true;
      was_quoted = true;
    } else if (c == ',') {
      fields.push_back(was_quoted ? field : std::string(trim(field)));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(where + ": a quoted field is not closed (missing '\"')");
  fields.push_back(was_quoted ? field : std::string(trim(field)));
  return fields;
}

// Parses a number written by the recorder (full precision, C locale). Empty means missing.
bool parse_value(std::string_view text, double& out) {
  text = trim(text);
  if (text.empty()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  // Flags (a campaign's success column) may be written as words.
  if (text == "true" || text == "True" || text == "TRUE") {
    out = 1.0;
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    out = 0.0;
    return true;
  }
  if (text.front() == '+') text.remove_prefix(1);
  const auto* first = text.data();
  const auto* last = text.data() + text.size();
  const auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last;
}

}  // namespace

std::size_t TimeSeries::find(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].name == name) return c;
  return npos;
}

SignalInfo parse_signal_header(std::string_view field) {
  field = trim(field);
  if (field.empty()) throw std::invalid_argument("empty column name");
  // The unit is the bracketed group that ends the field after a space ("q_BI[0] [-]"), so a
  // name may itself hold an index in brackets ("q_BI[0]").
  if (field.back() == ']') {
    const auto open = field.rfind('[');
    if (open != std::string_view::npos && (open == 0 || field[open - 1] == ' ' || field[open - 1] == '\t')) {
      SignalInfo info{std::string(trim(field.substr(0, open))),
                      std::string(trim(field.substr(open + 1, field.size() - open - 2)))};
      if (info.name.empty())
        throw std::invalid_argument("no signal name before the unit in '" + std::string(field) + "'");
      if (info.unit.find_first_of("[]") != std::string::npos)
        throw std::invalid_argument("unbalanced brackets in '" + std::string(field) + "'");
      return info;
    }
  }
  // No unit: brackets may only form indices, balanced and closed.
  int depth = 0;
  for (const char c : field) {
    if (c == '[') ++depth;
    if (c == ']' && --depth < 0) break;
  }
  if (depth != 0) throw std::invalid_argument("unbalanced brackets in '" + std::string(field) + "'");
  for (std::size_t i = 1; i < field.size(); ++i)
    if (field[i] == '[' && (field[i - 1] == ' ' || field[i - 1] == '\t'))
      throw std::invalid_argument("text after the unit in '" + std::string(field) + "'");
  return {std::string(field), ""};
}

TimeSeries parse_csv_table(std::istream& in, const std::string& source, const std::string& expected_header,
                           const TableChecks& checks) {
  TimeSeries ts;
  ts.source = source;
  std::string line;
  std::size_t line_no = 0;
  const auto where = [&](std::size_t n) { return source + ":" + std::to_string(n); };

  // Header: the first non-empty line.
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // UTF-8 byte-order mark from a spreadsheet
    if (trim(line).empty()) continue;
    have_header = true;
    break;
  }
  if (!have_header)
    throw InputError(source + ": the file is empty; expected a header line '" + expected_header + "'");
  const auto header = split_csv_line(line, where(line_no));
  std::set<std::string> seen;
  for (std::size_t c = 0; c < header.size(); ++c) {
    SignalInfo info;
    try {
      info = parse_signal_header(header[c]);
    } catch (const std::invalid_argument& e) {
      throw InputError(where(line_no) + ": header field " + std::to_string(c + 1) + ": " + e.what() +
                       "; expected 'name [unit]'");
    }
    if (!seen.insert(info.name).second)
      throw InputError(where(line_no) + ": column '" + info.name + "' appears twice in the header");
    ts.columns.push_back(std::move(info));
  }
  if (checks.header) checks.header(ts, where(line_no), header);

  ts.values.assign(ts.columns.size(), {});
  const std::size_t header_line = line_no;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const auto fields = split_csv_line(line, where(line_no));
    if (fields.size() != ts.columns.size())
      throw InputError(where(line_no) + ": expected " + std::to_string(ts.columns.size()) +
                       " fields (as in the header on line " + std::to_string(header_line) +
                       "), found " + std::to_string(fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double v = 0.0;
      if (!parse_value(fields[c], v))
        throw InputError(where(line_no) + ": column " + std::to_string(c + 1) + " ('" +
                         ts.columns[c].name + "') is '" + fields[c] + "', expected a number");
      ts.values[c].push_back(v);
    }
    if (checks.row) checks.row(ts, where(line_no), fields);
  }
  if (ts.row_count() == 0)
    throw InputError(source + ": the header is there but no data row follows it");
  return ts;
}

TimeSeries parse_timeseries_csv(std::istream& in, const std::string& source) {
  TableChecks checks;
  checks.header = [](const TimeSeries& ts, const std::string& where, const std::vector<std::string>& header) {
    const SignalInfo& time = ts.columns.front();
    if ((time.name != "t" && time.name != "time") || time.unit != "s")
      throw InputError(where + ": the first column must be time in seconds, 't [s]'; found '" + header.front() + "'");
    if (ts.columns.size() < 2) throw InputError(where + ": the header names no signal after 't [s]'");
  };
  checks.row = [](const TimeSeries& ts, const std::string& where, const std::vector<std::string>& fields) {
    const auto& t = ts.values[0];
    if (!std::isfinite(t.back()))
      throw InputError(where + ": the time is '" + fields[0] + "', expected a finite number");
    if (t.size() > 1 && t.back() < t[t.size() - 2]) {
      std::ostringstream msg;
      msg.precision(17);
      msg << where << ": time " << t.back() << " s is earlier than the previous row's " << t[t.size() - 2]
          << " s; rows must be in time order";
      throw InputError(msg.str());
    }
  };
  return parse_csv_table(in, source, "t [s],name [unit],...", checks);
}

TimeSeries read_timeseries_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the time series (expected a CSV file)");
  return parse_timeseries_csv(in, file.string());
}

}  // namespace kosmodyn::report
