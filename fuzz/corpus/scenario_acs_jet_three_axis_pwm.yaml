# Three-axis attitude hold by jets with pulse-width modulation (issue 14; book §1.10 [E10.6] pulse
# mode, §3.5 end, F26): the 12 thrusters of Fig. 3.1 (jet_three_axis_hold.yaml) driven not by relays
# but by a quaternion PD whose torque is allocated over them (non-negative thrusts at minimum fuel
# with zero net force: pure couples, control/thruster_allocation.hpp) and turned into on-times every
# 0.5 s with the minimum impulse bit 0.5 N x 20 ms (shorter demands dropped and carried to the next
# period, so the mean impulse is kept). From the same 2 deg offset and 0.1 deg/s tip-off the PD
# settles in a few minutes and then holds against the gravity gradient with small pulses.
name: jet_three_axis_pwm
description: Twelve-thruster three-axis PD hold with minimum-fuel allocation and pulse-width modulation
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 3000 s, output_interval: 1 s}
orbit: {altitude: 500 km, inclination: 51.6 deg}
spacecraft: {mass: 800 kg, moments_of_inertia: [900, 1100, 700]}
attitude: {reference: inertial, angles: [2 deg, -2 deg, 2 deg], rate: [0.1 deg/s, -0.1 deg/s, 0.1 deg/s]}
disturbances: {gravity_gradient: true}
clock: {base_period: 0.5 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 20 kg}
  # A1: +x couple (y = +-L1/2 firing along +-z); A2: -x
  - {type: thruster, name: A1a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[0]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: A1b, position: [0, -1 m, 0], direction: [0, 0, -1], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[1]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: A2a, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[2]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: A2b, position: [0, -1 m, 0], direction: [0, 0, 1], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[3]", command_kind: on_time, min_on: 20 ms}
  # B1: +y couple (z = +-L2/2 firing along +-x); B2: -y
  - {type: thruster, name: B1a, position: [0, 0, 0.8 m], direction: [1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[4]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: B1b, position: [0, 0, -0.8 m], direction: [-1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[5]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: B2a, position: [0, 0, 0.8 m], direction: [-1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[6]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: B2b, position: [0, 0, -0.8 m], direction: [1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[7]", command_kind: on_time, min_on: 20 ms}
  # C1: +z couple (x = +-L3/2 firing along +-y); C2: -z
  - {type: thruster, name: C1a, position: [0.6 m, 0, 0], direction: [0, 1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[8]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: C1b, position: [-0.6 m, 0, 0], direction: [0, -1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[9]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: C2a, position: [0.6 m, 0, 0], direction: [0, -1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[10]", command_kind: on_time, min_on: 20 ms}
  - {type: thruster, name: C2b, position: [-0.6 m, 0, 0], direction: [0, 1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: "alloc.on_time[11]", command_kind: on_time, min_on: 20 ms}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.02, damping: 0.9, attitude: truth.q_BI, rate: truth.w_B}
  - {type: thruster_allocation, name: alloc, thrusters: [A1a, A1b, A2a, A2b, B1a, B1b, B2a, B2b, C1a, C1b, C2a, C2b], torque: pd.torque_B}
