# Four variable-speed CMGs (VSCMG; rotor J_s = 0.1 kg m^2 at 1000 rad/s, h = 100 N m s each, 12 deg/s) in
# the 54.74 deg pyramid slew a 10 000 kg m^2 body 60 deg about x. From beta = 0 (H = 0) the momentum the slew
# needs (262 N m s at the 1.5 deg/s coast) builds along -x, the pyramid's trap: along x the plain CMG
# pseudo-inverse runs into an internal singularity and stops when it is commanded open loop
# (GeneralSteering.PyramidSlewAlongXThePseudoInverseStopsAtAnInternalSingularityTheSrInversePasses,
# VscmgSteering.PyramidSlewCrossesTheSingularityThatStopsThePseudoInverse). The velocity steering law (law: vscmg;
# Schaub & Junkins' weighted minimum norm, the form Basilisk's vscmgVelocitySteering uses) solves for the
# gimbal rates and the rotor accelerations together, with the wheel weight W_s = wheel_weight exp(-mu delta)
# growing as the singularity measure delta = det(D D^T)/h^6 falls; the rotors take the law's wheel_accels
# through their acceleration_command. Measured: in this closed loop the path passes the singular set at
# delta = 1.2e-5 (t = 62.5 s, |h_x| = 153 N m s, on the way back), W_s reaches 1.9998 there, and the body ends
# on target. The wheel torque needed there is small (the rotor speeds change by less than 1e-3 rad/s): the PD's
# small corrections keep this path just off the exact singular state, and law: pseudo_inverse gets through it
# too here; the open-loop tests above are the case where only the VSCMG passes. Plot steer.determinant
# (delta), steer.wheel_weight, c1..c4.rotor_speed and the gimbal angles.
# Tested: VscmgAssembly.SingularityScenarioFollowsTheSlewAndConservesMomentum. Runs in under a second.
name: vscmg_singularity
description: 60 deg slew about x with four VSCMGs in the pyramid, velocity steering through the internal singularity
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.05 s}
run: {t_final: 200 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 5000 kg, moments_of_inertia: [10000, 10000, 10000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: c1, gimbal_axis: [0.57735026918962576, 0.57735026918962576, 0.57735026918962576], spin_ref: [-0.70710678118654752, 0.70710678118654752, 0], command: "steer.rates[0]",
     rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: "steer.wheel_accels[0]"}}
  - {type: cmg, name: c2, gimbal_axis: [-0.57735026918962576, 0.57735026918962576, 0.57735026918962576], spin_ref: [-0.70710678118654752, -0.70710678118654752, 0], command: "steer.rates[1]",
     rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: "steer.wheel_accels[1]"}}
  - {type: cmg, name: c3, gimbal_axis: [-0.57735026918962576, -0.57735026918962576, 0.57735026918962576], spin_ref: [0.70710678118654752, -0.70710678118654752, 0], command: "steer.rates[2]",
     rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: "steer.wheel_accels[2]"}}
  - {type: cmg, name: c4, gimbal_axis: [0.57735026918962576, -0.57735026918962576, 0.57735026918962576], spin_ref: [0.70710678118654752, 0.70710678118654752, 0], command: "steer.rates[3]",
     rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: "steer.wheel_accels[3]"}}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.1 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [1, 0, 0], angle: 60 deg, start: 10 s, max_rate: 1.5 deg/s, max_acceleration: 0.05 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [c1, c2, c3, c4], law: vscmg, wheel_weight: 2, mu: 10,
     torque: pd.torque_B, angles: truth.cmg_angles, rotor_speeds: truth.cmg_rotor_speeds}
