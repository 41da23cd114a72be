#pragma once
// Star tracker, per camera (book §1.7; digest book_ch1 §3.4, S10): the camera's attitude with two
// accurate angles about the cross-boresight axes and a roll about the boresight an order of
// magnitude worse (L718), a 5 x 7 deg field of view (L741), invalid above a rate limit (exposure
// smear, 0.15-0.5 deg/s, L729), a cyclic update (the chain's period), and Sun/Earth/Moon exclusion
// angles (as 42 and S2E have; the book names only the baffle against stray light, L712). The
// 5 x 7 deg field enters only through the assumption below (no catalogue, no image). Two
// cameras at an angle are fused into a three-axis attitude (book L700, L737).
//
// Camera frame S: +z_S the boresight, C_SB the mounting. The chain's three axes are the error
// angles e = (e_x, e_y, e_z) about the camera's x, y, z axes [rad] (white noise, bias, Gauss-Markov,
// random walk, quantisation, spikes, drifting bias all act on them). The measured attitude:
//   C_S'I = C(e) C_SB C_BI,   C_BI,measured = C_SB^T C_S'I,
// with C(e) the passive rotation by the rotation vector e (math::quat_from_axis_angle). The output
// value is q_BI (scalar first), passed through the chain's Stuck and Off faults and output delay.
// A camera is invalid when: the rate |w_B| exceeds max_rate; the Sun is within sun_exclusion of
// the boresight (unless the Earth hides it); the Earth's limb is within earth_exclusion of the
// boresight (angle to the Earth's centre < its angular radius + earth_exclusion); the Moon is
// within moon_exclusion (when a Moon direction is given). The star catalogue and image (S11) are
// not modelled: the sky is assumed to hold >= 3 stars everywhere (the book's catalogue design, L741).
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"

namespace kosmodyn::models::sensors {

using math::Quat;

inline constexpr std::uint32_t kFlagRateTooHigh = kFlagModel << 0;
inline constexpr std::uint32_t kFlagSunExcluded = kFlagModel << 1;
inline constexpr std::uint32_t kFlagEarthExcluded = kFlagModel << 2;
inline constexpr std::uint32_t kFlagMoonExcluded = kFlagModel << 3;

struct StarTrackerParams {
  std::string name;
  OutputChainParams chain;  ///< axes 3: error angles about camera x, y, z [rad]; C_SB = the camera's mounting
  double max_rate_rad_s = 0.5 * math::kPi / 180.0;  ///< book L729: 0.15 - 0.5 deg/s
  double sun_exclusion_rad = 30.0 * math::kPi / 180.0;   ///< not in the book (a typical baffle)
  double earth_exclusion_rad = 20.0 * math::kPi / 180.0; ///< from the limb; not in the book
  double moon_exclusion_rad = 10.0 * math::kPi / 180.0;  ///< not in the book
  double earth_radius_m = 6371.0e3;
};

struct StarTrackerState {
  OutputChainState chain;
};

void validate(const StarTrackerParams& p);
StarTrackerState make_star_tracker_state(const NoiseStream& noise);

/// One sample. q_BI: true attitude (scalar first); w_B: true rate [rad/s]; sun_B: unit Sun
/// direction; earth_B: Earth centre minus spacecraft, body axes [m]; moon_B: unit Moon direction
/// or zero (no Moon). value = the measured q_BI (canonical: q0 >= 0).
ChainOutput sample_star_tracker(const StarTrackerParams& p, StarTrackerState& s, double t_s, const Quat& q_BI,
                                const Vec3& w_B, const Vec3& sun_B, const Vec3& earth_B, const Vec3& moon_B);

/// Preset: cross-boresight accuracy sigma (1 sigma, white), roll about the boresight 10 sigma
/// (book L718: "an order of magnitude lower"), book field and rate limit.
StarTrackerParams star_tracker_preset(const std::string& name, const Mat3& C_SB, double period_s, double sigma_cross_rad);

/// Two cameras fused into one attitude (book L700/L737). Both valid: the symmetric TRIAD of the
/// two measured boresights (each camera's accurate direction), with the bisector and the difference
/// of the two unit boresights as the reference pair (they are orthogonal), so both cameras count
/// equally and neither camera's poor roll enters. One valid: that camera's attitude. None, or
/// boresights less than 1 deg apart (no second direction): invalid.
struct FusedAttitude {
  Quat q_BI = math::quat_identity();
  bool valid = false;
  int cameras = 0;  ///< cameras used
};
FusedAttitude fuse_two_cameras(const ChainOutput& camera1, const Mat3& C_S1B, const ChainOutput& camera2, const Mat3& C_S2B);

}  // namespace kosmodyn::models::sensors
