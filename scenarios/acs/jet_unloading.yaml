# Momentum unloading by jets, book §6.1 (digest book_ch6_8 §1.2, §2.1, Fig. 6.2: the open-loop
# scheme). A wheel holds the x axis against a constant body torque M_b = 2 mN m (a PD on the
# truth); its momentum grows until the unloading module sees |k_x| > H_p = 2 N m s, then fires the
# jets' -x couple (M_p = 10 mN m: the Fig. 3.1 set, arms 1 m, thrust 10 mN, hydrazine) while the
# wheel keeps the attitude, until |k_x| <= H_0 = 0.5 N m s. The trigger is the total momentum
# k_c = J w + H ([6.1-h], §2.4), which only external torques change, so by the book: the jets fire
# for (H_p - H_0)/(M_p - M_b) = 187.5 s ([6.1-d] with the disturbance kept, digest §5 item 13)
# every (H_p - H_0)/M_b + 187.5 = 937.5 s, the first time at H_p/M_b = 1000 s
# (tests: JetUnloadingModule.*).
name: jet_unloading
description: Open-loop jet unloading of a wheel against a constant disturbance (book §6.1, Fig. 6.2)
kind: spacecraft
integrator: {method: dop853, rtol: 1e-10, atol: 1e-12}
run: {t_final: 3000 s, output_interval: 1 s}
orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}
spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}
attitude: {reference: inertial}
disturbances: {gravity_gradient: false}
clock: {base_period: 0.1 s}
actuators:
  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.02, max_speed: 6000 rpm, command: pd.torque}
  - {type: constant_torque, name: disturbance, torque_B: [2e-3 N m, 0, 0]}
  - {type: propellant_tank, name: tank, propellant: 2 kg}
  - {type: thruster_set, name: rcs, layout: fig3_1, thrust: 0.01 N, arms: [1 m, 1 m, 1 m], propellant: hydrazine, tank: tank,
     command_x: "unload.state[0]"}
sensors:
  - {type: truth, name: truth}
flight_software:
  - {type: axis_pd, name: pd, axis: x, natural_frequency: 0.1 1/s, damping: 0.7071067811865476, attitude: truth.q_BI, rate: truth.w_B}
  - {type: jet_unloading, name: unload, scheme: open_loop, trigger: total_momentum, on_level: [2 N m s, 2 N m s, 2 N m s],
     off_level: [0.5 N m s, 0.5 N m s, 0.5 N m s], jet_torque: [0.01 N m, 0.01 N m, 0.01 N m],
     momentum: truth.h_wheels_B, rate: truth.w_B}
