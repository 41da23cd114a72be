// Result files are written through "<file>.tmp" and rename (issue 19): a failure leaves the
// earlier file as it was and no temporary file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kosmodyn/sim/atomic_file.hpp"
#include "kosmodyn/sim/summary.hpp"

namespace fs = std::filesystem;
namespace ks = kosmodyn::sim;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kosmodyn_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(AtomicFile, ReplacesTheFileWhole) {
  const fs::path d = fresh_dir("replace");
  ks::write_file_atomically(d / "a.txt", "first\n");
  ks::write_file_atomically(d / "a.txt", "second\n");
  EXPECT_EQ(read(d / "a.txt"), "second\n");
  EXPECT_FALSE(fs::exists(ks::temporary_path_for(d / "a.txt")));
  fs::remove_all(d);
}

TEST(AtomicFile, FailureLeavesNoTemporaryFile) {
  const fs::path d = fresh_dir("fail");
  // rename() onto a non-empty directory fails after the temporary file was written.
  fs::create_directories(d / "busy" / "inside");
  try {
    ks::write_file_atomically(d / "busy", "text");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + (d / "busy").string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(ks::temporary_path_for(d / "busy")));
  EXPECT_TRUE(fs::is_directory(d / "busy" / "inside"));
  // A folder that does not exist: the message names the file.
  EXPECT_THROW(ks::write_file_atomically(d / "missing" / "x.json", "{}"), std::runtime_error);
  fs::remove_all(d);
}

TEST(AtomicFile, SummaryGoesThroughATemporaryFile) {
  const fs::path d = fresh_dir("summary");
  ks::write_summary(nlohmann::json{{"a", 1}}, (d / "summary.json").string());
  EXPECT_EQ(read(d / "summary.json"), "{\n  \"a\": 1\n}\n");
  fs::create_directories(d / "blocked.json" / "x");
  EXPECT_THROW(ks::write_summary(nlohmann::json{{"a", 2}}, (d / "blocked.json").string()), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "blocked.json.tmp"));
  fs::remove_all(d);
}
