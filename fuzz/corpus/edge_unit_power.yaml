name: edge
kind: rigid_body
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
run: {t_final: 10 s, output_interval: 1 s}
body:
  name: sat
  inertia: {value: [[120, 0, 0], [0, 180, 0], [0, 0, 210]], unit: kg m^99999999999}
initial_attitude: {angles: [30 deg, -10 deg, 5 deg], sequence: 3-2-1}
torque: {body: [0.1 N m, 0, 0]}
