# tachometric_handover.yaml with the bumpless hand-back: `hold_mode: bumpless` on the x wheel loop
# (the book's tachometric loop, §4.5.3, M = -k (phi + S/T - R Omega)). While x is handed over to the
# jets the loop keeps S/T - R Omega instead of S: S = S_held + T R (Omega - Omega_at_hold), the
# integral re-referenced to the momentum the unloading takes out of the wheel (Delta Omega = -75
# rad/s, T R Delta Omega = -0.5 rad s). At the hand-back its torque is the torque at the hold plus
# -k (phi_release - phi_hold) = -0.036 N m instead of the freeze's -1.39 N m, and the largest |phi|
# after it is the relay's 1.9 mrad at the release instead of 40 mrad (docs/unloading.md, "Bumpless
# hand-back"). Tests: TachoBumpless.* (tests/acs/test_loop_handover.cpp, on tachometric_handover.yaml
# with this key added).
name: tachometric_bumpless
description: The tachometric hand-over of tachometric_handover.yaml with a bumpless hand-back (hold_mode bumpless; book §4.5.3, §6.1)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}
run: {t_final: 1300 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rwx, axis: [1, 0, 0], inertia: 0.02, max_speed: 6000 rpm, command: "handx.value[0]"}
  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.02, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.02, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: constant_torque, name: disturbance, torque_I: [2e-3 N m, 0, 0]}
  - {type: propellant_tank, name: tank, propellant: 5 kg}
  - {type: thruster_set, name: rcs, layout: fig3_1, thrust: 0.05 N, arms: [1 m, 1 m, 1 m], propellant: hydrazine, tank: tank,
     command_x: rx.state, command_y: ry.state, command_z: rz.state}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.3 1/s, damping: 0.7071067811865476,
     attitude: truth.q_BI, rate: truth.w_B}
  - {type: jet_unloading, name: unload, scheme: closed_loop, trigger: wheel_momentum, on_level: [2 N m s, 2 N m s, 2 N m s],
     off_level: [0.5 N m s, 0.5 N m s, 0.5 N m s], jet_torque: [0.05 N m, 0.05 N m, 0.05 N m],
     brake_torque: [0.01 N m, 0.01 N m, 0.01 N m], momentum: truth.h_wheels_B}
  # the wheel loop of x: the book's tachometric loop, S/T - R Omega held while x is handed over
  - {type: tachometric, name: tx, axis: x, wheel: rwx, triple_root: 0.3 1/s, attitude: truth.q_BI, wheel_speed: "truth.wheel_speed[0]",
     hold: "unload.state[0]", hold_mode: bumpless}
  - {type: axis_select, name: handx, primary: tx.torque_B, secondary: unload.wheel_torque_B, select: unload.state}
  - {type: axis_select, name: hand, primary: pd.torque_B, secondary: unload.wheel_torque_B, select: unload.state}
  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: hand.value}
  # the jet attitude loop, one relay per axis (book A1), armed only while its axis is handed over
  - {type: relay, name: rx, axis: x, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[0]"}
  - {type: relay, name: ry, axis: y, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[1]"}
  - {type: relay, name: rz, axis: z, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[2]"}
