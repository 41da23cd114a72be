#pragma once
// Runs the built kosmodyn binary (KOSMODYN_BINARY, set by tests/CMakeLists.txt) in a fresh
// temporary folder per test, stdin from /dev/null, and captures its exit code, stdout and
// stderr (run_env: with environment variables set); command_output gives a shell command's
// standard output. Shared by the tests of several folders (tests/cli, tests/tether, tests/startup).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace kosmodyn::testing {

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The standard output of the shell command `cmd` (popen; its stderr and exit code are not kept).
inline std::string command_output(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("kosmodyn_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) +
            "_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Runs the binary with `args` (already shell-quoted where needed) in the test's folder.
  CliResult run(const std::string& args) const { return run_env("", args); }
  /// The same with the environment assignments `env` ("A=1 B='x y'", shell-quoted) before the
  /// binary, through env(1); none when empty.
  CliResult run_env(const std::string& env, const std::string& args) const {
    const std::filesystem::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd '" + dir_.string() + "' && " + (env.empty() ? std::string() : "env " + env + " ") + "'" +
                            std::string(KOSMODYN_BINARY) + "' " + args + " </dev/null >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  static std::string source(const std::string& rel) { return std::string(KOSMODYN_SOURCE_DIR) + "/" + rel; }

  std::filesystem::path dir_;
};

}  // namespace kosmodyn::testing
