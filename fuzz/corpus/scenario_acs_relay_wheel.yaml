# The book's relay wheel system (book §4.4, digest book_ch3_4 §2.4 and A1): one channel, the
# three-position relay sigma = k1 phi + k2 phi' with dead zone sigma_on, hysteresis sigma_off,
# delay h and minimum pulse (thresholds 0.2 and 0.15 deg written in rad, k1 = 1), driving a reaction wheel at +-M0. Every switching is a located event;
# the run settles into the two-sided single-pulse limit cycle (phase plane phi, phi').
name: relay_wheel
description: Relay wheel channel about x, the two-sided limit cycle of book §4.4
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 3000 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude:
  reference: inertial
  angles: [1 deg, 0, 0]
  rate: [0.01 deg/s, 0, 0]
disturbances: {gravity_gradient: false}
clock: {base_period: 1 s}
actuators:
  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.02, max_speed: 6000 rpm, command: relay.torque,
     power: {motor_efficiency: 0.8, drive_efficiency: 0.9, idle: 0.5 W}}
flight_software:
  - {type: relay, name: relay, axis: x, k1: 1, k2: 10 s, sigma_on: 0.00349066, sigma_off: 0.00261799, delay: 0.2 s,
     min_on: 0.5 s, torque: 0.002 N m}
