#pragma once
// The exception-to-status guard at the C ABI boundary of the plugins (sim/plugin_abi.hpp: "No C++
// exception crosses the boundary"), shared by kosmodyn_mpi.so (mpi_engine.cpp) and kosmodyn_hdf5.so
// (hdf5_store.cpp). Header-only, so that a plugin still links no part of kosmodyn_core
// (-Wl,--no-undefined, CMakeLists.txt "Plugins").
#include <cstring>
#include <exception>
#include <stdexcept>

#include "kosmodyn/sim/plugin_abi.hpp"

namespace kosmodyn::plugin {

/// A host callback failed: the host holds the error and rethrows it once the plugin returns
/// (KOSMODYN_PLUGIN_HOST_ERROR, no message).
struct HostError {};

/// Runs f() and returns the ABI's status: KOSMODYN_PLUGIN_OK, or what f threw turned into a status
/// and a message put into error_sink (std::invalid_argument: KOSMODYN_PLUGIN_INVALID_ARGUMENT;
/// any other std::exception: KOSMODYN_PLUGIN_RUNTIME_ERROR; anything else: the same with
/// `unknown_error`, which names the plugin); HostError: KOSMODYN_PLUGIN_HOST_ERROR without a message.
template <class F>
int guarded(F&& f, void* error_sink, kosmodyn_text_put put_error, const char* unknown_error) {
  auto fail = [&](int status, const char* message) {
    put_error(error_sink, message, std::strlen(message));
    return status;
  };
  try {
    f();
    return KOSMODYN_PLUGIN_OK;
  } catch (const HostError&) {
    return KOSMODYN_PLUGIN_HOST_ERROR;
  } catch (const std::invalid_argument& e) {
    return fail(KOSMODYN_PLUGIN_INVALID_ARGUMENT, e.what());
  } catch (const std::exception& e) {
    return fail(KOSMODYN_PLUGIN_RUNTIME_ERROR, e.what());
  } catch (...) {
    return fail(KOSMODYN_PLUGIN_RUNTIME_ERROR, unknown_error);
  }
}

}  // namespace kosmodyn::plugin
