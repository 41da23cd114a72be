#pragma once
// Thruster geometry (reaction jets, book §1.10 and §3.1) as plain data and pure functions: the
// force and torque of one thruster or of a set about a given centre of mass, the influence
// matrices the allocation (control/thruster_allocation) works on, the 12-thruster / 6-pair layout
// of the book's Fig. 3.1, the pure-couple check, the propellant presets of §1.10 and the exhaust
// velocity of [E10.2]/[E10.3]. The spacecraft assembly (sim/) owns the thrusters' states (valve
// open/closed, delays, propellant); nothing here keeps state. Doc: docs/thrusters.md.
//
// Signs and frames: a thruster at position_B (from the body's reference point, body axes) pushes
// the body along direction_B (unit; the direction of the force ON THE BODY, i.e. opposite to the
// exhaust jet). With thrust f [N] the force is F_B = f d_B and its torque about the centre of
// mass c_B is tau_B = (r_B - c_B) x F_B (book [E9.3]: the moment of the jet's thrust about the
// centre of mass; digest book_ch1 §2.5).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/actuators/thruster.hpp"  // ThrusterParams, kStandardGravity_m_s2, kBookGravity_m_s2

namespace kosmodyn::models::actuators {

using math::Vec3;

/// One thruster's mounting and its nominal (full) thrust P.
struct ThrusterGeometry {
  std::string name;                    ///< e.g. "A1a" (Fig. 3.1 preset)
  Vec3 position_B = Vec3::Zero();      ///< nozzle position from the body's reference point [m]
  Vec3 direction_B = Vec3::UnitX();    ///< unit direction of the thrust force on the body [-]
  double thrust_N = 0.0;               ///< P: the thrust when open [N], > 0
};

/// The geometry of one of the assembly's thrusters (models/actuators/thruster.hpp; its position is
/// given from the centre of mass, so pass com_B = 0 to the functions below, or its own reference).
ThrusterGeometry thruster_geometry(const ThrusterParams& p);

/// Checks one thruster: finite position, a direction of unit length (within 1e-9; a zero or
/// non-unit direction is refused, never normalised silently) and a finite thrust > 0. Throws
/// std::invalid_argument naming the thruster and the field.
void validate_thruster(const ThrusterGeometry& t);
/// validate_thruster for each; also refuses an empty set and duplicate names.
void validate_thruster_set(const std::vector<ThrusterGeometry>& set);

/// Force on the body at thrust level thrust_N (0 <= thrust_N; not clipped to P here) [N].
Vec3 force_B(const ThrusterGeometry& t, double thrust_N);
/// Force at the nominal thrust P [N].
Vec3 force_B(const ThrusterGeometry& t);
/// Torque about the centre of mass com_B at thrust level thrust_N: (r - c) x F [N m].
Vec3 torque_B(const ThrusterGeometry& t, const Vec3& com_B, double thrust_N);
/// Torque at the nominal thrust P [N m].
Vec3 torque_B(const ThrusterGeometry& t, const Vec3& com_B);

/// Sums over a set at the given thrust levels (thrust_N.size() == set.size()).
Vec3 force_B(const std::vector<ThrusterGeometry>& set, const Eigen::VectorXd& thrust_N);
Vec3 torque_B(const std::vector<ThrusterGeometry>& set, const Vec3& com_B, const Eigen::VectorXd& thrust_N);

/// Torque influence matrix (3 x n): column i = (r_i - c) x d_i, the torque per newton of
/// thruster i's thrust [N m / N = m]. tau_B = T f.
Eigen::Matrix<double, 3, Eigen::Dynamic> torque_influence(const std::vector<ThrusterGeometry>& set,
                                                          const Vec3& com_B);
/// Wrench influence matrix (6 x n): rows 0-2 the torque columns above, rows 3-5 the force per
/// newton d_i [-]. (tau_B; F_B) = W f.
Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_influence(const std::vector<ThrusterGeometry>& set,
                                                          const Vec3& com_B);

// ---- pure couples (book §3.1) --------------------------------------------------------------------

/// Two thrusters that, fired together at the same thrust level, form a pure couple.
struct CouplePair {
  int first = 0;    ///< index into the thruster set
  int second = 0;   ///< index into the thruster set
  int axis = 0;     ///< 0, 1, 2: body x, y, z
  int sign = +1;    ///< +1: the couple is +P L about +axis, -1: about -axis
  double arm_m = 0; ///< L: the distance between the two lines of action [m]
};

/// The pure-couple test of a pair at equal thrust P (the smaller of the two nominal thrusts):
/// the net force |F_a + F_b| and the torque, which for a pure couple does not depend on the
/// centre of mass (tau(c) = tau(0) - c x F_net).
struct CoupleCheck {
  double net_force_N = 0.0;   ///< |P d_a + P d_b|
  Vec3 torque_B = Vec3::Zero();  ///< about the reference point; for a pure couple about any point
  bool is_pure_couple = false;   ///< net_force_N <= tol_rel * P
};
CoupleCheck check_pure_couple(const ThrusterGeometry& a, const ThrusterGeometry& b, double tol_rel = 1e-12);

/// The 12 thrusters of the book's Fig. 3.1 and their 6 pairs (indices into `thrusters`).
struct Fig31Layout {
  std::vector<ThrusterGeometry> thrusters;
  std::vector<CouplePair> pairs;  ///< order A1, A2, B1, B2, C1, C2 (x+, x-, y+, y-, z+, z-)
};

/// The reference layout of Fig. 3.1 (book §3.1, digest book_ch3_4 §1.1): 12 thrusters of equal
/// thrust P in 6 pure-couple pairs, A1 A1: M_x = +P L1, A2 A2: M_x = -P L1, B1 B1: M_y = +P L2,
/// B2 B2: M_y = -P L2, C1 C1: M_z = +P L3, C2 C2: M_z = -P L3. The book fixes the couples, not the
/// coordinates; this geometry (docs/thrusters.md, with a drawing) satisfies its description: each
/// pair's nozzle axes lie in the plane through the centre of mass perpendicular to its principal
/// axis, antiparallel, separated by L_i, and symmetric about centre_B (the design centre of mass);
/// the positive and the negative pair of an axis share their two nozzle sites (six clusters of two
/// opposite nozzles, the geometry of scenarios/acs/jet_three_axis_hold.yaml):
///   A1a  centre + (0, +L1/2, 0)  dir +z     A1b  centre + (0, -L1/2, 0)  dir -z
///   A2a  centre + (0, +L1/2, 0)  dir -z     A2b  centre + (0, -L1/2, 0)  dir +z
///   B1a  centre + (0, 0, +L2/2)  dir +x     B1b  centre + (0, 0, -L2/2)  dir -x
///   B2a  centre + (0, 0, +L2/2)  dir -x     B2b  centre + (0, 0, -L2/2)  dir +x
///   C1a  centre + (+L3/2, 0, 0)  dir +y     C1b  centre + (-L3/2, 0, 0)  dir -y
///   C2a  centre + (+L3/2, 0, 0)  dir -y     C2b  centre + (-L3/2, 0, 0)  dir +y
/// Order of `thrusters`: A1a A1b A2a A2b B1a B1b B2a B2b C1a C1b C2a C2b.
Fig31Layout fig31_layout(double thrust_N, double L1_m, double L2_m, double L3_m,
                         const Vec3& centre_B = Vec3::Zero());

// ---- propellants and specific impulse (book §1.10) ------------------------------------------------

// g: kStandardGravity_m_s2 (9.80665, the value that defines q in seconds) and kBookGravity_m_s2
// (9.8, the book's Examples 3.1 and 3.2) come from thruster.hpp, as does the inverse
// isp_seconds_from_exhaust_velocity(w, g).

/// Exhaust velocity from the weight-based specific impulse q [s]: w = g q (book [E10.2],
/// q = P/G_c = w/g). The alternative definition [E10.3] q' = P dt / dm is in m/s and IS w.
double exhaust_velocity_m_s(double isp_s, double g_m_s2 = kStandardGravity_m_s2);
/// Mass flow m_c = P / w = P / (g q) [kg/s] (book [E10.1], [E10.2]).
double mass_flow_kg_s(double thrust_N, double isp_s, double g_m_s2 = kStandardGravity_m_s2);
/// Propellant of one firing dm = P dt / (g q) [kg] (digest book_ch1 §2.6, derived from [E10.2]).
double propellant_used_kg(double thrust_N, double on_time_s, double isp_s,
                          double g_m_s2 = kStandardGravity_m_s2);

/// A propellant class with the book's specific-impulse figure (weight-based q, seconds).
struct PropellantPreset {
  std::string name;         ///< lookup key
  double isp_min_s = 0.0;   ///< lower end of the book's range
  double isp_max_s = 0.0;   ///< upper end (= min where the book gives one number)
  double isp_nominal_s = 0.0;  ///< the midpoint of the range (our choice; the book gives ranges)
  std::string source;       ///< where the book says it
};

/// Lookup by name: "h2o2" (150 s), "hydrazine" (180-230 s), "bipropellant" (300-400 s),
/// "electrothermal" (200-250 s), "spt" (1000-1500 s); book §1.10, digest book_ch1 §4.2 rows
/// 39-43. "cold_gas" is refused: the book describes cold-gas jets but gives no specific impulse
/// (digest book_ch1 §5 item 30), so none is invented; give the thruster's Isp explicitly. An
/// unknown name is refused with the list of known ones. std::invalid_argument in both cases.
PropellantPreset propellant_preset(const std::string& name);
/// The names propellant_preset accepts.
std::vector<std::string> propellant_preset_names();

}  // namespace kosmodyn::models::actuators
