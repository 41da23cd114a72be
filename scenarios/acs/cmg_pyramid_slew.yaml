# Four CMGs (G = 100 N m s, 12 deg/s) in the 54.74 deg pyramid (book §5.1, digest book_ch5 §1.1: the
# octahedron) slew a 10 000 kg m^2 body 40 deg about the body axis (1, 1, 0)/sqrt2 with the book's
# trapezoidal profile (§4.7), the quaternion PD tracking it with w x h_cmg fed forward, and the
# singularity-robust inverse with dither steering the gimbals. That axis is the pyramid's classic trap:
# from beta = 0 the pseudo-inverse runs into the internal elliptic singularity at |h| = 1.15 G along it
# (Wie's pyramid example) and stays there, asking for rates hundreds of times the limit; the SR inverse
# (k0 = 0.01, mu = 10) passes through it (det(A A^T) = steer.gram_determinant falls to 3e-8, |h| goes on
# to 2 G), every gimbal rate inside 12 deg/s, and the body reaches its target. Compare: law: pseudo_inverse
# (tested: CmgAssembly.PyramidSrSlewPassesTheSingularity). Runs in well under a second.
name: cmg_pyramid_slew
description: 40 deg slew about (1, 1, 0) with four CMGs in the 54.74 deg pyramid, SR-inverse steering past a singularity
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 300 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 5000 kg, moments_of_inertia: [10000, 10000, 10000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: c1, momentum: 100 N m s, gimbal_axis: [0.57735026918962576, 0.57735026918962576, 0.57735026918962576], spin_ref: [-0.70710678118654752, 0.70710678118654752, 0], command: "steer.rates[0]"}
  - {type: cmg, name: c2, momentum: 100 N m s, gimbal_axis: [-0.57735026918962576, 0.57735026918962576, 0.57735026918962576], spin_ref: [-0.70710678118654752, -0.70710678118654752, 0], command: "steer.rates[1]"}
  - {type: cmg, name: c3, momentum: 100 N m s, gimbal_axis: [-0.57735026918962576, -0.57735026918962576, 0.57735026918962576], spin_ref: [0.70710678118654752, -0.70710678118654752, 0], command: "steer.rates[2]"}
  - {type: cmg, name: c4, momentum: 100 N m s, gimbal_axis: [0.57735026918962576, -0.57735026918962576, 0.57735026918962576], spin_ref: [0.70710678118654752, 0.70710678118654752, 0], command: "steer.rates[3]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.1 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [1, 1, 0], angle: 40 deg, start: 10 s, max_rate: 1.5 deg/s, max_acceleration: 0.05 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [c1, c2, c3, c4], law: sr_inverse, k0: 0.01, mu: 10, torque: pd.torque_B, angles: truth.cmg_angles}
