# Deployer law (16) exactly as printed (no feed-forward), reels held after t2, from the default
# start (each tether in equilibrium with its reel, 0.0139 N): it forms, the length ahead of the
# program by about T / K_l (10.7 m at t1, 1.4-2.2 m at t2); compare the tracking with the default
# feed-forward form (0.47 m). From the preloaded start it stick-slips: spatial_literal_preloaded.yaml
# (issue 18 §1; docs/tether_spatial.md).
name: spatial_literal_law
kind: tether_spatial
description: "spatial_nominal with the literal brake law (16)"
integrator: {method: dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
satellites: {count: 3, model: point}
deployer: {law: literal, hold_after_t2: true}
separation: {omega0: {value: [0, 0, 0.1], unit: rad/s}}
