# The ADCS day: one day of three-axis attitude hold about the orbital frame with four reaction
# wheels in the book's pyramid (book §4.6.2: alpha = arctan sqrt 2 about body x, beta1 = pi/4),
# a quaternion PD at 10 Hz through the minimum-norm distribution (book §4.6.1), gravity gradient,
# a two-body orbit, the analytic Sun and the tilted dipole sampled at each tick by a truth sensor,
# RK4 at 0.1 s. The same physics is written out by hand in bench/adcs_day_baseline.hpp; the two
# agree to rounding (tests/acs/test_adcs_day.cpp) and docs/benchmarks.md times them side by side.
name: adcs_day
description: One day of nadir hold with a 4-wheel pyramid, quaternion PD at 10 Hz, gravity gradient
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 86400 s, output_interval: 10 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 500 km
  inclination: 97.4 deg
  j2: false
spacecraft:
  mass: 500 kg
  moments_of_inertia: [120, 100, 80]      # wheels counted as locked to the body
  products_of_inertia: [2, -1, 1.5]       # book products I_xy, I_xz, I_yz
attitude:
  reference: orbital_book_a
  angles: [5 deg, -3 deg, 4 deg]
  rate: [0.01 deg/s, -0.02 deg/s, 0.015 deg/s]
disturbances:
  gravity_gradient: true
clock: {base_period: 0.1 s}
energy_accounting: false
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [1, -1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: reaction_wheel, name: rw4, axis: [1, 1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[3]"}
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
