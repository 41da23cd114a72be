# A time-optimal jet slew that does not start at rest (book §3.5, digest F8): the body turns at
# 0.2 deg/s about x when a 20 deg target is commanded; the switching-curve law fires the jets
# with -sign(s), s = (phi - phi_n) + phi'|phi'|/(2 eps), eps = M/J = 1 N m / 1000 kg m^2, so the
# trajectory accelerates to the parabola through the target and brakes along it (one switching).
# The closed form (control/jet_slew.hpp) gives the time to the target, T = (-phi' + 2 sqrt(eps
# |x| + phi'^2/2)) / eps = 34.20 s from x = -20 deg, switching once at 15.4 s; the law is sampled at 20 Hz and stops
# inside its dead band (0.05 deg, 0.005 deg/s), then holds there with occasional pulse pairs.
name: jet_time_optimal_slew
description: Time-optimal (switching-curve) jet slew of 20 deg from a moving start (book §3.5, F8)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 400 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1200, 1400]}
attitude: {reference: inertial, angles: [0, 0, 0], rate: [0.2 deg/s, 0, 0]}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.05 s}
actuators:
  - {type: propellant_tank, name: tank, propellant: 10 kg}
  - {type: thruster, name: jet_p, position: [0, 1 m, 0], direction: [0, 0, 1], thrust: 1 N, isp: 220 s, tank: tank,
     command: slew.state, fire_when: positive}
  - {type: thruster, name: jet_n, position: [0, 1 m, 0], direction: [0, 0, -1], thrust: 1 N, isp: 220 s, tank: tank,
     command: slew.state, fire_when: negative}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: switching_curve, name: slew, axis: x, torque: 1 N m, target: 20 deg, angle_deadband: 0.05 deg,
     rate_deadband: 0.005 deg/s, attitude: truth.q_BI, rate: truth.w_B}
