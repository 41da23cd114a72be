#include "kosmodyn/models/actuators/thruster.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::actuators {

namespace {
[[noreturn]] void fail(const ThrusterParams& p, const std::string& what) {
  throw std::invalid_argument("thruster '" + p.name + "': " + what);
}
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

void validate(const ThrusterParams& p) {
  if (!finite3(p.position_B)) fail(p, "position must be finite");
  if (!finite3(p.direction_B) || std::abs(p.direction_B.norm() - 1.0) > 1e-12) fail(p, "direction must be a unit vector");
  if (!(std::isfinite(p.thrust_N) && p.thrust_N > 0.0)) fail(p, "thrust must be finite and > 0 N");
  if (!(std::isfinite(p.isp_s) && p.isp_s > 0.0)) fail(p, "specific impulse must be finite and > 0 s");
  if (!(std::isfinite(p.isp_gravity_m_s2) && p.isp_gravity_m_s2 > 0.0)) fail(p, "the g of the specific impulse must be > 0");
  for (const auto& [v, n] : {std::pair{p.opening_delay_s, "opening_delay"}, {p.closing_delay_s, "closing_delay"},
                             {p.min_on_s, "min_on"}, {p.max_on_s, "max_on"}})
    if (!(std::isfinite(v) && v >= 0.0)) fail(p, std::string(n) + " must be finite and >= 0 s");
  if (p.max_on_s > 0.0 && p.max_on_s < p.min_on_s) fail(p, "max_on must be >= min_on");
}

double isp_seconds_from_exhaust_velocity(double w_m_s, double g_m_s2) {
  if (!(std::isfinite(w_m_s) && w_m_s > 0.0)) throw std::invalid_argument("exhaust velocity must be finite and > 0 m/s");
  if (!(std::isfinite(g_m_s2) && g_m_s2 > 0.0)) throw std::invalid_argument("g must be finite and > 0 m/s^2");
  return w_m_s / g_m_s2;
}

}  // namespace kosmodyn::models::actuators
