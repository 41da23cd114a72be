# The VSCMG null motion (review after issue 15; docs/cmg.md "VSCMG null motion and failures"). The slew of
# vscmg_singularity.yaml (four VSCMGs, J_s = 0.1 kg m^2 at 1000 rad/s, in the 54.74 deg pyramid; 60 deg about x)
# with a constant wheel weight W_s = 3e4 (mu = 0) so that the wheel modes take a few per cent of the torque all the
# way (about W_s J_s^2 / (W_g (J_s Omega)^2 C^2) of it): the rotor speeds drift from 1000 rad/s during the slew
# and nothing in the plain law brings them back. null_gain: k adds the preferred accelerations
# Omega'_p = -k (Omega - speed_reference) projected by I - W Q^T (Q W Q^T)^-1 Q, which changes no body torque:
# after the slew the rotor speeds return to 1000 rad/s (the error decays at k (1 - 2 W_s / (2 W_s + W_g C^2 sum
# Omega^2 / 2)) = 0.92 k for the pyramid's range modes, exactly k for its null-space modes), the gimbals turning
# so that the cluster momentum stays what the body needs, and the attitude response is the one without null
# motion to the law's held-command error. Plot c1..c4.rotor_speed and pd.error_B.
# Tested: VscmgNullMotion.TheRotorSpeedsReturnAndTheAttitudeIsUnchanged. Runs in about a second.
name: vscmg_null_motion
description: 60 deg slew about x with four VSCMGs whose wheels take a share of the torque; the null motion brings the rotor speeds back
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.05 s}
run: {t_final: 300 s, output_interval: 0.5 s}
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
  - {type: cmg_steering, name: steer, cmgs: [c1, c2, c3, c4], law: vscmg, wheel_weight: 3e4, mu: 0, null_gain: 0.1 1/s, speed_reference: 1000 rad/s,
     torque: pd.torque_B, angles: truth.cmg_angles, rotor_speeds: truth.cmg_rotor_speeds}
