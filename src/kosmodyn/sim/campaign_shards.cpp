#include "kosmodyn/sim/campaign_shards.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/sim/atomic_file.hpp"

namespace kosmodyn::sim {

namespace fs = std::filesystem;

namespace {
constexpr const char* kPlanFormat = "kosmodyn montecarlo plan 1";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("montecarlo: cannot read " + p.string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

nlohmann::json plan_json(const ShardPlan& p) {
  nlohmann::json shards = nlohmann::json::array();
  for (std::size_t j = 0; j < p.shards.size(); ++j)
    shards.push_back({{"index", j}, {"first", p.shards[j].first}, {"runs", p.shards[j].runs}});
  return {{"format", kPlanFormat}, {"identity", p.identity}, {"runs", p.runs}, {"scenario_copy", p.scenario_copy},
          {"shards", shards}};
}

fs::path shard_dir(const std::string& dir, std::size_t j) { return fs::path(dir) / "shards" / std::to_string(j); }
}  // namespace

std::vector<ShardRange> shard_ranges(std::size_t runs, std::size_t shards) {
  if (shards < 1 || shards > runs)
    throw std::invalid_argument("montecarlo plan: expected 1 <= shards <= runs (" + std::to_string(runs) + "), got " +
                                std::to_string(shards));
  std::vector<ShardRange> out;
  std::size_t first = 0;
  for (std::size_t j = 0; j < shards; ++j) {
    const std::size_t n = runs / shards + (j < runs % shards ? 1 : 0);
    out.push_back({first, n});
    first += n;
  }
  return out;
}

ShardPlan write_shard_plan(const std::string& dir, const std::string& scenario_file, std::size_t runs,
                           std::size_t shards, const nlohmann::json& identity) {
  ShardPlan p;
  p.runs = runs;
  p.shards = shard_ranges(runs, shards);
  p.identity = identity;
  p.scenario_copy = "scenario" + fs::path(scenario_file).extension().string();
  const fs::path plan_path = fs::path(dir) / "plan.json";
  const std::string text = plan_json(p).dump(2) + "\n";
  const std::string scenario = read_text(scenario_file);
  if (fs::exists(plan_path)) {
    if (read_text(plan_path) != text || read_text(fs::path(dir) / p.scenario_copy) != scenario)
      throw std::runtime_error("montecarlo plan: " + plan_path.string() +
                               " holds another plan (scenario, seed, runs or shards differ); use another --out");
    return p;  // the same plan again
  }
  fs::create_directories(dir);
  write_file_atomically(fs::path(dir) / p.scenario_copy, scenario);
  write_file_atomically(plan_path, text);  // last: a plan.json means a complete plan
  return p;
}

ShardPlan read_shard_plan(const std::string& dir) {
  const fs::path plan_path = fs::path(dir) / "plan.json";
  if (!fs::exists(plan_path))
    throw std::runtime_error("montecarlo: " + plan_path.string() + " not found (make it with `kosmodyn montecarlo plan`)");
  const nlohmann::json j = nlohmann::json::parse(read_text(plan_path), nullptr, false);
  if (j.is_discarded() || j.value("format", "") != kPlanFormat || !j.contains("shards") || !j["shards"].is_array() ||
      !j.contains("runs") || !j.contains("identity"))
    throw std::runtime_error("montecarlo: " + plan_path.string() + " is not a kosmodyn plan (" + kPlanFormat + ")");
  ShardPlan p;
  p.runs = j["runs"].get<std::size_t>();
  p.identity = j["identity"];
  p.scenario_copy = j.value("scenario_copy", "");
  for (const auto& s : j["shards"]) p.shards.push_back({s["first"].get<std::size_t>(), s["runs"].get<std::size_t>()});
  return p;
}

CampaignResult run_shard(const std::string& dir, std::size_t index, const RunFunction& run, unsigned threads,
                         std::atomic<bool>* stop) {
  const ShardPlan p = read_shard_plan(dir);
  if (index >= p.shards.size())
    throw std::invalid_argument("montecarlo shard: expected --index in [0, " + std::to_string(p.shards.size() - 1) +
                                "] (the plan has " + std::to_string(p.shards.size()) + " shards), got " +
                                std::to_string(index));
  CampaignOptions o;
  o.runs = p.shards[index].runs;
  o.first_index = p.shards[index].first;
  o.threads = threads;
  o.out_dir = shard_dir(dir, index).string();
  o.resume = true;  // a task run again (a requeue, a retry) does only what is missing
  o.identity = p.identity;
  o.identity["shard"] = index;
  return run_campaign(o, run, stop);
}

CampaignResult merge_shards(const std::string& dir) {
  const auto t_start = std::chrono::steady_clock::now();
  const ShardPlan p = read_shard_plan(dir);
  std::vector<std::string> problems;
  std::map<std::size_t, std::size_t> owner;  // run index -> shard that recorded it
  std::vector<nlohmann::json> rows;
  rows.reserve(p.runs);
  for (std::size_t j = 0; j < p.shards.size(); ++j) {
    const ShardRange r = p.shards[j];
    const fs::path path = shard_dir(dir, j) / "runs.jsonl";
    if (!fs::exists(path)) {
      problems.push_back("shard " + std::to_string(j) + " (runs " + std::to_string(r.first) + " to " +
                         std::to_string(r.first + r.runs - 1) + ") has not run: no " + path.string());
      continue;
    }
    std::vector<std::size_t> missing;
    std::set<std::size_t> here;
    for (auto& row : read_run_rows(path.string(), false)) {
      const std::size_t i = row["index"].get<std::size_t>();
      if (i < r.first || i >= r.first + r.runs) {
        problems.push_back("run " + std::to_string(i) + " is in shard " + std::to_string(j) + ", whose range is " +
                           std::to_string(r.first) + " to " + std::to_string(r.first + r.runs - 1));
        continue;
      }
      const auto [it, fresh] = owner.emplace(i, j);
      if (!fresh) {
        problems.push_back("run " + std::to_string(i) + " is recorded twice in shard " + std::to_string(j) +
                           " (two tasks ran the shard at once?): delete " + shard_dir(dir, j).string() +
                           " and run the shard again");
        continue;
      }
      here.insert(i);
      rows.push_back(std::move(row));
    }
    for (std::size_t i = r.first; i < r.first + r.runs; ++i)
      if (!here.count(i)) missing.push_back(i);
    if (!missing.empty()) {
      std::ostringstream o;
      o << "shard " << j << " misses " << missing.size() << " of its " << r.runs << " runs (";
      for (std::size_t k = 0; k < std::min<std::size_t>(missing.size(), 10); ++k) o << (k ? ", " : "") << missing[k];
      o << (missing.size() > 10 ? ", ..." : "") << "): run `kosmodyn montecarlo shard " << dir << " --index " << j << "`";
      problems.push_back(o.str());
    }
  }
  if (!problems.empty()) {
    // One line (the CLI's rule for a failure), the problems separated by "; ".
    std::string msg = "refused, " + std::to_string(problems.size()) + " problem(s): ";
    for (std::size_t k = 0; k < problems.size(); ++k) msg += (k ? "; " : "") + problems[k];
    throw std::runtime_error(msg);
  }
  std::sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["index"].get<std::size_t>() < b["index"].get<std::size_t>();
  });
  std::string journal;
  for (const auto& r : rows) journal += r.dump() + "\n";
  write_file_atomically(fs::path(dir) / "runs.jsonl", journal);
  CampaignResult res;
  res.aggregate = write_campaign_outputs(dir, rows);
  res.total_done = res.already_done = rows.size();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  nlohmann::json manifest = {{"identity", p.identity},
                             {"runs", p.runs},
                             {"format", "kosmodyn montecarlo 1"},
                             {"status", "complete"},
                             {"runs_done", rows.size()},
                             {"engine", {{"name", "shards"}, {"shards", p.shards.size()}}},
                             {"files",
                              {{"rows", "runs.jsonl"},
                               {"summary", "summary.csv"},
                               {"aggregate", "aggregate.json"},
                               {"report_table", "campaign.csv"},
                               {"plan", "plan.json"}}}};
  write_file_atomically(fs::path(dir) / "manifest.json", manifest.dump(2) + "\n");
  return res;
}

}  // namespace kosmodyn::sim
