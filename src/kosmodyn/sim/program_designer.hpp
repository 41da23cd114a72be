#pragma once
// The program designer: solves the paper's parametric problem (paper §"Nominal program": choose
// phi, t1, k_v, V_r, omega0 so that l(t_end) = l_end, l_dot(t_end) = 0 and the constraints hold;
// "the parameters are redundant, so the solution is not unique").
//
// The user names the free parameters (any subset of phi, t1, t2, k_v, V_r, omega0, each with
// bounds) and the targets (l_end, omega_end, F_min and the tolerances in
// PlanarDeploymentTargets). The designer finds values with
//   * l(t2) = l_end (end of braking) to within l_end_tolerance (a bracketed 1-D root on a
//     "closing" parameter makes this exact to ~1e-4 of the tolerance),
//   * the residual speed l_dot(t2) within residual_speed_bound. The brake law (10) slows the
//     tether exponentially and never reaches zero speed by itself, so the residual speed is a
//     bounded quantity; the deployer arrests it when it locks the reel (impulse m l_dot per
//     tether, reported), and where more than one parameter is free the designer MINIMISES it,
//   * every constraint of the verification run met (tension >= F_min, no reel stall,
//     theta_dot = theta_t_dot = omega_end at t_end).
// Method: one free parameter -> bracketed root finding (TOMS 748, Boost.Math) on l(t2) - l_end.
// Several -> Levenberg-Marquardt (Eigen unsupported NonLinearOptimization, forward-difference
// Jacobian) on the residuals  [(l(t2) - l_end)/tol, l_dot(t2)/bound, constraint penalties,
// small regularisation], over parameters mapped smoothly into their bounds, then the exact
// 1-D polish of l(t2) on the closing parameter. When no feasible program exists the result
// says which constraint binds, with its value.
#include <string>
#include <vector>

#include "kosmodyn/sim/planar_deployment_system.hpp"

namespace kosmodyn::sim {

enum class DesignParameter { ThrustAngle, T1, T2, BrakeGain, SeparationSpeed, Omega0 };

/// "phi", "t1", "t2", "k_v", "V_r", "omega0" (the scenario keys).
std::string parameter_name(DesignParameter p);
/// Inverse of parameter_name; throws std::invalid_argument listing the accepted names.
DesignParameter parameter_from_name(const std::string& name);
/// Current value of a parameter in a configuration (SI: rad, s, kg/s, m/s, rad/s).
double parameter_value(const PlanarDeploymentConfig& config, DesignParameter p);
void set_parameter(PlanarDeploymentConfig& config, DesignParameter p, double value);

struct FreeParameter {
  DesignParameter which = DesignParameter::T1;
  /// Bounds (SI). NaN: defaults around the start value (see default_bounds).
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
};

/// Default search bounds for a parameter: [start/4, 4 start] for t1, t2, k_v, omega0;
/// [0, 4 start + 0.1 m/s] for V_r; [0.05, pi/2 - 0.05] rad for phi (the thrust must pull the
/// tether out and turn the formation forward).
void default_bounds(const PlanarDeploymentConfig& start, FreeParameter& p);

struct DesignRequest {
  PlanarDeploymentConfig start;          ///< the program to start from, with the targets
  std::vector<FreeParameter> free;       ///< at least one
  RunOptions run_options;                ///< t_final_s = horizon within which t_end must occur
  bool minimize_residual_speed = true;   ///< with >= 2 free parameters
  int max_function_evaluations = 400;    ///< LM budget (simulations), excluding the polish
};

struct ParameterChange {
  std::string name;
  double before = 0.0;
  double after = 0.0;
};

struct DesignResult {
  bool feasible = false;
  std::string message;                 ///< success summary, or the binding constraint and its value
  std::string binding_constraint;      ///< empty when feasible
  PlanarDeploymentConfig designed;     ///< the program found (the start when nothing was found)
  std::vector<ParameterChange> changes;
  PlanarDeploymentResult verification; ///< a full run of the designed program (stop at t_end)
  int simulations = 0;
  std::string method;                  ///< "bracketed root (TOMS 748)" / "Levenberg-Marquardt + polish"
};

/// Throws std::invalid_argument for a malformed request (no free parameter, a duplicate,
/// bounds that do not contain the start value, ...).
DesignResult design_program(const DesignRequest& request);

}  // namespace kosmodyn::sim
