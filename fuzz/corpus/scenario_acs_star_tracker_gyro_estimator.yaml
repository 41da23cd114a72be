# The attitude loop closed on an estimate (issue 13): the ADCS day's spacecraft (nadir hold about
# F_orb-A, 4-wheel pyramid, PD at 10 Hz, gravity gradient) for one orbit, with a multiplicative
# extended Kalman filter (mekf) between the sensors and the PD: it propagates the attitude with the
# book's digital rate sensor (bias 0.3 deg/h, noise 0.1 deg/h, §1.8 L935) and updates it with a star
# tracker (5"/50" 1 sigma, 2 Hz), estimating the gyro bias. The PD reads mekf.q_BI and mekf.w_B
# instead of the sensors (sensors_demo.yaml) or the truth (adcs_day.yaml): only the wiring differs.
# The filter's bias estimate converges to the gyro's 0.3 deg/h = 1.454e-6 rad/s per axis, and the
# estimation error stays inside its 3-sigma outputs (mekf.attitude_error_B against
# mekf.sigma_attitude_B; MekfInTheLoop.* in tests/acs/test_mekf_loop.cpp).
name: star_tracker_gyro_estimator
description: Nadir hold for one orbit with the PD on a star-tracker + gyro MEKF (attitude and gyro bias estimated)
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 5700 s, output_interval: 10 s}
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
  # boresight on body +z tilted 20 deg towards the zenith (+y), as in sensors_demo.yaml
  - type: star_tracker
    name: st
    period: 0.5 s
    mounting: [[1, 0, 0], [0, 0.9396926207859084, -0.3420201433256687], [0, 0.3420201433256687, 0.9396926207859084]]
    noise: [5 arcsec, 5 arcsec, 50 arcsec]
    max_rate: 0.5 deg/s
flight_software:
  - {type: mekf, name: mekf, gyro: gyro, star_tracker: st, initial_sigma_attitude: 0.01 deg, initial_sigma_bias: 5 deg/h}
  - type: attitude_pd
    name: pd
    reference: orbital_book_a
    natural_frequency: 0.05 1/s
    damping: 0.8
    gyroscopic_compensation: true
    attitude: mekf.q_BI
    rate: mekf.w_B
    position: truth.r_I
    velocity: truth.v_I
    wheel_momentum: truth.h_wheels_B
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3, rw4]
    torque: pd.torque_B
