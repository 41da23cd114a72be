#include "kosmodyn/models/orbit/gravity.hpp"

#include <cmath>

namespace kosmodyn::models::orbit {

Vec3 two_body_acceleration(const Vec3& r_I, double mu) {
  const double r2 = r_I.squaredNorm();
  return (-mu / (r2 * std::sqrt(r2))) * r_I;  // book §8.1 [8.1-c]: g = -mu r / r^3
}

Vec3 j2_acceleration(const Vec3& r_I, const CentralBody& body, const Vec3& pole_I) {
  const double r2 = r_I.squaredNorm();
  const double r = std::sqrt(r2);
  const double z = r_I.dot(pole_I);
  const double k = -1.5 * body.j2 * body.mu_m3_s2 * body.radius_m * body.radius_m / (r2 * r2 * r);
  return k * ((1.0 - 5.0 * z * z / r2) * r_I + 2.0 * z * pole_I);
}

double two_body_potential(const Vec3& r_I, double mu) { return -mu / r_I.norm(); }

double j2_potential(const Vec3& r_I, const CentralBody& body, const Vec3& pole_I) {
  const double r2 = r_I.squaredNorm();
  const double r = std::sqrt(r2);
  const double z = r_I.dot(pole_I);
  return body.mu_m3_s2 * body.j2 * body.radius_m * body.radius_m * (3.0 * z * z / r2 - 1.0) / (2.0 * r2 * r);
}

}  // namespace kosmodyn::models::orbit
