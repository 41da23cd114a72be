#include "kosmodyn/sim/campaign_mpi.hpp"

#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/sim/plugin.hpp"
#include "kosmodyn/sim/plugin_abi.hpp"

// The engine itself is the plugin kosmodyn_mpi.so (src/plugins/mpi_engine.cpp), opened here only
// when a campaign runs under mpirun: no other process maps Open MPI (issue 18 §5). This side
// holds the journal and the run function and hands them over as C callbacks.
// KOSMODYN_HAVE_MPI: set on this file by CMakeLists.txt when the plugin is built.

namespace kosmodyn::sim {

namespace {
long env_size(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::strtol(v, nullptr, 10) : 0;
}

#ifdef KOSMODYN_HAVE_MPI
const PluginSpec kMpiPlugin{"kosmodyn_mpi", "montecarlo under mpirun (the MPI engine)",
                            "Open MPI (Debian libopenmpi-dev, openmpi-bin)"};

// What the plugin's callbacks reach: the campaign, the journal, and the first error raised in a
// callback (rethrown here once the plugin has returned, so that it keeps its type).
struct Host {
  const CampaignOptions& options;
  const RunFunction& run;
  std::atomic<bool>* stop;
  std::unique_ptr<CampaignJournal> journal;
  std::vector<std::uint64_t> pending;
  CampaignResult result;
  std::exception_ptr error;

  template <class F>
  int guarded(F f) noexcept {
    try {
      f();
      return 0;
    } catch (...) {
      if (!error) error = std::current_exception();
      return 1;
    }
  }
};

Host& host_of(void* ctx) { return *static_cast<Host*>(ctx); }

int open_journal(void* ctx, const std::uint64_t** pending, std::size_t* count) {
  Host& h = host_of(ctx);
  return h.guarded([&] {
    h.journal = std::make_unique<CampaignJournal>(h.options);
    h.pending.assign(h.journal->pending().begin(), h.journal->pending().end());
    *pending = h.pending.data();
    *count = h.pending.size();
  });
}

int append(void* ctx, std::uint64_t index, const char* row_json, std::size_t size) {
  Host& h = host_of(ctx);
  return h.guarded([&] {
    nlohmann::json row = nlohmann::json::parse(row_json, row_json + size);
    row["index"] = static_cast<std::size_t>(index);
    h.journal->append(std::move(row));
  });
}

int note(void* ctx, const char* key, const char* value_json, std::size_t size) {
  Host& h = host_of(ctx);
  return h.guarded([&] { h.journal->note(key, nlohmann::json::parse(value_json, value_json + size)); });
}

int finish(void* ctx, unsigned workers, double wall_time_s) {
  Host& h = host_of(ctx);
  return h.guarded([&] { h.result = h.journal->finish(workers, wall_time_s); });
}

// On a worker's run thread. run_guarded turns the run's exceptions into an "error" row; a
// failure to serialise it ends the process, as an exception escaping the thread did before.
void run_one(void* ctx, std::uint64_t index, void* sink, kosmodyn_text_put put) noexcept {
  Host& h = host_of(ctx);
  const std::string text = run_guarded(h.run, static_cast<std::size_t>(index)).dump();
  put(sink, text.data(), text.size());
}

int stop_requested(void* ctx) { return host_of(ctx).stop && host_of(ctx).stop->load() ? 1 : 0; }

void put_string(void* sink, const char* data, std::size_t size) { static_cast<std::string*>(sink)->assign(data, size); }
#endif  // KOSMODYN_HAVE_MPI

}  // namespace

bool launched_under_mpi() { return env_size("OMPI_COMM_WORLD_SIZE") > 1 || env_size("PMI_SIZE") > 1; }

#ifndef KOSMODYN_HAVE_MPI

bool mpi_available() { return false; }

CampaignResult run_campaign_mpi(const CampaignOptions&, const RunFunction&, std::atomic<bool>*, const MpiCampaignOptions&) {
  throw std::runtime_error("montecarlo: this kosmodyn was built without MPI (install libopenmpi-dev and reconfigure)");
}

#else

bool mpi_available() { return true; }

CampaignResult run_campaign_mpi(const CampaignOptions& opt, const RunFunction& run, std::atomic<bool>* stop,
                                const MpiCampaignOptions& mo) {
  if (!(mo.run_timeout_s >= 0)) throw std::invalid_argument("montecarlo: expected run_timeout_s >= 0");
  if (!(mo.heartbeat_s > 0) || !(mo.worker_silence_s > mo.heartbeat_s))
    throw std::invalid_argument("montecarlo: expected 0 < heartbeat_s < worker_silence_s");
  auto engine = reinterpret_cast<kosmodyn_mpi_run_campaign_fn>(plugin_symbol(kMpiPlugin, "kosmodyn_mpi_run_campaign"));
  Host h{opt, run, stop, nullptr, {}, {}, nullptr};
  const kosmodyn_mpi_host callbacks{&h, open_journal, append, note, finish, run_one, stop_requested};
  const kosmodyn_mpi_options options{mo.retries, mo.run_timeout_s, mo.worker_silence_s, mo.heartbeat_s};
  int role = -1;
  std::string message;
  const int status = engine(&callbacks, &options, &role, &message, put_string);
  if (h.error) std::rethrow_exception(h.error);
  if (status == KOSMODYN_PLUGIN_INVALID_ARGUMENT) throw std::invalid_argument(message);
  if (status != KOSMODYN_PLUGIN_OK) throw std::runtime_error(message.empty() ? "montecarlo (MPI): the engine failed" : message);
  if (role == KOSMODYN_MPI_SINGLE) return run_campaign(opt, run, stop);
  if (role == KOSMODYN_MPI_WORKER) {
    CampaignResult res;
    res.worker_rank = true;
    return res;
  }
  return h.result;
}

#endif

}  // namespace kosmodyn::sim
