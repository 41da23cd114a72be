#include "kosmodyn/models/sensors/magnetometer.hpp"

#include <stdexcept>

namespace kosmodyn::models::sensors {

void validate(const MagnetometerParams& p) {
  const std::string who = "magnetometer '" + p.name + "'";
  validate(p.chain, who);
  if (p.torquer_count < 0 || p.torquer_count > kMaxTorquers)
    throw std::invalid_argument(who + ": torquers must be at most " + std::to_string(kMaxTorquers));
  for (int i = 0; i < p.torquer_count; ++i) {
    const Vec3& r = p.torquer_position_B[static_cast<std::size_t>(i)];
    if (!r.allFinite() || r.norm() <= 0.0)
      throw std::invalid_argument(who + ": torquer_position[" + std::to_string(i) +
                                  "] must be finite and not at the magnetometer (a dipole's field is singular there)");
  }
}

MagnetometerState make_magnetometer_state(const MagnetometerParams&, const NoiseStream& noise) {
  return {make_chain_state(noise)};
}

Vec3 dipole_field_at(const Vec3& m, const Vec3& r) {
  const double d = r.norm();
  const Vec3 e = r / d;
  return kMu0Over4Pi * (3.0 * e * e.dot(m) - m) / (d * d * d);
}

ChainOutput sample_magnetometer(const MagnetometerParams& p, MagnetometerState& s, double t_s, const Vec3& B_B,
                                const std::array<Vec3, kMaxTorquers>* torquer_dipole_B) {
  Vec3 B = B_B;
  if (torquer_dipole_B != nullptr)
    for (int i = 0; i < p.torquer_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      // The field at the magnetometer, which sits at -r from the torquer.
      B += dipole_field_at((*torquer_dipole_B)[ui], -p.torquer_position_B[ui]);
    }
  return sample(p.chain, s.chain, t_s, sensor_from_body(p.chain, B), true);
}

}  // namespace kosmodyn::models::sensors
