#pragma once
// The implicit stage equation of one tether of the spatial model for the imex-ark integrator
// (docs/benchmarks.md, "Spatial formation"). The stiff part f_I of the spatial model is, per
// tether k: the satellite's relative kinematics r' = v, the tether's pull on the relative
// motion v' = -(1/m_k + 1/m_hub) T_k u_k (paper eq. (12)-(13), the reduced mass of satellite and
// hub), and the paying deployer L' = L_dot, m_in L_dot' = T_k - U_k (eq. (15)-(16)). Everything
// else (gravity, thrust, the other tethers' pull on the hub, attitudes) is explicit and fixed
// during the solve, so the tethers decouple: 4 unknowns each (r and L_dot; v and L follow).
#include "kosmodyn/control/deployer_law.hpp"
#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::sim {

/// Find (r, v, L, V) with
///   r = a_r + gamma v,            v = a_v - gamma inv_mu T(d, L) u,
///   L = a_L + gamma V,            V = a_V + gamma (T(d, L) - U(t, L, V)) / m_in   (paying)
///   L = a_L, V = a_V                                                             (not paying)
/// where d u = r + sat_attach - hub_attach, T = C (d - L)/L on a taut tether and 0 on a slack
/// one (paper eq. (13)).
struct TetherStageProblem {
  math::Vec3 a_r = math::Vec3::Zero(), a_v = math::Vec3::Zero();
  math::Vec3 guess_r = math::Vec3::Zero();  ///< starting value of r (e.g. a_r + gamma a_v)
  double guess_V = 0.0;                     ///< starting value of V (e.g. a_V)
  double a_L = 0.0, a_V = 0.0;
  double gamma_s = 0.0;                               ///< h a_ii >= 0
  math::Vec3 sat_attach_I = math::Vec3::Zero();       ///< r_k in OXYZ
  math::Vec3 hub_attach_I = math::Vec3::Zero();       ///< r_ck in OXYZ
  double stiffness_N = 0.0, reel_inertia_kg = 0.0;
  double inv_reduced_mass_1pkg = 0.0;                 ///< 1/m_k + 1/m_hub
  bool taut = true, paying = true;
};

struct TetherStageSolution {
  bool ok = false;
  math::Vec3 r = math::Vec3::Zero(), v = math::Vec3::Zero();
  double L = 0.0, V = 0.0;
  int iterations = 0;
};

/// Newton's method with the exact Jacobian (4 x 4) from (guess_r, guess_V); steps that would
/// make L <= 0 are halved; once r's rows are solved, V alone is corrected (see the .cpp). ok =
/// false when it does not converge to a relative residual of 1e-12 (tether_stage_residual) in 30
/// iterations (the integrator then shrinks h).
TetherStageSolution solve_tether_stage(const TetherStageProblem& p, const control::DeployerLawParams& law,
                                       const control::NominalSample& nominal);

/// The relative residual max(|R_r| / (1 + max |r|), |R_V| / (1 + |V|)) of the stage equation at
/// a solution (R_r = r - a_r - gamma a_v - gamma^2 g(r, L), R_V = V - a_V - gamma (T - U) / m_in),
/// evaluated afresh: solve_tether_stage's contract is that it is <= 1e-12 whenever ok (a test
/// measures it over a whole Fig. 5 run, TetherStageContract in test_spatial). Infinity where the
/// solution is outside L > 0, d > 0.
double tether_stage_residual(const TetherStageProblem& p, const control::DeployerLawParams& law,
                             const control::NominalSample& nominal, const TetherStageSolution& s);

/// Shampine's error filter e = (I - gamma J_I)^-1 err on one tether's implicit rows
/// (r, v, L, V), J_I the Jacobian of the stage equation's f_I at the state (r, L, V) given in
/// p.a_r, p.a_L, p.a_V (the integrator's new point). Solved with the same closed-form step as
/// the Newton iteration (one linear solve, no residual evaluations).
struct TetherRowsError {
  math::Vec3 r = math::Vec3::Zero(), v = math::Vec3::Zero();
  double L = 0.0, V = 0.0;
};
TetherRowsError filter_tether_error(const TetherStageProblem& p, const control::DeployerLawParams& law,
                                    const control::NominalSample& nominal, const TetherRowsError& err);

}  // namespace kosmodyn::sim
