# The Sun coordinator (issue 13, S9; book §1.6 L644-665): a fine Sun head (+-2 deg) on a two-axis
# gimbal driven by steppers through gears (1.8 deg / 1620 = 4 arcsec a step, 1000 steps/s), its
# angles read to 2 arcsec (L663), tracking the Sun to <= 1 arcmin (L665) from a nadir-pointed
# spacecraft. 500 km Sun-synchronous orbit at the March equinox with raan 0: the Sun lies in the
# orbit plane (beta angle ~0), so in body axes it turns about the orbit normal (body z in F_orb-A)
# at the orbital rate 1.1e-3 rad/s: the servo's steady lag w/K = 1.1e-3/5 = 2.2e-4 rad = 0.76 arcmin.
# The gimbal base: outer axis on body z (the orbit normal, range +-180 deg), line of sight at zero
# on body +y (the zenith), inner axis on body x (+-10 deg, the beta-angle range). The orbit has an
# eclipse of ~35 min: the coordinator loses the Sun at the shadow's entry, rasters in the dark, and
# at the exit its coarse channel (a whole-sphere cell, 1 deg) slews the head onto the Sun: capture,
# then track. Its Sun direction feeds a gyro + Sun + magnetometer MEKF (as a Sun sensor's would);
# the attitude loop itself holds nadir on the truth, so the estimate is an observer here.
# SunCoordinatorLoop.* in tests/acs/test_sun_coordinator.cpp.
name: sun_coordinator
description: Sun coordinator tracking the Sun from a nadir-pointed LEO spacecraft for one orbit with an eclipse
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.05 s}
run: {t_final: 5700 s, output_interval: 5 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 500 km
  inclination: 97.4 deg
  raan: 0 deg
  j2: false
spacecraft:
  mass: 500 kg
  moments_of_inertia: [120, 100, 80]
attitude:
  reference: orbital_book_a
  angles: [0, 0, 0]
  rate: [0, 0, 0]
disturbances:
  gravity_gradient: true
clock: {base_period: 0.05 s}
energy_accounting: false
seed: 2026
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 0, 0], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [0, 1, 0], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [0, 0, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
sensors:
  - {type: truth, name: truth}
  - {type: rate_gyro, name: gyro, period: 0.1 s, bias: 0.3 deg/h, noise: 0.1 deg/h, lsb: 2e-3 deg/h, range: 2 deg/s}
  - type: sun_coordinator
    name: coord
    period: 0.05 s
    # rows: x_G (outer axis) = body z, y_G (inner axis at zero) = body x, z_G (line of sight at zero) = body y
    mounting: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    motor_step: 1.8 deg
    gear_ratio: 1620
    max_step_rate: 1000 Hz
    loop_gain: 5 1/s
    outer_min: -180 deg
    outer_max: 180 deg
    inner_min: -10 deg
    inner_max: 10 deg
    head_half_fov: 2 deg
    head_noise: 2 arcsec
    track_threshold: 1 arcmin
    coarse_half_fov: 180 deg
    coarse_lsb: 1 deg
    lsb: 2 arcsec
    noise: 1 arcsec
  - {type: magnetometer, name: mag, period: 1 s, noise: 50 nT}
flight_software:
  - {type: mekf, name: mekf, gyro: gyro, sun_sensor: coord, magnetometer: mag, position: truth.r_I, initial_sigma_attitude: 1 deg, initial_sigma_bias: 5 deg/h}
  - type: attitude_pd
    name: pd
    reference: orbital_book_a
    natural_frequency: 0.05 1/s
    damping: 0.8
    gyroscopic_compensation: true
    attitude: truth.q_BI
    rate: truth.w_B
    position: truth.r_I
    velocity: truth.v_I
    wheel_momentum: truth.h_wheels_B
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3]
    torque: pd.torque_B
