# Paper Fig. 5: point-mass satellites, full spatial model with disturbances (paper §7):
# omega0 = (0.05, -0.05, 0.1) 1/s in hub axes, hub CM offset 0.1 r along x_c,
# dynamic asymmetry (J_zc - J_yc)/J_xc = 0.1 (taken as J_zc = 352 kg m^2, digest §10.10).
# Expected: the formation forms; alpha_c1 oscillates with bounded, nearly constant amplitude.
name: fig5
kind: tether_spatial
description: "Paper Fig. 5 (disturbed separation, point-mass satellites)"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 352], unit: kg m^2}, cm_offset: {value: [0.2, 0, 0], unit: m}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: point, mass: 20 kg, stiffness: 7070 N, reel_inertia: 0.2 kg, thrust: 2 N, thrust_angle: 60 deg}
deployer: {law: feedforward, K_l: 0.2 kg/s^2, K_v: 7.8 kg/s}
separation: {omega0: {value: [0.05, -0.05, 0.1], unit: rad/s}}
orbit: {altitude: 500 km}
