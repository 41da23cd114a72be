# Paper §7: rigid satellites WITHOUT rate damping. The paper reports that the satellites'
# attitude relative to the tethers is unstable, phi is lost and the formation fails. Here: the
# roll about each tether left by the tilted omega_0 (0.05, 0.068, 0.018 1/s) is never damped, the
# body-fixed thrust turns about the tethers, the arc-1 spin-up is lost (0.0015 1/s at t1), the
# tensions vanish, the satellites tumble after t2 and tether 2 touches the hub at t = 908.7 s
# (901.1 s before the quaternion attitudes of issue 18 §5, 884.8 s before the reel-speed tolerance of issue 18 §5, 906.0 s before the missed-crossing fix of issue 18, 903.0 s from the preloaded start, issue 18 §1; a chaotic tumble: the time and the tether move with rounding-level changes; docs/tether_spatial.md,
# "fig6_no_damping: how it fails").
name: fig6_no_damping
kind: tether_spatial
description: "Fig. 6 data with K_omega = 0 (paper: unstable, formation fails)"
integrator: {method: dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 352], unit: kg m^2}, cm_offset: {value: [0.2, 0, 0], unit: m}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: rigid, mass: 20 kg, inertia: {value: [0.32, 0.32, 0.32], unit: kg m^2}, size: 0.2 m, rate_damping: 0 kg m^2/s}
separation: {omega0: {value: [0.05, -0.05, 0.1], unit: rad/s}}
# the program is planned with the design hub of Table 1 (J = 320 kg m^2); the disturbed hub above
# (J_zc = 352, cm offset) acts on the plant only: the deployers must not know it (issue 18 §2)
nominal: {hub_inertia: 320 kg m^2}
orbit: {altitude: 500 km}
