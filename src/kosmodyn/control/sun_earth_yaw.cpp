// Yaw from the Sun in the nadir hold (issue 13): see sun_earth_yaw.hpp.
#include "kosmodyn/control/sun_earth_yaw.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::control {

void validate(const SunEarthYawParams& p, const Vec3& d) {
  if (!p.enabled) return;
  if (!(std::abs(p.sun_plane_axis_B.norm() - 1.0) < 1e-9))
    throw std::invalid_argument("sun-earth yaw: sun_plane_axis_B must be a unit vector");
  if (std::abs(p.sun_plane_axis_B.dot(d)) > 1e-6)
    throw std::invalid_argument("sun-earth yaw: the sun-plane axis must be perpendicular to the horizon sensor's boresight");
  if (!(p.gate_rad > 0.0 && p.gate_rad < 0.5 * M_PI))
    throw std::invalid_argument("sun-earth yaw: gate must be in (0, 90 deg)");
  if (!(p.yaw_error_limit_rad > 0.0) || !std::isfinite(p.yaw_error_limit_rad))
    throw std::invalid_argument("sun-earth yaw: yaw_error_limit must be positive and finite");
}

SunEarthYawMeasurement sun_earth_yaw_error(const Vec3& p, const Vec3& n, const Vec3& s, double gate_rad) {
  SunEarthYawMeasurement m;
  m.sun_nadir_angle_rad = std::atan2(s.cross(n).norm(), s.dot(n));
  if (!(m.sun_nadir_angle_rad > gate_rad && m.sun_nadir_angle_rad < M_PI - gate_rad)) return m;
  const Vec3 p_h = p - p.dot(n) * n;
  const Vec3 s_h = s - s.dot(n) * n;
  m.yaw_error_rad = std::atan2(n.dot(p_h.cross(s_h)), p_h.dot(s_h));
  m.usable = true;
  return m;
}

}  // namespace kosmodyn::control
