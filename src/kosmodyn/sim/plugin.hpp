#pragma once
// Finding and opening kosmodyn's plugins (sim/plugin_abi.hpp): kosmodyn_mpi.so and
// kosmodyn_hdf5.so, opened with dlopen the first time they are needed, never closed.
//
// Where a plugin is looked for, in order:
//   1. $KOSMODYN_PLUGIN_DIR when set (a ':'-separated list of folders): there only;
//   2. the folder of the running executable (readlink /proc/self/exe): build/ next to
//      build/kosmodyn, or the bin/ of a relocated install;
//   3. the folder of the object that holds the kosmodyn library when it is not the executable
//      (the Python module);
//   4. the install location, CMAKE_INSTALL_FULL_LIBDIR/kosmodyn (`cmake --install`);
//   5. the build tree it was built in (so that the test executables in build/tests/ find the
//      plugins in build/).
#include <filesystem>
#include <string>
#include <vector>

namespace kosmodyn::sim {

struct PluginSpec {
  const char* name;        ///< file stem: "kosmodyn_mpi" -> kosmodyn_mpi.so
  const char* needed_for;  ///< "the MPI engine of `kosmodyn montecarlo` under mpirun"
  const char* needs;       ///< what it is built with: "Open MPI (Debian libopenmpi-dev, openmpi-bin)"
};

/// The folders searched, in order (above).
std::vector<std::filesystem::path> plugin_search_path();

/// The address of `symbol` in the plugin (opened on first use, checked for its ABI and
/// version). Throws std::runtime_error naming the files looked for and what to install when the
/// plugin is missing, and dlerror()'s text when it is there but cannot be loaded (e.g. libmpi
/// not installed).
void* plugin_symbol(const PluginSpec& plugin, const char* symbol);

}  // namespace kosmodyn::sim
