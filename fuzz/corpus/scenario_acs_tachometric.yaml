# The book's tachometric loop (book §4.5.3, digest V5): the wheel speed replaces the rate gyro,
# M = -k (phi + (1/T) int phi dt - R Omega), tuned by the triple root v = 0.1 1/s on I = 100 kg m^2,
# I_M = 0.1 kg m^2 (k = 3 N m/rad, T = 30 s, R = 0.01 s). A constant disturbance of 1e-3 N m leaves
# the static error phi_st = T R M_B / I_M = 3.000e-3 rad while the wheel speed ramps.
name: tachometric
description: Tachometric feedback loop with a step disturbance (book §4.5.3, V5)
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 600 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.1, max_speed: 3000 rpm, command: tacho.torque}
  - {type: constant_torque, name: disturbance, torque_B: [1e-3, 0, 0]}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: tachometric, name: tacho, axis: x, wheel: rw, triple_root: 0.1 1/s, attitude: truth.q_BI,
     wheel_speed: "truth.wheel_speed[0]"}
