#include "kosmodyn/sim/program_designer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace kosmodyn::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(7);
  os << v;
  return os.str();
}

// ---- one evaluation = one simulation of the program up to t_end ------------------------

struct Evaluator {
  const DesignRequest& request;
  RunOptions options;
  int simulations = 0;

  explicit Evaluator(const DesignRequest& r) : request(r), options(r.run_options) {}

  /// nullopt-like: completed=false and failure set when the configuration is invalid.
  PlanarDeploymentResult run(PlanarDeploymentConfig config) {
    config.stop_at_t_end = true;
    PlanarDeploymentResult r;
    try {
      validate(config);
    } catch (const std::invalid_argument& e) {
      r.failure = std::string("invalid program: ") + e.what();
      return r;
    }
    ++simulations;
    return run_planar_deployment(config, options);
  }
};

bool reached_t2(const PlanarDeploymentResult& r) { return std::isfinite(r.end_of_braking_length_m); }

// ---- parameter bounds and the smooth map u -> p inside them ------------------------------

struct Bounded {
  DesignParameter which;
  double lower, upper, start;
  double to_value(double u) const { return lower + (upper - lower) * 0.5 * (1.0 + std::sin(u)); }
  double to_u(double p) const {
    const double s = std::clamp(2.0 * (p - lower) / (upper - lower) - 1.0, -1.0, 1.0);
    return std::asin(s);
  }
};

// Priority of the parameter that closes l(t2) = l_end exactly: the one whose effect on the
// length is most direct (the thrust duration, then the brake gain, the braking end, ...).
int closing_priority(DesignParameter p) {
  switch (p) {
    case DesignParameter::T1: return 0;
    case DesignParameter::BrakeGain: return 1;
    case DesignParameter::T2: return 2;
    case DesignParameter::SeparationSpeed: return 3;
    case DesignParameter::ThrustAngle: return 4;
    case DesignParameter::Omega0: return 5;
  }
  return 6;
}

// ---- 1-D: bracketed root of l(t2; p) - l_end -----------------------------------------------

struct CloseResult {
  bool ok = false;
  double value = kNaN;
  double residual_m = kNaN;
  double min_seen_m = std::numeric_limits<double>::infinity();
  double max_seen_m = -std::numeric_limits<double>::infinity();
  std::string why;
};

CloseResult close_length(Evaluator& ev, PlanarDeploymentConfig config, const Bounded& b, double from) {
  const double l_end = config.targets.l_end_m;
  CloseResult out;
  auto f = [&](double v) {
    set_parameter(config, b.which, v);
    const PlanarDeploymentResult r = ev.run(config);
    if (!reached_t2(r)) return kNaN;
    const double d = r.end_of_braking_length_m - l_end;
    out.min_seen_m = std::min(out.min_seen_m, r.end_of_braking_length_m);
    out.max_seen_m = std::max(out.max_seen_m, r.end_of_braking_length_m);
    return d;
  };
  // Bracket: from the start value, step outwards on both sides, doubling, inside the bounds.
  const double f0 = f(from);
  double a = from, fa = f0, c = kNaN, fc = kNaN;
  bool found = std::isfinite(f0) && f0 == 0.0;
  if (found) {
    out.ok = true;
    out.value = from;
    out.residual_m = 0.0;
    return out;
  }
  double step = (b.upper - b.lower) / 64.0;
  double last_lo = from, f_lo = f0, last_hi = from, f_hi = f0;
  for (int k = 0; k < 12 && !found; ++k, step *= 2.0) {
    for (int side : {+1, -1}) {
      double& last = side > 0 ? last_hi : last_lo;
      double& f_last = side > 0 ? f_hi : f_lo;
      if ((side > 0 && last >= b.upper) || (side < 0 && last <= b.lower)) continue;
      const double v = std::clamp(from + side * step, b.lower, b.upper);
      const double fv = f(v);
      if (std::isfinite(fv) && std::isfinite(f_last) && (fv == 0.0 || (fv > 0.0) != (f_last > 0.0))) {
        a = last;
        fa = f_last;
        c = v;
        fc = fv;
        found = true;
        break;
      }
      last = v;
      f_last = fv;
    }
  }
  if (!found) {
    out.why = "l(t2) = l_end not reachable by varying " + parameter_name(b.which) + " in [" + fmt(b.lower) + ", " +
              fmt(b.upper) + "]: l(t2) ranged over [" + fmt(out.min_seen_m) + ", " + fmt(out.max_seen_m) + "] m, l_end = " +
              fmt(l_end) + " m";
    return out;
  }
  if (fc == 0.0) {
    out.ok = true;
    out.value = c;
    out.residual_m = 0.0;
    return out;
  }
  const double tol_m = 1e-4 * config.targets.l_end_tolerance_m;
  double best_v = std::fabs(fa) < std::fabs(fc) ? a : c;
  double best_f = std::min(std::fabs(fa), std::fabs(fc));
  auto g = [&](double v) {
    const double fv = f(v);
    if (!std::isfinite(fv)) throw std::runtime_error("run failed inside the bracket");
    if (std::fabs(fv) < best_f) {
      best_f = std::fabs(fv);
      best_v = v;
    }
    // Stop as soon as the length is within tol_m: return exactly 0 (TOMS 748 then stops).
    return std::fabs(fv) <= tol_m ? 0.0 : fv;
  };
  std::uintmax_t max_iter = 60;
  const double lo = std::min(a, c), hi = std::max(a, c);
  const double flo = (lo == a) ? fa : fc, fhi = (lo == a) ? fc : fa;
  try {
    boost::math::tools::toms748_solve(g, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(50), max_iter);
  } catch (const std::exception& e) {
    out.why = std::string("root finding on ") + parameter_name(b.which) + " failed: " + e.what();
  }
  out.value = best_v;
  out.residual_m = best_f;
  out.ok = best_f <= config.targets.l_end_tolerance_m;
  if (!out.ok && out.why.empty()) {
    out.why = "root finding on " + parameter_name(b.which) + " stopped at |l(t2) - l_end| = " + fmt(best_f) + " m";
  }
  return out;
}

// ---- several: Levenberg-Marquardt on residuals ---------------------------------------------

struct LmContext {
  Evaluator* ev;
  PlanarDeploymentConfig base;
  std::vector<Bounded> params;
  Eigen::VectorXd u0;
  bool minimize_speed;
  // best point seen (smallest sum of squares)
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_u;
};

constexpr int kFixedResiduals = 5;

struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  LmContext* ctx = nullptr;
  LmFunctor() = default;
  explicit LmFunctor(LmContext* c) : ctx(c) {}
  int inputs() const { return static_cast<int>(ctx->params.size()); }
  int values() const { return kFixedResiduals + inputs(); }

  int operator()(const Eigen::VectorXd& u, Eigen::VectorXd& r) const {
    PlanarDeploymentConfig c = ctx->base;
    for (std::size_t i = 0; i < ctx->params.size(); ++i) set_parameter(c, ctx->params[i].which, ctx->params[i].to_value(u[i]));
    r.setZero(values());
    const auto& tg = c.targets;
    const double order_gap = c.program.t2_s - c.program.t1_s;
    if (order_gap <= 1.0) {
      // t1 must precede t2: a continuous penalty instead of a run.
      r[0] = 1e3 * (2.0 - order_gap);
      r[4] = 1e3;
    } else {
      const PlanarDeploymentResult res = ctx->ev->run(c);
      if (!reached_t2(res)) {
        r[0] = 1e4;
        r[4] = 1e3;
      } else {
        r[0] = (res.end_of_braking_length_m - tg.l_end_m) / tg.l_end_tolerance_m;
        const double v = res.end_of_braking_speed_mps / tg.residual_speed_bound_mps;
        r[1] = ctx->minimize_speed ? v : std::max(0.0, v - 1.0);
        double min_f = std::numeric_limits<double>::infinity();
        for (double f : res.min_tension_N) {
          if (std::isfinite(f)) min_f = std::min(min_f, f);
        }
        r[2] = 10.0 * std::max(0.0, tg.tension_min_N - min_f) / std::max(tg.tension_min_N, 1e-3);
        r[3] = 10.0 * res.reel_stalls;
        if (!res.failure.empty()) {
          r[4] = 1e3;
        } else if (!std::isfinite(res.t_end_s)) {
          r[4] = 100.0;
        } else {
          r[4] = 10.0 * std::max(0.0, res.spin_at_end_of_braking_radps - c.program.omega_end_radps) /
                 c.program.omega_end_radps;
        }
      }
    }
    // Regularisation: keeps the problem well posed (m >= n) and the design near the start.
    for (int i = 0; i < inputs(); ++i) r[kFixedResiduals + i] = 1e-3 * (u[i] - ctx->u0[i]);
    const double cost = r.squaredNorm();
    if (cost < ctx->best_cost) {
      ctx->best_cost = cost;
      ctx->best_u = u;
    }
    return 0;
  }
};

PlanarDeploymentConfig apply(const PlanarDeploymentConfig& base, const std::vector<Bounded>& params,
                             const Eigen::VectorXd& u) {
  PlanarDeploymentConfig c = base;
  for (std::size_t i = 0; i < params.size(); ++i) set_parameter(c, params[i].which, params[i].to_value(u[i]));
  return c;
}

}  // namespace

std::string parameter_name(DesignParameter p) {
  switch (p) {
    case DesignParameter::ThrustAngle: return "phi";
    case DesignParameter::T1: return "t1";
    case DesignParameter::T2: return "t2";
    case DesignParameter::BrakeGain: return "k_v";
    case DesignParameter::SeparationSpeed: return "V_r";
    case DesignParameter::Omega0: return "omega0";
  }
  return "?";
}

DesignParameter parameter_from_name(const std::string& name) {
  for (DesignParameter p : {DesignParameter::ThrustAngle, DesignParameter::T1, DesignParameter::T2,
                            DesignParameter::BrakeGain, DesignParameter::SeparationSpeed, DesignParameter::Omega0}) {
    if (parameter_name(p) == name) return p;
  }
  throw std::invalid_argument("unknown design parameter '" + name + "': expected one of phi, t1, t2, k_v, V_r, omega0");
}

double parameter_value(const PlanarDeploymentConfig& c, DesignParameter p) {
  switch (p) {
    case DesignParameter::ThrustAngle: return c.program.thrust_angle_rad;
    case DesignParameter::T1: return c.program.t1_s;
    case DesignParameter::T2: return c.program.t2_s;
    case DesignParameter::BrakeGain: return c.program.brake_gain_kgps;
    case DesignParameter::SeparationSpeed: return c.initial.separation_speed_mps;
    case DesignParameter::Omega0: return c.initial.omega0_radps;
  }
  return kNaN;
}

void set_parameter(PlanarDeploymentConfig& c, DesignParameter p, double v) {
  switch (p) {
    case DesignParameter::ThrustAngle: c.program.thrust_angle_rad = v; break;
    case DesignParameter::T1: c.program.t1_s = v; break;
    case DesignParameter::T2: c.program.t2_s = v; break;
    case DesignParameter::BrakeGain: c.program.brake_gain_kgps = v; break;
    case DesignParameter::SeparationSpeed: c.initial.separation_speed_mps = v; break;
    case DesignParameter::Omega0: c.initial.omega0_radps = v; break;
  }
}

void default_bounds(const PlanarDeploymentConfig& start, FreeParameter& p) {
  const double v = parameter_value(start, p.which);
  double lo = 0.25 * v, hi = 4.0 * v;
  if (p.which == DesignParameter::SeparationSpeed) {
    lo = 0.0;
    hi = 4.0 * v + 0.1;
  } else if (p.which == DesignParameter::ThrustAngle) {
    lo = 0.05;
    hi = kPi / 2.0 - 0.05;
  }
  if (!std::isfinite(p.lower)) p.lower = lo;
  if (!std::isfinite(p.upper)) p.upper = hi;
}

DesignResult design_program(const DesignRequest& request) {
  if (request.free.empty()) throw std::invalid_argument("design: name at least one free parameter (phi, t1, t2, k_v, V_r, omega0)");
  validate(request.start);
  if (!(request.run_options.t_final_s > request.start.program.t2_s)) {
    throw std::invalid_argument("design: the horizon t_final (" + fmt(request.run_options.t_final_s) +
                                " s) must exceed t2; t_end must be reached within it");
  }
  std::vector<Bounded> params;
  for (FreeParameter fp : request.free) {
    default_bounds(request.start, fp);
    for (const auto& b : params) {
      if (b.which == fp.which) throw std::invalid_argument("design: free parameter '" + parameter_name(fp.which) + "' named twice");
    }
    const double v = parameter_value(request.start, fp.which);
    if (!(fp.lower < fp.upper) || v < fp.lower || v > fp.upper) {
      throw std::invalid_argument("design: bounds of '" + parameter_name(fp.which) + "' must satisfy lower < upper and contain the start value " +
                                  fmt(v) + ", got [" + fmt(fp.lower) + ", " + fmt(fp.upper) + "]");
    }
    params.push_back({fp.which, fp.lower, fp.upper, v});
  }

  Evaluator ev(request);
  DesignResult out;
  out.designed = request.start;
  const auto closing_it = std::min_element(params.begin(), params.end(), [](const Bounded& a, const Bounded& b) {
    return closing_priority(a.which) < closing_priority(b.which);
  });
  const Bounded closing = *closing_it;

  PlanarDeploymentConfig candidate = request.start;
  std::string close_failure;
  if (params.size() == 1) {
    out.method = "bracketed root on " + parameter_name(closing.which) + " (TOMS 748)";
  } else {
    out.method = "Levenberg-Marquardt on " + std::to_string(params.size()) + " parameters, then bracketed root on " +
                 parameter_name(closing.which) + " (TOMS 748)";
    LmContext ctx;
    ctx.ev = &ev;
    ctx.base = request.start;
    ctx.params = params;
    ctx.minimize_speed = request.minimize_residual_speed;
    ctx.u0.resize(static_cast<Eigen::Index>(params.size()));
    for (std::size_t i = 0; i < params.size(); ++i) ctx.u0[i] = params[i].to_u(params[i].start);
    ctx.best_u = ctx.u0;
    LmFunctor functor(&ctx);
    // Forward differences with h = 1e-5 |u|: far above the run-to-run noise of the length
    // (rtol 1e-10 -> ~1e-7 m) and small against the curvature of l(t2; u).
    Eigen::NumericalDiff<LmFunctor> diff(functor, 1e-10);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<LmFunctor>> lm(diff);
    lm.parameters.maxfev = request.max_function_evaluations;
    lm.parameters.xtol = 1e-10;
    lm.parameters.ftol = 1e-12;
    Eigen::VectorXd u = ctx.u0;
    const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(u);
    if (status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation) {
      out.method += "; the LM stopped on its run budget (" + std::to_string(request.max_function_evaluations) +
                    "), the best point seen is used";
    }
    candidate = apply(request.start, params, ctx.best_u);
  }
  // Exact closure of l(t2) = l_end on the closing parameter (its bounds respect t1 < t2).
  Bounded cb = closing;
  if (cb.which == DesignParameter::T1) cb.upper = std::min(cb.upper, candidate.program.t2_s - 1.0);
  if (cb.which == DesignParameter::T2) cb.lower = std::max(cb.lower, candidate.program.t1_s + 1.0);
  const CloseResult cr = close_length(ev, candidate, cb, parameter_value(candidate, cb.which));
  if (cr.ok) {
    set_parameter(candidate, cb.which, cr.value);
  } else {
    close_failure = cr.why;
  }

  out.designed = candidate;
  out.designed.stop_at_t_end = request.start.stop_at_t_end;
  PlanarDeploymentConfig verify = candidate;
  out.verification = ev.run(verify);
  out.simulations = ev.simulations;
  for (const auto& p : params) {
    out.changes.push_back({parameter_name(p.which), p.start, parameter_value(candidate, p.which)});
  }

  const auto& v = out.verification;
  if (!close_failure.empty()) {
    out.feasible = false;
    out.binding_constraint = "l(t2) = l_end";
    out.message = "no feasible program: " + close_failure;
  } else if (!v.all_constraints_met()) {
    out.feasible = false;
    const ConstraintVerdict* first = v.first_violation();
    out.binding_constraint = first ? first->name : "run failed";
    out.message = "no feasible program within the bounds: the binding constraint is '" + out.binding_constraint +
                  "': " + (first ? first->detail : v.failure);
    if (!v.failure.empty() && (!first || first->detail != v.failure)) out.message += " (" + v.failure + ")";
  } else {
    out.feasible = true;
    out.message = "feasible program: l(t2) = " + fmt(v.end_of_braking_length_m) + " m at t2 = " + fmt(v.end_of_braking_time_s) +
                  " s, residual speed " + fmt(v.end_of_braking_speed_mps) + " m/s (arrest impulse " + fmt(v.arrest_impulse_Ns) +
                  " N s per tether), t_end = " + fmt(v.t_end_s) + " s";
  }
  return out;
}

}  // namespace kosmodyn::sim
