#pragma once
// Validators for numeric command-line options. CLI11's own Range and PositiveNumber check the
// value after conversion, and the conversion saturates: "--runs 99999999999999999999" became
// 2^63-1 and passed. These read the text themselves, so an overflow is refused as out of range.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace kosmodyn::cli {

/// An integer written in decimal, in [lo, hi]. The message names the option (CLI11 prefixes it).
inline CLI::Validator integer_in(long long lo, long long hi) {
  const std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        long long v = 0;
        const char* b = s.data();
        const char* e = s.data() + s.size();
        if (b != e && *b == '+') ++b;
        const auto [p, ec] = std::from_chars(b, e, v);
        if (s.empty() || p != e || (ec != std::errc() && ec != std::errc::result_out_of_range))
          return "expected " + what + ", got '" + s + "'";
        if (ec == std::errc::result_out_of_range || v < lo || v > hi) return "expected " + what + ", got " + s;
        return std::string();
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// A finite number (not nan, not inf).
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return "expected a finite number, got '" + s + "'";
        return std::string();
      },
      "FINITE");
}

}  // namespace kosmodyn::cli
