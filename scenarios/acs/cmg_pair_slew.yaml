# The scissored pair (book §5.5.1, §5.7.1; book_ch1 §2.8): two gyrodynes (G = 100 N m s, 12 deg/s) with
# parallel gimbals along body z, at beta = (45, -45) deg: a bias momentum of sqrt2 G along +x, and
# D = sin(beta1 - beta2) = 1, the pair's best-conditioned state (at beta = (90, -90) the momenta cancel
# but D = 0: Cramer's rule (5.6) has no solution there, the pair's singular state). A rest-to-rest slew
# of 20 deg about body x (the book's trapezoidal profile, §4.7) is tracked by the quaternion PD with
# w x h_cmg fed forward, and the pair is steered by (5.6) with the body rate w_z in its gyroscopic
# terms: the gimbals scissor symmetrically (beta1 + beta2 = 0 throughout), h_cmg stays along +x and
# falls by J_x w = 87 N m s at the coast, D stays above 0.5. The pair makes no torque along z (its
# momentum and rates lie in the x-y plane); nothing asks for one here. Runs in well under a second.
name: cmg_pair_slew
description: 20 deg slew about x with the scissored CMG pair, Cramer's-rule steering (5.6)
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 200 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 3000 kg, moments_of_inertia: [5000, 6000, 7000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: g1, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 45 deg, command: "steer.rates[0]"}
  - {type: cmg, name: g2, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: -45 deg, command: "steer.rates[1]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.1 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [1, 0, 0], angle: 20 deg, start: 10 s, max_rate: 1 deg/s, max_acceleration: 0.05 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [g1, g2], law: pair, torque: pd.torque_B, angles: truth.cmg_angles, rate: truth.w_B}
