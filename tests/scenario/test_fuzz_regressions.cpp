// Inputs the fuzzer (fuzz/fuzz_scenario_loader.cpp, docs/hardening.md) found the loader
// mishandling, each kept as a test; and the whole seed corpus fuzz/corpus/ replayed through the
// loader, so that the fuzz target's contract holds in every ordinary test run, not only in the
// hardening stage: every input either loads or is refused with ONE clear line
// "FILE:LINE: KEY.PATH: expected <what>, got <what>" whose LINE lies inside the text.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "kosmodyn/scenario/registry.hpp"

namespace ks = kosmodyn::scenario;

namespace {

const std::string kHead =
    "name: edge\n"
    "kind: rigid_body\n"
    "run: {t_final: 10 s, output_interval: 1 s}\n"
    "body:\n"
    "  name: sat\n"
    "  inertia: {value: [[120, 0, 0], [0, 180, 0], [0, 0, 210]], unit: kg m^2}\n";

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The refusal of `text`, as the user sees it: what() read as the C string it is.
std::string refusal(const std::string& text) {
  try {
    (void)ks::load_scenario_text(text, "f.yaml", ks::builtin_registry());
  } catch (const ks::ScenarioError& e) {
    return std::string(e.what());
  }
  return "";
}

}  // namespace

// Found by the fuzzer (2026-12-24, 10k inputs in): a NUL byte inside a quoted key was echoed into
// the message raw, so what() ended at the NUL and the user saw a key path with neither
// "expected" nor "got". Fixed in format_error (node.cpp): a NUL is written as \x00.
TEST(FuzzRegressions, ANulByteInAQuotedKeyIsEscapedAndTheMessageKeepsItsExpectedPart) {
  const std::string text = kHead + "\"k" + std::string(1, '\0') + "ey\": 1\n";
  ASSERT_EQ(text.find('\0'), kHead.size() + 2);
  const std::string message = refusal(text);
  EXPECT_EQ(message.rfind("f.yaml:7: ", 0), 0u) << message;  // the key's line
  EXPECT_NE(message.find("k\\x00ey: expected "), std::string::npos) << message;
  EXPECT_NE(message.find(", got "), std::string::npos) << message;
}

TEST(FuzzRegressions, ANulByteInAQuotedValueIsEscapedToo) {
  const std::string nul(1, '\0');
  const std::string text = kHead + "description: \"a" + nul + "b\"\ninitial_rate: \"x" + nul + "y\"\n";
  const std::string message = refusal(text);
  EXPECT_EQ(message.rfind("f.yaml:8: initial_rate: expected ", 0), 0u) << message;
  EXPECT_NE(message.find("x\\x00y"), std::string::npos) << message;
  EXPECT_EQ(message.find('\0'), std::string::npos);
}

// The seed corpus (the shipped scenarios, the issue-19 edge cases, the fuzzer's findings) under
// the fuzz target's own rule.
TEST(FuzzRegressions, EverySeedInputLoadsOrIsRefusedWithOneClearLine) {
  const std::filesystem::path dir = std::filesystem::path(KOSMODYN_SOURCE_DIR) / "fuzz" / "corpus";
  const std::regex clear(R"(^f\.yaml:([0-9]+): [^\n]+: expected [^\n]+, got [^\n]*$)");
  const ks::Registry registry = ks::builtin_registry();
  int files = 0, loaded = 0, refused = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string text = read_bytes(entry.path());
    ++files;
    try {
      (void)ks::load_scenario_text(text, "f.yaml", registry);
      ++loaded;
    } catch (const std::exception& e) {
      ++refused;
      const std::string message = e.what();
      std::smatch m;
      ASSERT_TRUE(std::regex_match(message, m, clear)) << entry.path() << ": " << message;
      const long line = std::stol(m[1]);
      long lines = 1;
      for (char c : text) lines += (c == '\n');
      EXPECT_GE(line, 1) << entry.path();
      EXPECT_LE(line, lines + 1) << entry.path() << ": " << message;
    }
  }
  std::printf("[measured] seed corpus: %d files, %d load, %d refused with a clear line\n", files, loaded, refused);
  // 37 shipped scenarios (all load), 60 edge cases, the findings.
  EXPECT_GE(files, 98);
  EXPECT_GE(loaded, 37);
  EXPECT_GE(refused, 50);
}
