#pragma once
// A progress bar on stderr, as an Observer. It draws only when stderr is a terminal and only
// once the run has taken longer than `delay_s` of wall time (short runs stay silent), and it
// redraws at most every 0.1 s. Nothing is written when stderr is not a terminal (logs, CI).
#include <chrono>
#include <cstdio>
#include <string>

#include "kosmodyn/sim/simulate.hpp"

namespace kosmodyn::sim {

/// True when the standard error stream is a terminal (isatty).
bool stderr_is_terminal();

class ProgressBar final : public Observer {
 public:
  /// `enabled` false makes every call a no-op (use stderr_is_terminal()).
  ProgressBar(double t0_s, double t_final_s, bool enabled, std::FILE* stream = stderr, double delay_s = 1.0);
  void observe(double t, const Vector& x, OutputReason reason) override;
  /// Erases the bar (if drawn). Called by the destructor too.
  void finish();
  ~ProgressBar() override;
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// The text of the bar for a fraction in [0, 1] and the elapsed wall time (for tests).
  static std::string render(double fraction, double elapsed_s, int width = 40);

 private:
  using Clock = std::chrono::steady_clock;
  double t0_, t1_;
  bool enabled_;
  std::FILE* stream_;
  double delay_s_;
  Clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace kosmodyn::sim
