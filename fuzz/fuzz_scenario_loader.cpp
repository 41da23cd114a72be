// libFuzzer target for the scenario loader (issue 19, "Keep it so"; docs/hardening.md).
//
// Feeds arbitrary bytes to scenario::load_scenario_text with the built-in registry, exactly as
// `kosmodyn check` and `kosmodyn run` read a file. The loader's contract (registry.hpp): any bad
// input throws ONE line, "FILE:LINE: KEY.PATH: expected <what>, got <what>" (node.cpp format_error).
//
// Fine:    a successful load; a std::exception whose what() is such a line, with LINE inside the
//          text (1 .. number of lines + 1).
// Finding: anything else: a crash, a sanitizer report (the library is built with ASan + UBSan),
//          an exception that is not a std::exception, a std::exception with another message
//          (an internal error, stoull's "stoull", yaml-cpp's own text, a multi-line message),
//          an out-of-memory or a timeout (libFuzzer's -rss_limit_mb and -timeout).
// A finding aborts, so libFuzzer saves the input as crash-<sha1>; see docs/hardening.md for how
// to minimise it and turn it into a test in tests/scenario/test_fuzz_regressions.cpp.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "kosmodyn/scenario/registry.hpp"

namespace {

constexpr std::string_view kFileName = "fuzz.yaml";

[[noreturn]] void finding(const char* what, const std::string& message) {
  std::fprintf(stderr, "kosmodyn fuzz finding: %s: %s\n", what, message.c_str());
  std::abort();
}

// "" when `message` is a clear kosmodyn message for `text`, else why not.
std::string unclear(const std::string& message, const std::string& text) {
  const std::string head = std::string(kFileName) + ":";
  if (message.rfind(head, 0) != 0) return "does not start with '" + head + "'";
  if (message.find('\n') != std::string::npos) return "more than one line";
  std::size_t i = head.size();
  long line = 0;
  while (i < message.size() && message[i] >= '0' && message[i] <= '9' && line < 1000000000L)
    line = 10 * line + (message[i++] - '0');
  if (i == head.size() || i >= message.size() || message[i] != ':') return "no line number after the file name";
  long lines = 1;
  for (char c : text) lines += (c == '\n');
  if (line < 1 || line > lines + 1) return "line " + std::to_string(line) + " outside the text's " + std::to_string(lines) + " lines";
  const std::size_t expected = message.find(": expected ", i);
  if (expected == std::string::npos) return "no ': expected '";
  if (message.find(", got ", expected) == std::string::npos) return "no ', got '";
  return "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const kosmodyn::scenario::Registry registry = kosmodyn::scenario::builtin_registry();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto loaded = kosmodyn::scenario::load_scenario_text(text, std::string(kFileName), registry);
    if (!loaded.job) finding("loaded without a job", "");
  } catch (const std::exception& e) {
    const std::string message = e.what();
    if (const std::string why = unclear(message, text); !why.empty()) finding(("unclear message (" + why + ")").c_str(), message);
  } catch (...) {
    finding("an exception that is not a std::exception", "");
  }
  return 0;
}
