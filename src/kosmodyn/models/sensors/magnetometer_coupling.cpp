// Magnetorquer interference as a coupling matrix (issue 13): see magnetometer_coupling.hpp.
#include "kosmodyn/models/sensors/magnetometer_coupling.hpp"

#include <stdexcept>
#include <string>

#include "kosmodyn/models/sensors/magnetometer.hpp"

namespace kosmodyn::models::sensors {

void validate_coupling_matrix(const Mat3& C, const std::string& who) {
  if (!C.allFinite()) throw std::invalid_argument(who + ": the coupling matrix must have finite elements (T/(A m^2))");
}

Mat3 point_dipole_coupling_matrix(const Vec3& r) {
  const double d = r.norm();
  if (!(d > 0.0) || !r.allFinite()) throw std::invalid_argument("point_dipole_coupling_matrix: r must be finite and non-zero");
  const Vec3 e = r / d;
  return kMu0Over4Pi * (3.0 * e * e.transpose() - Mat3::Identity()) / (d * d * d);
}

}  // namespace kosmodyn::models::sensors
