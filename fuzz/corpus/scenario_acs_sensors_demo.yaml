# Sensors in the loop: the ADCS day's spacecraft (nadir hold about the book's orbital frame F_orb-A,
# 4-wheel pyramid, quaternion PD at 10 Hz, gravity gradient) for two orbits, with its attitude from a
# star tracker and its rate from a rate gyro instead of the truth sensor (docs/acs.md, "Sensors in a
# scenario"). Beside them, recorded for plots of output against truth: a chord horizon sensor on
# the nadir (body -y), a two-axis and a slit Sun sensor, a magnetometer and the tachometer of rw1.
# The numbers are the book's where it gives them (digital rate sensor §1.8 L935, Sun sensor 1',
# horizon sensor 3' L568); the star tracker's 5"/50" (cross-boresight/roll, book L718: roll 10x
# worse) is a typical figure. The gyro bias alone would offset the attitude by (2 xi / nu) |b| =
# 8e-5 rad; the star tracker's noise, passed by the PD's proportional path, dominates: the error
# stays below 9e-4 rad over the second orbit (measured 8.7e-4 rad; the horizon sensor's roll
# against the truth: 2.6e-3 rad max, 3 sigma of its 3' accuracy).
name: sensors_demo
description: ADCS day physics for two orbits with the PD on a star tracker and a rate gyro; horizon, Sun sensors, magnetometer, tachometer recorded
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 11400 s, output_interval: 10 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 500 km
  inclination: 97.4 deg
  j2: false
spacecraft:
  mass: 500 kg
  moments_of_inertia: [120, 100, 80]
  products_of_inertia: [2, -1, 1.5]
attitude:
  reference: orbital_book_a
  angles: [1 deg, -1 deg, 1 deg]
  rate: [0, 0, 0]
disturbances:
  gravity_gradient: true
clock: {base_period: 0.1 s}
energy_accounting: false
seed: 2026
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [1, -1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: reaction_wheel, name: rw4, axis: [1, 1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[3]"}
sensors:
  - {type: truth, name: truth}
  # the book's digital rate sensor (§1.8 L935), three axes
  - {type: rate_gyro, name: gyro, bias: 0.3 deg/h, noise: 0.1 deg/h, lsb: 2e-3 deg/h, range: 2 deg/s}
  # boresight on body +z tilted 20 deg towards the zenith (+y): 110 deg from the nadir, and at least
  # 70 deg from a Sun near the orbital plane; rows = the sensor axes in body axes
  - type: star_tracker
    name: st
    period: 0.5 s
    mounting: [[1, 0, 0], [0, 0.9396926207859084, -0.3420201433256687], [0, 0.3420201433256687, 0.9396926207859084]]
    noise: [5 arcsec, 5 arcsec, 50 arcsec]
    max_rate: 0.5 deg/s
  - {type: horizon_sensor, name: hor, chords: 6, accuracy: 3 arcmin, min_altitude: 450 km, max_altitude: 1000 km}
  - {type: sun_sensor_two_axis, name: sun2, noise: 1 arcmin, mounting: [[0, 1, 0], [0, 0, 1], [1, 0, 0]]}
  - {type: sun_sensor_slit, name: slit, mounting: [[0, 1, 0], [0, 0, 1], [1, 0, 0]]}
  - {type: magnetometer, name: mag, noise: 50 nT, bias: [200 nT, -100 nT, 150 nT]}
  - {type: wheel_tachometer, name: tach1, wheel: rw1}
flight_software:
  - type: attitude_pd
    name: pd
    reference: orbital_book_a
    natural_frequency: 0.05 1/s
    damping: 0.8
    gyroscopic_compensation: true
    attitude: st.q_BI
    rate: gyro.rate_B
    position: truth.r_I
    velocity: truth.v_I
    wheel_momentum: truth.h_wheels_B
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3, rw4]
    torque: pd.torque_B
