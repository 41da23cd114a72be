#include "kosmodyn/sim/campaign_hdf5.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "kosmodyn/sim/atomic_file.hpp"
#include "kosmodyn/sim/montecarlo.hpp"
#include "kosmodyn/sim/plugin.hpp"
#include "kosmodyn/sim/plugin_abi.hpp"

namespace kosmodyn::sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number_or_nan(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return kNaN;  // null (JSON's NaN), missing, or not a number
}

std::int64_t row_index(const json& r) {
  if (!r.is_object() || !r.contains("index") || !r["index"].is_number_integer())
    throw std::invalid_argument("campaign store: expected every row to have an integer \"index\"");
  return r["index"].get<std::int64_t>();
}

}  // namespace

CampaignColumns campaign_columns(std::vector<json> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const json& a, const json& b) { return row_index(a) < row_index(b); });
  CampaignColumns c;
  const std::size_t n = rows.size();
  // The union of the column names (as summary.csv has them: vectors as name[i]).
  std::map<std::string, std::vector<double>> params, metrics;
  std::map<std::string, std::vector<std::string>> texts;
  std::set<std::string> numeric_metric, text_metric;
  bool any_class = false;
  for (const auto& r : rows) {
    if (r.contains("parameters") && r["parameters"].is_object())
      for (const auto& [k, v] : r["parameters"].items()) {
        if (v.is_array())
          for (std::size_t i = 0; i < v.size(); ++i) params.try_emplace(k + "[" + std::to_string(i) + "]", n, kNaN);
        else
          params.try_emplace(k, n, kNaN);
      }
    if (r.contains("metrics") && r["metrics"].is_object())
      for (const auto& [k, v] : r["metrics"].items()) (v.is_string() ? text_metric : numeric_metric).insert(k);
    any_class = any_class || r.contains("reason_class");
  }
  // A metric that is a string in one row and a number in another is numeric (NaN for the text).
  for (const auto& k : numeric_metric) metrics.try_emplace(k, n, kNaN);
  for (const auto& k : text_metric)
    if (!numeric_metric.count(k)) texts.try_emplace(k, n, std::string());
  c.index.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const json& r = rows[i];
    const std::int64_t idx = row_index(r);
    if (i > 0 && idx == c.index.back())
      throw std::invalid_argument("campaign store: run " + std::to_string(idx) + " appears twice");
    c.index.push_back(idx);
    c.status.push_back(r.value("status", ""));
    c.success.push_back(r.value("success", false) ? 1 : 0);
    c.reason.push_back(r.contains("reason") && r["reason"].is_string() ? r["reason"].get<std::string>() : "");
    if (any_class)
      c.reason_class.push_back(r.contains("reason_class") && r["reason_class"].is_string() ? r["reason_class"].get<std::string>() : "");
    if (r.contains("parameters") && r["parameters"].is_object())
      for (const auto& [k, v] : r["parameters"].items()) {
        if (v.is_array())
          for (std::size_t j = 0; j < v.size(); ++j) params[k + "[" + std::to_string(j) + "]"][i] = number_or_nan(v[j]);
        else
          params[k][i] = number_or_nan(v);
      }
    if (r.contains("metrics") && r["metrics"].is_object())
      for (const auto& [k, v] : r["metrics"].items()) {
        if (auto m = metrics.find(k); m != metrics.end()) m->second[i] = number_or_nan(v);
        else if (auto t = texts.find(k); t != texts.end() && v.is_string()) t->second[i] = v.get<std::string>();
      }
  }
  for (auto& [k, v] : params) c.parameters.emplace_back(k, std::move(v));
  for (auto& [k, v] : metrics) c.metrics.emplace_back(k, std::move(v));
  for (auto& [k, v] : texts) c.text_metrics.emplace_back(k, std::move(v));
  return c;
}

CampaignSeries campaign_series(const std::vector<json>& unsorted) {
  std::vector<const json*> rows;
  for (const auto& r : unsorted) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(), [](const json* a, const json* b) { return row_index(*a) < row_index(*b); });
  CampaignSeries s;
  auto grid_of = [](const json& r) -> const json* {
    if (!r.contains("series") || !r["series"].is_object() || !r["series"].contains("grid")) return nullptr;
    const json& g = r["series"]["grid"];
    return g.is_array() ? &g : nullptr;
  };
  // The common grid: the longest; its name, unit and the signal names from the runs.
  const json* longest = nullptr;
  std::map<std::string, std::string> units;
  for (const json* r : rows) {
    const json* g = grid_of(*r);
    if (!g) continue;
    if (!longest || g->size() > longest->size()) {
      longest = g;
      s.grid_name = (*r)["series"].value("grid_name", "t");
      s.grid_unit = (*r)["series"].value("grid_unit", "s");
    }
    if ((*r)["series"].contains("signals") && (*r)["series"]["signals"].is_object())
      for (const auto& [name, sig] : (*r)["series"]["signals"].items()) {
        auto& u = units[name];
        if (u.empty() && sig.is_object() && sig.contains("unit") && sig["unit"].is_string()) u = sig["unit"].get<std::string>();
      }
  }
  if (!longest || units.empty()) return s;
  for (const auto& v : *longest) s.grid.push_back(number_or_nan(v));
  const std::size_t G = s.grid.size(), n = rows.size();
  std::map<std::string, std::size_t> slot;
  for (const auto& [name, unit] : units) {
    slot[name] = s.signals.size();
    s.signals.push_back({name, unit, std::vector<double>(n * G, kNaN)});
  }
  for (std::size_t r = 0; r < n; ++r) {
    const json* g = grid_of(*rows[r]);
    if (!g) continue;
    bool prefix = g->size() <= G;
    for (std::size_t k = 0; prefix && k < g->size(); ++k) prefix = number_or_nan((*g)[k]) == s.grid[k];
    if (!prefix) {
      s.off_grid.push_back(row_index(*rows[r]));
      continue;
    }
    const json& ser = (*rows[r])["series"];
    if (!ser.contains("signals") || !ser["signals"].is_object()) continue;
    for (const auto& [name, sig] : ser["signals"].items()) {
      // {"unit": ..., "values": [...]} or the bare list
      const json* vp = &sig;
      if (sig.is_object() && sig.contains("values")) vp = &sig["values"];
      const json& vals = *vp;
      if (!vals.is_array()) continue;
      double* row = s.signals[slot.at(name)].values.data() + r * G;
      for (std::size_t k = 0; k < std::min(vals.size(), g->size()); ++k) row[k] = number_or_nan(vals[k]);
    }
  }
  return s;
}

std::string hdf5_missing_message() {
  return "this kosmodyn is built without HDF5 (install Debian's libhdf5-dev, e.g. with scripts/install-deps.sh, "
         "and configure again); runs.jsonl, summary.csv and campaign.csv need no HDF5";
}

namespace {

// The attributes export_campaign_hdf5 writes: what the campaign is and its aggregate.
json export_attributes(const fs::path& dir, const std::vector<json>& rows) {
  json a = json::object();
  a["source"] = "runs.jsonl";
  std::ifstream mi(dir / "manifest.json");
  if (mi) {
    const json m = json::parse(mi, nullptr, false);
    if (!m.is_discarded() && m.contains("identity")) a["identity"] = m["identity"];
    if (!m.is_discarded() && m.contains("runs")) a["campaign_runs"] = m["runs"];
  }
  a["aggregate"] = aggregate_rows(rows);
  return a;
}

std::vector<json> journal_rows(const fs::path& dir) {
  const fs::path journal = dir / "runs.jsonl";
  if (!fs::exists(journal))
    throw std::runtime_error(journal.string() + ": no such file (expected a campaign folder written by kosmodyn montecarlo)");
  std::vector<json> all = read_run_rows(journal.string(), false);  // the journal is never cut here
  std::vector<json> rows;
  std::set<std::int64_t> seen;
  for (auto& r : all)
    if (seen.insert(row_index(r)).second) rows.push_back(std::move(r));  // the first row of an index, as --resume
  if (rows.empty()) throw std::runtime_error(journal.string() + ": no finished run");
  std::stable_sort(rows.begin(), rows.end(), [](const json& a, const json& b) { return row_index(a) < row_index(b); });
  return rows;
}

}  // namespace

fs::path export_campaign_hdf5(const fs::path& dir, const Hdf5StoreOptions& options) {
  if (!hdf5_built_in()) throw std::runtime_error(hdf5_missing_message());
  const std::vector<json> rows = journal_rows(dir);
  const fs::path file = dir / "campaign.h5";
  write_campaign_hdf5(file, rows, export_attributes(dir, rows), options);
  return file;
}

// ---- the writer and the reader: the plugin kosmodyn_hdf5.so (issue 18 §5) ----------------------
// src/plugins/hdf5_store.cpp, opened here on first use, so that no other process maps HDF5.
// KOSMODYN_HAVE_HDF5: set on this file by cmake/hdf5.cmake when the plugin is built.

#ifndef KOSMODYN_HAVE_HDF5

bool hdf5_built_in() { return false; }

void write_campaign_hdf5(const fs::path&, const std::vector<json>&, const json&, const Hdf5StoreOptions&) {
  throw std::runtime_error(hdf5_missing_message());
}

CampaignStore read_campaign_hdf5(const fs::path&) { throw std::runtime_error(hdf5_missing_message()); }

Hdf5DatasetLayout hdf5_dataset_layout(const fs::path&, const std::string&) { throw std::runtime_error(hdf5_missing_message()); }

#else  // KOSMODYN_HAVE_HDF5

bool hdf5_built_in() { return true; }

namespace {

const PluginSpec kHdf5Plugin{"kosmodyn_hdf5", "the HDF5 campaign store (campaign.h5)",
                             "HDF5 (Debian libhdf5-dev)"};

template <class F>
F hdf5_entry(const char* symbol) {
  return reinterpret_cast<F>(plugin_symbol(kHdf5Plugin, symbol));
}

void put_string(void* sink, const char* data, std::size_t size) { static_cast<std::string*>(sink)->assign(data, size); }

// A plugin call's status as the exception it stands for.
void throw_on(int status, const std::string& message) {
  if (status == KOSMODYN_PLUGIN_OK) return;
  if (status == KOSMODYN_PLUGIN_INVALID_ARGUMENT) throw std::invalid_argument(message);
  throw std::runtime_error(message.empty() ? "HDF5: the campaign store plugin failed" : message);
}

// The writer's progress callback: after_dataset, its exception kept for the host to rethrow.
struct Progress {
  const Hdf5StoreOptions& options;
  std::exception_ptr error;
};

int progress(void* ctx, const char* dataset) {
  auto& p = *static_cast<Progress*>(ctx);
  try {
    if (p.options.after_dataset) p.options.after_dataset(dataset);
    return 0;
  } catch (...) {
    p.error = std::current_exception();
    return 1;
  }
}

}  // namespace

void write_campaign_hdf5(const fs::path& file, const std::vector<json>& rows, const json& attributes,
                         const Hdf5StoreOptions& opt) {
  if (opt.deflate_level < 1 || opt.deflate_level > 9)
    throw std::invalid_argument("campaign store: expected deflate_level in 1..9, got " + std::to_string(opt.deflate_level));
  if (opt.chunk_bytes < sizeof(double) || opt.table_chunk_rows == 0)
    throw std::invalid_argument("campaign store: expected chunk_bytes >= 8 and table_chunk_rows >= 1");
  if (!attributes.is_object()) throw std::invalid_argument("campaign store: expected the attributes as a JSON object");
  const CampaignColumns c = campaign_columns(rows);
  const CampaignSeries s = campaign_series(rows);
  const auto write = hdf5_entry<kosmodyn_hdf5_write_fn>("kosmodyn_hdf5_write");
  const fs::path tmp = temporary_path_for(file);
  Progress p{opt, nullptr};
  std::string message;
  const int status = write(file.c_str(), tmp.c_str(), &c, &s, &attributes, &opt, &p, progress, &message, put_string);
  if (p.error) std::rethrow_exception(p.error);
  throw_on(status, message);
}

CampaignStore read_campaign_hdf5(const fs::path& file) {
  if (!fs::exists(file)) throw std::runtime_error(file.string() + ": no such file");
  const auto read = hdf5_entry<kosmodyn_hdf5_read_fn>("kosmodyn_hdf5_read");
  CampaignStore st;
  std::string message;
  throw_on(read(file.c_str(), &st, &message, put_string), message);
  return st;
}

Hdf5DatasetLayout hdf5_dataset_layout(const fs::path& file, const std::string& dataset) {
  const auto layout = hdf5_entry<kosmodyn_hdf5_layout_fn>("kosmodyn_hdf5_layout");
  Hdf5DatasetLayout L;
  std::string message;
  throw_on(layout(file.c_str(), dataset.c_str(), &L, &message, put_string), message);
  return L;
}

#endif  // KOSMODYN_HAVE_HDF5

}  // namespace kosmodyn::sim
