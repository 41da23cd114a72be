#pragma once
// Three-axis magnetometer (book §1.9 L963, §6.2.1; digest book_ch1 S16, book_ch6_8 F8): the
// geomagnetic field in body axes (the environment's dipole or WMM, truth B_B) through the common
// output chain, plus, as an option, the field of the spacecraft's own magnetorquers at the
// magnetometer (as S2E offers): each torquer a point dipole m at position r relative to the
// magnetometer,
//   B = mu0 / (4 pi) (3 r_hat (r_hat . m) - m) / |r|^3        [T]
// (the field of a magnetic dipole; Jackson, Classical Electrodynamics, 3rd ed., eq. 5.56).
// A single-axis magnetometer (the Meteor unloading's B_y, book §6.2.4) is axes = 1 with the
// measuring axis as the first row of C_SB. Hard iron is the chain's bias, soft iron its scale
// factor and misalignment.
#include <array>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"

namespace kosmodyn::models::sensors {

inline constexpr int kMaxTorquers = 6;
inline constexpr double kMu0Over4Pi = 1e-7;  ///< mu0 / (4 pi) [T m / A] (exact in the pre-2019 SI; 1e-7 to 1e-10 now)

struct MagnetometerParams {
  std::string name;
  OutputChainParams chain;  ///< unit T
  int torquer_count = 0;    ///< magnetorquers whose field the magnetometer sees
  /// Torquer centre minus magnetometer position, body axes [m] (Eigen does not zero-initialise:
  /// filled with zeros here, which validate() refuses for the torquers in use).
  std::array<Vec3, kMaxTorquers> torquer_position_B = zero_vectors();
  static std::array<Vec3, kMaxTorquers> zero_vectors() {
    std::array<Vec3, kMaxTorquers> a;
    a.fill(Vec3::Zero());
    return a;
  }
};

struct MagnetometerState {
  OutputChainState chain;
};

void validate(const MagnetometerParams& p);
MagnetometerState make_magnetometer_state(const MagnetometerParams& p, const NoiseStream& noise);

/// Field of a point dipole m [A m^2] at offset r from it [m] [T] (any axes, the same for both).
Vec3 dipole_field_at(const Vec3& m, const Vec3& r);

/// One sample: B_B the true field [T] (truth: the environment's field in body axes);
/// torquer_dipole_B the commanded dipoles of the torquers [A m^2] (only the first torquer_count
/// are read; nullptr: none).
ChainOutput sample_magnetometer(const MagnetometerParams& p, MagnetometerState& s, double t_s, const Vec3& B_B,
                                const std::array<Vec3, kMaxTorquers>* torquer_dipole_B = nullptr);

}  // namespace kosmodyn::models::sensors
