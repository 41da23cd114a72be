# A rest-to-rest slew by jets, book §3.5, Example 3.2 (digest book_ch3_4 §1.6, V2): J = 1e5 kg m^2,
# coast rate omega_n = 1 deg/s, one thruster per sign at the arm L = 1 m, I = 100 s (the book's
# g = 9.8). With P = 100 N the spin-up and the braking each last t1 = J omega_n / (P L) = 17.453 s;
# the pulses are on_time commands (valve closings located as events), braking at 100 s. Fuel per
# slew m = 2 U_m omega_n = 3.562 kg (the book: 3.56 kg); slew angle omega_n * 100 s = 100 deg.
name: jet_slew
description: Rest-to-rest jet slew of 100 deg at 1 deg/s, Example 3.2 (book §3.5)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}
run: {t_final: 150 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 5000 kg, moments_of_inertia: [1e5, 1e5, 1e5]}
attitude: {reference: inertial, angles: [0, 0, 0], rate: [0, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 50 kg}
  - {type: thruster, name: spin_up, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: spin_up_cmd.value, command_kind: on_time}
  - {type: thruster, name: brake, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: brake_cmd.value, command_kind: on_time}
flight_software:
  # one pulse each of t1 = J omega_n / (P L) = 1e5 * (pi/180) / 100 s
  - {type: command_profile, name: spin_up_cmd, unit: s, initial: 17.453292519943, final: 0, step_time: 0.1 s}
  - {type: command_profile, name: brake_cmd, unit: s, initial: 0, final: 17.453292519943, step_time: 100 s,
     step_times: [100.1 s], step_values: [0]}
