# Paper §7, last paragraph: without hub stabilisation (M_theta = 0, k_theta = 0) the spatial
# case with the Fig. 6 data is unstable. In this model it forms: the length-tracking deployers
# (16) keep paying out, and the hub librates as a centrifugal pendulum (period 3.50 s after
# t_end) with bounded, constant amplitude; max angle of a tether to the hub surface normal
# 0.607 rad. docs/tether_spatial.md "k_theta = 0 in the spatial model" (with the disturbance map,
# docs/derivations/ktheta0_disturbance_map.sh) says why and what was checked.
name: spatial_ktheta0
kind: tether_spatial
description: "Fig. 6 data with k_theta = 0 (paper: formation unstable)"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 352], unit: kg m^2}, cm_offset: {value: [0.2, 0, 0], unit: m}, k_theta: 0 kg m^2/s}
satellites: {count: 3, model: rigid, mass: 20 kg, inertia: {value: [0.32, 0.32, 0.32], unit: kg m^2}, size: 0.2 m, rate_damping: -0.1 kg m^2/s}
separation: {omega0: {value: [0.05, -0.05, 0.1], unit: rad/s}}
orbit: {altitude: 500 km}
