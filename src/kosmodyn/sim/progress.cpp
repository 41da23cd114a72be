#include "kosmodyn/sim/progress.hpp"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace kosmodyn::sim {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(double t0_s, double t_final_s, bool enabled, std::FILE* stream, double delay_s)
    : t0_(t0_s), t1_(t_final_s), enabled_(enabled), stream_(stream), delay_s_(delay_s), start_(Clock::now()), last_draw_(start_) {}

std::string ProgressBar::render(double fraction, double elapsed_s, int width) {
  if (!std::isfinite(fraction)) fraction = 0.0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const auto w = static_cast<std::size_t>(std::max(width, 0));
  const auto filled = std::min(w, static_cast<std::size_t>(std::floor(fraction * static_cast<double>(w))));
  // Built by append: GCC 12 warns falsely (-Wrestrict, GCC bug 105651) on "[" + std::string(...).
  std::string bar;
  bar.reserve(w + 2);
  bar.push_back('[');
  bar.append(filled, '#');
  bar.append(w - filled, ' ');
  bar.push_back(']');
  char tail[96];
  if (fraction > 0.0 && fraction < 1.0) {
    const double remaining = elapsed_s * (1.0 - fraction) / fraction;
    std::snprintf(tail, sizeof tail, " %5.1f%%  %.0f s elapsed, ~%.0f s left", 100.0 * fraction, elapsed_s, remaining);
  } else {
    std::snprintf(tail, sizeof tail, " %5.1f%%  %.0f s elapsed", 100.0 * fraction, elapsed_s);
  }
  return bar + tail;
}

void ProgressBar::observe(double t, const Vector& /*x*/, OutputReason /*reason*/) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_s_) return;
  if (drawn_ && std::chrono::duration<double>(now - last_draw_).count() < 0.1) return;
  const double span = t1_ - t0_;
  const double fraction = span > 0.0 ? (t - t0_) / span : 1.0;
  std::fprintf(stream_, "\r%s", render(fraction, elapsed).c_str());
  std::fflush(stream_);
  drawn_ = true;
  last_draw_ = now;
}

void ProgressBar::finish() {
  if (!drawn_) return;
  // Erase the line so that the next message starts clean.
  std::fprintf(stream_, "\r%*s\r", 100, "");
  std::fflush(stream_);
  drawn_ = false;
}

ProgressBar::~ProgressBar() { finish(); }

}  // namespace kosmodyn::sim
