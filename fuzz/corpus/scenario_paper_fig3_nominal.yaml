# Paper Fig. 3 (a-g), nominal deployment of the triangular tethered constellation, planar model,
# with hub alignment control. All values are paper Table 1 unless said otherwise.
name: fig3_nominal
description: "Zabolotnov et al. 2022, Table 1 nominal program, k_theta = -100 (Fig. 3a-3g)"
kind: tether_planar
integrator:
  method: dopri5
  rtol: 1e-10
  atol: 1e-10
run:
  t_final: 2500 s          # t_end ~ 1713 s (paper: tau_3 = 170 -> 1700 s); 800 s of steady spin after it
  output_interval: 0.5 s
model:
  satellites: 3
  hub_inertia: 320 kg m^2  # = 2/5 m_c r^2, m_c = 200 kg (Table 1)
  hub_radius: 2 m
  satellite_mass: 20 kg
program:
  thrust: 2 N
  thrust_angle: 60 deg     # pi/3
  t1: 200 s                # tau_1 = 20 with omega0 = 0.1 1/s
  t2: 600 s                # tau_2 = 60
  brake_gain: 0.202 kg/s
  hub_gain: -100 N m s/rad # Table 1 writes kg m^2/s (per radian per second)
  omega_end: 0.1 rad/s
initial:
  # l(0) is not given by the paper (det A = 0 at l = 0). 0.2 m: the satellite sphere
  # (radius r_k = 0.2 m, Table 2) touching the hub at separation. With k_theta = -100 the
  # result depends weakly on it: l(t2) = 1000.08 m for 1 cm, 1000.30 m for 0.2 m
  # (docs/tether_planar.md).
  length: 0.2 m
  separation_speed: 0.1 m/s
  spin_rate: 0.1 rad/s
targets:
  length: 1000 m
  # The paper's example is "1 km tethers" with no stated tolerance; Table 1's program reaches
  # 1000.30 m here. `kosmodyn design` on fig3_design.yaml closes it to the centimetre.
  length_tolerance: 1 m
  residual_speed_bound: 0.08 m/s   # the brake law leaves 0.077 m/s at t2 (aligned closed form: 0.0758)
  tension_min: 0.2 N
  spin_tolerance: 1e-6 rad/s
