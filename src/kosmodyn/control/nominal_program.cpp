#include "kosmodyn/control/nominal_program.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::control {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("nominal program: " + what);
}
}  // namespace

std::string phase_name(DeploymentPhase phase) {
  switch (phase) {
    case DeploymentPhase::Thrust: return "thrust";
    case DeploymentPhase::Brake: return "brake";
    case DeploymentPhase::SpinUp: return "spin_up";
    case DeploymentPhase::Done: return "done";
  }
  return "unknown";
}

void validate(const DeploymentProgram& p) {
  require(std::isfinite(p.thrust_N) && p.thrust_N >= 0.0, "thrust F0 must be >= 0 N, got " + std::to_string(p.thrust_N));
  require(std::isfinite(p.thrust_angle_rad) && std::fabs(p.thrust_angle_rad) < 3.14159265358979323846,
          "thrust angle phi must be in (-pi, pi) rad, got " + std::to_string(p.thrust_angle_rad));
  require(std::isfinite(p.t1_s) && p.t1_s >= 0.0, "t1 must be >= 0 s, got " + std::to_string(p.t1_s));
  require(std::isfinite(p.t2_s) && p.t2_s > p.t1_s,
          "t2 must be greater than t1 (" + std::to_string(p.t1_s) + " s), got " + std::to_string(p.t2_s));
  require(std::isfinite(p.brake_gain_kgps) && p.brake_gain_kgps >= 0.0,
          "brake gain k_v must be >= 0 kg/s, got " + std::to_string(p.brake_gain_kgps));
  // Paper eq. (11): k_theta < 0 (0 switches the hub control off).
  require(std::isfinite(p.hub_gain_kgm2ps) && p.hub_gain_kgm2ps <= 0.0,
          "hub gain k_theta must be <= 0 kg m^2/s (paper eq. (11): k_theta < 0), got " + std::to_string(p.hub_gain_kgm2ps));
  require(std::isfinite(p.omega_end_radps) && p.omega_end_radps > 0.0,
          "omega_end must be > 0 rad/s, got " + std::to_string(p.omega_end_radps));
}

bool thrust_on(DeploymentPhase phase) {
  return phase == DeploymentPhase::Thrust || phase == DeploymentPhase::SpinUp;
}

double thrust_for_phase(const DeploymentProgram& p, DeploymentPhase phase) {
  return thrust_on(phase) ? p.thrust_N : 0.0;
}

double thrust_schedule(const DeploymentProgram& p, double t, double t_end) {
  // Paper eq. (9), boundaries exactly as printed.
  if (t < p.t1_s) return p.thrust_N;
  if (t <= p.t2_s) return 0.0;
  if (t < t_end) return p.thrust_N;
  return 0.0;
}

bool reel_free(DeploymentPhase phase) {
  return phase == DeploymentPhase::Thrust || phase == DeploymentPhase::Brake;
}

double centrifugal_tension_estimate(double m, double l, double r, double thd, double ttd) {
  const double w = thd + ttd;
  return m * (l + r) * w * w / 4.0;  // paper eq. (10)
}

double brake_force(const DeploymentProgram& p, double m, double l, double l_dot, double r, double thd,
                   double ttd) {
  return centrifugal_tension_estimate(m, l, r, thd, ttd) + p.brake_gain_kgps * l_dot;  // paper eq. (10)
}

double hub_torque(const DeploymentProgram& p, double thd, double ttd) {
  return p.hub_gain_kgm2ps * (thd - ttd);  // paper eq. (11)
}

}  // namespace kosmodyn::control
