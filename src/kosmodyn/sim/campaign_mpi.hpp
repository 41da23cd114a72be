#pragma once
// The MPI engine of a Monte Carlo campaign (docs/montecarlo.md, "Beyond one machine"):
// `mpirun --enable-recovery -np P kosmodyn montecarlo SCENARIO ...`.
//
//  * Rank 0 is the master: it hands run indices out one at a time (a rank that finishes early
//    takes more), receives each row and records it through sim::CampaignJournal, the same code
//    as the thread engine, so runs.jsonl, summary.csv and aggregate.json are byte-identical for
//    the same seed whatever P.
//  * A worker that dies loses only its run in hand: the master notices (the worker's process is
//    gone when it runs on the master's host, or it has sent no heartbeat for worker_silence_s)
//    and hands that run out again up to `retries` times, then records it as "lost". Open MPI
//    4.1 aborts the whole job on a dead rank unless mpirun is given --enable-recovery (measured
//    on Debian's 4.1.4; without it a killed rank ends the job and `--resume` continues it).
//  * A run in hand longer than run_timeout_s is recorded as "timeout" (not retried: the same
//    draws would time out again); the worker's late row is discarded.
// Built only when CMake finds MPI (KOSMODYN_HAVE_MPI), as the plugin kosmodyn_mpi.so opened here
// on first use (sim/plugin.hpp; src/plugins/mpi_engine.cpp); otherwise run_campaign_mpi throws.
#include <atomic>

#include "kosmodyn/sim/montecarlo.hpp"

namespace kosmodyn::sim {

struct MpiCampaignOptions {
  unsigned retries = 1;           ///< hand-outs again of a run lost with its worker
  double run_timeout_s = 0;       ///< 0: no timeout
  double worker_silence_s = 10;   ///< a busy worker silent this long is taken for dead
  double heartbeat_s = 0.5;       ///< a busy worker's heartbeat period
};

/// True when the library was built with MPI.
bool mpi_available();
/// True when the process was started by an MPI launcher with more than one rank
/// (OMPI_COMM_WORLD_SIZE or PMI_SIZE > 1), without initialising MPI.
bool launched_under_mpi();

/// Runs the campaign over the ranks of MPI_COMM_WORLD (initialised here if need be, finalised
/// at exit). Every rank calls it with the same options and run function; rank 0 returns the
/// result, the workers return with worker_rank = true. With one rank it is run_campaign.
/// options.threads is ignored (one run at a time per rank). Throws std::runtime_error without
/// MPI or on an MPI error at the master.
CampaignResult run_campaign_mpi(const CampaignOptions& options, const RunFunction& run, std::atomic<bool>* stop,
                                const MpiCampaignOptions& mpi);

}  // namespace kosmodyn::sim
