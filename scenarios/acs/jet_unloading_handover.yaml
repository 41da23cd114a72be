# Closed-loop jet unloading with the axis HANDED to the jet attitude loop, book §6.1 Fig. 6.3
# (digest book_ch6_8 §2.2, feature F18). Three wheels on the body axes hold the attitude through a
# quaternion PD against constant torques M_b = 2 mN m about x and -1 mN m about z. When |H_i| of a
# wheel passes H_p = 2 N m s, jet_unloading (closed_loop) latches s_i = sign H_i; on that axis
#   * the axis_select `hand` gives the wheel the brake +M_brake s_i (10 mN m) instead of the PD's
#     command, so the wheel's momentum falls at exactly M_brake;
#   * the jet relay of the axis (enable: unload.state[i]) is armed and holds the attitude against
#     the brake and M_b: a one-sided limit cycle on its right (x) or left (z) line, inside
#     phi0 = sigma_on/k1 = 2 mrad plus the pulse's overshoot (docs/phase_plane.md);
# until |H_i| <= H_0 = 0.5 N m s, when the axis goes back to the PD and the relay is idle again.
# The jets take M_b too, so the unloading time is (H_p - H_0)/M_brake = 150 s whatever M_b (not the
# open-loop (H_p - H_0)/(M_p - M_b)). x hands over at about 100 s and 1000 s, z at about 500 s.
# The torques are given in inertial axes (the body is held at the inertial frame) so the momentum
# budget closes exactly. Tests: JetHandover.* (tests/acs/test_jet_handover.cpp).
name: jet_unloading_handover
description: Closed-loop jet unloading, the axis handed to the jet relay while the wheel brakes (book §6.1, Fig. 6.3)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}
run: {t_final: 1300 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rwx, axis: [1, 0, 0], inertia: 0.02, initial_speed: 90 rad/s, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.02, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.02, initial_speed: -75 rad/s, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: constant_torque, name: disturbance, torque_I: [2e-3 N m, 0, -1e-3 N m]}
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
  - {type: axis_select, name: hand, primary: pd.torque_B, secondary: unload.wheel_torque_B, select: unload.state}
  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: hand.value}
  # the jet attitude loop, one relay per axis (book A1), armed only while its axis is handed over
  - {type: relay, name: rx, axis: x, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[0]"}
  - {type: relay, name: ry, axis: y, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[1]"}
  - {type: relay, name: rz, axis: z, k1: 1, k2: 2 s, sigma_on: 2e-3, sigma_off: 2e-3, min_on: 0.2 s, torque: 0.05 N m, enable: "unload.state[2]"}
