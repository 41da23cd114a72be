# The scissored pair of cmg_pair_slew.yaml (two gyrodynes, G = 100 N m s, gimbals along body z, Cramer's
# rule (5.6)) with the rotors on compliant suspensions (issue 15, G17/G18; docs/cmg.md "Rotor suspension"):
#  * g1 on an elastic suspension (book §5.4.2, Fig. 5.18): transverse inertia I3 = 0.5 kg m^2, angular
#    stiffness C1 = 5000 N m/rad, a damper of 5 N m s/rad. rho1 = (C1/I3)^(1/2) = 100 1/s (book §5.5.2's
#    rho1), nu = G/I3 = 200 1/s, n = 2: by (5.1) the precession mode is at rho1 w*1 = 41.42 1/s and the
#    nutation at rho1 w*2 = 241.42 1/s (digest V3). Its precession torque G beta' h x g is carried by the
#    spring: alpha2 -> G beta'/C1 (6e-4 rad at the slew's 0.03 rad/s). A ten times softer, lightly damped
#    spring (C1 = 500, D = 1) makes the attitude loop unstable here: the precession mode at C1/G = 5 1/s,
#    damping ratio 0.01, has a resonant gain G^2/(C1 D) that with the PD's rate gain (900 N m s/rad) closes
#    a loop gain of about 3.6 through the body (docs/cmg.md "Rotor suspension").
#  * g2 on electromagnetic bearings (book §5.4.3, (5.2) as corrected in digest §6 item 6): C = 1000 N m/rad,
#    g = C/G = 10 1/s (book §5.5.2), the PID regulator W = 1 + 1/(T0 s) + T s with T = 0.08 s, T0 = 0.6 s
#    (§5.5.2), and the feedforward G lambda, so with its ideal rate loop only the body's own rate (w.h, w.s)
#    deflects the rotor.
# The report's attitude section plots both rotors' tilts (CMG rotor tilt, mrad). The slew is the pair's 20 deg
# about x; body + CMG momentum is conserved (no external torque) with the tilted rotors' momenta included.
name: cmg_rotor_suspension
description: 20 deg slew with the CMG pair, one rotor on an elastic suspension, one on EM bearings (G17/G18)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 150 s, output_interval: 0.1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 3000 kg, moments_of_inertia: [5000, 6000, 7000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - type: cmg
    name: g1
    momentum: 100 N m s
    gimbal_axis: [0, 0, 1]
    spin_ref: [1, 0, 0]
    initial_angle: 45 deg
    command: "steer.rates[0]"
    suspension: {model: elastic, transverse_inertia: 0.5 kg m^2, stiffness: 5000 N m/rad, damping: 5 N m s/rad}
  - type: cmg
    name: g2
    momentum: 100 N m s
    gimbal_axis: [0, 0, 1]
    spin_ref: [1, 0, 0]
    initial_angle: -45 deg
    command: "steer.rates[1]"
    suspension: {model: em_bearing, stiffness: 1000 N m/rad, derivative_time: 0.08 s, integral_time: 0.6 s}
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
