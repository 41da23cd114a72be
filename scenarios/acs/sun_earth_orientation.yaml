# Sun-Earth orientation in nadir hold (issue 13; the book's §1.3 L349, §1.6 L638: the yaw axis
# along the local vertical, a second axis in the solar-meridian plane, towards the Sun): the
# earth_acquisition module starts in nadir hold (initial_mode) and steers the yaw about the
# measured nadir so that body -x lies in the plane of the nadir and the Sun (yaw_steering;
# control/sun_earth_yaw.hpp, docs/sensors.md "Yaw from the Sun"). The yaw error is measured on a
# wide two-axis Sun sensor whose boresight lies between zenith (body +y) and body -x, 55 deg from
# zenith (its twin on the +x side), and on the horizon sensor's nadir: no truth in the flight software.
# A polar orbit at the March equinox with raan 6 deg: the Sun about 6.5 deg off the orbit plane, so
# the Sun passes 6.5 deg from zenith at noon (inside the 10 deg gate: the yaw is held on the gyro
# while the yaw reference turns by ~180 deg) and there is an eclipse (gyro hold too). Starts 30 deg
# past noon with a 3 deg yaw offset; one orbit and a bit (eclipse, the noon gate, the 180 deg yaw).
# SunEarthYaw.* in tests/acs/test_sun_earth_yaw.cpp.
name: sun_earth_orientation
description: Nadir hold with yaw from the Sun (Sun-Earth orientation), gyro hold in eclipse and near zenith
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 6500 s, output_interval: 5 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 700 km
  inclination: 90 deg
  raan: 6 deg
  true_anomaly: 30 deg
  j2: false
spacecraft:
  mass: 150 kg
  moments_of_inertia: [30, 25, 20]
attitude:
  reference: orbital_book_a
  angles: [0 deg, 3 deg, 0 deg]   # roll, yaw (about the vertical y0), pitch
  rate: [0, 0, 0]                 # co-rotating with the orbital frame
disturbances:
  gravity_gradient: true
clock: {base_period: 0.1 s}
energy_accounting: false
seed: 13
actuators:
  - {type: reaction_wheel, name: rw_x, axis: [1, 0, 0], inertia: 0.05, max_torque: 0.3 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw_y, axis: [0, 1, 0], inertia: 0.05, max_torque: 0.3 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw_z, axis: [0, 0, 1], inertia: 0.05, max_torque: 0.3 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
sensors:
  - {type: truth, name: truth}
  # the book's digital rate sensor (§1.8 L935), three axes
  - {type: rate_gyro, name: gyro, bias: 0.3 deg/h, noise: 0.1 deg/h, lsb: 2e-3 deg/h, range: 5 deg/s}
  # a wide two-axis Sun sensor, 1 arcmin: boresight (sensor +z) at 55 deg from body +y towards
  # body -x, sensor +x in that plane, sensor +y on body -z; alpha covers 10 deg past zenith to the
  # eclipse, beta +-60 deg across
  - type: sun_sensor_two_axis
    name: sun
    period: 0.1 s
    noise: 1 arcmin
    half_fov_x: 65 deg
    half_fov_y: 60 deg
    mounting: [[0.5735764363510461, 0.8191520442889918, 0], [0, 0, -1], [-0.8191520442889918, 0.5735764363510461, 0]]
  # its twin looking forward: boresight 55 deg from body +y towards body +x (sensor +y on body +z);
  # after the eclipse the Sun rises ahead, on this side
  - type: sun_sensor_two_axis
    name: sun_fwd
    period: 0.1 s
    noise: 1 arcmin
    half_fov_x: 65 deg
    half_fov_y: 60 deg
    mounting: [[-0.5735764363510461, 0.8191520442889918, 0], [0, 0, 1], [0.8191520442889918, 0.5735764363510461, 0]]
  # four chords, boresight on body -y (the default mounting), 0.05 deg 1-sigma roll/pitch
  - {type: horizon_sensor, name: horizon, chords: 4, period: 0.1 s, accuracy: 0.05 deg, margin: 5 deg}
flight_software:
  - type: earth_acquisition
    name: acq
    gyro: gyro
    sun_sensor: sun
    horizon_sensor: horizon
    initial_mode: nadir_hold
    natural_frequency: 0.1 1/s
    damping: 0.7
    max_torque: 0.2 N m
    integral_time: 200 s
    yaw_steering:
      sun_sensors: [sun, sun_fwd]   # the first valid one
      axis: [-1, 0, 0]      # body -x into the solar meridian, towards the Sun
      gate: 10 deg          # yaw from the Sun only while 10 deg < angle(Sun, nadir) < 170 deg
      yaw_error_limit: 20 deg
  - type: wheel_distribution
    name: dist
    wheels: [rw_x, rw_y, rw_z]
    torque: acq.torque_B
