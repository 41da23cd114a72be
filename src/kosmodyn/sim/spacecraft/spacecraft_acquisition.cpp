// The Earth-acquisition flight software of the spacecraft assembly (issue 13, Faces): the mode
// logic of control/earth_acquisition.hpp sampled at its ticks, its state (mode, the mode's start,
// the nadir-hold integral) kept by the system. Reads the sensors' held outputs from the bus
// (gyro rate, the two-axis Sun sensor's direction and validity, a presence flag, the horizon
// sensor's nadir, validity and Earth-present flag); writes the body torque for a
// wheel_distribution, the mode (0 rate damping, 1 Sun search, 2 Sun pointing, 3 Earth search,
// 4 nadir hold) and the measured Sun and nadir errors.
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::sim::spacecraft {

void SpacecraftSystem::reset_acquisition_modules() {
  acquisition_state_.assign(model_.earth_acquisitions.size(), control::EarthAcquisitionState{});
  // ---- yaw from the Sun (issue 13): the configured first mode
  for (std::size_t k = 0; k < acquisition_state_.size(); ++k) acquisition_state_[k].mode = model_.earth_acquisitions[k].initial_mode;
}

void SpacecraftSystem::run_earth_acquisition(std::size_t k, double t) {
  const EarthAcquisitionModule& m = model_.earth_acquisitions[k];
  control::EarthAcquisitionInputs in;
  in.rate_B = read3(m.rate);
  in.sun_B = read3(m.sun);
  in.sun_valid = read(m.sun_valid) > 0.5;
  in.sun_present = read(m.sun_present) > 0.5;
  in.nadir_B = read3(m.nadir);
  in.horizon_valid = read(m.horizon_valid) > 0.5;
  in.earth_present = read(m.earth_present) > 0.5;
  if (m.params.yaw.enabled) {  // ---- yaw from the Sun (issue 13)
    for (std::size_t j = 0; j < m.yaw_sun_count && !in.yaw_sun_valid; ++j) {  // the first valid sensor
      in.yaw_sun_valid = read(m.yaw_sun_valid[j]) > 0.5;
      if (in.yaw_sun_valid) in.yaw_sun_B = read3(m.yaw_sun[j]);
    }
  }
  const control::EarthAcquisitionOutput o = control::earth_acquisition_step(m.params, acquisition_state_[k], in, t);
  for (std::size_t i = 0; i < 3; ++i) bus_[m.out_torque_B + i] = o.torque_B[static_cast<Eigen::Index>(i)];
  bus_[m.out_mode] = static_cast<double>(o.mode);
  bus_[m.out_sun_error] = o.sun_error_rad;
  bus_[m.out_nadir_error] = o.nadir_error_rad;
  if (m.params.yaw.enabled) {
    bus_[m.out_yaw_error] = o.yaw_error_rad;
    bus_[m.out_yaw_source] = static_cast<double>(o.yaw_source);
    bus_[m.out_sun_nadir_angle] = o.sun_nadir_angle_rad;
  }
}

}  // namespace kosmodyn::sim::spacecraft
