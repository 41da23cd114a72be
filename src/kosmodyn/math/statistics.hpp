#pragma once
// How one sampled quantity differs between the successful and the failed runs of a campaign
// (a Monte Carlo "filtering" of the outcome): the regionalised sensitivity of Spear & Hornberger
// (Water Res. 14 (1980) 43-49) with the two-sample Kolmogorov-Smirnov distance between the two
// groups' distributions, which also sees a two-sided dependence (failures at both ends), and
// the point-biserial correlation, which gives the direction of a one-sided one.
#include <cstddef>
#include <optional>
#include <vector>

namespace kosmodyn::math {

struct SuccessSplit {
  std::size_t n_success = 0, n_failure = 0;  ///< finite samples in each group
  double mean_success = 0.0, mean_failure = 0.0;
  /// Pearson's r of the value and the 0/1 success (point-biserial): (mean_success -
  /// mean_failure) / sd * sqrt(p (1 - p)), sd over all samples (population), p the success
  /// share; 0 for a constant value.
  double r_point_biserial = 0.0;
  /// sup_x |F_success(x) - F_failure(x)| of the two empirical distributions, in [0, 1].
  double ks_distance = 0.0;
  /// Asymptotic two-sample KS p-value Q(sqrt(n_e) D) with n_e = n_s n_f / (n_s + n_f) and
  /// Q(l) = 2 sum_k (-1)^(k-1) exp(-2 k^2 l^2) (Kolmogorov); rough for groups of a few runs.
  double ks_p_value = 1.0;
};

/// The split of `values` by `success` (same length; non-finite values are left out). Empty
/// when either group has no finite sample. Throws std::invalid_argument for unequal lengths.
std::optional<SuccessSplit> split_by_success(const std::vector<double>& values, const std::vector<bool>& success);

/// Kolmogorov's limiting distribution's tail Q(lambda) = P(sqrt(n) D > lambda).
double kolmogorov_tail(double lambda);

}  // namespace kosmodyn::math
