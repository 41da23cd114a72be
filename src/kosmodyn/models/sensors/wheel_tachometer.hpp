#pragma once
// Wheel tachometer: the optical encoder of the DM20-250 wheel (book §4.2; digest book_ch3_4 V9,
// F24): a screen with 240 holes read by two optical pairs shifted by 90 deg (quadrature), used as
// the pseudo-rate of the tachometric loop (§4.5.3). The encoder counts edges; the speed over one
// sample period T is the count difference times the angle per count:
//   count(gamma) = floor(gamma N / (2 pi)),   N = slots (one channel) or 4 slots (quadrature),
//   Omega_measured = (count_k - count_(k-1)) (2 pi / N) / T,
// so the speed is quantised to 2 pi / (N T) (0.0065 rad/s for 960 counts at 1 s). One channel
// gives no direction: it counts edges either way, |Omega|. The result then passes through the
// common output chain (axes 1, rad/s: noise, faults, delay; no error terms by default).
// The rotor angle gamma (relative to the body, unwrapped) is the wheel's angle state when the
// assembly has one; otherwise sample_tachometer_speed() integrates the sampled speed by the
// trapezoid rule (exact for a speed linear in time between samples).
#include <cstdint>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"

namespace kosmodyn::models::sensors {

struct WheelTachometerParams {
  std::string name;
  OutputChainParams chain;  ///< axes 1, rad/s
  int slots = 240;          ///< book §4.2 (DM20-250): 240 holes
  bool quadrature = true;   ///< two optical pairs at 90 deg: 4 counts per slot, signed
  int counts_per_revolution() const { return quadrature ? 4 * slots : slots; }
};

struct WheelTachometerState {
  OutputChainState chain;
  std::int64_t last_count = 0;
  double angle_rad = 0.0;   ///< integrated rotor angle (sample_tachometer_speed)
  double last_speed_rad_s = 0.0;
  double last_t_s = 0.0;
  bool started = false;
};

void validate(const WheelTachometerParams& p);
WheelTachometerState make_tachometer_state(const NoiseStream& noise);

/// The encoder count at rotor angle gamma.
std::int64_t encoder_count(const WheelTachometerParams& p, double gamma_rad);

/// One sample from the rotor angle gamma (relative to the body, unwrapped) [rad]. The first
/// sample has no previous count: invalid.
ChainOutput sample_tachometer_angle(const WheelTachometerParams& p, WheelTachometerState& s, double t_s, double gamma_rad);
/// One sample from the true speed Omega (relative to the body) [rad/s]; the angle is integrated
/// in the State from 0 at the first sample.
ChainOutput sample_tachometer_speed(const WheelTachometerParams& p, WheelTachometerState& s, double t_s, double Omega_rad_s);

}  // namespace kosmodyn::models::sensors
