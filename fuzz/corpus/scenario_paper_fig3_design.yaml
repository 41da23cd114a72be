# The paper's parametric problem solved by `kosmodyn design`: Table 1 with t1 and k_v both off
# by +20 % and free; find a program that brings the tethers to 1000 m within 1 cm at the end of
# braking, with a residual speed no larger than Table 1's (0.0758 m/s, the aligned closed form),
# every constraint met and omega_end = 0.1 1/s. `kosmodyn run` on it runs the perturbed program.
name: fig3_design
description: "Table 1 with t1, k_v +20 %: design t1 and k_v for l(t2) = 1000 m +- 1 cm"
kind: tether_planar
integrator:
  method: dopri5
  rtol: 1e-10
  atol: 1e-10
run:
  t_final: 20000 s     # the horizon within which t_end must occur
  output_interval: 0.5 s
stop_at_t_end: true
model:
  satellites: 3
  hub_inertia: 320 kg m^2
  hub_radius: 2 m
  satellite_mass: 20 kg
program:
  thrust: 2 N
  thrust_angle: 60 deg
  t1: 240 s                # 1.2 x 200 s
  t2: 600 s
  brake_gain: 0.2424 kg/s  # 1.2 x 0.202 kg/s
  hub_gain: -100 N m s/rad
  omega_end: 0.1 rad/s
initial:
  length: 0.2 m
  separation_speed: 0.1 m/s
  spin_rate: 0.1 rad/s
targets:
  length: 1000 m
  length_tolerance: 0.01 m
  residual_speed_bound: 0.0758 m/s
  tension_min: 0.2 N
  spin_tolerance: 1e-6 rad/s
design:
  free:
    - parameter: t1
      lower: 100 s
      upper: 550 s
    - parameter: k_v
      lower: 0.05 kg/s
      upper: 1 kg/s
  minimize_residual_speed: true
