#pragma once
// Campaigns beyond one machine, added to `kosmodyn montecarlo` (apps/commands/montecarlo_cluster.cpp,
// docs/montecarlo.md): the MPI engine under mpirun, and the job-array subcommands plan | shard | merge.
#include <CLI/CLI.hpp>

#include <atomic>
#include <memory>

#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::cli {

/// Options of the MPI engine (`--retries`, `--run-timeout`).
struct EngineArgs {
  unsigned retries = 1;
  double run_timeout_s = 0;
};

/// Adds --retries and --run-timeout to `montecarlo`, and its subcommands plan, shard and merge.
std::shared_ptr<EngineArgs> add_montecarlo_cluster(CLI::App* montecarlo);
/// True when one of plan | shard | merge was given (its callback did the work).
bool montecarlo_cluster_subcommand_used(const CLI::App* montecarlo);
/// The campaign on the engine that fits: the MPI engine when started by mpirun with more than
/// one rank, the threads otherwise. --run-timeout needs the MPI engine (a thread cannot be
/// stopped): refused (std::invalid_argument) on threads.
sim::CampaignResult run_campaign_on_engine(const sim::CampaignOptions& options, const sim::RunFunction& run,
                                           std::atomic<bool>* stop, const EngineArgs& engine);

}  // namespace kosmodyn::cli
