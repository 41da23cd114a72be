# A day of wheel control with magnetic unloading (issue 16; docs/acs.md, "Magnetorquers and
# magnetic unloading"): the ADCS day's spacecraft (nadir hold about F_orb-A, 4-wheel pyramid,
# quaternion PD with gyroscopic compensation, gravity gradient) on its sun-synchronous orbit
# (500 km, 97.4 deg), with a constant body torque of 5e-5 N m about body z (a solar-pressure
# offset, say) that builds about 4.3 N m s of wheel momentum a day along the orbit normal. Three
# coils of the book's 100 A m^2 small-spacecraft torquer (§6.2.1) unload the wheels by the
# cross-product law P = c (H x B)/B^2 (book (6.3)-(6.5)), c = 1e-3 1/s, on the magnetometer's field,
# every second. The wheels' momentum stays bounded, near |M|/c = 0.05 N m s along the orbit normal
# (tests/acs/test_magnetorquers.cpp compares the same day without unloading, where it grows by
# M T = 4.3 N m s). 10 Hz PD and RK4 at 0.1 s as in adcs_day; the day runs in about a second.
name: magnetic_unloading_day
description: One day of nadir hold with a 4-wheel pyramid and magnetic unloading by the cross-product law on a sun-synchronous orbit
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 86400 s, output_interval: 30 s}
epoch: 2026-03-20T00:00:00Z
constants: modern
orbit:
  altitude: 500 km
  inclination: 97.4 deg
  j2: false
spacecraft:
  mass: 500 kg
  moments_of_inertia: [120, 100, 80]      # wheels counted as locked to the body
  products_of_inertia: [2, -1, 1.5]
attitude:
  reference: orbital_book_a
  angles: [5 deg, -3 deg, 4 deg]
  rate: [0.01 deg/s, -0.02 deg/s, 0.015 deg/s]
disturbances:
  gravity_gradient: true
clock: {base_period: 0.1 s}
energy_accounting: false
seed: 16
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [1, -1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[2]"}
  - {type: reaction_wheel, name: rw4, axis: [1, 1, -1], inertia: 0.02, max_torque: 0.1 N m, max_speed: 6000 rpm, command: "dist.wheel_torque[3]"}
  - {type: constant_torque, name: offset, torque_B: [0, 0, 5e-5 N m]}
  - {type: magnetorquer, name: mtq, preset: small_100, max_power: 5 W, command: unload.dipole_B}
sensors:
  - {type: truth, name: truth}
  - {type: magnetometer, name: mag, period: 1 s, noise: 50 nT}
flight_software:
  - type: attitude_pd
    name: pd
    reference: orbital_book_a
    natural_frequency: 0.05 1/s
    damping: 0.8
    gyroscopic_compensation: true
    attitude: truth.q_BI
    rate: truth.w_B
    position: truth.r_I
    velocity: truth.v_I
    wheel_momentum: truth.h_wheels_B
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3, rw4]
    torque: pd.torque_B
  - {type: magnetic_unloading, name: unload, period: 1 s, gain: 1e-3 1/s, momentum: truth.h_wheels_B, field: mag.B_B}
