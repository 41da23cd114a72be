# Book §2.8.4: which disturbance torque dominates at 850 km. Expected: gravity gradient (solar pressure above aerodynamic).
# The reference spacecraft (also in tests/disturbances/test_regimes_2_8_4.cpp): a 2 m cube bus
# whose centre of mass is 0.1, 0.2, 0.2 m off its centre, a 6 m^2 two-sided solar panel 1.5 m
# out along +z, I = diag(6000, 2000, 6500) kg m^2 (gravity-gradient stable in the book's axes),
# residual dipole 0.5 A m^2; held 2 deg in pitch off the book's orbital frame (ideal
# stabilisation: the torques are what the attitude controller must reject) for one orbit.
# summary.json results.disturbance_breakdown lists max/mean/RMS of each torque and the
# dominant one.
name: disturbance_breakdown_850km
description: Disturbance torque breakdown along one orbit at 850 km (book §2.8.4)
kind: orbit_attitude
integrator: {method: dop853, rtol: 1e-10, atol: 1e-10}
run: {t_final: 6200 s, output_interval: 10 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 850 km
  inclination: 98 deg
  raan: 0.5 rad
  j2: true
spacecraft:
  mass: 1500 kg
  moments_of_inertia: [6000, 2000, 6500]
  centre_of_mass: [0.1 m, 0.2 m, 0.2 m]
  box: {edges: [2 m, 2 m, 2 m], specular_reflectivity: 0.1}
  plates:
    - {name: panel+y, normal: [0, 1, 0], area: 6 m^2, centre: [0, 0, 1.5 m], specular_reflectivity: 0.1}
    - {name: panel-y, normal: [0, -1, 0], area: 6 m^2, centre: [0, 0, 1.5 m], specular_reflectivity: 0.1}
  residual_dipole: [0.5, 0, 0]
attitude:
  mode: held
  reference: orbital_book_a
  angles: [0 deg, 0 deg, 2 deg]
environment:
  sun: low_precision
  eclipse: conical
  atmosphere: {scale: 1.0, corotating: true}
  field: {model: tilted_dipole}
disturbances:
  gravity_gradient: true
  aerodynamic: true
  solar_pressure: true
  magnetic: true
