#pragma once
// The two scanning Earth horizon sensors of book §1.5 (digest book_ch1 [E5.1], §3.2, S4, S5),
// optional variants beside the chord sensor (horizon_sensor.hpp).
//
// Nimbus: scanning perpendicular to the horizon (L430-450, Fig. 1.14). Two mirrors turn at the
// scan rate v, one about the instrument's z axis (pitch channel), one about its x axis (roll
// channel); the scan angle chi is counted from +y (the book's body axes: -y to the Earth). With
// the line of sight d(chi) = (-sin chi, cos chi, 0) (pitch) or (0, cos chi, sin chi) (roll) in
// instrument axes S (chain.C_SB; identity = the book's body axes), the line of sight enters the
// Earth at chi_a and leaves it at chi_b, where d . n_S = cos(beta):
//   A cos(chi - chi_n) = cos(beta),  chi_a,b = chi_n -+ acos(cos(beta) / A),
// A and chi_n the length and direction of n_S's projection on the scan plane. The measured times
// tau1 = chi_a / v (from +y to the horizon "a") and tau2 = (2 pi - chi_b) / v (from "b" back to +y)
// give the book's
//   theta = (1/2) v (tau2 - tau1)
// (digest §5 item 24: this sign holds for the positive scan sense about +z, resp. +x, used here).
// It is exact for the pitch channel whatever the roll: (chi_a + chi_b)/2 is the direction of the
// nadir's projection; the roll channel gives atan(tan(phi) / cos(theta)), the roll's projection.
// Timing noise and the clock's LSB act on tau1 and tau2; a channel whose scan plane misses the
// Earth, or whose start +y sees the Earth, is lost.
//
// Meteor: conical scanning along the horizon (L452-463, Fig. 1.15). The mirror turns about the
// instrument axis (sensor z, nominally the nadir) tilted at pi/2 - beta0/2, so the line of sight
// sweeps a cone of half-angle beta0 = beta at the design altitude and, at ideal orientation,
// slides along the horizon (output 0). The book gives no formula: the model is the digest's
// DERIVED one (amplitude proportional to the tilt, phase = the tilt's plane): the detector's field
// of view 2 alpha (L426) sees the Earth over the fraction
//   s(chi) = clamp(1/2 + (beta - gamma(chi)) / (2 alpha), 0, 1),  gamma = angle(d(chi), n_S),
// sampled at N phases of a revolution; its first harmonic (a, b) = (2/N) sum s_k (cos chi_k,
// sin chi_k) gives the tilt of the nadir off the cone axis, (x, y) = 2 alpha (a, b) (gamma = beta0 -
// tilt cos(chi - psi_tilt) to first order), and the mean gives beta - beta0 = 2 alpha (mean s - 1/2).
// Valid while some phase sees the Earth and some sees space; a clipped phase (s = 0 or 1) flags the
// saturation zone. The book's accuracy is 15' (L463).
#include <array>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"

namespace kosmodyn::models::sensors {

inline constexpr std::uint32_t kFlagPitchChannelLost = kFlagModel << 0;
inline constexpr std::uint32_t kFlagRollChannelLost = kFlagModel << 1;
inline constexpr std::uint32_t kFlagSignalClipped = kFlagModel << 2;

struct NimbusHorizonSensorParams {
  std::string name;
  OutputChainParams chain;  ///< axes 2: roll, pitch [rad]; C_SB: the instrument axes (identity: body)
  double scan_rate_rad_s = 2.0 * math::kPi;  ///< v
  double timing_noise_s = 0.0;   ///< white noise on each of tau1, tau2
  double timing_lsb_s = 0.0;     ///< clock resolution (0: none)
  double horizon_radius_m = 6371.0e3;
};

/// One channel's timing.
struct NimbusChannel {
  double tau1_s = 0.0, tau2_s = 0.0;
  bool ok = false;
};
/// Exact crossing times of one channel for the unit nadir n_S: pitch (mirror about z) or roll
/// (mirror about x).
NimbusChannel nimbus_channel(const Vec3& n_S, double beta_rad, double scan_rate_rad_s, bool pitch);

struct NimbusOutput {
  ChainOutput attitude;  ///< value[0] roll, value[1] pitch [rad]
  NimbusChannel pitch, roll;  ///< measured times (noise, LSB)
};

struct ConicalHorizonSensorParams {
  std::string name;
  OutputChainParams chain;  ///< axes 2: roll, pitch [rad]; C_SB: cone axis = sensor z
  double cone_half_angle_rad = 0.0;  ///< beta0 (mirror at pi/2 - beta0/2 to the axis, book L452)
  double ifov_half_width_rad = 0.0;  ///< alpha (the detector's field is 2 alpha, L426)
  int phases = 36;                   ///< detector samples per revolution
  double signal_noise = 0.0;         ///< white noise of each sample, in fractions of the full signal
  double horizon_radius_m = 6371.0e3;
};

struct ConicalOutput {
  ChainOutput attitude;  ///< value[0] roll, value[1] pitch [rad]
  double tilt_x_rad = 0.0, tilt_y_rad = 0.0;  ///< the demodulated tilt in sensor axes
  double beta_offset_rad = 0.0;               ///< beta - beta0 from the mean signal
  bool earth_present = false;
  bool clipped = false;
};

struct ScannerState {
  OutputChainState chain;
};

void validate(const NimbusHorizonSensorParams& p);
void validate(const ConicalHorizonSensorParams& p);
ScannerState make_scanner_state(const NoiseStream& noise);

/// earth_B: Earth centre minus spacecraft, body axes [m].
NimbusOutput sample_nimbus_horizon_sensor(const NimbusHorizonSensorParams& p, ScannerState& s, double t_s, const Vec3& earth_B);
ConicalOutput sample_conical_horizon_sensor(const ConicalHorizonSensorParams& p, ScannerState& s, double t_s, const Vec3& earth_B);

/// Meteor preset: cone for the design altitude, the book's 15' accuracy as the 1-sigma white noise
/// of roll and pitch (L463), alpha = 1.5 deg (the 3 x 3 deg instantaneous field of the four-chord
/// unit, L593: the book gives none for Meteor), 36 phases.
ConicalHorizonSensorParams conical_horizon_sensor_preset(const std::string& name, double design_altitude_m, double period_s,
                                                         double horizon_radius_m = 6371.0e3);

}  // namespace kosmodyn::models::sensors
