#include "kosmodyn/models/environment/geomagnetic.hpp"

#include <cmath>
#include <stdexcept>

namespace kosmodyn::models::environment {

void validate(const DipoleField& f) {
  if (!std::isfinite(f.P3_T_m3) || !(f.P3_T_m3 >= 0.0)) throw std::invalid_argument("dipole strength P3 must be finite and >= 0 [T m^3]");
  if (!(f.tilt_rad >= 0.0 && f.tilt_rad <= 3.14159265358979323846)) throw std::invalid_argument("dipole tilt must be in [0, 180] deg");
  if (!std::isfinite(f.pole_longitude_rad)) throw std::invalid_argument("dipole pole longitude must be finite");
}

Vec3 dipole_axis_E(const DipoleField& f) {
  const double st = std::sin(f.tilt_rad);
  return Vec3(st * std::cos(f.pole_longitude_rad), st * std::sin(f.pole_longitude_rad), std::cos(f.tilt_rad));
}

Mat3 geomagnetic_from_earth_fixed(const DipoleField& f) {
  const Vec3 y = dipole_axis_E(f);
  Vec3 z = Vec3::UnitZ().cross(y);
  if (z.norm() < 1e-12) z = Vec3(-std::sin(f.pole_longitude_rad), std::cos(f.pole_longitude_rad), 0.0);
  z.normalize();
  const Vec3 x = y.cross(z);
  Mat3 C;
  C.row(0) = x.transpose();
  C.row(1) = y.transpose();
  C.row(2) = z.transpose();
  return C;
}

Vec3 dipole_field(const Vec3& r, const Vec3& m_hat, double P3) {
  const double rn = r.norm();
  const Vec3 rh = r / rn;
  return (P3 / (rn * rn * rn)) * (m_hat - 3.0 * m_hat.dot(rh) * rh);  // book [6.2-c] in vector form
}

Vec3 dipole_field_I(const DipoleField& f, const Mat3& C_EI, const Vec3& r_I) {
  const Vec3 m_I = C_EI.transpose() * dipole_axis_E(f);
  return dipole_field(r_I, m_I, f.P3_T_m3);
}

double geomagnetic_latitude(const Vec3& r, const Vec3& m_hat) { return std::asin(m_hat.dot(r.normalized())); }

Vec3 aligned_dipole_field_book_a(double B0, double i, double u) {
  // book eq. (6.1)
  return Vec3(B0 * std::sin(i) * std::cos(u), -2.0 * B0 * std::sin(i) * std::sin(u), -B0 * std::cos(i));
}

}  // namespace kosmodyn::models::environment
