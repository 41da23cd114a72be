#include "kosmodyn/sim/tether_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kosmodyn/models/tether_spatial.hpp"

namespace kosmodyn::sim {

using math::Vec3;

namespace {

/// Residual of (r, V) at one iterate, with what the Newton step needs. The Jacobian has the
/// structure [[A, b_s u], [c_s u^T, delta]] with A = alpha I + beta u u^T (the tether acts along
/// u only), so the step is solved in closed form (Sherman-Morrison) instead of by a 4 x 4 LU.
struct Iterate {
  bool ok = true;
  Vec3 R_r = Vec3::Zero();
  double R_V = 0.0;
  Vec3 u = Vec3::UnitX(), g = Vec3::Zero();  // g = -inv_mu T u
  double alpha = 1.0, beta = 0.0, b_s = 0.0, c_s = 0.0, delta = 1.0;
  double mu_dTdL = 0.0;  // for the error filter
};

/// k = gamma / m_in is the same at every iterate: the caller passes it (one division per solve).
Iterate evaluate(const TetherStageProblem& p, const control::DeployerLawParams& law,
                 const control::NominalSample& nominal, const Vec3& r, double V, double k) {
  Iterate it;
  const double gm = p.gamma_s, g2 = gm * gm, mu = p.inv_reduced_mass_1pkg;
  const double L = p.paying ? p.a_L + gm * V : p.a_L;
  const Vec3 dr = r + p.sat_attach_I - p.hub_attach_I;
  const double d = dr.norm();
  if (!(L > 0.0) || !(d > 0.0) || !std::isfinite(d)) {
    it.ok = false;
    return it;
  }
  // Two reciprocals instead of five divisions (kept for speed: docs/benchmarks.md, session 10).
  const double inv_d = 1.0 / d;
  it.u = dr * inv_d;
  double T = 0.0, dT_dd = 0.0, dT_dL = 0.0;
  if (p.taut) {
    const double inv_L = 1.0 / L;
    T = models::tether_tension_taut(p.stiffness_N, d, L);  // the right-hand side's own expression
    dT_dd = p.stiffness_N * inv_L;
    dT_dL = -dT_dd * d * inv_L;
  }
  const double muT_d = mu * T * inv_d;
  it.g = (-mu * T) * it.u;
  it.mu_dTdL = mu * dT_dL;
  it.R_r = r - p.a_r - gm * p.a_v - g2 * it.g;
  // d(R_r)/dr = I - g2 dg/dr, dg/dr = -mu (dT/dd u u^T + (T/d)(I - u u^T)).
  it.alpha = 1.0 + g2 * muT_d;
  it.beta = g2 * (mu * dT_dd - muT_d);
  if (p.paying) {
    const control::BrakeForceSlopes U = control::deployer_brake_force_slopes(law, L, V, nominal);
    it.R_V = V - p.a_V - k * (T - U.U_N);
    it.b_s = g2 * gm * it.mu_dTdL;  // d(R_r)/dV = -g2 dg/dL dL/dV, dg/dL = -mu dT/dL u, dL/dV = gamma
    it.c_s = -k * dT_dd;            // d(R_V)/dr = -k dT/dd u^T
    it.delta = 1.0 - k * (gm * dT_dL - gm * U.dU_dL_Npm - U.dU_dLdot_Nspm);
  }
  return it;
}

/// The Newton step (dr, dV) solving J (dr, dV) = (R_r, R_V).
void newton_step(const Iterate& it, bool paying, Vec3& dr, double& dV) {
  const double inv_ab = 1.0 / (it.alpha + it.beta), inv_alpha = 1.0 / it.alpha;  // independent
  const double uR = it.u.dot(it.R_r);
  dV = 0.0;
  if (paying) dV = (it.R_V - it.c_s * uR * inv_ab) / (it.delta - it.c_s * it.b_s * inv_ab);
  const Vec3 w = it.R_r - (it.b_s * dV) * it.u;
  dr = (w - (it.beta * inv_ab) * it.u.dot(w) * it.u) * inv_alpha;  // A^-1 w
}

}  // namespace

TetherStageSolution solve_tether_stage(const TetherStageProblem& p, const control::DeployerLawParams& law,
                                       const control::NominalSample& nominal) {
  TetherStageSolution s;
  Vec3 r = p.guess_r;
  double V = p.paying ? p.guess_V : p.a_V;
  constexpr int kMaxIterations = 30;
  const double k = p.gamma_s / p.reel_inertia_kg;
  Iterate it = evaluate(p, law, nominal, r, V, k);
  if (!it.ok) return s;
  // The scale is the iterate's own (at the end: the solution's), as tether_stage_residual measures it.
  auto r_converged = [&](const Iterate& x, double tol) {
    return x.R_r.cwiseAbs().maxCoeff() <= tol * (1.0 + r.cwiseAbs().maxCoeff());
  };
  auto converged = [&](const Iterate& x, double tol) {
    return r_converged(x, tol) && std::abs(x.R_V) <= tol * (1.0 + std::abs(V));
  };
  // Iterate to the contract itself, 1e-12 of the scale, and accept only a residual that was
  // evaluated: a Newton step taken without the residual after it (session 8's shortcut for steps
  // below 1e-9 of the scale) left up to 2.1e-12 over Fig. 5 (TetherStageContract in test_spatial,
  // docs/benchmarks.md, session 10). Iterating to 1e-13 instead costs twice the IMEX phase: at
  // short tethers R_V's rounding floor is near 1e-12 and such solves run to the 30 iterations.
  for (int n = 1; n <= kMaxIterations && !converged(it, 1e-12); ++n) {
    Vec3 dr;
    double dV;
    if (p.paying && r_converged(it, 1e-12)) {
      // r already solves its rows: correct V alone (dR_V/dV at fixed r is delta). A full step
      // would move r by rounding, and at a short tether each ulp of r moves T by (C / L) ulp(d),
      // which puts a floor of ~1.5e-12 of the scale under R_V at 1 cm (ShortTetherAtOneCentimetre);
      // V enters R_V directly, so this step takes R_V to its own rounding (6e-14 of it at 1 cm).
      dr.setZero();
      dV = it.R_V / it.delta;
    } else {
      newton_step(it, p.paying, dr, dV);
    }
    double step = 1.0;
    Iterate trial;
    for (int halvings = 0; halvings < 30; ++halvings, step *= 0.5) {
      trial = evaluate(p, law, nominal, r - step * dr, V - step * dV, k);
      if (trial.ok) break;  // stay inside L > 0, d > 0
    }
    if (!trial.ok) return s;
    r -= step * dr;
    V -= step * dV;
    it = trial;
    s.iterations = n;
  }
  if (!converged(it, 1e-12)) return s;
  s.ok = true;
  s.r = r;
  s.V = V;
  s.L = p.paying ? p.a_L + p.gamma_s * V : p.a_L;
  s.v = p.a_v + p.gamma_s * it.g;
  return s;
}

double tether_stage_residual(const TetherStageProblem& p, const control::DeployerLawParams& law,
                             const control::NominalSample& nominal, const TetherStageSolution& s) {
  const Iterate it = evaluate(p, law, nominal, s.r, s.V, p.gamma_s / p.reel_inertia_kg);
  if (!it.ok) return std::numeric_limits<double>::infinity();
  return std::max(it.R_r.cwiseAbs().maxCoeff() / (1.0 + s.r.cwiseAbs().maxCoeff()), std::abs(it.R_V) / (1.0 + std::abs(s.V)));
}

TetherRowsError filter_tether_error(const TetherStageProblem& p, const control::DeployerLawParams& law,
                                    const control::NominalSample& nominal, const TetherRowsError& err) {
  // (I - gamma J) e = err with f_I = (v, g(r, L), V, (T - U)/m_in) reduces, by e_v = (e_r -
  // err_r)/gamma and e_L = err_L + gamma e_V, to the Newton system J_N (e_r, e_V) = (R_r, R_V)
  // with R_r = err_r + gamma err_v + gamma^2 dg/dL err_L, R_V = err_V + (gamma/m)(dT/dL - dU/dL) err_L.
  const double g = p.gamma_s;
  TetherRowsError e = err;
  if (!(g > 0.0)) return e;
  // The Jacobian at the point itself: evaluate() with V = a_V puts L at a_L + gamma a_V, so
  // shift a_L back to have L = a_L there.
  TetherStageProblem q = p;
  if (q.paying) q.a_L = p.a_L - g * p.a_V;
  const double k = g / p.reel_inertia_kg;
  Iterate it = evaluate(q, law, nominal, p.a_r, p.a_V, k);
  if (!it.ok) return e;
  double dT_dL_minus_dU_dL = 0.0;
  if (q.paying) {
    const double L = p.a_L;
    const control::BrakeForceSlopes U = control::deployer_brake_force_slopes(law, L, p.a_V, nominal);
    dT_dL_minus_dU_dL = it.mu_dTdL / p.inv_reduced_mass_1pkg - U.dU_dL_Npm;
  }
  it.R_r = err.r + g * err.v + (g * g) * (-it.mu_dTdL * err.L) * it.u;
  it.R_V = q.paying ? err.V + k * dT_dL_minus_dU_dL * err.L : 0.0;
  Vec3 e_r;
  double e_V;
  newton_step(it, q.paying, e_r, e_V);
  e.r = e_r;
  e.v = (e_r - err.r) / g;
  if (q.paying) {
    e.V = e_V;
    e.L = err.L + g * e_V;
  }
  return e;
}

}  // namespace kosmodyn::sim
