#pragma once
// Argument checks of the control/ design calculators (slew_design, wheel_sizing): one message form,
// "control::<function>: <argument> must be <expected>, got <value>", thrown as
// std::invalid_argument (the CLI and the loader show it as it is).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kosmodyn::control::detail {

[[noreturn]] inline void fail(const char* function, const char* argument, const std::string& expected, double value) {
  std::ostringstream os;
  os.precision(17);
  os << "control::" << function << ": " << argument << " must be " << expected << ", got " << value;
  throw std::invalid_argument(os.str());
}
inline void require_positive(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) fail(function, argument, "finite and > 0", value);
}
inline void require_finite(const char* function, const char* argument, double value) {
  if (!std::isfinite(value)) fail(function, argument, "finite", value);
}

}  // namespace kosmodyn::control::detail
