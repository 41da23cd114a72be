#pragma once
// Sun sensors (book §1.6; digest book_ch1 §3.3, S6, S7): the proportional two-axis sensor
// (coordinate photodiode, 20 x 20 deg field, 1' accuracy, L688) and the binary slit presence
// sensor with zones (116 x 42 deg field of regard with four zones whose all-on region is the
// central 2 x 2 deg box, L667-676; the GEO 20 x 180 deg variant, L680). Both see the Sun only when
// the Earth does not hide it (eclipse = the Sun occulted by the Earth, sensor_geometry.hpp).
//
// Angles in the sensor frame S (boresight +z_S), s_S the unit Sun vector:
//  * two-axis proportional sensor: the Sun image on the detector sits at f (tan alpha, tan beta),
//    alpha = atan(s_x / s_z), beta = atan(s_y / s_z); the field is |alpha| <= half_fov_x,
//    |beta| <= half_fov_y with s_z > 0;
//  * slit sensor: azimuth a = atan2(s_x, s_z) in the sensor's x-z plane (the long direction of the
//    field, up to +-90 deg for the GEO fan) and elevation e = asin(s_y) out of it; a zone is a
//    rectangle in (a, e); the sensor gives one bit per zone.
// The book gives the slit sensor's field sizes but not its zones (Fig. 1.28 is not in the digest).
// The preset's zones are the digest's DERIVED reading (§3.3 item 2): two half-fields split along a
// and two along e, each reaching 1 deg past the centre line, so that all four are lit exactly in
// |a| <= 1 deg, |e| <= 1 deg. The GEO preset has one zone, its whole field.
// Noise, bias, faults and delay act on the angles (the chain's axes 0, 1, unit rad); the slit
// sensor's bits are evaluated on the noisy angles (edge jitter).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "kosmodyn/models/sensors/output_chain.hpp"
#include "kosmodyn/models/sensors/sensor_geometry.hpp"

namespace kosmodyn::models::sensors {

/// Model-specific reasons in ChainOutput::flags.
inline constexpr std::uint32_t kFlagSunOcculted = kFlagModel << 0;   ///< the Earth hides the Sun
inline constexpr std::uint32_t kFlagSunOutOfField = kFlagModel << 1; ///< the Sun outside the field

struct TwoAxisSunSensorParams {
  std::string name;
  OutputChainParams chain;  ///< axes 2: alpha, beta [rad]; C_SB: boresight = sensor z
  double half_fov_x_rad = 10.0 * math::kPi / 180.0;  ///< book L688: 20 x 20 deg field
  double half_fov_y_rad = 10.0 * math::kPi / 180.0;
  double earth_radius_m = 6371.0e3;  ///< the occulting sphere (mean radius)
};

struct SunZone {
  double azimuth_min_rad = 0.0, azimuth_max_rad = 0.0;
  double elevation_min_rad = 0.0, elevation_max_rad = 0.0;
  bool contains(double a, double e) const {
    return a >= azimuth_min_rad && a <= azimuth_max_rad && e >= elevation_min_rad && e <= elevation_max_rad;
  }
};
inline constexpr int kMaxSunZones = 8;

struct SlitSunSensorParams {
  std::string name;
  OutputChainParams chain;  ///< axes 2: azimuth, elevation [rad] (noise = edge jitter)
  SunZone field;            ///< field of regard: the Sun is "present" inside it
  int zone_count = 0;
  std::array<SunZone, kMaxSunZones> zones{};
  double earth_radius_m = 6371.0e3;
};

struct SunSensorState {
  OutputChainState chain;
};

/// The slit sensor's output: the chain's (azimuth, elevation) plus the bits.
struct SlitSunSensorOutput {
  ChainOutput angles;
  std::uint32_t zones_lit = 0;  ///< bit i: zone i sees the Sun
  bool sun_present = false;     ///< in the field of regard (and valid)
  bool all_zones_lit = false;   ///< every zone lit: the Sun in the zones' intersection (2 x 2 deg)
};

void validate(const TwoAxisSunSensorParams& p);
void validate(const SlitSunSensorParams& p);
SunSensorState make_sun_sensor_state(const NoiseStream& noise);

/// alpha, beta of a unit vector in sensor axes (s_z > 0 assumed by the caller).
inline double two_axis_alpha(const Vec3& s_S) { return std::atan2(s_S.x(), s_S.z()); }
inline double two_axis_beta(const Vec3& s_S) { return std::atan2(s_S.y(), s_S.z()); }
/// Azimuth and elevation of the slit sensor.
inline double slit_azimuth(const Vec3& s_S) { return std::atan2(s_S.x(), s_S.z()); }
inline double slit_elevation(const Vec3& s_S) { return std::asin(std::clamp(s_S.y(), -1.0, 1.0)); }

/// One sample. sun_B: unit vector to the Sun, body axes (truth: the environment's Sun direction);
/// earth_B: Earth centre minus spacecraft position, body axes [m] (= -C_BI r_I).
ChainOutput sample_two_axis_sun_sensor(const TwoAxisSunSensorParams& p, SunSensorState& s, double t_s, const Vec3& sun_B,
                                       const Vec3& earth_B);
SlitSunSensorOutput sample_slit_sun_sensor(const SlitSunSensorParams& p, SunSensorState& s, double t_s, const Vec3& sun_B,
                                           const Vec3& earth_B);

/// Presets. The book's accuracy 1' (L688) is read as the 1-sigma white noise of each angle (the
/// book does not say which statistic).
TwoAxisSunSensorParams two_axis_sun_sensor_preset(const std::string& name, const Mat3& C_SB, double period_s);
/// 116 x 42 deg (azimuth x elevation) with the derived four zones (book L667-676).
SlitSunSensorParams slit_sun_sensor_small_spacecraft_preset(const std::string& name, const Mat3& C_SB, double period_s);
/// GEO: 20 x 180 deg field (elevation +-10 deg, azimuth +-90 deg), one zone (book L680).
SlitSunSensorParams slit_sun_sensor_geo_preset(const std::string& name, const Mat3& C_SB, double period_s);

}  // namespace kosmodyn::models::sensors
