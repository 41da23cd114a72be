#include "kosmodyn/models/environment/eclipse.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::environment {

double illumination_cylindrical(const Vec3& r_I, const Vec3& r_sun_I, double R) {
  const Vec3 s = r_sun_I.normalized();
  const double along = r_I.dot(s);
  if (along >= 0.0) return 1.0;  // on the day side of the terminator plane
  return (r_I - along * s).norm() < R ? 0.0 : 1.0;
}

double illumination_conical(const Vec3& r_I, const Vec3& r_sun_I, double R, double R_sun) {
  const Vec3 d = r_sun_I - r_I;  // satellite -> Sun
  const double rn = r_I.norm(), dn = d.norm();
  if (!(rn > 0.0) || !(dn > 0.0)) throw std::domain_error("eclipse: the satellite is at the centre of the Earth or the Sun");
  const double a = std::asin(std::min(1.0, R_sun / dn));  // apparent radius of the Sun
  // Apparent radius of the (spherical) Earth; below the sphere of radius R (possible near the
  // poles of the ellipsoid at low altitude) the Earth fills half the sky.
  const double b = std::asin(std::min(1.0, R / rn));
  const double c = std::acos(std::clamp(-r_I.dot(d) / (rn * dn), -1.0, 1.0));  // separation
  if (c >= a + b) return 1.0;              // no overlap
  if (c <= b - a) return 0.0;              // umbra: the Earth covers the Sun
  if (c <= a - b) return 1.0 - (b * b) / (a * a);  // annular (not reachable near the Earth)
  // Partial overlap of two discs (Montenbruck & Gill eq. 3.87).
  const double x = (c * c + a * a - b * b) / (2.0 * c);
  const double y = std::sqrt(std::max(0.0, a * a - x * x));
  const double A = a * a * std::acos(std::clamp(x / a, -1.0, 1.0)) +
                   b * b * std::acos(std::clamp((c - x) / b, -1.0, 1.0)) - c * y;
  return std::clamp(1.0 - A / (math::kPi * a * a), 0.0, 1.0);
}

double eclipse_duration_book(double T, double R, double r, double i) {
  if (!(r > R) || !(T > 0.0)) throw std::invalid_argument("eclipse duration needs r > R and T > 0");
  const double si = std::abs(std::sin(i));
  const double k = std::sqrt(1.0 - (R * R) / (r * r));
  if (si <= k) return 0.0;  // i < arccos(R/r): the orbit never enters the shadow (book Ex. 2.9)
  return T / math::kPi * std::acos(k / si);
}

}  // namespace kosmodyn::models::environment
