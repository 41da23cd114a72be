# The minimum-peak-power slew of book §4.7: 60 deg about the body z axis in t_n = 300 s with
# t1 = t_n/3 (slew.profile: minimum_peak_power), tracked by the quaternion PD with the profile's
# rate and acceleration fed forward, through three orthogonal DM20-250 wheels (book §4.2).
# The sizing of the same slew:
#   kosmodyn size wheels --inertia 599.8264 --slew-angle-deg 60 --slew-time-s 300 --wheel-inertia 0.1736
# (I = J_zz - I_M, the body without the rotor's spin inertia, book (4.11)) gives
# H >= 1.5 I phi_n/t_n = 3.141 N m s and M >= 4.5 I phi_n/t_n^2 = 0.03141 N m; the run's peak
# |rwz.momentum + I_M w_z| and |rwz.torque| agree (tests/sizing, SizingSimulation.ShippedSlewScenarioNeedsWhatTheSizingSays).
name: slew_sizing
description: 60 deg rest-to-rest slew about z in 300 s, minimum-peak-power profile (t1 = t_n/3), three DM20-250 wheels
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.05 s}
run: {t_final: 340 s, output_interval: 0.05 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 800 kg, moments_of_inertia: [400, 500, 600]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.05 s}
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
    natural_frequency: 0.5 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [0, 0, 1], angle: 60 deg, start: 20 s, duration: 300 s, profile: minimum_peak_power}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_wheels_B
  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B}
