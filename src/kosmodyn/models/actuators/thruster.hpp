#pragma once
// A reaction-jet thruster (book §1.10, digest book_ch1 §2.6 [E10.1]-[E10.6], feature A2): a force
// of constant magnitude P along a fixed direction while the valve is open, nothing while it is
// closed. The valve follows its command after the opening delay tau0 and the closing delay tau1
// (the simplified profile of Fig. 1.43, dashed line [E10.5]: thrust rises and falls at once).
//
// Specific impulse, both of the book's definitions:
//   q = P dt / dG = w / g   in seconds, with the propellant's weight dG = g dm   [E10.2]
//   q = P dt / dm = w       in m/s, numerically the exhaust velocity              [E10.3]
// kosmodyn keeps q in seconds together with the g it was defined with (the book uses g = 9.8,
// e.g. Example 3.1; data sheets use the standard g0 = 9.80665), so that both definitions and both
// g's give the same exhaust velocity w = g q and the same mass flow m_c = P / w [E10.1].
#include <Eigen/Core>
#include <string>

namespace kosmodyn::models::actuators {

/// The standard acceleration of gravity [m/s^2] (the SI definition of the kilogram-force).
inline constexpr double kStandardGravity_m_s2 = 9.80665;
/// The book's g in the specific impulse (Example 3.1: g = 9.8 m/s^2).
inline constexpr double kBookGravity_m_s2 = 9.8;

struct ThrusterParams {
  std::string name;
  Eigen::Vector3d position_B = Eigen::Vector3d::Zero();   ///< nozzle, from the centre of mass [m]
  Eigen::Vector3d direction_B = Eigen::Vector3d::UnitX(); ///< unit: the force on the body (the jet leaves along -direction)
  double thrust_N = 0.0;                                  ///< P while open
  double isp_s = 0.0;                                     ///< q, weight-based [s]
  double isp_gravity_m_s2 = kStandardGravity_m_s2;        ///< the g that q was defined with
  double opening_delay_s = 0.0;                           ///< tau0: command on -> thrust
  double closing_delay_s = 0.0;                           ///< tau1: command off -> no thrust
  double min_on_s = 0.0;                                  ///< minimum command length (impulse bit P min_on)
  double max_on_s = 0.0;                                  ///< longest continuous firing (0: no limit)
};

/// Throws std::invalid_argument naming the thruster and the parameter.
void validate(const ThrusterParams& p);

/// w = g q [m/s] (both Isp definitions, [E10.2]-[E10.3]).
inline double exhaust_velocity_m_s(const ThrusterParams& p) { return p.isp_gravity_m_s2 * p.isp_s; }
/// m_c = P / w [kg/s] while open ([E10.1]).
inline double mass_flow_kg_s(const ThrusterParams& p) { return p.thrust_N / exhaust_velocity_m_s(p); }
/// The force on the body while open, body axes [N].
inline Eigen::Vector3d force_B(const ThrusterParams& p) { return p.thrust_N * p.direction_B; }
/// Its moment about the centre of mass while open, body axes [N m].
inline Eigen::Vector3d torque_B(const ThrusterParams& p) { return p.position_B.cross(force_B(p)); }
/// The minimum impulse bit P min_on [N s] ([E10.6]).
inline double minimum_impulse_N_s(const ThrusterParams& p) { return p.thrust_N * p.min_on_s; }

/// q in seconds from an exhaust velocity in m/s (the second definition) for a given g.
double isp_seconds_from_exhaust_velocity(double w_m_s, double g_m_s2 = kStandardGravity_m_s2);

}  // namespace kosmodyn::models::actuators
