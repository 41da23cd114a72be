# Three-axis attitude hold by jets, book §3.1 Fig. 3.1 (digest book_ch3_4 §1.1): 12 thrusters in 6
# pure-couple pairs, A1/A2 about x (separation L1 = 2 m), B1/B2 about y (L2 = 1.6 m), C1/C2 about z
# (L3 = 1.2 m), P = 0.5 N each, hydrazine (I = 220 s). One relay per axis (book A1: k1 = 1,
# tau = 2 s, phi0 = 0.1 deg, minimum pulse 0.05 s) drives the two pairs of its axis; a couple
# puts no force on the orbit. Gravity gradient at 500 km acts on the offset body; from a tip-off
# of 0.1 deg/s per axis and a 2 deg offset the jets bring every axis into its +-0.1 deg band.
name: jet_three_axis_hold
description: Twelve-thruster (six-pair) three-axis relay hold, book Fig. 3.1
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 3000 s, output_interval: 1 s}
orbit: {altitude: 500 km, inclination: 51.6 deg}
spacecraft: {mass: 800 kg, moments_of_inertia: [900, 1100, 700]}
attitude: {reference: inertial, angles: [2 deg, -2 deg, 2 deg], rate: [0.1 deg/s, -0.1 deg/s, 0.1 deg/s]}
disturbances: {gravity_gradient: true}
clock: {base_period: 1 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 20 kg}
  # A1: +x couple (y = +-L1/2 firing along +-z); A2: -x
  - {type: thruster, name: A1a, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 0.5 N, isp: 220 s, tank: tank, command: rx.state, fire_when: positive}
  - {type: thruster, name: A1b, position: [0, -1 m, 0], direction: [0, 0, -1], thrust: 0.5 N, isp: 220 s, tank: tank, command: rx.state, fire_when: positive}
  - {type: thruster, name: A2a, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 0.5 N, isp: 220 s, tank: tank, command: rx.state, fire_when: negative}
  - {type: thruster, name: A2b, position: [0, -1 m, 0], direction: [0, 0, 1], thrust: 0.5 N, isp: 220 s, tank: tank, command: rx.state, fire_when: negative}
  # B1: +y couple (z = +-L2/2 firing along +-x); B2: -y
  - {type: thruster, name: B1a, position: [0, 0, 0.8 m], direction: [1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: ry.state, fire_when: positive}
  - {type: thruster, name: B1b, position: [0, 0, -0.8 m], direction: [-1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: ry.state, fire_when: positive}
  - {type: thruster, name: B2a, position: [0, 0, 0.8 m], direction: [-1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: ry.state, fire_when: negative}
  - {type: thruster, name: B2b, position: [0, 0, -0.8 m], direction: [1, 0, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: ry.state, fire_when: negative}
  # C1: +z couple (x = +-L3/2 firing along +-y); C2: -z
  - {type: thruster, name: C1a, position: [0.6 m, 0, 0], direction: [0, 1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: rz.state, fire_when: positive}
  - {type: thruster, name: C1b, position: [-0.6 m, 0, 0], direction: [0, -1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: rz.state, fire_when: positive}
  - {type: thruster, name: C2a, position: [0.6 m, 0, 0], direction: [0, -1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: rz.state, fire_when: negative}
  - {type: thruster, name: C2b, position: [-0.6 m, 0, 0], direction: [0, 1, 0], thrust: 0.5 N, isp: 220 s, tank: tank, command: rz.state, fire_when: negative}
flight_software:
  - {type: relay, name: rx, axis: x, k1: 1, k2: 2 s, sigma_on: 0.0017453, sigma_off: 0.0017453, min_on: 0.05 s, torque: 1 N m}
  - {type: relay, name: ry, axis: y, k1: 1, k2: 2 s, sigma_on: 0.0017453, sigma_off: 0.0017453, min_on: 0.05 s, torque: 0.8 N m}
  - {type: relay, name: rz, axis: z, k1: 1, k2: 2 s, sigma_on: 0.0017453, sigma_off: 0.0017453, min_on: 0.05 s, torque: 0.6 N m}
