name: wheel_failure
description: >
  Nadir hold with the book's four-wheel pyramid (digest §2.9) through a minimum-norm distribution with
  momentum limits; wheel rw2 seizes at t = 1800 s: the body takes its momentum, the distribution
  re-solves over the other three and the envelope shrinks from the rhombic dodecahedron to a
  parallelepiped (summary.json: distributions, dist.envelope_margin in the time series).
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 5400 s, output_interval: 10 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit: {altitude: 500 km, inclination: 97.4 deg, j2: false}
spacecraft:
  mass: 500 kg
  moments_of_inertia: [120, 100, 80]
  products_of_inertia: [2, -1, 1.5]
attitude:
  reference: orbital_book_a
  angles: [5 deg, -3 deg, 4 deg]
  rate: [0.01 deg/s, -0.02 deg/s, 0.015 deg/s]
disturbances: {gravity_gradient: true}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, initial_speed: 50 rad/s, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, initial_speed: -50 rad/s, command: "dist.wheel_torque[1]",
     failure: {mode: seized, time: 1800 s}}
  - {type: reaction_wheel, name: rw3, axis: [1, -1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, initial_speed: 50 rad/s, command: "dist.wheel_torque[2]"}
  - {type: reaction_wheel, name: rw4, axis: [1, 1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, initial_speed: -50 rad/s, command: "dist.wheel_torque[3]"}
sensors:
  - {type: truth, name: truth}
flight_software:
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
    wheels: [rw1, rw2, rw3, rw4]
    torque: pd.torque_B
    wheel_speeds: truth.wheel_speed
    momentum_limits: true
