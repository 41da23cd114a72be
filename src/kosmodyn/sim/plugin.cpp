#include "kosmodyn/sim/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "kosmodyn/sim/plugin_abi.hpp"
#include "kosmodyn/version.hpp"

// Set by CMakeLists.txt on this file only (the other objects keep their ccache entries).
#ifndef KOSMODYN_PLUGIN_INSTALL_DIR
#define KOSMODYN_PLUGIN_INSTALL_DIR ""
#endif
#ifndef KOSMODYN_PLUGIN_BUILD_DIR
#define KOSMODYN_PLUGIN_BUILD_DIR ""
#endif

namespace kosmodyn::sim {

namespace fs = std::filesystem;

namespace {

void add_unique(std::vector<fs::path>& dirs, const fs::path& d) {
  if (d.empty()) return;
  for (const auto& x : dirs)
    if (x == d) return;
  dirs.push_back(d);
}

// The folder of the object holding this function: the executable, or the Python module.
fs::path library_object_dir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&library_object_dir), &info) == 0 || !info.dli_fname || !*info.dli_fname) return {};
  std::error_code ec;
  const fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : p.parent_path();
}

// Each plugin opened once (RTLD_NODELETE: never unmapped; the MPI engine's atexit handler
// lives in it).
std::mutex g_mu;
std::map<std::string, void*>& loaded() {
  static std::map<std::string, void*> m;
  return m;
}

void* open_plugin(const PluginSpec& spec) {
  const std::string file = std::string(spec.name) + ".so";
  std::string looked;
  for (const auto& dir : plugin_search_path()) {
    const fs::path path = dir / file;
    looked += (looked.empty() ? "" : ", ") + path.string();
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    // RTLD_GLOBAL: Open MPI opens its own components (mca_*.so), which look for libmpi's and
    // libopen-pal's symbols in the global scope. The plugin itself exports only its entry points.
    void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
    if (!h) {
      const char* e = ::dlerror();
      throw std::runtime_error(std::string(spec.needed_for) + ": cannot load the plugin " + path.string() + ": " +
                               (e ? e : "dlopen failed") + " (it needs " + spec.needs + " installed)");
    }
    auto abi = reinterpret_cast<kosmodyn_plugin_abi_fn>(::dlsym(h, "kosmodyn_plugin_abi"));
    auto version = reinterpret_cast<kosmodyn_plugin_version_fn>(::dlsym(h, "kosmodyn_plugin_version"));
    if (!abi || !version || abi() != KOSMODYN_PLUGIN_ABI || std::string(version()) != kVersion)
      throw std::runtime_error(std::string(spec.needed_for) + ": the plugin " + path.string() +
                               " is not from this kosmodyn build (ABI or version " + (version ? version() : "?") + " against " +
                               kVersion + "); rebuild or reinstall it with kosmodyn");
    return h;
  }
  throw std::runtime_error(std::string(spec.needed_for) + " needs the plugin " + file + ", which was not found (looked for " +
                           looked + "). Install " + spec.needs + ", configure and build it (cmake --build build --target " +
                           spec.name + "), or install kosmodyn with it (cmake --install build), or set KOSMODYN_PLUGIN_DIR to "
                           "the folder that holds it");
}

}  // namespace

std::vector<fs::path> plugin_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("KOSMODYN_PLUGIN_DIR"); env && *env) {
    std::string s = env;
    for (std::size_t start = 0;;) {
      const std::size_t colon = s.find(':', start);
      add_unique(dirs, s.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
    return dirs;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) add_unique(dirs, exe.parent_path());
  add_unique(dirs, library_object_dir());
  add_unique(dirs, fs::path(KOSMODYN_PLUGIN_INSTALL_DIR));
  add_unique(dirs, fs::path(KOSMODYN_PLUGIN_BUILD_DIR));
  return dirs;
}

void* plugin_symbol(const PluginSpec& spec, const char* symbol) {
  void* h = nullptr;
  {
    std::lock_guard<std::mutex> lock(g_mu);
    void*& l = loaded()[spec.name];
    if (!l) l = open_plugin(spec);
    h = l;
  }
  void* s = ::dlsym(h, symbol);
  if (!s)
    throw std::runtime_error(std::string(spec.needed_for) + ": the plugin " + spec.name + ".so has no " + symbol +
                             "; rebuild or reinstall it with kosmodyn");
  return s;
}

}  // namespace kosmodyn::sim
