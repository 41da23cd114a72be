# The default scenario: a torque-free triaxial body spun about its intermediate principal axis
# with a small perturbation. Rotation about the axis of the middle moment is unstable
# (the "tennis racket" or Dzhanibekov effect): the body rate about that axis reverses sign
# again and again, every ~120 s here, while the energy and the inertial angular momentum stay
# constant. tests/cli checks the interval between flips against the analytic solution
# (Landau & Lifshitz, Mechanics §37: 2 K(k) / rate of the elliptic argument).
name: default
description: Torque-free triaxial body started near its intermediate axis (intermediate-axis flip)
kind: rigid_body

integrator:
  method: dop853
  rtol: 1e-12
  atol: 1e-14
run:
  t_final: 600 s
  output_interval: 0.5 s

body:
  principal_moments: [100 kg m^2, 150 kg m^2, 200 kg m^2]
initial_attitude:
  quaternion: [1, 0, 0, 0]
initial_rate: [0.01 rad/s, 0.2 rad/s, 0.01 rad/s]
