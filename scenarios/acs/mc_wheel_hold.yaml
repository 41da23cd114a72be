# A Monte Carlo campaign of the spacecraft kind (docs/montecarlo.md): three orthogonal reaction
# wheels hold an inertial attitude with a quaternion PD at 10 Hz that reads the attitude from the
# truth and the rate from a biased rate gyro. Dispersed: the moments of inertia (5 % 1 sigma), the
# gyro bias (per axis), the initial attitude (a small random rotation, 2 deg 1 sigma per axis of the
# rotation vector), the initial rate, and every wheel's Coulomb friction (one draw per wheel).
# Success: pointing within 0.1 deg and rate within 0.01 deg/s after 200 s, wheels below 90 % speed.
# Run: kosmodyn montecarlo scenarios/acs/mc_wheel_hold.yaml --runs 20
name: mc_wheel_hold
description: Wheel pointing hold with dispersed inertia, gyro bias, initial attitude and wheel friction
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 300 s, output_interval: 1 s}
orbit: {altitude: 700 km, inclination: 98 deg, j2: false}
spacecraft: {mass: 200 kg, moments_of_inertia: [40, 50, 60]}
attitude:
  reference: inertial
  angles: [3 deg, -2 deg, 4 deg]
  rate: [0.05 deg/s, -0.03 deg/s, 0.02 deg/s]
disturbances: {gravity_gradient: true}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rw1, axis: [1, 0, 0], inertia: 0.01, max_torque: 0.05 N m, max_speed: 6000 rpm, friction: {coulomb: 2e-4 N m}, command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rw2, axis: [0, 1, 0], inertia: 0.01, max_torque: 0.05 N m, max_speed: 6000 rpm, friction: {coulomb: 2e-4 N m}, command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rw3, axis: [0, 0, 1], inertia: 0.01, max_torque: 0.05 N m, max_speed: 6000 rpm, friction: {coulomb: 2e-4 N m}, command: "dist.wheel_torque[2]"}
sensors:
  - {type: truth, name: truth}
  - {type: rate_gyro, name: gyro, bias: [0, 0, 0]}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.1 1/s
    damping: 0.8
    attitude: truth.q_BI
    rate: gyro.rate_B
  - type: wheel_distribution
    name: dist
    wheels: [rw1, rw2, rw3]
    torque: pd.torque_B
montecarlo:
  runs: 20
  seed: 17
  dispersions:
    - {path: spacecraft.moments_of_inertia, distribution: normal, mode: scale, sigma: 0.05}
    - {path: "sensors[gyro].bias", distribution: normal, sigma: 0.001 deg/s}
    - {path: attitude.angles, distribution: uniform_rotation, rotation: angles_123, sigma: 2 deg}
    - {path: attitude.rate, distribution: normal, sigma: 0.02 deg/s}
    - {path: "actuators[*].friction.coulomb", distribution: uniform, mode: scale, low: 0.5, high: 2}
  # every run's body rate on a 10 s grid: its row's "series", campaign.h5's /series/ (--format hdf5)
  series: {signals: [truth.w_B.x, truth.w_B.y, truth.w_B.z], interval: 10 s}
  success:
    max_pointing_error: 0.06 deg after 200 s
    max_rate_error: 0.005 deg/s after 200 s
    max_wheel_speed_fraction: 0.9
