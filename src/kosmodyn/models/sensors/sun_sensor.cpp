#include "kosmodyn/models/sensors/sun_sensor.hpp"

#include <stdexcept>

namespace kosmodyn::models::sensors {
namespace {

constexpr double kDeg = math::kPi / 180.0;
constexpr double kArcmin = kDeg / 60.0;

void require(bool ok, const std::string& who, const std::string& field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " must be " + expected);
}

void validate_zone(const SunZone& z, const std::string& who, const std::string& field) {
  require(std::isfinite(z.azimuth_min_rad) && std::isfinite(z.azimuth_max_rad) && z.azimuth_min_rad < z.azimuth_max_rad &&
              z.azimuth_min_rad >= -math::kPi && z.azimuth_max_rad <= math::kPi,
          who, field + ".azimuth", "an interval min < max within [-180, 180] deg");
  require(std::isfinite(z.elevation_min_rad) && std::isfinite(z.elevation_max_rad) &&
              z.elevation_min_rad < z.elevation_max_rad && z.elevation_min_rad >= -0.5 * math::kPi &&
              z.elevation_max_rad <= 0.5 * math::kPi,
          who, field + ".elevation", "an interval min < max within [-90, 90] deg");
}

}  // namespace

void validate(const TwoAxisSunSensorParams& p) {
  const std::string who = "two-axis Sun sensor '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (alpha, beta)");
  require(std::isfinite(p.half_fov_x_rad) && p.half_fov_x_rad > 0.0 && p.half_fov_x_rad < 0.5 * math::kPi, who,
          "field_of_view (x)", "in (0, 180) deg");
  require(std::isfinite(p.half_fov_y_rad) && p.half_fov_y_rad > 0.0 && p.half_fov_y_rad < 0.5 * math::kPi, who,
          "field_of_view (y)", "in (0, 180) deg");
  require(std::isfinite(p.earth_radius_m) && p.earth_radius_m > 0.0, who, "earth_radius", "finite and > 0 m");
}

void validate(const SlitSunSensorParams& p) {
  const std::string who = "slit Sun sensor '" + p.name + "'";
  validate(p.chain, who);
  require(p.chain.axes == 2, who, "axes", "2 (azimuth, elevation)");
  validate_zone(p.field, who, "field");
  require(p.zone_count >= 1 && p.zone_count <= kMaxSunZones, who, "zones", "1 to " + std::to_string(kMaxSunZones));
  for (int i = 0; i < p.zone_count; ++i) validate_zone(p.zones[static_cast<std::size_t>(i)], who, "zones[" + std::to_string(i) + "]");
  require(std::isfinite(p.earth_radius_m) && p.earth_radius_m > 0.0, who, "earth_radius", "finite and > 0 m");
}

SunSensorState make_sun_sensor_state(const NoiseStream& noise) { return {make_chain_state(noise)}; }

ChainOutput sample_two_axis_sun_sensor(const TwoAxisSunSensorParams& p, SunSensorState& s, double t_s, const Vec3& sun_B,
                                       const Vec3& earth_B) {
  const Vec3 u = sensor_from_body(p.chain, sun_B);
  std::uint32_t extra = 0;
  const bool lit = !sun_occulted_by_earth(sun_B, earth_B, p.earth_radius_m);
  if (!lit) extra |= kFlagSunOcculted;
  const double alpha = two_axis_alpha(u), beta = two_axis_beta(u);
  const bool in_field = u.z() > 0.0 && std::abs(alpha) <= p.half_fov_x_rad && std::abs(beta) <= p.half_fov_y_rad;
  if (!in_field) extra |= kFlagSunOutOfField;
  // The chain's input is the true angle pair: outside the field it has no meaning, and the
  // sample is marked unavailable (value 0).
  ChainOutput o = sample(p.chain, s.chain, t_s, in_field ? Vec3(alpha, beta, 0.0) : Vec3::Zero(), lit && in_field);
  o.flags |= extra;
  return o;
}

SlitSunSensorOutput sample_slit_sun_sensor(const SlitSunSensorParams& p, SunSensorState& s, double t_s, const Vec3& sun_B,
                                           const Vec3& earth_B) {
  const Vec3 u = sensor_from_body(p.chain, sun_B);
  std::uint32_t extra = 0;
  const bool lit = !sun_occulted_by_earth(sun_B, earth_B, p.earth_radius_m);
  if (!lit) extra |= kFlagSunOcculted;
  const double a = slit_azimuth(u), e = slit_elevation(u);
  const bool in_field = p.field.contains(a, e);
  if (!in_field) extra |= kFlagSunOutOfField;
  SlitSunSensorOutput out;
  out.angles = sample(p.chain, s.chain, t_s, in_field ? Vec3(a, e, 0.0) : Vec3::Zero(), lit && in_field);
  out.angles.flags |= extra;
  if (!out.angles.valid) return out;
  const double am = out.angles.value[0], em = out.angles.value[1];
  out.sun_present = true;
  for (int i = 0; i < p.zone_count; ++i)
    if (p.zones[static_cast<std::size_t>(i)].contains(am, em)) out.zones_lit |= 1u << i;
  out.all_zones_lit = out.zones_lit == (1u << p.zone_count) - 1u;
  return out;
}

TwoAxisSunSensorParams two_axis_sun_sensor_preset(const std::string& name, const Mat3& C_SB, double period_s) {
  TwoAxisSunSensorParams p;
  p.name = name;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  p.chain.C_SB = C_SB;
  p.chain.white_sigma = Vec3(1.0 * kArcmin, 1.0 * kArcmin, 0.0);  // book §1.6 L688: accuracy 1'
  return p;                                                         // field 20 x 20 deg: the defaults
}

SlitSunSensorParams slit_sun_sensor_small_spacecraft_preset(const std::string& name, const Mat3& C_SB, double period_s) {
  SlitSunSensorParams p;
  p.name = name;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  p.chain.C_SB = C_SB;
  const double A = 58.0 * kDeg, E = 21.0 * kDeg, box = 1.0 * kDeg;  // book L667: 116 x 42 deg; L676: 2 x 2 deg
  p.field = {-A, A, -E, E};
  p.zone_count = 4;
  p.zones[0] = {-A, box, -E, E};
  p.zones[1] = {-box, A, -E, E};
  p.zones[2] = {-A, A, -E, box};
  p.zones[3] = {-A, A, -box, E};
  return p;
}

SlitSunSensorParams slit_sun_sensor_geo_preset(const std::string& name, const Mat3& C_SB, double period_s) {
  SlitSunSensorParams p;
  p.name = name;
  p.chain.axes = 2;
  p.chain.period_s = period_s;
  p.chain.C_SB = C_SB;
  p.field = {-90.0 * kDeg, 90.0 * kDeg, -10.0 * kDeg, 10.0 * kDeg};  // book L680: 20 x 180 deg
  p.zone_count = 1;
  p.zones[0] = p.field;
  return p;
}

}  // namespace kosmodyn::models::sensors
