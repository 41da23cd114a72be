#include "kosmodyn/report/campaign.hpp"

#include "kosmodyn/math/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <type_traits>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/page.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/montecarlo.hpp"
#include "kosmodyn/version.hpp"

namespace kosmodyn::report {

CampaignTable parse_campaign_csv(std::istream& in, const std::string& source) {
  CampaignTable c;
  TableChecks checks;
  std::size_t success = TimeSeries::npos;
  checks.header = [&success](const TimeSeries& t, const std::string& where, const std::vector<std::string>&) {
    success = t.find("success");
    if (success == TimeSeries::npos)
      throw InputError(where + ": no 'success' column; expected 'run,<parameters>,success,<metrics>'");
  };
  checks.row = [&success](const TimeSeries& t, const std::string& where, const std::vector<std::string>& fields) {
    const double s = t.values[success].back();
    if (s != 0.0 && s != 1.0)
      throw InputError(where + ": success is '" + fields[success] + "', expected 1 or 0 (true or false)");
  };
  c.table = parse_csv_table(in, source, "run,<parameters>,success,<metrics>", checks);
  c.success_column = success;
  const std::string& first = c.table.columns.front().name;
  std::size_t p0 = 0;
  if (success != 0 && (first == "run" || first == "run_index" || first == "index")) {
    c.run_column = 0;
    p0 = 1;
  }
  for (std::size_t i = p0; i < success; ++i) c.parameters.push_back(i);
  for (std::size_t i = success + 1; i < c.table.column_count(); ++i) c.metrics.push_back(i);
  return c;
}

CampaignTable read_campaign_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the campaign table (expected a CSV file)");
  return parse_campaign_csv(in, file.string());
}

Proportion wilson_interval(std::size_t successes, std::size_t runs, double z) {
  Proportion p;
  p.successes = successes;
  p.runs = runs;
  if (runs == 0) {  // no information: the whole interval
    p.high = 1.0;
    return p;
  }
  const double n = static_cast<double>(runs);
  const double ph = static_cast<double>(successes) / n;
  const double z2 = z * z;
  // Wilson (1927), Newcombe (1998) eq. for method 3: roots in p of (p̂ − p)² = z² p (1 − p) / n.
  const double denom = 1.0 + z2 / n;
  const double centre = (ph + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(ph * (1.0 - ph) / n + z2 / (4.0 * n * n)) / denom;
  p.rate = ph;
  p.low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  p.high = successes == runs ? 1.0 : std::min(1.0, centre + half);
  return p;
}

std::size_t histogram_bins(std::size_t n) {
  const auto root = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  return std::clamp<std::size_t>(root, 5, 40);
}

Histogram histogram(const std::vector<double>& values, const std::vector<bool>& success, std::size_t bins) {
  if (values.size() != success.size()) throw std::invalid_argument("histogram: values and success differ in length");
  if (bins == 0) throw std::invalid_argument("histogram: at least one bin expected");
  Histogram h;
  double lo = INFINITY, hi = -INFINITY;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) {  // no finite value at all
    h.missing = values.size();
    return h;
  }
  if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
    bins = 1;
  }
  const double width = (hi - lo) / static_cast<double>(bins);
  for (std::size_t b = 0; b <= bins; ++b) h.edges.push_back(b == bins ? hi : lo + width * static_cast<double>(b));
  h.success.assign(bins, 0);
  h.failure.assign(bins, 0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) {
      ++h.missing;
      continue;
    }
    auto b = static_cast<std::size_t>((v - lo) / width);
    b = std::min(b, bins - 1);  // the maximum belongs to the last bin
    (success[i] ? h.success : h.failure)[b]++;
  }
  return h;
}

std::vector<std::uint16_t> quantise_column(const std::vector<double>& values, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) lo = hi = 0.0;  // no finite value: every code is "missing"
  const double span = hi - lo;
  std::vector<std::uint16_t> q(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) {
      q[i] = 65535;
    } else {
      const double k = span > 0 ? std::round((v - lo) / span * 65534.0) : 0.0;
      q[i] = static_cast<std::uint16_t>(std::clamp(k, 0.0, 65534.0));
    }
  }
  return q;
}

std::string base64(const void* data, std::size_t bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const unsigned v = p[i] << 16 | p[i + 1] << 8 | p[i + 2];
    out += abc[v >> 18 & 63];
    out += abc[v >> 12 & 63];
    out += abc[v >> 6 & 63];
    out += abc[v & 63];
  }
  if (i < bytes) {
    const unsigned v = p[i] << 16 | (i + 1 < bytes ? p[i + 1] << 8 : 0);
    out += abc[v >> 18 & 63];
    out += abc[v >> 12 & 63];
    out += i + 1 < bytes ? abc[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

// Little-endian bytes of integers, whatever the host.
template <typename T>
std::string le_base64(const std::vector<T>& v) {
  std::string bytes(v.size() * sizeof(T), '\0');
  for (std::size_t i = 0; i < v.size(); ++i) {
    auto x = static_cast<std::make_unsigned_t<T>>(v[i]);
    for (std::size_t b = 0; b < sizeof(T); ++b) bytes[i * sizeof(T) + b] = static_cast<char>(x >> (8 * b) & 0xff);
  }
  return base64(bytes.data(), bytes.size());
}

}  // namespace

nlohmann::ordered_json campaign_data(const CampaignTable& c, const std::string& title,
                             const std::optional<nlohmann::ordered_json>& summary, std::size_t compact_above) {
  const TimeSeries& t = c.table;
  const std::size_t n = t.row_count();
  std::vector<bool> ok(n);
  std::size_t successes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ok[i] = t.values[c.success_column][i] == 1.0;
    successes += ok[i] ? 1 : 0;
  }
  const Proportion p = wilson_interval(successes, n);

  nlohmann::ordered_json j;
  j["kind"] = "campaign";
  j["kosmodyn_version"] = kVersion;
  j["uplot_version"] = std::string(assets::uplot_version());
  j["title"] = title;
  j["inputs"] = {{"table", t.source}, {"runs", n}, {"columns", t.column_count()}};
  j["success"] = {{"successes", p.successes}, {"runs", p.runs}, {"rate", p.rate},
                  {"low", p.low},             {"high", p.high}, {"confidence", 0.95}};
  std::vector<double> run(n);
  for (std::size_t i = 0; i < n; ++i) run[i] = c.run_column ? t.values[*c.run_column][i] : static_cast<double>(i + 1);
  // A large campaign: the histograms as always, the values as 16-bit codes (quantise_column).
  const bool compact = n > compact_above;
  if (compact) {
    j["compact"] = true;
    std::vector<std::int32_t> runs(n);
    std::vector<std::uint8_t> oks(n);
    for (std::size_t i = 0; i < n; ++i) {
      runs[i] = static_cast<std::int32_t>(run[i]);
      oks[i] = ok[i] ? 1 : 0;
    }
    j["run_b64"] = le_base64(runs);
    j["ok_b64"] = le_base64(oks);
  } else {
    j["run"] = run;
    j["ok"] = ok;
  }
  const auto columns_json = [&](const std::vector<std::size_t>& cols, const char* role) {
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const auto col : cols) {
      const Histogram h = histogram(t.values[col], ok, histogram_bins(n));
      nlohmann::ordered_json cj = {{"name", t.columns[col].name}, {"unit", t.columns[col].unit}, {"role", role}};
      if (compact) {
        double lo = 0, hi = 0;
        const auto q = quantise_column(t.values[col], lo, hi);
        cj["q"] = {{"lo", lo}, {"hi", hi}, {"b64", le_base64(q)}};
      } else {
        cj["values"] = t.values[col];
      }
      cj["histogram"] = {{"edges", h.edges}, {"success", h.success}, {"failure", h.failure}, {"missing", h.missing}};
      arr.push_back(std::move(cj));
    }
    return arr;
  };
  j["parameters"] = columns_json(c.parameters, "parameter");
  j["metrics"] = columns_json(c.metrics, "metric");
  if (compact) {
    // The failed runs' exact values for the table (the page lists at most 200).
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    std::size_t failed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (ok[i]) continue;
      if (++failed > 200) continue;
      nlohmann::ordered_json r = nlohmann::ordered_json::array({run[i]});
      for (const auto col : c.parameters) r.push_back(t.values[col][i]);
      for (const auto col : c.metrics) r.push_back(t.values[col][i]);
      rows.push_back(std::move(r));
    }
    j["failed"] = {{"count", failed}, {"rows", rows}};
  }
  // The parameters ranked by how differently they are distributed over the successful and the
  // failed runs (math/statistics.hpp; the same numbers as aggregate.json's sensitivity).
  std::vector<std::pair<std::size_t, math::SuccessSplit>> ranked;
  for (const auto col : c.parameters)
    if (const auto split = math::split_by_success(t.values[col], ok)) ranked.emplace_back(col, *split);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.second.ks_distance > b.second.ks_distance; });
  nlohmann::ordered_json sens = nlohmann::ordered_json::array();
  for (const auto& [col, e] : ranked)
    sens.push_back({{"name", t.columns[col].name},
                    {"unit", t.columns[col].unit},
                    {"ks_distance", e.ks_distance},
                    {"ks_p_value", e.ks_p_value},
                    {"r_point_biserial", e.r_point_biserial},
                    {"mean_success", e.mean_success},
                    {"mean_failure", e.mean_failure}});
  j["sensitivity"] = sens;
  j["summary"] = summary ? *summary : nlohmann::ordered_json();
  return j;
}

std::string render_campaign_html(const CampaignTable& campaign, const std::string& title,
                                 const std::optional<nlohmann::ordered_json>& summary, std::size_t compact_above) {
  std::string html = page::start_page(assets::campaign_html(), title);
  page::fill(html, "CAMPAIGN_JS", assets::campaign_js());
  page::fill(html, "DATA", page::json_for_script(campaign_data(campaign, title, summary, compact_above)));
  return html;
}

namespace {

CampaignTable table_from_columns(const sim::CampaignColumns& cols, const std::string& source) {
  CampaignTable c;
  TimeSeries& t = c.table;
  t.source = source;
  auto add = [&](const std::string& name, std::vector<double> v) {
    t.columns.push_back({name, ""});
    t.values.push_back(std::move(v));
    return t.columns.size() - 1;
  };
  std::vector<double> run(cols.index.begin(), cols.index.end());
  c.run_column = add("run", std::move(run));
  for (const auto& [k, v] : cols.parameters) c.parameters.push_back(add(k, v));
  c.success_column = add("success", std::vector<double>(cols.success.begin(), cols.success.end()));
  for (const auto& [k, v] : cols.metrics) c.metrics.push_back(add(k, v));
  return c;
}

}  // namespace

CampaignTable campaign_table_from_rows(const std::vector<nlohmann::json>& rows, const std::string& source) {
  // The first row of an index, as --resume and the HDF5 export keep it.
  std::vector<nlohmann::json> unique;
  std::set<std::int64_t> seen;
  for (const auto& r : rows)
    if (r.contains("index") && r["index"].is_number_integer() && seen.insert(r["index"].get<std::int64_t>()).second)
      unique.push_back(r);
  if (unique.empty()) throw InputError(source + ": no finished run");
  return table_from_columns(sim::campaign_columns(std::move(unique)), source);
}

CampaignTable read_campaign_hdf5_table(const std::filesystem::path& file) {
  try {
    return table_from_columns(sim::read_campaign_hdf5(file).runs, file.string());
  } catch (const std::runtime_error& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

std::filesystem::path write_campaign_report(const std::filesystem::path& dir) {
  const CampaignTable campaign = std::filesystem::exists(dir / "campaign.csv") ? read_campaign_csv(dir / "campaign.csv")
                                 : std::filesystem::exists(dir / "campaign.h5") && sim::hdf5_built_in()
                                     ? read_campaign_hdf5_table(dir / "campaign.h5")
                                     : campaign_table_from_rows(sim::read_run_rows((dir / "runs.jsonl").string(), false),
                                                                (dir / "runs.jsonl").string());
  std::optional<nlohmann::ordered_json> summary;
  const auto summary_file = dir / "summary.json";
  if (std::filesystem::exists(summary_file))
    summary = page::parse_summary_json(page::read_text_file(summary_file), summary_file.string());
  const auto name = std::filesystem::absolute(dir).lexically_normal().filename().string();
  const std::string html = render_campaign_html(campaign, "kosmodyn campaign: " + name, summary);
  const auto out = dir / "report.html";
  page::write_text_file(out, html);
  return out;
}

std::filesystem::path write_folder_report(const std::filesystem::path& dir, const ReportOptions& options) {
  if (std::filesystem::is_directory(dir) && !std::filesystem::exists(dir / "timeseries.csv") &&
      (std::filesystem::exists(dir / "campaign.csv") || std::filesystem::exists(dir / "campaign.h5") ||
       std::filesystem::exists(dir / "runs.jsonl")))
    return write_campaign_report(dir);
  return write_report(dir, options);
}

}  // namespace kosmodyn::report
