#pragma once
// Invariant audit: an Observer that records the system's energy and angular momentum at every
// observation (grid, events, samples, end) and reports their largest drift from the first one.
// Meaningful for closed (conservative) systems; a system without invariants gives an empty
// report (available == false).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct AuditSample {
  double t_s;
  double energy_J;
  Eigen::Vector3d H_I;  ///< angular momentum, inertial axes [N m s]
};

struct AuditReport {
  bool available = false;     ///< system.has_invariants() and at least one observation
  std::size_t samples = 0;
  double energy0_J = 0.0;
  Eigen::Vector3d H0_I = Eigen::Vector3d::Zero();
  double max_energy_drift_J = 0.0;          ///< max |E - E0|
  double max_energy_drift_relative = 0.0;   ///< max |E - E0| / |E0| (|E0| = 0: absolute value)
  double max_H_norm_drift_relative = 0.0;   ///< max | |H| - |H0| | / |H0|
  double max_H_vector_drift_relative = 0.0; ///< max |H - H0| / |H0| (direction and size)
  double t_max_energy_drift_s = 0.0;
  double t_max_H_vector_drift_s = 0.0;
};

class InvariantAudit final : public Observer {
 public:
  /// keep_history: also store every sample (for plots); the report needs none of them.
  explicit InvariantAudit(const HybridSystem& system, bool keep_history = false);
  void observe(double t, const Vector& x, OutputReason reason) override;
  const AuditReport& report() const { return report_; }
  const std::vector<AuditSample>& history() const { return history_; }

 private:
  const HybridSystem& system_;
  bool keep_history_;
  AuditReport report_;
  std::vector<AuditSample> history_;
};

}  // namespace kosmodyn::sim
