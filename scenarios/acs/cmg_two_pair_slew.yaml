# The two-pair ("square") system of the book's Fig. 5.48 (§5.7.4, digest book_ch5 §1.13): CMGs 1, 2 with
# gimbals along +z, CMGs 3, 4 along -y, all g_ref = +x, G = 100 N m s, 12 deg/s, starting at the figure's
# initial state g = 0 with Delta = x12 - x34 = 2 sqrt2 (beta = -45, 45, 135, -135 deg). A 30 deg rest-to-rest
# slew about body x (the book's trapezoidal profile, §4.7; 1.75 G of momentum at the coast) is tracked by
# the quaternion PD with w x h_cmg fed forward and steered by the tuning law (5.15): the two groups realise
# the torque exactly (A lambda = m) while tau Delta' + Delta = Delta*, Delta* chosen by the rhombus-area
# selector (5.16) (steer.delta_star; try delta_selector: gram, w_volume, equal_modulus). At g = 0 the
# rhombus-area optimum is +-2 sqrt2 (a tie broken by the sign of x), so when the body comes to rest and
# h_x returns to about 0 the selector may flip sign and the groups reconfigure at the rate limit; the
# Gram and W-volume selectors choose 3.27 there. Every selector reaches the target (tested:
# CmgAssembly.TwoPairSlewReachesTheTargetWithEachSelector).
# Runs in well under a second.
name: cmg_two_pair_slew
description: 30 deg slew about x with the two-pair CMG system of Fig. 5.48, tuning law (5.15), Delta* by the rhombus areas
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 250 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 5000 kg, moments_of_inertia: [10000, 11000, 12000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: c1, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: -45 deg, command: "steer.rates[0]"}
  - {type: cmg, name: c2, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 45 deg, command: "steer.rates[1]"}
  - {type: cmg, name: c3, momentum: 100 N m s, gimbal_axis: [0, -1, 0], spin_ref: [1, 0, 0], initial_angle: 135 deg, command: "steer.rates[2]"}
  - {type: cmg, name: c4, momentum: 100 N m s, gimbal_axis: [0, -1, 0], spin_ref: [1, 0, 0], initial_angle: -135 deg, command: "steer.rates[3]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.1 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [1, 0, 0], angle: 30 deg, start: 10 s, max_rate: 1 deg/s, max_acceleration: 0.05 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [c1, c2, c3, c4], law: two_pair, delta_selector: rhombus_area, tau: 2 s, torque: pd.torque_B, angles: truth.cmg_angles}
