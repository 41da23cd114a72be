# A body at rest, a full inertia tensor with products of inertia, and a constant 0.1 N m
# torque about body x. Not torque-free, so summary.json has no invariant audit.
name: constant_torque
description: Spin-up of a body with products of inertia under a constant body torque
kind: rigid_body
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
run: {t_final: 20 min, output_interval: 1 s}
body:
  name: sat
  inertia:
    value: [[120, -5, 2], [-5, 180, -3], [2, -3, 210]]
    unit: kg m^2
  attitude_state: dcm
initial_attitude:
  angles: [30 deg, -10 deg, 5 deg]
  sequence: 3-2-1
torque:
  body: [0.1 N m, 0, 0]
renormalize_period: 10 s
