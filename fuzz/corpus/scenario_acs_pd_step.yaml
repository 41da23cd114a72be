# The book's linear wheel loop (book §4.5.1, digest V4): u = -k1 (phi - phi_n) - k2 phi' about x,
# gains from nu = 0.1 1/s and xi = sqrt2/2 on I_x = 100 kg m^2, a 1 deg step at t = 10 s. The
# response overshoots by exp(-pi) = 4.32 % and first reaches phi_n at t_n = 3 pi/(2 sqrt2 nu) = 33.3 s
# after the step. A 100 Hz loop keeps the sampled law close to the continuous one.
name: pd_step
description: Single-axis PD step response with a reaction wheel (book §4.5.1, V4)
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.01 s}
run: {t_final: 200 s, output_interval: 0.1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100.02, 120, 140]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.01 s}
actuators:
  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.02, max_torque: 0.5 N m, max_speed: 6000 rpm, command: pd.torque}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: axis_pd, name: pd, axis: x, natural_frequency: 0.1 1/s, damping: 0.7071067811865476, commanded_angle: 1 deg,
     step_time: 10 s, attitude: truth.q_BI, rate: truth.w_B}
