#pragma once
// The sensor components of the spacecraft assembly (issue 13, wiring the models of
// models/sensors/ into the tick): one plain struct per sensor type with the model's parameters,
// the position of the sensor in the scenario's `sensors:` list (its random stream's index) and
// the offsets of its output slots on the bus. The assembly keeps one flat array per type and a
// State per sensor (SpacecraftSystem); step 3 of the tick samples each due sensor from the truth
// (docs/acs.md, "Sensors in a scenario"). No virtual call, no allocation at a tick.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "kosmodyn/models/sensors/horizon_sensor.hpp"
#include "kosmodyn/models/sensors/magnetometer.hpp"
#include "kosmodyn/models/sensors/magnetometer_coupling.hpp"
#include "kosmodyn/models/sensors/rate_gyro.hpp"
#include "kosmodyn/models/sensors/star_tracker.hpp"
#include "kosmodyn/models/sensors/sun_coordinator.hpp"  // ---- sun coordinator (issue 13)
#include "kosmodyn/models/sensors/sun_sensor.hpp"
#include "kosmodyn/models/sensors/wheel_tachometer.hpp"

namespace kosmodyn::sim::spacecraft {

/// What every sampled sensor has: its clock, its stream index and its validity slot.
struct SensorCommon {
  int every_ticks = 1;
  std::uint32_t stream_index = 0;  ///< position in `sensors:` (the noise stream's sensor index)
  std::size_t out_valid = 0;       ///< 1 valid, 0 not
};

/// Rate gyro: rate about the input axes (rows of C_SB), and with 3 axes the rate in body axes
/// C_SB^T rate_S (the mounting undone; the errors stay in it).
struct RateGyroSensor {
  SensorCommon c;
  models::sensors::RateGyroParams params;
  std::size_t out_rate_S = 0;
  std::size_t out_rate_B = SIZE_MAX;  ///< SIZE_MAX: fewer than 3 axes
};

struct MagnetometerSensor {
  SensorCommon c;
  models::sensors::MagnetometerParams params;
  std::size_t out_B_S = 0;
  std::size_t out_B_B = SIZE_MAX;
  /// ---- magnetorquer interference (issue 13): (magnetorquer, coil) of each of the first
  /// params.torquer_count torquers, whose offsets are params.torquer_position_B
  std::array<std::pair<std::size_t, std::size_t>, models::sensors::kMaxTorquers> torquer_coils{};
  // ---- magnetometer coupling matrix (issue 13): B_seen = B + sum C m over these magnetorquers
  // (models/sensors/magnetometer_coupling.hpp); empty with the point-dipole form above
  struct Coupling {
    std::size_t magnetorquer = 0;                  ///< index in the model's magnetorquers
    math::Mat3 C_T_per_Am2 = math::Mat3::Zero();  ///< body field per body dipole of its coils
  };
  std::vector<Coupling> coupling;
};

/// Two-axis proportional Sun sensor: the angles (alpha, beta) and the unit Sun direction they
/// give, in sensor and body axes.
struct TwoAxisSunSensor {
  SensorCommon c;
  models::sensors::TwoAxisSunSensorParams params;
  std::size_t out_angles = 0, out_sun_B = 0;
};

/// Slit presence Sun sensor: (azimuth, elevation), the zones' bits, presence, all zones lit.
struct SlitSunSensor {
  SensorCommon c;
  models::sensors::SlitSunSensorParams params;
  std::size_t out_angles = 0, out_zones = 0, out_present = 0, out_all_zones = 0;
};

struct StarTrackerSensor {
  SensorCommon c;
  models::sensors::StarTrackerParams params;
  std::size_t out_q_BI = 0;
};

/// Chord horizon sensor: roll and pitch (book §1.5), the nadir they give in body axes, presence
/// flags, the chords used and the Earth's angular radius estimate.
struct HorizonSensor {
  SensorCommon c;
  models::sensors::ChordHorizonSensorParams params;
  std::size_t out_roll_pitch = 0, out_nadir_B = 0, out_earth_present = 0, out_sun_present = 0, out_chords_used = 0,
              out_earth_radius = 0;
};

struct WheelTachometerSensor {
  SensorCommon c;
  models::sensors::WheelTachometerParams params;
  std::size_t wheel = 0;  ///< index into SpacecraftModel::wheels
  std::size_t out_speed = 0;
};

// ---- sun coordinator (issue 13, S9): the gimbal tracker of models/sensors/sun_coordinator.hpp,
// sampled in spacecraft_sun_coordinator.cpp. Outputs: the measured gimbal angles (outer, inner), the
// Sun direction they give (body axes, as a Sun sensor's sun_B), the mode, the gimbal's step
// positions, the fine head's error and, from the truth, the tracking error (for plots).
struct SunCoordinatorSensor {
  SensorCommon c;
  models::sensors::SunCoordinatorParams params;
  std::size_t out_angles = 0, out_sun_B = 0, out_mode = 0, out_gimbal = 0, out_head_error = 0, out_tracking_error = 0;
};

/// Every sampled sensor of the assembly, one flat array per type, plus their random streams'
/// seed and run index.
struct SensorSet {
  std::vector<RateGyroSensor> rate_gyros;
  std::vector<MagnetometerSensor> magnetometers;
  std::vector<TwoAxisSunSensor> sun_two_axis;
  std::vector<SlitSunSensor> sun_slit;
  std::vector<StarTrackerSensor> star_trackers;
  std::vector<HorizonSensor> horizon_sensors;
  std::vector<WheelTachometerSensor> tachometers;
  std::vector<SunCoordinatorSensor> sun_coordinators;  ///< ---- sun coordinator (issue 13)
  std::uint64_t seed = 1;          ///< scenario key `seed`
  std::uint32_t run_index = 0;     ///< a Monte Carlo run's index (0: a single run)
  bool empty() const {
    return rate_gyros.empty() && magnetometers.empty() && sun_two_axis.empty() && sun_slit.empty() && star_trackers.empty() &&
           horizon_sensors.empty() && tachometers.empty() &&
           sun_coordinators.empty();  // ---- sun coordinator (issue 13)
  }
};

}  // namespace kosmodyn::sim::spacecraft
