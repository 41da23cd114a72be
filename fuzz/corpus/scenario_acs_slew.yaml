# A rest-to-rest slew of 60 deg about the body z axis with the book's trapezoidal profile (book §4.7:
# acceleration to omega_n, coast, braking), tracked by the quaternion PD with the profile's rate and
# acceleration fed forward, through three orthogonal DM20-250 wheels (book §4.2: 20 N m s, 0.25 N m).
name: slew
description: 60 deg rest-to-rest slew about z, trapezoidal profile, three DM20-250 wheels
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.1 s}
run: {t_final: 600 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 800 kg, moments_of_inertia: [400, 500, 600]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: reaction_wheel, name: rwx, preset: DM20-250, axis: [1, 0, 0], command: "dist.wheel_torque[0]"}
  - {type: reaction_wheel, name: rwy, preset: DM20-250, axis: [0, 1, 0], command: "dist.wheel_torque[1]"}
  - {type: reaction_wheel, name: rwz, preset: DM20-250, axis: [0, 0, 1], command: "dist.wheel_torque[2]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.2 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [0, 0, 1], angle: 60 deg, start: 20 s, max_rate: 0.3 deg/s, max_acceleration: 0.02 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_wheels_B
  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B}
