# Law (16) as printed and the paper's brake-only rule with no hold after t2: under the
# spin-up tension of arc 3 the reels pay out (digest §10.6).
name: spatial_literal_no_hold
kind: tether_spatial
description: "literal law (16), reels not held after t2"
integrator: {method: dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
satellites: {count: 3, model: point}
deployer: {law: literal, hold_after_t2: false}
separation: {omega0: {value: [0, 0, 0.1], unit: rad/s}}
