#pragma once
// Sun coordinator (issue 13, S9; book §1.6 L644-665, digest book_ch1 §3.3 item 6): the
// compensation method. A fine Sun head with a narrow, high-resolution field sits in a two-axis
// gimbal; each gimbal axis is driven by a stepper motor through a high-ratio gear, the stepper's
// electronics a DC-voltage-to-frequency converter and commutation (L663): the head's error signal
// sets the step rate. The gimbal angles are read by inductive angle sensors ("reductosyns") with an
// LSB of 2 arc-seconds (L663; digest §5 item 31: 2'' is arc-seconds, 1' arc-minutes); the device
// gives the attitude to the Sun to <= 1' (L665). It searches, "captures" the Sun, then passes
// smoothly to tracking (L646).
//
// What is modelled, and why:
//  * the gimbal position is a whole number of output steps per axis (step = motor step / gear
//    ratio), discrete state changed only at the sensor's samples, like every sensor State
//    (docs/sensors.md): between two samples the stepper runs at the frequency set at the earlier
//    sample (the V/f converter's output held), so the steps taken over dt are the whole part of the
//    accumulated phase (the fraction is carried). A stepper at a constant commanded rate does
//    exactly this; its rotor dynamics (settling within one step, well under a sample period) and
//    missed steps are not modelled. The gimbal's own inertia does not load the spacecraft.
//  * the loop, per axis: step rate f = clamp(K e / step, +-f_max) [steps/s], e the fine head's
//    error: the inner axis takes alpha, the outer -beta / cos(inner) (the coordinated servo: an
//    outer turn moves the line of sight by cos(inner) of it across the head). A sampled type-1 loop
//    with the rate held over T: e_(k+1) = (1 - K T) e_k + w T for a target moving at w, so the
//    steady lag is e = w / K (DERIVED; stable for K T < 2, no overshoot for K T <= 1); the whole-step
//    position adds less than 2 steps (|e - w/K| < 2 step for 0 < K T <= 1: the carried phase is
//    < 1 step and the loop passes it at a gain <= 1).
//  * modes: Search (the Sun not in the head: a raster over the gimbal range, the outer axis swept
//    limit to limit at f_max, the inner stepped by `scan_lane_rad` at each end, reversing at the
//    inner limits), Capture (the Sun in the head: the loop drives the error down), Track (the same
//    loop, entered when the error has stayed below `track_threshold_rad` for `track_samples`
//    samples: the book's smooth transition), Hold (the Sun lost from Capture or Track: the gimbal
//    stops for `hold_s`, then Search; the Sun back in the head: Capture). With a coarse channel
//    (`coarse_half_fov_rad` > 0; the book's two-stage scheme, L640: "search" and "coarse" sensors
//    built into one device or separate) Search slews instead, both axes at up to f_max, to the
//    gimbal angles of the coarse channel's Sun direction rounded to `coarse_lsb_rad`, whenever the
//    Sun is lit and within coarse_half_fov of z_G; the raster otherwise.
//  * the output: the two gimbal angles (outer, inner) through the common output chain (axes 2,
//    LSB 2'' by the preset, noise, bias, faults, delay), valid only in Track, with the Sun lit and
//    no axis at its limit; the Sun direction in body axes from the measured angles.
//  * the fine head: a proportional two-axis head (as sun_sensor.hpp's, alpha = atan(s_x/s_z),
//    beta = atan(s_y/s_z)) with a square field +-`head_half_fov_rad` and white noise
//    `head_noise_rad` from the sensor's stream (draw slots kDrawModel, +1); a point Sun, no penumbra.
//
// Frames: G, the gimbal base, fixed in the body (C_GB, rows = G axes in body axes): the outer axis
// is x_G, the inner axis is y_G at zero outer angle, the line of sight is z_G at zero angles.
// Line of sight l_G = R_x(outer) R_y(inner) z = (sin i, -sin o cos i, cos o cos i) (active
// rotations); head frame H: C_HG = (R_x(o) R_y(i))^T, boresight z_H = the line of sight.
#include <cstdint>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"
#include "kosmodyn/models/sensors/sun_sensor.hpp"

namespace kosmodyn::models::sensors {

inline constexpr std::uint32_t kFlagGimbalLimit = kFlagModel << 2;  ///< an axis at its stop
inline constexpr std::uint32_t kFlagNotTracking = kFlagModel << 3;  ///< mode is not Track

enum class SunCoordinatorMode : std::uint8_t { Search = 0, Capture = 1, Track = 2, Hold = 3 };

/// One gimbal axis: a stepper through a gear.
struct GimbalAxisParams {
  double step_rad = 1.8 * math::kPi / 180.0 / 1620.0;  ///< output step = motor step / gear ratio (1.8 deg / 1620 = 4'')
  double max_step_rate_hz = 1000.0;                    ///< stepper's max step rate (output rate 1.1 deg/s)
  double min_rad = -90.0 * math::kPi / 180.0, max_rad = 90.0 * math::kPi / 180.0;  ///< stops
  double initial_rad = 0.0;                            ///< angle at switch-on (rounded to a step)
};

struct SunCoordinatorParams {
  std::string name;
  OutputChainParams chain;       ///< axes 2: (outer, inner) gimbal angles [rad]; C_SB must stay identity
  Mat3 C_GB = Mat3::Identity();  ///< gimbal base: x_G outer axis, y_G inner axis at zero, z_G line of sight at zero
  GimbalAxisParams outer, inner;
  double loop_gain_1_s = 5.0;                               ///< K: step rate = K e / step
  double head_half_fov_rad = 2.0 * math::kPi / 180.0;       ///< the fine head's square field
  double head_noise_rad = 0.0;                              ///< fine head white noise per axis, 1 sigma
  double track_threshold_rad = math::kPi / 180.0 / 60.0;  ///< Capture -> Track with |e| below this (book L665: 1') ...
  int track_samples = 5;                                    ///< ... for this many samples in a row
  double hold_s = 10.0;                                     ///< Hold before Search after a loss
  double scan_lane_rad = 3.6 * math::kPi / 180.0;           ///< inner spacing of the raster's lanes
  double coarse_half_fov_rad = 0.0;                         ///< coarse channel's cone about z_G (0: none)
  double coarse_lsb_rad = 1.0 * math::kPi / 180.0;          ///< its angles' resolution (< head_half_fov)
  double earth_radius_m = 6371.0e3;
};

struct SunCoordinatorState {
  OutputChainState chain;
  std::int64_t steps_outer = 0, steps_inner = 0;  ///< gimbal position [steps]
  double phase_outer = 0.0, phase_inner = 0.0;    ///< carried fraction of a step
  double rate_outer_hz = 0.0, rate_inner_hz = 0.0; ///< step rates held since the last sample [steps/s]
  double last_t_s = 0.0;
  bool started = false;
  SunCoordinatorMode mode = SunCoordinatorMode::Search;
  int below_count = 0;        ///< Capture: samples in a row with |e| < track threshold
  double lost_at_s = 0.0;     ///< Hold: when the Sun was lost
  int scan_dir = 1;           ///< Search: outer sweep direction
  int lane_dir = 1;           ///< Search: inner lane direction
  bool lane_change = false;   ///< Search: the inner moving to the next lane (outer stopped)
  std::int64_t lane_target = 0;  ///< Search: inner step of the next lane
};

struct SunCoordinatorOutput {
  ChainOutput angles;                 ///< measured (outer, inner) [rad]; valid: Track, lit, no stop
  Vec3 sun_B = Vec3::Zero();          ///< unit Sun direction from the measured angles (zero if invalid)
  SunCoordinatorMode mode = SunCoordinatorMode::Search;
  double outer_rad = 0.0, inner_rad = 0.0;  ///< true gimbal angles (whole steps)
  double head_alpha_rad = 0.0, head_beta_rad = 0.0;  ///< fine head's measured error (0 if the Sun not in it)
  bool sun_in_head = false;
  bool at_limit = false;
  bool lit = false;
};

void validate(const SunCoordinatorParams& p);
SunCoordinatorState make_sun_coordinator_state(const SunCoordinatorParams& p, const NoiseStream& noise);

/// Line of sight in gimbal-base axes for gimbal angles (outer, inner).
Vec3 sun_coordinator_line_of_sight_G(double outer_rad, double inner_rad);
/// Gimbal angles that put the line of sight on a unit direction d_G (inner in [-90, 90] deg).
void sun_coordinator_angles_for(const Vec3& d_G, double& outer_rad, double& inner_rad);

/// One sample at t_s (samples in increasing time): the gimbal advanced from the previous sample at
/// the held step rates, the head's error measured, the mode updated, the new step rates set, the
/// angles through the chain. sun_B: unit Sun direction in body axes; earth_B: Earth centre minus
/// spacecraft, body axes [m].
SunCoordinatorOutput sample_sun_coordinator(const SunCoordinatorParams& p, SunCoordinatorState& s, double t_s, const Vec3& sun_B,
                                            const Vec3& earth_B);

/// Preset: the book's values where it gives them (LSB 2'' on both angles, L663), the rest the
/// DERIVED defaults above (4'' output step, K = 5 1/s: lag w/K <= 1' for w <= 1.45e-3 rad/s).
SunCoordinatorParams sun_coordinator_preset(const std::string& name, const Mat3& C_GB, double period_s);

}  // namespace kosmodyn::models::sensors
