#include "kosmodyn/models/sensors/sensor_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace kosmodyn::models::sensors {

double earth_angular_radius(double R, double H) { return std::asin(R / (R + H)); }

bool ray_hits_sphere(const Vec3& d, const Vec3& c, double radius) {
  const double c2 = c.squaredNorm(), r2 = radius * radius;
  if (c2 <= r2) return true;
  const double along = d.dot(c);
  if (along <= 0.0) return false;  // the sphere is behind
  return c2 - along * along <= r2;
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

RollPitch roll_pitch_from_nadir_B(const Vec3& n_B) {
  const Vec3 n = n_B.normalized();
  return {std::asin(std::clamp(n.z(), -1.0, 1.0)), std::atan2(-n.x(), -n.y())};
}

Vec3 nadir_B_from_roll_pitch(double phi, double theta) {
  return {-std::sin(theta) * std::cos(phi), -std::cos(theta) * std::cos(phi), std::sin(phi)};
}

Vec3 direction_from_boresight_offset(double x, double y) {
  const double rho = std::hypot(x, y), psi = std::atan2(y, x);
  return {std::sin(rho) * std::cos(psi), std::sin(rho) * std::sin(psi), std::cos(rho)};
}

Mat3 nadir_pointing_mounting() {
  Mat3 C;
  C << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;
  return C;
}

}  // namespace kosmodyn::models::sensors
