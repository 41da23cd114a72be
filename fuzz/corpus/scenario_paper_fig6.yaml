# Paper Fig. 6: as Fig. 5 with rigid satellites (J = 0.32 kg m^2, r_k = 0.2 m) and rate
# damping (25) K_omega = -0.1 kg m^2/s. Expected: formation succeeds, alpha_1 decays to ~0.
name: fig6
kind: tether_spatial
description: "Paper Fig. 6 (rigid satellites with rate damping)"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 352], unit: kg m^2}, cm_offset: {value: [0.2, 0, 0], unit: m}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: rigid, mass: 20 kg, inertia: {value: [0.32, 0.32, 0.32], unit: kg m^2}, size: 0.2 m, rate_damping: -0.1 kg m^2/s}
separation: {omega0: {value: [0.05, -0.05, 0.1], unit: rad/s}}
orbit: {altitude: 500 km}
