# Spatial model, no disturbances, point-mass satellites (paper §7, the case "closest to the
# nominal motion"). The tether lengths must track the nominal program and the triangle must
# stay symmetric (docs/validation.md states how closely).
name: spatial_nominal
kind: tether_spatial
description: "Paper Tables 1-2, no disturbances, point-mass satellites, 500 km circular orbit"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 320], unit: kg m^2}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: point, mass: 20 kg, stiffness: 7070 N, reel_inertia: 0.2 kg, thrust: 2 N, thrust_angle: 60 deg}
deployer: {law: feedforward, K_l: 0.2 kg/s^2, K_v: 7.8 kg/s, hold_after_t2: true}
nominal: {brake_gain: 0.202 kg/s, spin_rate0: 0.1 rad/s, spin_rate_end: 0.1 rad/s, separation_speed: 0.1 m/s, l0: 0.01 m, t1: 200 s, t2: 600 s}
separation: {omega0: {value: [0, 0, 0.1], unit: rad/s}}
orbit: {altitude: 500 km}
