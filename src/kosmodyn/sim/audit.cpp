#include "kosmodyn/sim/audit.hpp"

#include <cmath>

namespace kosmodyn::sim {

InvariantAudit::InvariantAudit(const HybridSystem& system, bool keep_history)
    : system_(system), keep_history_(keep_history) {}

void InvariantAudit::observe(double t, const Vector& x, OutputReason /*reason*/) {
  if (!system_.has_invariants()) return;
  const double E = system_.energy(t, x);
  const Eigen::Vector3d H = system_.angular_momentum_I(t, x);
  if (keep_history_) history_.push_back(AuditSample{t, E, H});
  AuditReport& r = report_;
  if (r.samples++ == 0) {
    r.available = true;
    r.energy0_J = E;
    r.H0_I = H;
    return;
  }
  const double dE = std::abs(E - r.energy0_J);
  if (dE > r.max_energy_drift_J || !std::isfinite(dE)) {
    r.max_energy_drift_J = dE;
    r.max_energy_drift_relative = r.energy0_J != 0.0 ? dE / std::abs(r.energy0_J) : dE;
    r.t_max_energy_drift_s = t;
  }
  const double H0 = r.H0_I.norm();
  const double scale = H0 > 0.0 ? H0 : 1.0;
  const double dHn = std::abs(H.norm() - H0) / scale;
  if (dHn > r.max_H_norm_drift_relative || !std::isfinite(dHn)) r.max_H_norm_drift_relative = dHn;
  const double dHv = (H - r.H0_I).norm() / scale;
  if (dHv > r.max_H_vector_drift_relative || !std::isfinite(dHv)) {
    r.max_H_vector_drift_relative = dHv;
    r.t_max_H_vector_drift_s = t;
  }
}

}  // namespace kosmodyn::sim
