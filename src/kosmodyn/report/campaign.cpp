#include "kosmodyn/report/campaign.hpp"

#include "kosmodyn/math/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/page.hpp"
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

nlohmann::ordered_json campaign_data(const CampaignTable& c, const std::string& title,
                             const std::optional<nlohmann::ordered_json>& summary) {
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
  j["run"] = run;
  j["ok"] = ok;
  const auto columns_json = [&](const std::vector<std::size_t>& cols, const char* role) {
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const auto col : cols) {
      const Histogram h = histogram(t.values[col], ok, histogram_bins(n));
      arr.push_back({{"name", t.columns[col].name},
                     {"unit", t.columns[col].unit},
                     {"role", role},
                     {"values", t.values[col]},
                     {"histogram", {{"edges", h.edges}, {"success", h.success}, {"failure", h.failure},
                                    {"missing", h.missing}}}});
    }
    return arr;
  };
  j["parameters"] = columns_json(c.parameters, "parameter");
  j["metrics"] = columns_json(c.metrics, "metric");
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
                                 const std::optional<nlohmann::ordered_json>& summary) {
  std::string html = page::start_page(assets::campaign_html(), title);
  page::fill(html, "CAMPAIGN_JS", assets::campaign_js());
  page::fill(html, "DATA", page::json_for_script(campaign_data(campaign, title, summary)));
  return html;
}

std::filesystem::path write_campaign_report(const std::filesystem::path& dir) {
  const CampaignTable campaign = read_campaign_csv(dir / "campaign.csv");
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
      std::filesystem::exists(dir / "campaign.csv"))
    return write_campaign_report(dir);
  return write_report(dir, options);
}

}  // namespace kosmodyn::report
