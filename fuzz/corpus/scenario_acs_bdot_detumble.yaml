# B-dot detumbling from tip-off rates (issue 16; docs/acs.md, "Magnetorquers and magnetic
# unloading"): a 10-15 kg m^2 small spacecraft released at a few deg/s on a polar orbit at
# 850 km, three 10 A m^2 coils on the body axes, a magnetometer sampled every second (5 nT noise)
# and the B-dot law P = -(k/|B|^2) dB/dt on the difference of successive samples, with the
# default gain k = 2 omega_orb (1 + sin i) J_min (Avanzini & Giulietti 2012). The coils saturate
# for the first orbit; the rotational energy falls orbit by orbit; the body ends up turning with
# the field, about twice the orbital rate about the orbit normal (the field's direction turns
# twice per orbit in inertial space on a polar orbit). Tested: tests/acs/test_magnetorquers.cpp.
name: bdot_detumble
description: B-dot detumbling of a small spacecraft from 3-4 deg/s tip-off rates with 10 A m^2 coils and a magnetometer
kind: spacecraft
integrator: {method: rk4, fixed_step: 1 s}
run: {t_final: 49000 s, output_interval: 30 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 850 km
  inclination: 90 deg
  j2: false
spacecraft:
  mass: 30 kg
  moments_of_inertia: [10, 12, 15]
attitude:
  reference: inertial
  angles: [0, 0, 0]
  rate: [3 deg/s, -3.5 deg/s, 2.5 deg/s]
disturbances:
  gravity_gradient: false
clock: {base_period: 1 s}
energy_accounting: false
seed: 16
actuators:
  - {type: magnetorquer, name: mtq, max_dipole: 3 A m^2, max_power: 1 W, command: bdot.dipole_B}
sensors:
  - {type: truth, name: truth}
  - {type: magnetometer, name: mag, noise: 5 nT}
flight_software:
  - {type: bdot, name: bdot, field: mag.B_B}
