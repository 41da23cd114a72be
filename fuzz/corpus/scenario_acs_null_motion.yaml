name: null_motion
description: >
  Null motion on the book's four-wheel pyramid: the wheels start at rest, where dry friction bites,
  and are biased to +-100 rad/s along the null direction (1, -1, 1, -1) of the axis matrix
  (digest §2.9) while a quaternion PD holds an inertial attitude; the null torques put nothing on
  the body.
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 600 s, output_interval: 1 s}
constants: modern
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 100 kg, moments_of_inertia: [120, 100, 80]}
attitude: {reference: inertial, angles: [2 deg, -1 deg, 1 deg], rate: [0, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_torque: 0.2 N m, max_speed: 600 rad/s, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_torque: 0.2 N m, max_speed: 600 rad/s, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [1, -1, -1], inertia: 0.02, max_torque: 0.2 N m, max_speed: 600 rad/s, command: "dist.wheel_torque[2]"}
  - {type: reaction_wheel, name: rw4, axis: [1, 1, -1], inertia: 0.02, max_torque: 0.2 N m, max_speed: 600 rad/s, command: "dist.wheel_torque[3]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.05 1/s, damping: 0.8, gyroscopic_compensation: true,
     attitude: truth.q_BI, rate: truth.w_B, wheel_momentum: truth.h_wheels_B}
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3, rw4]
    torque: pd.torque_B
    wheel_speeds: truth.wheel_speed
    null_motion: {gain: 0.02 1/s, target_speeds: [100 rad/s, -100 rad/s, 100 rad/s, -100 rad/s]}
