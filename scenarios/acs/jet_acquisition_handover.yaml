# A jet acquisition handed to the wheels (review of issue 16: the hand-over inputs on the control
# loops; docs/unloading.md). The body starts 0.05 rad off about x and turning away at 5 mrad/s, and
# the x wheel holds H_x = 2.2 N m s, above H_p = 2 N m s. At the first tick closed-loop
# jet_unloading latches s_x = +1: the axis_select `hand` gives the x wheel the brake
# M_brake = 10 mN m instead of the PD's command, and the switching_curve `cx` (book §3.5, the
# time-optimal law, control/jet_slew.hpp), whose `enable` is unload.state[0], takes the axis with
# the jets. The disturbance about x is -M_brake, so on the handed axis the body is free: the
# curve's closed forms hold exactly (sampled at 0.1 s): one -x pulse until the curve
# s = phi + phi'|phi'|/(2 eps) is met (t_s = (phi' + sqrt(eps phi + phi'^2/2))/eps = 22.24 s),
# one +x pulse braking along it into the dead band (t_n = 34.49 s). When |H_x| <= H_0 = 1.8 N m s
# (after (2.2 - 1.8)/M_brake = 40 s) the axis goes back to the quaternion PD, and the curve, which
# would still fight the PD's steady offset M_b/k_p if the PD were softer, cannot fire again.
# Tests: LoopHandover.* (tests/acs/test_loop_handover.cpp).
name: jet_acquisition_handover
description: Jet acquisition by the time-optimal switching curve, handed to the wheel PD (book §3.5, §6.1)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}
run: {t_final: 200 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude: {reference: inertial, angles: [0.05 rad, 0, 0], rate: [5e-3 rad/s, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rwx, axis: [1, 0, 0], inertia: 0.02, initial_speed: 110 rad/s, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.02, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.02, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: constant_torque, name: disturbance, torque_I: [-1e-2 N m, 0, 0]}
  - {type: propellant_tank, name: tank, propellant: 5 kg}
  - {type: thruster_set, name: rcs, layout: fig3_1, thrust: 0.05 N, arms: [1 m, 1 m, 1 m], propellant: hydrazine, tank: tank,
     command_x: cx.state}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.3 1/s, damping: 0.7071067811865476,
     attitude: truth.q_BI, rate: truth.w_B}
  - {type: jet_unloading, name: unload, scheme: closed_loop, trigger: wheel_momentum, on_level: [2 N m s, 2 N m s, 2 N m s],
     off_level: [1.8 N m s, 1.8 N m s, 1.8 N m s], jet_torque: [0.05 N m, 0.05 N m, 0.05 N m],
     brake_torque: [0.01 N m, 0.01 N m, 0.01 N m], momentum: truth.h_wheels_B}
  - {type: axis_select, name: hand, primary: pd.torque_B, secondary: unload.wheel_torque_B, select: unload.state}
  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: hand.value}
  # the jet loop of x: the time-optimal switching curve, armed only while x is handed over
  - {type: switching_curve, name: cx, axis: x, torque: 0.05 N m, angle_deadband: 2e-3, rate_deadband: 6e-5 rad/s,
     attitude: truth.q_BI, rate: truth.w_B, enable: "unload.state[0]"}
