# Monte Carlo around Fig. 5: dispersed separation rates, springs, hub asymmetry, thrusters
# and deployer gains (docs/montecarlo.md). Run: kosmodyn montecarlo scenarios/paper/fig5_montecarlo.yaml --runs 100
name: fig5_montecarlo
kind: tether_spatial
description: "Fig. 5 with dispersions"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 5 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 352], unit: kg m^2}, cm_offset: {value: [0.2, 0, 0], unit: m}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: point}
separation: {omega0: {value: [0.05, -0.05, 0.1], unit: rad/s}}
orbit: {altitude: 500 km}
montecarlo:
  runs: 100
  seed: 20220128
  dispersions:
    - {parameter: separation.omega0, distribution: normal, sigma: {value: [0.01, 0.01, 0.005], unit: rad/s}}
    - {parameter: separation.speed, distribution: truncated_normal, mode: scale, sigma: 0.1, low: 0.7, high: 1.3, per_satellite: true}
    - {parameter: separation.velocity_error, distribution: normal, sigma: 0.005 m/s, per_satellite: true}
    - {parameter: hub.cm_offset, distribution: uniform, low: {value: [-0.05, -0.05, -0.02], unit: m}, high: {value: [0.05, 0.05, 0.02], unit: m}}
    - {parameter: hub.inertia, distribution: normal, mode: scale, sigma: [0.02, 0.02, 0.02]}
    - {parameter: satellites.thrust, distribution: normal, mode: scale, sigma: 0.03, per_satellite: true}
    - {parameter: satellites.thrust_angle, distribution: normal, sigma: 1 deg, per_satellite: true}
    - {parameter: deployer.K_v, distribution: uniform, mode: scale, low: 0.9, high: 1.1}
