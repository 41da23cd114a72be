#pragma once
// Planar Lagrangian model of a hub-and-spoke tethered constellation (paper eqs. (1)-(8)),
// generalised to N >= 2 satellites in a symmetric star.
//
// Generalised coordinates q = (l, theta, theta_t):
//   l        tether length [m] (the same for every tether, by symmetry: paper assumption 1)
//   theta    hub rotation angle [rad], measured in the non-rotating CM frame O x0 y0
//   theta_t  tether angle [rad], the same for every tether, same frame
// Satellite k (k = 0..N-1) sits at  r e(theta + theta_0k) + l e(theta_t + theta_0k),
// theta_0k = 2 pi k / N (paper eqs. (2)-(3), typo of theta_0k corrected, digest §9.1).
//
// The equations were derived with sympy (docs/derivations/tether_planar_lagrange.py, which
// expands the full sum over the N satellites for N = 2..5 and checks the closed forms used
// here). With M = N m and delta = theta - theta_t, s = sin(delta), c = cos(delta):
//
//   T = J thd^2/2 + (M/2) [ld^2 + r^2 thd^2 + l^2 ttd^2 - 2 r ld thd s + 2 r l thd ttd c]
//   A = M [[1, -r s, 0], [-r s, r^2 + J/M, l r c], [0, l r c, l^2]]          (mass matrix)
//   B = Q + M [ r thd^2 c + l ttd^2,  -ttd (2 r ld c + l r ttd s),  -l (2 ld ttd - r thd^2 s) ]
//   Q = ( N (F cos phi - F_c),  N F r sin(phi - delta) + M_theta,  N F l sin phi )
//
// The paper's printed A, B (eq. (5)) are these divided by 3m, with the OCR errors listed in
// the digest §9.4-9.7 (its B row 1 is wrong; rows 2, 3 lost dots on l). det A = J M^2 l^2, so
// the model is singular at l = 0 (digest §10.1): every function here requires l > 0.
//
// Everything is a pure function of (const model, q, q_dot, inputs): no hidden state. (The
// optional TetherPlanarInputs::thrust_trig is an input: cos phi, sin phi precomputed by the caller.)
#include <Eigen/Core>
#include <limits>

namespace kosmodyn::models {

/// Constant parameters of the planar model (paper Table 1 symbols in brackets).
struct TetherPlanarModel {
  int satellite_count = 3;          ///< N >= 2 satellites in a symmetric star (paper: 3)
  double hub_inertia_kgm2 = 320.0;  ///< J, hub moment of inertia about its CM (paper Table 1)
  double hub_radius_m = 2.0;        ///< r, hub radius = tether attachment radius (paper Table 1)
  double satellite_mass_kg = 20.0;  ///< m, mass of ONE satellite (paper Table 1)
};

/// Throws std::invalid_argument with a message naming the bad field.
void validate(const TetherPlanarModel& model);

/// Generalised coordinates and velocities.
struct TetherPlanarState {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();      ///< (l [m], theta [rad], theta_t [rad])
  Eigen::Vector3d q_dot = Eigen::Vector3d::Zero();  ///< (l_dot [m/s], theta_dot, theta_t_dot [rad/s])
};

/// cos phi and sin phi of a thrust angle phi, computed once by a caller whose angle is constant
/// over a run (the plan's right-hand side took them at every evaluation; issue 18 §5).
struct ThrustAngleTrig {
  double angle_rad = std::numeric_limits<double>::quiet_NaN();  ///< the phi they belong to
  double cos_phi = std::numeric_limits<double>::quiet_NaN();
  double sin_phi = std::numeric_limits<double>::quiet_NaN();
};

/// {phi, std::cos(phi), std::sin(phi)}.
ThrustAngleTrig thrust_angle_trig(double angle_rad);

/// Applied forces, the same on every satellite / tether (symmetric configuration).
struct TetherPlanarInputs {
  double thrust_N = 0.0;          ///< F, thrust magnitude on each satellite
  double thrust_angle_rad = 0.0;  ///< phi, from the tether direction towards the spin direction
  double tension_N = 0.0;         ///< F_c, tension of each tether (= deployer brake force)
  double hub_torque_Nm = 0.0;     ///< M_theta, external torque on the hub (paper eq. (11))
  /// Optional: used only when its angle_rad has the bits of thrust_angle_rad (else cos phi and
  /// sin phi are computed), so a stale or absent pair cannot change a result.
  ThrustAngleTrig thrust_trig{};
};

/// Total mass of the satellites M = N m.
double satellites_mass_kg(const TetherPlanarModel& model);

/// Mass matrix A(q) = d^2 T / d q_dot^2 (the paper's A times 3m).
Eigen::Matrix3d mass_matrix(const TetherPlanarModel& model, const Eigen::Vector3d& q);

/// Velocity-dependent part of B: B = Q + velocity_terms (Coriolis and centrifugal terms).
Eigen::Vector3d velocity_terms(const TetherPlanarModel& model, const TetherPlanarState& x);

/// Generalised forces Q (paper eq. (8), generalised from 3 to N).
Eigen::Vector3d generalized_forces(const TetherPlanarModel& model, const Eigen::Vector3d& q,
                                   const TetherPlanarInputs& u);

/// q_ddot from A q_ddot = Q + velocity_terms (free reel: l is a degree of freedom).
Eigen::Vector3d accelerations(const TetherPlanarModel& model, const TetherPlanarState& x,
                              const TetherPlanarInputs& u);

/// Kinetic energy T [J] (orbital motion excluded, paper assumption 2).
double kinetic_energy(const TetherPlanarModel& model, const TetherPlanarState& x);

/// Angular momentum about the system CM, along the orbit normal [N m s]:
/// H = p_theta + p_theta_t = J thd + M [r^2 thd + l^2 ttd + r l c (thd + ttd) - r ld s].
/// dH/dt = Q_theta + Q_theta_t (a rotation of both angles together is a symmetry of T).
double angular_momentum(const TetherPlanarModel& model, const TetherPlanarState& x);

/// Generalised momenta p = A q_dot.
Eigen::Vector3d generalized_momenta(const TetherPlanarModel& model, const TetherPlanarState& x);

/// Power of the generalised forces Q . q_dot [W]; dT/dt equals it on every solution.
double generalized_power(const TetherPlanarModel& model, const TetherPlanarState& x,
                         const TetherPlanarInputs& u);

/// Torque of the N tethers on the hub about its centre [N m]: -N r F_c sin(delta). Newton-Euler
/// for the hub alone then reads J theta_ddot = M_theta + hub_tether_torque (digest §11).
double hub_tether_torque(const TetherPlanarModel& model, const Eigen::Vector3d& q, double tension_N);

// ---- locked reel: l is held fixed (l_dot = l_ddot = 0), F_c is the constraint reaction ----

struct LockedReelAccelerations {
  double theta_ddot = 0.0;    ///< [rad/s^2]
  double theta_t_ddot = 0.0;  ///< [rad/s^2]
  double tension_N = 0.0;     ///< reaction F_c of each tether that keeps l fixed
};

/// Reduced dynamics with the reel locked: the lower 2x2 block of A q_ddot = B (rows 2, 3 do
/// not contain F_c), then row 1 gives the reaction
///   F_c = F cos phi + m (l ttd^2 + r c thd^2 + r s theta_ddot)           (digest §11).
/// x.q_dot[0] (l_dot) is ignored and taken as 0; u.tension_N is ignored.
LockedReelAccelerations locked_reel_accelerations(const TetherPlanarModel& model,
                                                  const TetherPlanarState& x,
                                                  const TetherPlanarInputs& u);

struct ReelArrest {
  TetherPlanarState after;    ///< state just after the arrest (l_dot = 0)
  double impulse_Ns = 0.0;    ///< impulse each tether (deployer) takes, >= 0 for l_dot > 0
};

/// Impulsive arrest of the reel: l_dot jumps to 0. The arrest impulse acts only along the
/// coordinate l, so p_theta and p_theta_t are conserved across it (digest §10.2); the new
/// rates solve the lower 2x2 block of A. The impulse per tether is -(p_l+ - p_l-)/N.
ReelArrest arrest_reel(const TetherPlanarModel& model, const TetherPlanarState& before);

/// Position of satellite k in the CM frame [m].
Eigen::Vector2d satellite_position(const TetherPlanarModel& model, const Eigen::Vector3d& q, int k);

}  // namespace kosmodyn::models
