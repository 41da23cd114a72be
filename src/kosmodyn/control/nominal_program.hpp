#pragma once
// The paper's nominal deployment program for the tethered constellation (paper §"Nominal
// deployment program", eqs. (9)-(11)): a relay thrust schedule on the satellites, a brake law
// in the hub deployers, and a hub alignment torque. Pure functions: measurements in, commands out.
// (Named DeploymentProgram, not NominalProgram: the spatial model's tabulated nominal input is
// control::NominalProgram in control/deployer_law.hpp; control::NominalTrajectory, tabulated
// from a planar run, is what can fill it.)
//
// Phases (the discrete state of a deployment; they change only at located events):
//   Thrust   arc 1, 0 <= t < t1:       thrust F0, reel free under the brake law (10)
//   Brake    arc 2, t1 <= t < t2:      thrust off, reel free under the brake law (10)
//   SpinUp   arc 3, t2 <= t < t_end:   thrust F0, reel LOCKED at the length reached at t2
//   Done     t >= t_end:               thrust off, reel locked
// t_end is the first time theta_t_dot reaches omega_end in arc 3 (a located event; paper
// eq. (9): "t_end is determined by reaching the required spin rate"; digest §10.4).
// Why the reel is locked at t2 (the paper is silent): with (10) still active and the thrust on,
// l_dot tends to F0 cos(phi)/k_v = 4.95 m/s and the tether would keep paying out (digest
// §10.2); arc 3 must start "after the tether end conditions are met", so the deployer holds it.
#include <string>

namespace kosmodyn::control {

enum class DeploymentPhase { Thrust = 0, Brake = 1, SpinUp = 2, Done = 3 };

/// "thrust", "brake", "spin_up", "done".
std::string phase_name(DeploymentPhase phase);

struct DeploymentProgram {
  double thrust_N = 2.0;                          ///< F0 per satellite (paper Table 1)
  double thrust_angle_rad = 3.14159265358979323846 / 3.0;  ///< phi (paper Table 1: pi/3)
  double t1_s = 200.0;                            ///< end of arc 1 (paper Table 1: tau1 = 20, omega0 = 0.1)
  double t2_s = 600.0;                            ///< end of braking (paper Table 1: tau2 = 60)
  double brake_gain_kgps = 0.202;                 ///< k_v of eq. (10) (paper Table 1)
  double hub_gain_kgm2ps = -100.0;                ///< k_theta of eq. (11) (paper Table 1); 0 = no hub control
  double omega_end_radps = 0.1;                   ///< omega_end (paper Table 1)
};

/// Throws std::invalid_argument naming the bad field (t1 < t2, k_v >= 0, k_theta <= 0, ...).
void validate(const DeploymentProgram& program);

/// True when the satellite thrusters fire in this phase (relay schedule (9)).
bool thrust_on(DeploymentPhase phase);
/// Thrust magnitude F(t) of eq. (9) in this phase [N].
double thrust_for_phase(const DeploymentProgram& program, DeploymentPhase phase);
/// Eq. (9) as a function of time, given the t_end that the run located [N].
double thrust_schedule(const DeploymentProgram& program, double t_s, double t_end_s);
/// True while the reel pays out under the brake law (arcs 1 and 2).
bool reel_free(DeploymentPhase phase);

/// F_in = m (l + r) (theta_dot + theta_t_dot)^2 / 4: the centrifugal tension estimate of eq. (10).
double centrifugal_tension_estimate(double satellite_mass_kg, double l_m, double hub_radius_m,
                                    double theta_dot_radps, double theta_t_dot_radps);
/// Brake law (10): F_c = F_in + k_v l_dot [N].
double brake_force(const DeploymentProgram& program, double satellite_mass_kg, double l_m,
                   double l_dot_mps, double hub_radius_m, double theta_dot_radps,
                   double theta_t_dot_radps);
/// Hub alignment torque (11): M_theta = k_theta (theta_dot - theta_t_dot) [N m].
double hub_torque(const DeploymentProgram& program, double theta_dot_radps, double theta_t_dot_radps);

}  // namespace kosmodyn::control
