# Paper Fig. 3 (d-e): the nominal program WITHOUT hub attitude control (k_theta = 0). The paper:
# "the hub rate theta_dot oscillates about the tether rate theta_t_dot, and the tensions about
# the values obtained with k_theta != 0". Whether that happens depends strongly on the initial
# length l(0), which the paper does not give (docs/tether_planar.md, "The l(0) map"): below
# ~1.5 m the tethers wrap against the hub, between ~1.5 m and ~15 m the reel stalls and the
# tether falls short of 1 km; from ~17 m on the paper's picture appears. 20 m is chosen because
# there the Table 1 program reaches ~1 km (998 m) without stalls.
name: fig3_no_hub_control
description: "Zabolotnov et al. 2022, Table 1 program with k_theta = 0 (Fig. 3d-3e), l(0) = 20 m"
kind: tether_planar
integrator:
  method: dopri5
  rtol: 1e-10
  atol: 1e-10
run:
  t_final: 2500 s
  output_interval: 0.05 s   # the hub swings with a period of ~3.2 s at 1 km
model:
  satellites: 3
  hub_inertia: 320 kg m^2
  hub_radius: 2 m
  satellite_mass: 20 kg
program:
  thrust: 2 N
  thrust_angle: 60 deg
  t1: 200 s
  t2: 600 s
  brake_gain: 0.202 kg/s
  hub_gain: 0 N m s/rad     # no hub control
  omega_end: 0.1 rad/s
initial:
  length: 20 m
  separation_speed: 0.1 m/s
  spin_rate: 0.1 rad/s
targets:
  length: 1000 m
  length_tolerance: 5 m       # the Table 1 program is not redesigned for k_theta = 0: 998.0 m
  residual_speed_bound: 0.08 m/s
  tension_min: 0.2 N
  # t_end is when theta_t_dot reaches omega_end; the hub rate then differs by its oscillation
  # (about 0.006 1/s): the paper's picture, so the hub's check uses that amplitude.
  spin_tolerance: 0.01 rad/s
