# Reaction-jet relay control, book §3.2-3.3 (digest book_ch3_4 §1.3-1.4, A1): one channel (x),
# the three-position relay sigma = k1 (phi + tau phi') with sigma_on = sigma_off = phi0 = 1e-3 rad,
# tau = 1 s, minimum pulse dt = 0.1 s, driving one thruster per torque sign at the arm L = 1 m
# (the book's setup, seed line 2909): P = 1 N, M = P L = 1 N m, J = 1000 kg m^2, so one pulse
# changes the rate by dphi' = M dt / J = 1e-4 rad/s. From a 0.5 deg offset the motion damps,
# slides, and settles into a two-sided single-pulse limit cycle between the switching lines. The
# book's impulsive formulas give 8 phi0 / dphi' = 80 s for the symmetric cycle and U_m dphi'^2 /
# (4 phi0) = 2.55e-6 kg/s (U_m = J / (g I L) = 1.0204 kg s, I = 100 s, g = 9.8); with the finite
# pulse and the tilted lines (docs/phase_plane.md) the symmetric cycle lasts 76.2 s, and the run
# settles on an asymmetric one (coast rates 5.72e-5 and 4.28e-5 rad/s) of 77.815 s and
# 2.6226e-6 kg/s, which the finite-pulse formula at that coast rate predicts to 4e-8:
#   kosmodyn phase-plane scenarios/acs/jet_two_sided_cycle.yaml
name: jet_two_sided_cycle
description: Jet relay channel about x settling into the two-sided single-pulse limit cycle (book §3.3)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-11, atol: 1e-13}
run: {t_final: 4000 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1200, 1400]}
attitude: {reference: inertial, angles: [0.5 deg, 0, 0], rate: [0.005 deg/s, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 1 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 10 kg}
  - {type: thruster, name: jet_p, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: positive}
  - {type: thruster, name: jet_n, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 1 N, isp: 100 s, isp_gravity: 9.8,
     tank: tank, command: relay.state, fire_when: negative}
flight_software:
  - {type: relay, name: relay, axis: x, k1: 1, k2: 1 s, sigma_on: 1e-3, sigma_off: 1e-3, min_on: 0.1 s, torque: 1 N m}
