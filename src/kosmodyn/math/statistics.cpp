#include "kosmodyn/math/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace kosmodyn::math {

double kolmogorov_tail(double lambda) {
  if (!(lambda > 0.0)) return 1.0;
  if (lambda < 0.2) return 1.0;  // the series converges slowly there, and Q > 0.99999
  double sum = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * lambda * lambda);
    sum += (k % 2 == 1 ? term : -term);
    if (term < 1e-17) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

std::optional<SuccessSplit> split_by_success(const std::vector<double>& values, const std::vector<bool>& success) {
  if (values.size() != success.size()) throw std::invalid_argument("split_by_success: values and success differ in length");
  std::vector<std::pair<double, bool>> v;
  v.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) v.emplace_back(values[i], success[i]);
  SuccessSplit s;
  double sum = 0.0, sum_s = 0.0, sum_f = 0.0;
  for (const auto& [x, ok] : v) {
    sum += x;
    (ok ? sum_s : sum_f) += x;
    (ok ? s.n_success : s.n_failure)++;
  }
  if (s.n_success == 0 || s.n_failure == 0) return std::nullopt;
  const auto n = static_cast<double>(v.size()), ns = static_cast<double>(s.n_success), nf = static_cast<double>(s.n_failure);
  const double mean = sum / n;
  s.mean_success = sum_s / ns;
  s.mean_failure = sum_f / nf;
  double var = 0.0;
  for (const auto& [x, ok] : v) var += (x - mean) * (x - mean);
  var /= n;
  const double p = ns / n;
  s.r_point_biserial = var > 0.0 ? (s.mean_success - s.mean_failure) / std::sqrt(var) * std::sqrt(p * (1.0 - p)) : 0.0;
  // KS distance: walk the sorted samples, stepping both empirical distributions past ties.
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double Fs = 0.0, Ff = 0.0, D = 0.0;
  for (std::size_t i = 0; i < v.size();) {
    const double x = v[i].first;
    for (; i < v.size() && v[i].first == x; ++i) {
      if (v[i].second)
        Fs += 1.0 / ns;
      else
        Ff += 1.0 / nf;
    }
    D = std::max(D, std::abs(Fs - Ff));
  }
  s.ks_distance = std::min(D, 1.0);
  s.ks_p_value = kolmogorov_tail(std::sqrt(ns * nf / (ns + nf)) * s.ks_distance);
  return s;
}

}  // namespace kosmodyn::math
