# Two double-gimbal CMGs (G = 50 N m s each, 12 deg/s on both gimbals) with rate-loop drives on all four
# gimbals (time constant 0.1 s; docs/cmg.md, "Drives and failures of the double-gimbal CMG") slew a
# 1000 kg m^2 body 60 deg about z at 3 deg/s. The gimbal inertias are illustrative (the book gives no DGCMG
# data): I_o = 0.3 kg m^2 about the outer axis (the outer gimbal with the inner gimbal and rotor it carries),
# I_i = 0.1 kg m^2 about the inner axis (the inner gimbal with the rotor). A driven gimbal's rate is a state
# (<name>.beta_rate, <name>.gamma_rate); h = G g + I_o beta' a_o + I_i gamma' a_i joins the body's momentum.
# At 15 s, in the coast, d2's inner gimbal locks (failure: {mode: stop}): its inner angle stays put, its
# gamma' goes to zero and I_i gamma' a_i goes to the body. From then on the steering drops d2's inner column
# (control/dgcmg_steering.hpp failed_columns): d2 is a single-gimbal CMG about its outer axis z, and d1's two
# columns with d2's outer one still span 3-D (d2 starts with its outer gimbal at 90 deg, so the two outer
# columns are not parallel), so the slew goes on and ends on target. d2's h_z is frozen at G sin(inner) from
# the lock on; d1's inner gimbal takes the rest of the coast's J_z w = 52.4 N m s.
# Measured: d2's inner angle held at -18.91 deg from 15 s; the request realised to 6e-15 N m at the output rows
# except about 1 s around 31 s (the end of the braking), where the rates are scaled to the 12 deg/s limit; the
# yaw error 8e-11 rad at 90 s.
# Tested: DgcmgDrive.ScenarioGoesOnAfterTheInnerLockAndEndsOnTarget (and the no-allocation check in
# SpacecraftLoading.TheAcquisitionUnloadingVariableMassAndVectorEstimatorPathsDoNotAllocate).
# Runs in under a second.
name: dgcmg_drive_failure
description: 60 deg slew about z with two rate-loop-driven double-gimbal CMGs; d2's inner gimbal locks at 15 s and the steering goes on without its column
kind: spacecraft
integrator: {method: rk4, fixed_step: 0.01 s}
run: {t_final: 90 s, output_interval: 0.5 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [1000, 1000, 1000]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
actuators:
  - {type: cmg, name: d1, momentum: 50 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: "steer.rates[0]",
     gimbal_inertia: 0.3 kg m^2, drive: {model: rate_loop, time_constant: 0.1 s},
     inner_gimbal: {axis: [0, 1, 0], initial_angle: -20 deg, command: "steer.inner_rates[0]",
                    gimbal_inertia: 0.1 kg m^2, drive: {model: rate_loop, time_constant: 0.1 s}}}
  - {type: cmg, name: d2, momentum: 50 N m s, gimbal_axis: [0, 0, 1], spin_ref: [-1, 0, 0], initial_angle: 90 deg, command: "steer.rates[1]",
     gimbal_inertia: 0.3 kg m^2, drive: {model: rate_loop, time_constant: 0.1 s},
     inner_gimbal: {axis: [0, 1, 0], initial_angle: 0 deg, command: "steer.inner_rates[1]",
                    gimbal_inertia: 0.1 kg m^2, drive: {model: rate_loop, time_constant: 0.1 s},
                    failure: {mode: stop, time: 15 s}}}
sensors:
  - {type: truth, name: truth}
flight_software:
  - type: attitude_pd
    name: pd
    reference: inertial
    natural_frequency: 0.3 1/s
    damping: 0.9
    gyroscopic_compensation: true
    slew: {axis: [0, 0, 1], angle: 60 deg, start: 5 s, max_rate: 3 deg/s, max_acceleration: 0.5 deg/s^2}
    attitude: truth.q_BI
    rate: truth.w_B
    wheel_momentum: truth.h_cmg_B
  - {type: cmg_steering, name: steer, cmgs: [d1, d2], law: pseudo_inverse, inner_limit: 70 deg, inner_gain: 0.5 1/s,
     torque: pd.torque_B, angles: truth.cmg_angles, inner_angles: truth.cmg_inner_angles}
