#pragma once
// Earth acquisition mode logic (issue 13, Faces: "Earth acquisition with horizon and Sun sensors";
// the classical sequence of book §1.4-§1.5's sensor set: gyro, Sun sensor, IR horizon sensor).
// From an arbitrary attitude and tip-off rates the mode goes, deciding only at its samples:
//
//   0 RateDamping   u = -K_d w (gyro) until |w| < damped_rate;
//   1 SunSearch     a rate loop about the search axis a: u = -K_d (w - w_s a), until the Sun
//                   sensor's presence flag; after one full turn 2 pi / w_s without the Sun the
//                   search turns about the second axis (a x b: the first sweep's great circle
//                   misses the Sun when it lies near a);
//   2 SunPointing   u = K_p (b x s) - K_d w on the two-axis output s (unit Sun direction, body),
//                   b the Sun sensor's boresight, until angle(b, s) < capture_angle and
//                   |w| < settled_rate; a lost Sun sends it back to SunSearch;
//   3 EarthSearch   Sun pointing kept, plus a rate of w_e about the Sun line:
//                   u = K_p (b x s) - K_d (w - w_e s), until the horizon sensor's Earth-present flag
//                   (and, with earth_capture_angle, its measured nadir within that angle);
//   4 NadirHold     on the horizon sensor's nadir n (valid): u = K_p e + K_i int e dt - K_d w with
//                   e = d x n, d the horizon sensor's boresight (body). Yaw (about n) is held by the
//                   gyro alone (rate damped). The integral takes the constant torque -K_d w0 h that
//                   the damping puts on the orbital rate w0 about the orbit normal h (yaw is
//                   unknown, so no rate feed-forward), and the gravity gradient's; without a valid
//                   horizon reading the mode only damps.
//                   ---- yaw from the Sun (issue 13, sun_earth_yaw.hpp): with `yaw` enabled the yaw
//                   about n is steered too, e += psi n with psi the Sun-Earth yaw error of a second
//                   (or the same) Sun sensor, clipped to +-yaw_error_limit; in eclipse and in the
//                   gate around nadir/zenith psi is the gyro hold (the last measured psi carried on
//                   by the gyro's w . n). Only near the vertical
//                   (|d x n| < 0.1 rad, as the integral).
//
// The torque is scaled as a whole (direction kept) to |u| <= max_torque. Gains per body axis from
// the inertia's diagonal: K_p = J w_n^2, K_d = 2 zeta w_n J, K_i = K_p / T_i.
#include <cstdint>
#include <limits>

#include "kosmodyn/control/sun_earth_yaw.hpp"
#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

enum class AcquisitionMode : std::uint8_t { RateDamping = 0, SunSearch = 1, SunPointing = 2, EarthSearch = 3, NadirHold = 4 };

struct EarthAcquisitionParams {
  Vec3 kp_Nm_rad = Vec3::Zero(), kd_Nms_rad = Vec3::Zero(), ki_Nm_rad_s = Vec3::Zero();
  double max_torque_Nm = 0.0;               ///< |u| limit (> 0)
  Vec3 sun_axis_B = Vec3::UnitX();          ///< b: the Sun sensor's boresight (unit)
  Vec3 nadir_axis_B = -Vec3::UnitY();       ///< d: the horizon sensor's boresight (unit)
  Vec3 search_axis_B = Vec3::UnitZ();       ///< a: unit, not along b
  double damped_rate_rad_s = 0.0;           ///< end of rate damping
  double sun_search_rate_rad_s = 0.0;       ///< w_s > 0
  double capture_angle_rad = 0.0;           ///< Sun pointing done within this
  double settled_rate_rad_s = 0.0;          ///< ... and this |w|
  double earth_search_rate_rad_s = 0.0;     ///< w_e > 0
  /// With it, Earth search ends only when the measured angle(d, n) is below it too (the chord
  /// sensor's Earth-present flag is set as soon as any chord sees the Earth, far outside its
  /// linear zone); infinity: the flag alone.
  double earth_capture_angle_rad = std::numeric_limits<double>::infinity();
  SunEarthYawParams yaw;  ///< ---- yaw from the Sun in nadir hold (issue 13); off by default
};
/// Throws std::invalid_argument naming the bad field.
void validate(const EarthAcquisitionParams& p);

struct EarthAcquisitionState {
  AcquisitionMode mode = AcquisitionMode::RateDamping;
  double mode_start_s = 0.0;   ///< when the current mode began
  Vec3 integral = Vec3::Zero();  ///< int e dt of NadirHold [rad s]
  double last_t_s = -1.0;      ///< the previous sample (-1: none)
  int search_axis = 0;         ///< 0: a, 1: a x b
  double yaw_hold_rad = 0.0;   ///< ---- yaw from the Sun (issue 13): the gyro hold's yaw error
};

/// What the module reads at a sample (the sensors' held outputs).
struct EarthAcquisitionInputs {
  Vec3 rate_B = Vec3::Zero();
  Vec3 sun_B = Vec3::Zero();
  bool sun_valid = false;     ///< the two-axis output is usable
  bool sun_present = false;   ///< the presence flag that ends the search
  Vec3 nadir_B = Vec3::Zero();
  bool horizon_valid = false;
  bool earth_present = false;
  // ---- yaw from the Sun (issue 13): the Sun sensor of the yaw steering (may be the same)
  Vec3 yaw_sun_B = Vec3::Zero();
  bool yaw_sun_valid = false;
};

struct EarthAcquisitionOutput {
  Vec3 torque_B = Vec3::Zero();
  AcquisitionMode mode = AcquisitionMode::RateDamping;
  double sun_error_rad = 0.0;    ///< angle(b, s) when the Sun output is valid, else 0
  double nadir_error_rad = 0.0;  ///< angle(d, n) when the horizon output is valid, else 0
  // ---- yaw from the Sun (issue 13)
  double yaw_error_rad = 0.0;        ///< psi in use (before the clip): measured or held; 0 when off
  YawSource yaw_source = YawSource::Off;
  double sun_nadir_angle_rad = 0.0;  ///< measured angle(s, n) of the yaw Sun sensor; 0 when not valid
};

/// One sample at time t: mode transitions first (at most one per sample), then the torque of
/// the mode in force.
EarthAcquisitionOutput earth_acquisition_step(const EarthAcquisitionParams& p, EarthAcquisitionState& s,
                                              const EarthAcquisitionInputs& in, double t_s);

}  // namespace kosmodyn::control
