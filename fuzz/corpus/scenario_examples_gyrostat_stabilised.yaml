# The body of scenarios/default.yaml with a momentum wheel along its intermediate axis.
# The wheel's momentum (0.05 kg m^2 at 3000 rpm = 15.7 N m s, about half the body's own
# 30 N m s) makes the spin about the intermediate axis stable: no flip, a small nutation.
name: gyrostat_stabilised
description: Intermediate-axis spin stabilised by a constant-speed momentum wheel
kind: rigid_body
integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}
run: {t_final: 600 s, output_interval: 0.5 s}
body:
  principal_moments: {value: [100, 150, 200], unit: kg m^2}
initial_rate: [0.01 rad/s, 0.2 rad/s, 0.01 rad/s]
rotors:
  - name: wheel_y
    axis: [0, 1, 0]
    axial_inertia: 0.05 kg m^2
    speed: 3000 rpm
rotor_drive: constant_speed
