// Step 3 of the tick for the sensors with error models (sensor_components.hpp): the truth they
// need is formed once per tick from the state (only what the due sensors read), each due sensor is
// sampled by its model's pure function on its own State, and its outputs are written to the bus.
// No allocation and no virtual call here (tested with every sensor type,
// SensorWiring.ATickWithEverySensorTypeDoesNotAllocate).
#include <cmath>

#include "kosmodyn/models/environment/geomagnetic.hpp"
#include "kosmodyn/models/environment/moon.hpp"
#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/models/environment/time.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace env = models::environment;
namespace sen = models::sensors;

void SpacecraftSystem::reset_sensor_states() {
  const SensorSet& S = model_.sensors;
  auto stream = [&](const SensorCommon& c) { return sen::sensor_noise_stream(S.seed, S.run_index, c.stream_index); };
  gyro_state_.clear();
  for (const RateGyroSensor& s : S.rate_gyros) gyro_state_.push_back(sen::make_rate_gyro_state(s.params, stream(s.c)));
  magnetometer_state_.clear();
  for (const MagnetometerSensor& s : S.magnetometers) magnetometer_state_.push_back(sen::make_magnetometer_state(s.params, stream(s.c)));
  sun_two_axis_state_.clear();
  for (const TwoAxisSunSensor& s : S.sun_two_axis) sun_two_axis_state_.push_back(sen::make_sun_sensor_state(stream(s.c)));
  sun_slit_state_.clear();
  for (const SlitSunSensor& s : S.sun_slit) sun_slit_state_.push_back(sen::make_sun_sensor_state(stream(s.c)));
  star_tracker_state_.clear();
  for (const StarTrackerSensor& s : S.star_trackers) star_tracker_state_.push_back(sen::make_star_tracker_state(stream(s.c)));
  horizon_state_.clear();
  for (const HorizonSensor& s : S.horizon_sensors) horizon_state_.push_back(sen::make_horizon_sensor_state(stream(s.c)));
  tachometer_state_.clear();
  for (const WheelTachometerSensor& s : S.tachometers) tachometer_state_.push_back(sen::make_tachometer_state(stream(s.c)));
  reset_sun_coordinator_states();  // ---- sun coordinator (issue 13)
}

namespace {
inline bool due(const SensorCommon& c, std::int64_t tick) { return tick % c.every_ticks == 0; }
}  // namespace

void SpacecraftSystem::run_sensors(std::int64_t tick, double t, const Vector& x) {
  const SensorSet& S = model_.sensors;
  auto any_due = [&](const auto& list) {
    for (const auto& s : list)
      if (due(s.c, tick)) return true;
    return false;
  };
  const bool want_field = any_due(S.magnetometers);
  const bool want_sun = any_due(S.sun_two_axis) || any_due(S.sun_slit) || any_due(S.star_trackers) || any_due(S.horizon_sensors);

  // ---- the truth at this tick (as the truth sensor forms it) ----
  const Vec3 r = body_.r_I.of(x), v = body_.v_I.of(x);
  const math::Quat q = models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x)).normalized();
  const Mat3 C_BI = math::dcm_from_quat(q);
  const Vec3 w_B = body_.w_B.of(x);
  const Vec3 earth_B = C_BI * (-r);  // Earth centre minus spacecraft, body axes [m]
  const env::EnvironmentModel& em = model_.base.environment;
  Vec3 B_B = Vec3::Zero(), sun_B = Vec3::UnitX();
  if (want_field) {
    Vec3 B_I;
    if (em.field_model == env::FieldModel::TiltedDipole) {
      B_I = env::dipole_field(r, env::earth_fixed_from_inertial(em.earth, t).transpose() * dipole_axis_E_, em.dipole.P3_T_m3);
    } else {
      const env::EnvironmentNeeds needs{false, false, true};
      B_I = env::sample_environment(em, needs, t, r, v).B_I;
    }
    B_B = C_BI * B_I;
  }
  if (want_sun) {
    const Vec3 r_sun_I = em.sun_model == env::SunModel::Erfa ? env::sun_position_erfa_I(em.earth.epoch, t) : env::sun_position_low_precision_I(em.sun, t);
    sun_B = C_BI * (r_sun_I - r).normalized();
  }
  // ---- the Moon for the star trackers' exclusion (issue 13): ERFA's eraMoon98, seen from the spacecraft
  Vec3 moon_B = Vec3::Zero();
  if (any_due(S.star_trackers)) moon_B = C_BI * (env::moon_position_erfa_I(em.earth.epoch, t) - r).normalized();

  auto put = [&](std::size_t off, const auto& vec, Eigen::Index n) {
    for (Eigen::Index i = 0; i < n; ++i) bus_[off + static_cast<std::size_t>(i)] = vec[i];
  };
  auto flag = [&](std::size_t off, bool b) { bus_[off] = b ? 1.0 : 0.0; };

  for (std::size_t k = 0; k < S.rate_gyros.size(); ++k) {
    const RateGyroSensor& s = S.rate_gyros[k];
    if (!due(s.c, tick)) continue;
    const sen::ChainOutput o = sen::sample_rate_gyro(s.params, gyro_state_[k], t, w_B);
    const int n = s.params.chain.axes;
    put(s.out_rate_S, o.value, n);
    if (s.out_rate_B != SIZE_MAX) put(s.out_rate_B, Vec3(s.params.chain.C_SB.transpose() * o.value.head<3>()), 3);
    flag(s.c.out_valid, o.valid);
  }
  for (std::size_t k = 0; k < S.magnetometers.size(); ++k) {
    const MagnetometerSensor& s = S.magnetometers[k];
    if (!due(s.c, tick)) continue;
    // ---- magnetorquer interference (issue 13): the listed coils' moments as they act now
    std::array<Vec3, sen::kMaxTorquers> coil_dipole_B;
    for (int j = 0; j < s.params.torquer_count; ++j) {
      const auto [mi, ci] = s.torquer_coils[static_cast<std::size_t>(j)];
      coil_dipole_B[static_cast<std::size_t>(j)] = mtq_state_[mi].moments[static_cast<Eigen::Index>(ci)] * model_.magnetorquers[mi].coils.coils[ci].axis_B;
    }
    // ---- magnetometer coupling matrix (issue 13): + C m of each listed magnetorquer's coils
    Vec3 B_seen_B = B_B;
    for (const MagnetometerSensor::Coupling& cp : s.coupling) B_seen_B += sen::coupling_field_B(cp.C_T_per_Am2, mtq_state_[cp.magnetorquer].dipole_B);
    const sen::ChainOutput o = sen::sample_magnetometer(s.params, magnetometer_state_[k], t, B_seen_B, s.params.torquer_count > 0 ? &coil_dipole_B : nullptr);
    put(s.out_B_S, o.value, s.params.chain.axes);
    if (s.out_B_B != SIZE_MAX) put(s.out_B_B, Vec3(s.params.chain.C_SB.transpose() * o.value.head<3>()), 3);
    flag(s.c.out_valid, o.valid);
  }
  for (std::size_t k = 0; k < S.sun_two_axis.size(); ++k) {
    const TwoAxisSunSensor& s = S.sun_two_axis[k];
    if (!due(s.c, tick)) continue;
    const sen::ChainOutput o = sen::sample_two_axis_sun_sensor(s.params, sun_two_axis_state_[k], t, sun_B, earth_B);
    put(s.out_angles, o.value, 2);
    // the Sun direction the two angles give: (tan alpha, tan beta, 1) normalised, in body axes
    const Vec3 s_S = o.valid ? Vec3(std::tan(o.value[0]), std::tan(o.value[1]), 1.0).normalized() : Vec3::Zero();
    put(s.out_sun_B, Vec3(s.params.chain.C_SB.transpose() * s_S), 3);
    flag(s.c.out_valid, o.valid);
  }
  for (std::size_t k = 0; k < S.sun_slit.size(); ++k) {
    const SlitSunSensor& s = S.sun_slit[k];
    if (!due(s.c, tick)) continue;
    const sen::SlitSunSensorOutput o = sen::sample_slit_sun_sensor(s.params, sun_slit_state_[k], t, sun_B, earth_B);
    put(s.out_angles, o.angles.value, 2);
    bus_[s.out_zones] = static_cast<double>(o.zones_lit);
    flag(s.out_present, o.sun_present);
    flag(s.out_all_zones, o.all_zones_lit);
    flag(s.c.out_valid, o.angles.valid);
  }
  for (std::size_t k = 0; k < S.star_trackers.size(); ++k) {
    const StarTrackerSensor& s = S.star_trackers[k];
    if (!due(s.c, tick)) continue;
    const sen::ChainOutput o = sen::sample_star_tracker(s.params, star_tracker_state_[k], t, q, w_B, sun_B, earth_B, moon_B);
    // an invalid sample keeps the last valid attitude on the bus (a zero quaternion is no
    // attitude for a reader that does not look at `valid`); before the first valid one it is 0
    if (o.valid) put(s.out_q_BI, o.value, 4);
    flag(s.c.out_valid, o.valid);
  }
  for (std::size_t k = 0; k < S.horizon_sensors.size(); ++k) {
    const HorizonSensor& s = S.horizon_sensors[k];
    if (!due(s.c, tick)) continue;
    const sen::HorizonSensorOutput o = sen::sample_chord_horizon_sensor(s.params, horizon_state_[k], t, earth_B, sun_B);
    put(s.out_roll_pitch, o.attitude.value, 2);
    const Vec3 n_B = o.attitude.valid ? sen::nadir_B_from_roll_pitch(o.attitude.value[0], o.attitude.value[1]) : Vec3::Zero();
    put(s.out_nadir_B, n_B, 3);
    flag(s.out_earth_present, o.earth_present);
    flag(s.out_sun_present, o.sun_present);
    bus_[s.out_chords_used] = o.chords_used;
    bus_[s.out_earth_radius] = o.r_estimate_rad;
    flag(s.c.out_valid, o.attitude.valid);
  }
  for (std::size_t k = 0; k < S.tachometers.size(); ++k) {
    const WheelTachometerSensor& s = S.tachometers[k];
    if (!due(s.c, tick)) continue;
    const WheelBlocks& b = wheel_blocks_[s.wheel];
    const sen::ChainOutput o = b.gamma >= 0 ? sen::sample_tachometer_angle(s.params, tachometer_state_[k], t, x[b.gamma])
                                            : sen::sample_tachometer_speed(s.params, tachometer_state_[k], t,
                                                                           x[static_cast<Eigen::Index>(b.Omega)]);
    bus_[s.out_speed] = o.value[0];
    flag(s.c.out_valid, o.valid);
  }
  if (!S.sun_coordinators.empty()) run_sun_coordinators(tick, t, x);  // ---- sun coordinator (issue 13)
}

}  // namespace kosmodyn::sim::spacecraft
