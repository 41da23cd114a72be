# Gravity-gradient pitch libration in a circular orbit (analytic truth, digest book_ch2 §6.3):
# in the book's axes (F_orb-A: x along track, y radial, z = -orbit normal) small pitch
# oscillations have Omega = omega0 sqrt(3 (I_x - I_y) / I_z). Book constants, 500 km, no J2:
# omega0 = 1.10875e-3 rad/s, Omega = 1.21458e-3 rad/s (period 5173.1 s). summary.json
# results.attitude_book_a.pitch_frequency_rad_s is measured from the pitch zero crossings.
name: pitch_libration
description: Pitch libration under gravity gradient, Omega = omega0 sqrt(3 (Ix - Iy) / Iz)
kind: orbit_attitude
integrator: {method: dop853, rtol: 1e-11, atol: 1e-11}
run: {t_final: 21800 s, output_interval: 5 s}
epoch: 2026-03-20T00:00:00Z
constants: book
orbit:
  altitude: 500 km
  inclination: 60 deg
  raan: 0.3 rad
  j2: false
spacecraft:
  mass: 500 kg
  moments_of_inertia: [1200, 800, 1000]
attitude:
  reference: orbital_book_a
  angles: [0 deg, 0 deg, 0.5 deg]
disturbances:
  gravity_gradient: true
