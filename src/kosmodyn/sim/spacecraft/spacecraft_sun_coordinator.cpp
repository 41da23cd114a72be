// ---- sun coordinator (issue 13, S9): step 3 of the tick for the gimbal Sun trackers
// (models/sensors/sun_coordinator.hpp, sensor_components.hpp SunCoordinatorSensor). The truth it
// needs (the Sun and the Earth in body axes) is formed as run_sensors() forms it, each due
// coordinator is sampled on its own State and its outputs are written to the bus. No allocation.
#include <cmath>

#include "kosmodyn/models/environment/sun.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

namespace env = models::environment;
namespace sen = models::sensors;

void SpacecraftSystem::reset_sun_coordinator_states() {
  const SensorSet& S = model_.sensors;
  sun_coordinator_state_.clear();
  for (const SunCoordinatorSensor& s : S.sun_coordinators)
    sun_coordinator_state_.push_back(sen::make_sun_coordinator_state(s.params, sen::sensor_noise_stream(S.seed, S.run_index, s.c.stream_index)));
}

void SpacecraftSystem::run_sun_coordinators(std::int64_t tick, double t, const Vector& x) {
  const SensorSet& S = model_.sensors;
  bool any = false;
  for (const SunCoordinatorSensor& s : S.sun_coordinators) any = any || tick % s.c.every_ticks == 0;
  if (!any) return;
  const Vec3 r = body_.r_I.of(x);
  const math::Quat q = models::quat_from_attitude_state(model_.base.attitude, body_.attitude.of(x)).normalized();
  const Mat3 C_BI = math::dcm_from_quat(q);
  const Vec3 earth_B = C_BI * (-r);
  const env::EnvironmentModel& em = model_.base.environment;
  const Vec3 r_sun_I = em.sun_model == env::SunModel::Erfa ? env::sun_position_erfa_I(em.earth.epoch, t) : env::sun_position_low_precision_I(em.sun, t);
  const Vec3 sun_B = C_BI * (r_sun_I - r).normalized();
  for (std::size_t k = 0; k < S.sun_coordinators.size(); ++k) {
    const SunCoordinatorSensor& s = S.sun_coordinators[k];
    if (tick % s.c.every_ticks != 0) continue;
    const sen::SunCoordinatorOutput o = sen::sample_sun_coordinator(s.params, sun_coordinator_state_[k], t, sun_B, earth_B);
    bus_[s.out_angles] = o.angles.value[0];
    bus_[s.out_angles + 1] = o.angles.value[1];
    for (int i = 0; i < 3; ++i) bus_[s.out_sun_B + static_cast<std::size_t>(i)] = o.sun_B[i];
    bus_[s.out_mode] = static_cast<double>(o.mode);
    bus_[s.out_gimbal] = o.outer_rad;
    bus_[s.out_gimbal + 1] = o.inner_rad;
    bus_[s.out_head_error] = o.head_alpha_rad;
    bus_[s.out_head_error + 1] = o.head_beta_rad;
    // from the truth, for plots: the measured direction's error while valid, else the line of
    // sight's angle from the Sun (what the search still has to close)
    const Vec3 los_B = s.params.C_GB.transpose() * sen::sun_coordinator_line_of_sight_G(o.outer_rad, o.inner_rad);
    const Vec3 seen_B = o.angles.valid ? o.sun_B : los_B;
    bus_[s.out_tracking_error] = std::atan2(seen_B.cross(sun_B).norm(), seen_B.dot(sun_B));
    bus_[s.c.out_valid] = o.angles.valid ? 1.0 : 0.0;
  }
}

}  // namespace kosmodyn::sim::spacecraft
