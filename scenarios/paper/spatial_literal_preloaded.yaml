# Deployer law (16) as printed from the preloaded start (the tether stretched to the program's 0.42 N,
# the reel at the opening rate): the reel is 2 m/s^2 out of equilibrium and stick-slips (issue 18 §1;
# docs/tether_spatial.md, "Initial tether and reel state"). Kept to show the failure.
name: spatial_literal_preloaded
kind: tether_spatial
description: "spatial_literal_law from the preloaded start (0.42 N, reel at the opening rate): stick-slip"
integrator: {method: dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
satellites: {count: 3, model: point}
deployer: {law: literal, hold_after_t2: true, initial_state: preloaded}
separation: {omega0: {value: [0, 0, 0.1], unit: rad/s}}
