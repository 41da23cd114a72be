# The book's Example 3.1 (§3.3, digest book_ch3_4 V1) by simulation: J = 1e5 kg m^2, I = 100 s,
# L = 1 m, one pulse changes the rate by dphi' = 1e-4 rad/s, the switching lines at phi0 = 1e-3 rad.
# One thruster per torque sign at the arm L (the book's U_m = J / (g I L) counts one thruster,
# seed line 2909): P = 100 N for the minimum pulse dt = 0.1 s gives P L dt = J dphi' = 10 N m s.
# The relay sigma = phi + tau phi' with a small tau = 0.01 s (the lines tilt by tau a = 5e-7 rad,
# so the switch-off at the end of the pulse is clean) starts on the book's symmetric cycle: phi = 0,
# phi' = dphi'/2 = 5e-5 rad/s, the maximum-fuel-rate cycle of the example.
# The book: U_m "= 100 kg s" (exactly 102.04), m_max = U_m dphi'^2 / (4 phi0) = 0.25e-3 kg/s, 0.9 kg per
# hour, 21.6 kg per day (exactly 0.918 kg/h, 22.04 kg/day with U_m = 102.04; digest note 28). With the
# finite pulse the period is 2 (dt + 2 (phi0 - tau a) / a) = 80.16 s instead of 8 phi0 / dphi' = 80 s,
# so 0.91653 kg per hour (tests: JetRelay.ExampleThreeOneBySimulation):
#   kosmodyn phase-plane scenarios/acs/jet_example_3_1.yaml
name: jet_example_3_1
description: The book's Example 3.1, the two-sided single-pulse cycle of maximum fuel rate, by simulation
kind: spacecraft
integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}
run: {t_final: 2000 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 5000 kg, moments_of_inertia: [1e5, 1.2e5, 1.4e5]}
attitude: {reference: inertial, angles: [0, 0, 0], rate: [5e-5 rad/s, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 1 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 100 kg}
  - {type: thruster, name: jet_p, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: positive}
  - {type: thruster, name: jet_n, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 100 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: negative}
flight_software:
  - {type: relay, name: relay, axis: x, k1: 1, k2: 0.01 s, sigma_on: 1e-3, sigma_off: 1e-3, min_on: 0.1 s, torque: 100 N m}
