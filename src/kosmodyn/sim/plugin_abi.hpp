#pragma once
// The C ABI between kosmodyn and its two plugins (issue 18 §5, docs/benchmarks.md "MPI and HDF5
// out of the single-run process"):
//
//   kosmodyn_mpi.so   the MPI engine of Monte Carlo campaigns (src/plugins/mpi_engine.cpp)
//   kosmodyn_hdf5.so  the HDF5 campaign store's writer and reader (src/plugins/hdf5_store.cpp)
//
// Each is a CMake MODULE library opened with dlopen (sim/plugin.hpp) only when a campaign runs
// under mpirun or an HDF5 store is written or read, so that a single `kosmodyn run` does not map
// Open MPI and HDF5 (39 of the 50 shared libraries it had, ~11-13 ms of every process start).
//
// A plugin links no part of kosmodyn_core (no second copy of its global state; checked with
// -Wl,--no-undefined): what it needs of the core comes in as C callbacks (the MPI engine's
// journal and run function), or, for the HDF5 store, as the plain-data structs of
// sim/campaign_hdf5.hpp (header-only types: std::vector, std::string, nlohmann::json), which the
// plugin and the core see alike because they are built together from the same tree: a plugin
// whose kosmodyn_plugin_abi() differs from KOSMODYN_PLUGIN_ABI, or whose version string is not
// kVersion, is refused. No C++ exception crosses the boundary: errors come back as a status
// and a message (or, for the host's own callbacks, are kept by the host and rethrown after the
// plugin has returned).
#include <cstddef>
#include <cstdint>

#define KOSMODYN_PLUGIN_ABI 1
#define KOSMODYN_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

extern "C" {

/// Text handed back to the caller: `put(sink, data, size)` copies it.
typedef void (*kosmodyn_text_put)(void* sink, const char* data, std::size_t size);

/// Every plugin: its ABI (KOSMODYN_PLUGIN_ABI) and the kosmodyn version it was built with.
typedef std::uint32_t (*kosmodyn_plugin_abi_fn)(void);
typedef const char* (*kosmodyn_plugin_version_fn)(void);

/// Status of a plugin call.
enum kosmodyn_plugin_status : int {
  KOSMODYN_PLUGIN_OK = 0,
  KOSMODYN_PLUGIN_RUNTIME_ERROR = 1,   ///< message in the error sink: std::runtime_error
  KOSMODYN_PLUGIN_INVALID_ARGUMENT = 2,///< message in the error sink: std::invalid_argument
  KOSMODYN_PLUGIN_HOST_ERROR = 3,      ///< a host callback failed; the host rethrows its own error
};

// ---- kosmodyn_mpi.so -------------------------------------------------------------------------

struct kosmodyn_mpi_options {
  unsigned retries;
  double run_timeout_s, worker_silence_s, heartbeat_s;
};

/// What the MPI engine needs of the core. Every callback but `run` returns 0, or nonzero when
/// it failed (the host keeps its exception; the plugin unwinds and returns
/// KOSMODYN_PLUGIN_HOST_ERROR).
struct kosmodyn_mpi_host {
  void* ctx;
  /// Master only, after MPI_Init: opens the campaign journal (sim::CampaignJournal); *pending,
  /// *count: the run indices not yet recorded, ascending (valid until finish).
  int (*open_journal)(void* ctx, const std::uint64_t** pending, std::size_t* count);
  /// Records a row (JSON text) as run `index`'s ("index" set by the host).
  int (*append)(void* ctx, std::uint64_t index, const char* row_json, std::size_t size);
  /// A manifest note: key and JSON text.
  int (*note)(void* ctx, const char* key, const char* value_json, std::size_t size);
  /// Closes the journal: summary files and manifest; the result stays with the host.
  int (*finish)(void* ctx, unsigned workers, double wall_time_s);
  /// Any thread: the row of run `index` (sim::run_guarded, which turns a run's exceptions into
  /// an "error" row) as JSON text, through put(sink, ...).
  void (*run)(void* ctx, std::uint64_t index, void* sink, kosmodyn_text_put put);
  /// Nonzero when the campaign is asked to stop (SIGINT).
  int (*stop_requested)(void* ctx);
};

/// What kosmodyn_mpi_run_campaign did on this rank.
enum kosmodyn_mpi_role : int {
  KOSMODYN_MPI_MASTER = 0,  ///< rank 0 of several: the journal is finished
  KOSMODYN_MPI_WORKER = 1,  ///< a worker rank: nothing recorded here
  KOSMODYN_MPI_SINGLE = 2,  ///< one rank only: the host runs the campaign on threads
};

/// Initialises MPI if need be (finalised at exit) and runs the campaign over MPI_COMM_WORLD.
/// Returns a kosmodyn_plugin_status; *role is set when it returns KOSMODYN_PLUGIN_OK.
typedef int (*kosmodyn_mpi_run_campaign_fn)(const kosmodyn_mpi_host* host, const kosmodyn_mpi_options* options,
                                            int* role, void* error_sink, kosmodyn_text_put put_error);

// ---- kosmodyn_hdf5.so ------------------------------------------------------------------------
// The pointers are to the structs of sim/campaign_hdf5.hpp (C++ plain data, same build).

/// Called after each dataset is written (Hdf5StoreOptions::after_dataset); returns nonzero to
/// abort the writer (the host keeps its exception).
typedef int (*kosmodyn_hdf5_progress)(void* ctx, const char* dataset);

/// Writes `temporary` (the columns, series and root attributes; see campaign_hdf5.hpp), flushes
/// and fsyncs it and renames it over `file`. `columns`: const CampaignColumns*; `series`: const
/// CampaignSeries*; `attributes`: const nlohmann::json* (an object); `options`: const
/// Hdf5StoreOptions* (its after_dataset is not called: progress is).
typedef int (*kosmodyn_hdf5_write_fn)(const char* file, const char* temporary, const void* columns, const void* series,
                                      const void* attributes, const void* options, void* progress_ctx,
                                      kosmodyn_hdf5_progress progress, void* error_sink, kosmodyn_text_put put_error);
/// Reads `file` into *store (CampaignStore*, default-constructed by the host).
typedef int (*kosmodyn_hdf5_read_fn)(const char* file, void* store, void* error_sink, kosmodyn_text_put put_error);
/// The layout of one dataset into *layout (Hdf5DatasetLayout*).
typedef int (*kosmodyn_hdf5_layout_fn)(const char* file, const char* dataset, void* layout, void* error_sink,
                                       kosmodyn_text_put put_error);

}  // extern "C"
