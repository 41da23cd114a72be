# The one-sided limit cycle under a constant disturbance, book §3.4 (digest book_ch3_4 §1.5, V3):
# the channel of jet_two_sided_cycle.yaml with M_B = 0.01 N m about x, above the onset threshold
# J dphi'^2 / (4 phi0) = 2.5e-3 N m. The thrusters fire on one switching line only (jet_n, against
# the disturbance); period T = 2 dphi' / eps_B = 20 s with eps_B = M_B / J = 1e-5 rad/s^2, mean fuel
# U_m eps_B = M_B / (g I L) = 1.0204e-5 kg/s whatever phi0 and the start, duty M_B / M = 1 %.
#   kosmodyn phase-plane scenarios/acs/jet_one_sided_cycle.yaml   (the prediction beside the run)
name: jet_one_sided_cycle
description: Jet relay channel about x under a constant disturbance, the one-sided limit cycle (book §3.4)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}
run: {t_final: 3000 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1200, 1400]}
attitude: {reference: inertial, angles: [0, 0, 0], rate: [0, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 1 s}
actuators:
  - {type: constant_torque, name: disturbance, torque_B: [0.01 N m, 0, 0]}
  - {type: propellant_tank, name: tank, propellant: 10 kg}
  - {type: thruster, name: jet_p, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: positive}
  - {type: thruster, name: jet_n, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: negative}
flight_software:
  - {type: relay, name: relay, axis: x, k1: 1, k2: 1 s, sigma_on: 1e-3, sigma_off: 1e-3, min_on: 0.1 s, torque: 1 N m}
