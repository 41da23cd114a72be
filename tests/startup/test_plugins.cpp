// What a kosmodyn process loads (issue 18 §5, docs/benchmarks.md "MPI and HDF5 out of the
// single-run process"): the CLI links neither Open MPI, HDF5 nor OpenSSL; the MPI engine and the
// HDF5 store are plugins opened on first use, and a missing plugin is a clear error naming the
// files looked for and what to install.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/cli_runner.hpp"
#include "kosmodyn/sim/campaign_hdf5.hpp"
#include "kosmodyn/sim/campaign_mpi.hpp"
#include "kosmodyn/sim/plugin.hpp"

namespace fs = std::filesystem;
namespace sim = kosmodyn::sim;
using kosmodyn::testing::CliFixture;
using kosmodyn::testing::CliResult;
using kosmodyn::testing::command_output;
using kosmodyn::testing::slurp;

namespace {

bool maps_contain(const std::string& what) { return slurp("/proc/self/maps").find(what) != std::string::npos; }

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (had_)
      ::setenv(name_.c_str(), old_.c_str(), 1);
    else
      ::unsetenv(name_.c_str());
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

class PluginCli : public CliFixture {
 protected:
  std::string campaign() const { return "'" + source("scenarios/acs/mc_wheel_hold.yaml") + "' --runs 1 --threads 1"; }
};

}  // namespace

TEST(Startup, TheCliAndTheTestsLinkNeitherMpiNorHdf5NorOpenSsl) {
  for (const std::string exe : {std::string(KOSMODYN_BINARY), fs::read_symlink("/proc/self/exe").string()}) {
    const std::string libs = command_output("ldd '" + exe + "'");
    ASSERT_NE(libs.find("libstdc++"), std::string::npos) << "ldd gave no list for " << exe << ":\n" << libs;
    for (const char* lib : {"libmpi", "libopen-pal", "libhdf5", "libcrypto", "libssl"})
      EXPECT_EQ(libs.find(lib), std::string::npos) << exe << " needs " << lib << ":\n" << libs;
  }
}

TEST(Startup, TheSearchPathIsTheEnvironmentsOrTheExecutablesFolderFirst) {
  {
    ScopedEnv env("KOSMODYN_PLUGIN_DIR", "/opt/a:/opt/b");
    EXPECT_EQ(sim::plugin_search_path(), (std::vector<fs::path>{"/opt/a", "/opt/b"}));
  }
  ScopedEnv env("KOSMODYN_PLUGIN_DIR", nullptr);
  const auto path = sim::plugin_search_path();
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), fs::read_symlink("/proc/self/exe").parent_path());
  // The build tree (build/, where the plugins and kosmodyn are) is searched too: the test
  // executables live in build/tests/.
  const fs::path build = fs::path(KOSMODYN_BINARY).parent_path();
  EXPECT_NE(std::find(path.begin(), path.end(), build), path.end()) << build;
}

TEST(Startup, TheHdf5PluginIsMappedOnlyWhenAStoreIsWritten) {
  if (!sim::hdf5_built_in()) GTEST_SKIP() << sim::hdf5_missing_message();
  ScopedEnv env("KOSMODYN_PLUGIN_DIR", nullptr);
  ASSERT_FALSE(maps_contain("libhdf5")) << "HDF5 mapped before any store was asked for";
  const fs::path dir = fs::temp_directory_path() / ("kosmodyn_startup_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<nlohmann::json> rows;
  for (int i = 0; i < 3; ++i)
    rows.push_back({{"index", i}, {"status", "ok"}, {"success", true}, {"reason", "ok"}, {"metrics", {{"m", 0.5 * i}}}});
  sim::write_campaign_hdf5(dir / "c.h5", rows, nlohmann::json::object());
  EXPECT_TRUE(maps_contain("kosmodyn_hdf5.so"));
  EXPECT_TRUE(maps_contain("libhdf5"));
  const auto st = sim::read_campaign_hdf5(dir / "c.h5");
  ASSERT_EQ(st.runs.size(), 3u);
  ASSERT_EQ(st.runs.metrics.size(), 1u);
  EXPECT_EQ(st.runs.metrics[0].second[2], 1.0);  // 0.5 * 2, exact in binary
  // The plugin's errors come back as the exceptions the API documents.
  EXPECT_THROW(sim::read_campaign_hdf5(dir / "missing.h5"), std::runtime_error);
  EXPECT_THROW(sim::hdf5_dataset_layout(dir / "c.h5", "/no/such/dataset"), std::runtime_error);
  fs::remove_all(dir);
}

TEST_F(PluginCli, AMissingHdf5PluginNamesTheFileAndWhatToInstall) {
  if (!sim::hdf5_built_in()) GTEST_SKIP() << sim::hdf5_missing_message();
  fs::create_directories(dir_ / "empty");
  const CliResult r = run_env("KOSMODYN_PLUGIN_DIR='" + (dir_ / "empty").string() + "'",
                              "montecarlo " + campaign() + " --format hdf5 --out mc");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find((dir_ / "empty" / "kosmodyn_hdf5.so").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("libhdf5-dev"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("KOSMODYN_PLUGIN_DIR"), std::string::npos) << r.err;
  // The campaign itself (runs.jsonl) needs no plugin; only campaign.h5 is missing.
  EXPECT_TRUE(fs::exists(dir_ / "mc" / "runs.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "mc" / "campaign.h5"));
}

TEST_F(PluginCli, AMissingMpiPluginNamesTheFileAndWhatToInstall) {
  if (!sim::mpi_available()) GTEST_SKIP() << "kosmodyn built without MPI";
  fs::create_directories(dir_ / "empty");
  // OMPI_COMM_WORLD_SIZE > 1 is what mpirun sets: the engine is asked for, its plugin is missing.
  const CliResult r = run_env("OMPI_COMM_WORLD_SIZE=2 KOSMODYN_PLUGIN_DIR='" + (dir_ / "empty").string() + "'",
                              "montecarlo " + campaign() + " --out mc");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find((dir_ / "empty" / "kosmodyn_mpi.so").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("libopenmpi-dev"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "mc" / "runs.jsonl"));
}

TEST_F(PluginCli, AFileThatIsNotAPluginIsRefusedWithTheLoadersReason) {
  if (!sim::hdf5_built_in()) GTEST_SKIP() << sim::hdf5_missing_message();
  fs::create_directories(dir_ / "bad");
  std::ofstream(dir_ / "bad" / "kosmodyn_hdf5.so") << "not an ELF file\n";
  const CliResult r = run_env("KOSMODYN_PLUGIN_DIR='" + (dir_ / "bad").string() + "'",
                              "montecarlo " + campaign() + " --format hdf5 --out mc");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot load the plugin " + (dir_ / "bad" / "kosmodyn_hdf5.so").string()), std::string::npos) << r.err;
}

TEST_F(PluginCli, ASingleRunMapsNoPlugin) {
  // The plugins are next to the binary; a run must not open them (LD_DEBUG=files lists every
  // object the loader opens, dlopen'd ones included).
  const CliResult r = run_env("LD_DEBUG=files", "check '" + source("scenarios/paper/fig5.yaml") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("libstdc++"), std::string::npos) << "LD_DEBUG gave nothing";
  for (const char* lib : {"kosmodyn_mpi", "kosmodyn_hdf5", "libmpi", "libhdf5", "libcrypto"})
    EXPECT_EQ(r.err.find(lib), std::string::npos) << lib;
}
