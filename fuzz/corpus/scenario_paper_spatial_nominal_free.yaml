# As spatial_nominal, without orbit and gravity: the spatial model then reproduces the
# planar nominal program (an independent check of the 3-D equations against part 1).
name: spatial_nominal_free
kind: tether_spatial
description: "spatial_nominal with gravity off (free system)"
integrator: {method: imex-dop853, rtol: 1.0e-8, atol: 1.0e-9}
run: {t_final: 2500 s, output_interval: 1 s}
hub: {mass: 200 kg, radius: 2 m, inertia: {value: [320, 320, 320], unit: kg m^2}, k_theta: -100 kg m^2/s}
satellites: {count: 3, model: point}
separation: {omega0: {value: [0, 0, 0.1], unit: rad/s}}
orbit: {enabled: false}
