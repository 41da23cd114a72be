// The MPI engine of Monte Carlo campaigns as a plugin, kosmodyn_mpi.so (sim/plugin_abi.hpp;
// docs/montecarlo.md "Beyond one machine"; the protocol is described in sim/campaign_mpi.hpp).
// Opened by sim::run_campaign_mpi only under mpirun, so that no other kosmodyn process maps
// Open MPI. It links no part of kosmodyn_core: the journal and the run function are the host's
// callbacks (kosmodyn_mpi_host); rows travel as JSON text.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>
#include <unistd.h>

// The C API only: no Open MPI / MPICH C++ bindings (deprecated, and in another library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include "kosmodyn/sim/plugin_abi.hpp"
#include "kosmodyn/version.hpp"
#include "plugin_guard.hpp"

namespace kosmodyn::plugin_mpi {

namespace {

using plugin::HostError;

void put_text(void* sink, const char* data, std::size_t size) { static_cast<std::string*>(sink)->assign(data, size); }

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Message tags of the hand-out protocol.
enum Tag : int { kTask = 1, kStop = 2, kResult = 3, kHeartbeat = 4, kHello = 5 };

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string("montecarlo (MPI): ") + what + ": " + std::string(msg, static_cast<std::size_t>(len)));
  }
}

// Set when a rank of the job has died: MPI_Finalize's closing fence can then wait for the dead
// rank forever (seen with Open MPI 4.1.4 and --enable-recovery, not every time), so the process
// leaves without it; under --enable-recovery mpirun accepts that (exit code 0, measured).
std::atomic<bool> g_rank_died{false};

void finalize_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && !g_rank_died.load()) MPI_Finalize();
}

void ensure_initialised() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  // Only the main thread calls MPI; a worker computes its run on a second thread.
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  std::atexit(finalize_at_exit);
}

std::string host_name() {
  char h[256] = {0};
  ::gethostname(h, sizeof h - 1);
  return h;
}

// ---- worker ----------------------------------------------------------------------------------

void worker_loop(MPI_Comm comm, const kosmodyn_mpi_host& host, const kosmodyn_mpi_options& mo) {
  const std::string hello = std::to_string(::getpid()) + " " + host_name();
  MPI_Send(hello.data(), static_cast<int>(hello.size()), MPI_CHAR, 0, kHello, comm);
  // The last row goes out with MPI_Isend and the worker goes on with its next run: a blocking
  // send of a 1.6 kB row waited for the master's next poll (0.3 s in 100 Fig. 5 runs, measured
  // with a timer in the worker), although Open MPI calls the message eager.
  std::string sending;
  MPI_Request sent = MPI_REQUEST_NULL;
  for (;;) {
    unsigned long long index = 0;
    MPI_Status st;
    MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, comm, &st);
    if (st.MPI_TAG != kTask) {
      if (index == 1) g_rank_died.store(true);  // the stop says a rank died
      // The master received every row it wanted before the stop; a late row it no longer
      // waits for (a timed-out run's) is let go.
      int done = 0;
      MPI_Test(&sent, &done, MPI_STATUS_IGNORE);
      if (!done) MPI_Request_free(&sent);
      return;
    }
    // The run on its own thread, so that this (MPI) thread can send heartbeats and hear a stop.
    std::promise<std::string> promise;
    std::future<std::string> row = promise.get_future();
    std::thread([&host, index, p = std::move(promise)]() mutable {
      std::string text;
      host.run(host.ctx, index, &text, put_text);
      p.set_value(std::move(text));
    }).detach();
    const auto beat = std::chrono::microseconds(static_cast<long long>(mo.heartbeat_s * 1e6));
    while (row.wait_for(beat) != std::future_status::ready) {
      MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, kHeartbeat, comm);
      int flag = 0;
      MPI_Iprobe(0, kStop, comm, &flag, MPI_STATUS_IGNORE);
      if (flag) {
        // The master is done (this run timed out and was recorded): leave without waiting for
        // the run, whose thread would outlive main's return.
        unsigned long long died = 0;
        MPI_Recv(&died, 1, MPI_UNSIGNED_LONG_LONG, 0, kStop, comm, MPI_STATUS_IGNORE);
        if (died != 1) MPI_Finalize();
        std::_Exit(0);
      }
    }
    MPI_Wait(&sent, MPI_STATUS_IGNORE);  // the previous row, long received by now
    sending = row.get();
    MPI_Isend(sending.data(), static_cast<int>(sending.size()), MPI_CHAR, 0, kResult, comm, &sent);
  }
}

// ---- master ----------------------------------------------------------------------------------

// Each worker holds up to kDepth run indices: the one it runs (front) and the next, already
// sent, so that it never waits for the master between runs (the hand-out latency is hidden;
// docs/benchmarks.md). Only the front one is "in hand": a dead worker's next run is handed out
// again without counting as an attempt. With a run timeout, one at a time: a run queued behind
// a hung one would wait for it.
std::size_t hand_depth(const kosmodyn_mpi_options& mo) { return mo.run_timeout_s > 0 ? 1 : 2; }

struct WorkerState {
  bool alive = true, stale = false;  ///< stale: the front run timed out and is recorded
  std::deque<std::size_t> hand;      ///< sent indices, in order; front() is running
  Clock::time_point started, last_heard;  ///< started: when front() began (as the master knows)
  long pid = -1;
  bool same_host = false;
};

nlohmann::json status_row(std::size_t index, const std::string& status, const std::string& reason,
                          const std::string& reason_class) {
  return {{"index", index}, {"status", status}, {"success", false}, {"reason", reason}, {"reason_class", reason_class}};
}

void master_loop(MPI_Comm comm, int size, const kosmodyn_mpi_host& host, const kosmodyn_mpi_options& mo) {
  const auto t_start = Clock::now();
  const std::uint64_t* pending = nullptr;
  std::size_t pending_count = 0;
  if (host.open_journal(host.ctx, &pending, &pending_count) != 0) {
    // The workers wait for a task: release them before reporting.
    unsigned long long none = 0;
    for (int r = 1; r < size; ++r) MPI_Send(&none, 1, MPI_UNSIGNED_LONG_LONG, r, kStop, comm);
    throw HostError();
  }
  auto stopping = [&host] { return host.stop_requested(host.ctx) != 0; };
  std::deque<std::size_t> queue(pending, pending + pending_count);
  const std::size_t to_record = queue.size();
  std::size_t recorded = 0;
  std::map<std::size_t, unsigned> attempts;
  nlohmann::json failures = nlohmann::json::array();
  std::size_t timeouts = 0;
  std::vector<WorkerState> w(static_cast<std::size_t>(size));
  w[0].alive = false;
  const std::string my_host = host_name();

  const std::size_t depth = hand_depth(mo);
  auto hand_out = [&](int r) {
    auto& s = w[static_cast<std::size_t>(r)];
    while (s.hand.size() < depth && !queue.empty() && !stopping()) {
      unsigned long long index = queue.front();
      queue.pop_front();
      check(MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, r, kTask, comm), "send a task");
      if (s.hand.empty()) {
        s.started = s.last_heard = Clock::now();
        s.stale = false;
      }
      s.hand.push_back(static_cast<std::size_t>(index));
      ++attempts[static_cast<std::size_t>(index)];
    }
  };
  // The host parses the row and sets its "index": the same journal line as the thread engine's.
  auto record_text = [&](std::size_t index, const std::string& text) {
    if (host.append(host.ctx, index, text.data(), text.size()) != 0) throw HostError();
    ++recorded;
  };
  auto record = [&](const nlohmann::json& row) { record_text(row["index"].get<std::size_t>(), row.dump()); };
  auto worker_died = [&](int r, const char* how) {
    auto& s = w[static_cast<std::size_t>(r)];
    s.alive = false;
    if (s.hand.empty()) return;
    // The runs sent but not begun go back first, uncounted.
    for (std::size_t k = s.hand.size(); k-- > 1;) {
      --attempts[s.hand[k]];
      queue.push_front(s.hand[k]);
    }
    const std::size_t index = s.hand.front();
    s.hand.clear();
    failures.push_back({{"rank", r}, {"index", index}, {"attempt", attempts[index]}, {"detected_by", how}});
    if (s.stale) return;  // already recorded as timed out
    if (attempts[index] <= mo.retries)
      queue.push_front(index);  // retried first, on the next free rank
    else
      record(status_row(index, "lost",
                        "the worker died during the run (rank " + std::to_string(r) + ", " + std::to_string(attempts[index]) +
                            " attempts)",
                        "worker died"));
  };

  for (int r = 1; r < size; ++r) hand_out(r);
  std::vector<char> buf;
  auto last_check = Clock::now();
  int idle_sleep_us = 20;
  double typical_run_s = 0;
  for (;;) {
    bool any_busy = false, any_alive = false;
    for (int r = 1; r < size; ++r) {
      any_busy = any_busy || (w[static_cast<std::size_t>(r)].alive && !w[static_cast<std::size_t>(r)].hand.empty());
      any_alive = any_alive || w[static_cast<std::size_t>(r)].alive;
    }
    // Every run recorded: done, even with a timed-out run still in a worker's hands (the stop
    // below makes that worker leave).
    if (recorded == to_record) break;
    const bool no_more = queue.empty() || stopping() || !any_alive;
    if (!any_busy && no_more) break;

    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &flag, &st), "probe");
    if (flag) {
      // After a row the next one is about a run away (each worker holds its next run, so a
      // late answer costs nothing): the sleep resumes at its cap. After anything else (a hello,
      // a heartbeat) it starts again at 20 us.
      idle_sleep_us = st.MPI_TAG == kResult ? static_cast<int>(std::clamp(typical_run_s * 0.25e6, 20.0, 10000.0)) : 20;
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      const int r = st.MPI_SOURCE;
      auto& s = w[static_cast<std::size_t>(r)];
      if (st.MPI_TAG == kHeartbeat) {
        unsigned long long index = 0;
        check(MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, r, kHeartbeat, comm, MPI_STATUS_IGNORE), "receive a heartbeat");
        s.last_heard = Clock::now();
      } else {
        buf.resize(static_cast<std::size_t>(count));
        check(MPI_Recv(buf.data(), count, MPI_CHAR, r, st.MPI_TAG, comm, MPI_STATUS_IGNORE), "receive");
        const std::string text(buf.begin(), buf.end());
        if (st.MPI_TAG == kHello) {
          const auto sp = text.find(' ');
          s.pid = std::strtol(text.substr(0, sp).c_str(), nullptr, 10);
          s.same_host = sp != std::string::npos && text.substr(sp + 1) == my_host;
        } else if (st.MPI_TAG == kResult && s.alive && !s.hand.empty()) {
          // A worker runs its indices in the order sent: this row is the front one's.
          if (!s.stale) record_text(s.hand.front(), text);
          s.hand.pop_front();
          s.stale = false;
          typical_run_s = seconds_since(s.started);  // a worker with a next run never idles
          s.started = s.last_heard = Clock::now();
          hand_out(r);
        }
      }
      continue;
    }
    // Nothing to receive: check the runs in hand every 50 ms, then sleep, longer the longer
    // nothing comes (20 us doubling up to a quarter of the last run's duration, at most 10 ms;
    // straight at that cap after a row):
    // the master shares the cores with its workers, its polling costs CPU (about 50 us a wake-up
    // with Open MPI 4.1 here), and the next run already in each worker's hands hides the
    // latency as long as the sleep is shorter than a run.
    if (seconds_since(last_check) > 0.05) {
      last_check = Clock::now();
      for (int r = 1; r < size; ++r) {
        auto& s = w[static_cast<std::size_t>(r)];
        if (!s.alive || s.hand.empty()) continue;
        if (s.same_host && s.pid > 0 && ::kill(static_cast<pid_t>(s.pid), 0) != 0 && errno == ESRCH)
          worker_died(r, "process gone");
        else if (seconds_since(s.last_heard) > mo.worker_silence_s)
          worker_died(r, "no heartbeat");
        else if (mo.run_timeout_s > 0 && !s.stale && seconds_since(s.started) > mo.run_timeout_s) {
          s.stale = true;
          ++timeouts;
          record(status_row(s.hand.front(), "timeout",
                            "the run exceeded --run-timeout " + std::to_string(mo.run_timeout_s) + " s", "timeout"));
        }
      }
      for (int r = 1; r < size; ++r)
        if (w[static_cast<std::size_t>(r)].alive) hand_out(r);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(idle_sleep_us));
    const int cap_us = static_cast<int>(std::clamp(typical_run_s * 0.25e6, 20.0, 10000.0));
    idle_sleep_us = std::min(2 * idle_sleep_us, cap_us);
  }
  // The stop carries 1 when a rank has died (every live rank then leaves without MPI_Finalize).
  if (!failures.empty()) g_rank_died.store(true);
  unsigned long long died = failures.empty() ? 0 : 1;
  for (int r = 1; r < size; ++r)
    if (w[static_cast<std::size_t>(r)].alive) MPI_Send(&died, 1, MPI_UNSIGNED_LONG_LONG, r, kStop, comm);
  auto note = [&host](const char* key, const nlohmann::json& value) {
    const std::string text = value.dump();
    if (host.note(host.ctx, key, text.data(), text.size()) != 0) throw HostError();
  };
  note("engine", {{"name", "mpi"}, {"ranks", size}, {"retries", mo.retries}, {"run_timeout_s", mo.run_timeout_s}});
  note("worker_failures", failures);
  note("timeouts", timeouts);
  if (host.finish(host.ctx, static_cast<unsigned>(size - 1), seconds_since(t_start)) != 0) throw HostError();
}

}  // namespace


int run_campaign(const kosmodyn_mpi_host& host, const kosmodyn_mpi_options& mo) {
  ensure_initialised();
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (size == 1) return KOSMODYN_MPI_SINGLE;
  // Each campaign on its own communicator, so that a late message cannot reach the next one.
  MPI_Comm comm;
  check(MPI_Comm_dup(MPI_COMM_WORLD, &comm), "MPI_Comm_dup");
  // Errors come back as codes: the master decides (a dead peer must not abort the master).
  MPI_Comm_set_errhandler(comm, MPI_ERRORS_RETURN);
  if (rank != 0) {
    worker_loop(comm, host, mo);
    return KOSMODYN_MPI_WORKER;
  }
  master_loop(comm, size, host, mo);
  return KOSMODYN_MPI_MASTER;
}

}  // namespace kosmodyn::plugin_mpi

KOSMODYN_PLUGIN_EXPORT std::uint32_t kosmodyn_plugin_abi(void) { return KOSMODYN_PLUGIN_ABI; }
KOSMODYN_PLUGIN_EXPORT const char* kosmodyn_plugin_version(void) { return kosmodyn::kVersion; }

KOSMODYN_PLUGIN_EXPORT int kosmodyn_mpi_run_campaign(const kosmodyn_mpi_host* host, const kosmodyn_mpi_options* options,
                                                     int* role, void* error_sink, kosmodyn_text_put put_error) {
  return kosmodyn::plugin::guarded([&] { *role = kosmodyn::plugin_mpi::run_campaign(*host, *options); }, error_sink, put_error,
                                   "montecarlo (MPI): unknown error");
}
