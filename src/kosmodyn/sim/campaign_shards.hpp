#pragma once
// Job-array campaigns (Slurm `sbatch --array`, PBS and the like; docs/montecarlo.md): a plan
// splits the run indices into S contiguous shards, each array task runs one shard into its own
// folder, and the merge joins them into the same files as a single-machine campaign.
//
//   DIR/plan.json             the manifest: identity (scenario SHA-256, seed, RNG), runs, shards
//   DIR/scenario<ext>         a copy of the scenario, which the shards read
//   DIR/shards/J/runs.jsonl   shard J's journal (sim::CampaignJournal: resumable, so a task
//                             run twice, or requeued after a kill, does only what is missing)
//   DIR/{runs.jsonl, summary.csv, campaign.csv, aggregate.json, manifest.json}   the merge
//
// The sim layer knows no scenario: the caller loads it and passes the identity and the run
// function (apps/commands/montecarlo_cluster.cpp).
#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::sim {

/// Run index range [first, first + runs) of one shard.
struct ShardRange {
  std::size_t first = 0, runs = 0;
};

/// `runs` split into `shards` contiguous ranges, as even as possible (the first runs % shards
/// ranges one run longer). Throws std::invalid_argument unless 1 <= shards <= runs.
std::vector<ShardRange> shard_ranges(std::size_t runs, std::size_t shards);

struct ShardPlan {
  std::size_t runs = 0;
  std::vector<ShardRange> shards;
  /// The campaign identity, as in a single-machine manifest.json (scenario file, SHA-256, seed, RNG).
  nlohmann::json identity;
  /// The scenario copy's file name inside the plan folder.
  std::string scenario_copy;
};

/// Writes DIR/plan.json and copies `scenario_file` into DIR. Writing the same plan again is a
/// no-op; a different plan in DIR is refused (std::runtime_error).
ShardPlan write_shard_plan(const std::string& dir, const std::string& scenario_file, std::size_t runs,
                           std::size_t shards, const nlohmann::json& identity);
/// Reads DIR/plan.json. Throws std::runtime_error naming the file if it is absent or malformed.
ShardPlan read_shard_plan(const std::string& dir);

/// Runs shard `index` of the plan in DIR into DIR/shards/<index>/ on `threads` threads,
/// resuming what an earlier run of the same shard left. Throws std::invalid_argument for an
/// index outside the plan.
CampaignResult run_shard(const std::string& dir, std::size_t index, const RunFunction& run, unsigned threads,
                         std::atomic<bool>* stop);

/// Joins the shards of DIR: checks that every run of the plan is recorded exactly once, in the
/// shard whose range holds it, and writes DIR/runs.jsonl (by index), summary.csv, campaign.csv,
/// aggregate.json (the same bytes as a single-machine campaign) and manifest.json. Throws
/// std::runtime_error listing every missing shard, missing run and doubled run otherwise (one
/// line, separated by "; ").
CampaignResult merge_shards(const std::string& dir);

}  // namespace kosmodyn::sim
