# Two double-gimbal CMGs (G = 50 N m s each, 12 deg/s on both gimbals; issue 15, G29) with their outer
# gimbals along body z slew a 1000 kg m^2 body 60 deg about z. The units start unequal: the inner angles
# -40 and +20 deg with rotor references +x and -x, so the CMGs hold 50 N m s, 49.2 of it along +z. The slew
# needs J_z w = 87 N m s at its 5 deg/s coast, so h_cmg,z must go to -38 N m s: both rotors tip toward -z,
# h_z = -G (sin i1 + sin i2) with i the inner angle, close to the cluster's limit. The pseudo-inverse over
# the stacked 3 x 4 Jacobian (control/dgcmg_steering.hpp) steers both gimbals of both units. The lock guard
# keeps every |inner angle| inside inner_limit = 70 deg over each held period (the hard limit; flag
# steer.lock_limited), and its null motion (inner_gain) pulls the inner angles toward 0 without torque.
# Measured: the largest |inner angle| is 69.06 deg, the lock measure steer.lock_measure = min |cos inner|
# stays >= 0.356, and the body ends on target. With the guard off (inner_limit: 0 deg, inner_gain: 0 1/s)
# a unit runs through the lock at 90 deg, where its rotor lies along its outer axis and it loses a degree
# of freedom: the lock measure falls to 6.5e-4 and the inner angles wind past -90 deg.
# Tested: DgcmgAssembly.SlewScenarioKeepsTheInnerAnglesInsideTheLimit, DgcmgAssembly.SteeringConservesBodyAndCmgMomentum.
# Runs in under a second.
name: dgcmg_slew
description: 60 deg slew about z with two double-gimbal CMGs, pseudo-inverse steering with the inner-gimbal lock guard
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 120 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1000, 1000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: d1, momentum: 50 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: "steer.rates[0]",
     inner_gimbal: {axis: [0, 1, 0], initial_angle: -40 deg, command: "steer.inner_rates[0]"}}
  - {type: cmg, name: d2, momentum: 50 N m s, gimbal_axis: [0, 0, 1], spin_ref: [-1, 0, 0], command: "steer.rates[1]",
     inner_gimbal: {axis: [0, 1, 0], initial_angle: 20 deg, command: "steer.inner_rates[1]"}}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.3 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [0, 0, 1], angle: 60 deg, start: 5 s, max_rate: 5 deg/s, max_acceleration: 0.5 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [d1, d2], law: pseudo_inverse, inner_limit: 70 deg, inner_gain: 0.5 1/s,
     torque: pd.torque_B, angles: truth.cmg_angles, inner_angles: truth.cmg_inner_angles}
