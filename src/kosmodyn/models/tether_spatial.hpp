#pragma once
// The spatial model of a hub-and-spoke tethered formation (paper eq. (12)-(21), (25); digest
// paper.md §4-§5): a rigid hub and N satellites (point masses or rigid bodies) in a geocentric
// inertial frame OXYZ, Earth gravity on every body, one-sided elastic tethers between attachment
// points, deployers whose unstretched lengths L_k are states with their own inertia, thrusters on
// the satellites, the hub alignment torque (11) and the satellites' rate damping (25).
//
// State (one vector, all bodies together; offsets in SpatialLayout):
//   hub:          r_I [m], v_I [m/s] (hub CM in OXYZ), q_BI (4, Hamilton, scalar first,
//                 math/rotation.hpp; the physics reads C_BI(q / |q|), rows e_xc, e_yc, e_zc in
//                 OXYZ: the paper's E of eq. (20)), w_B [rad/s] (hub rate in hub axes)
//   satellite k:  r_SH_I, v_SH_I (satellite CM relative to the hub CM, OXYZ axes; relative
//                 coordinates keep the metre-level tether geometry exact next to a 7e6 m orbit
//                 radius), and for a rigid satellite q_BI (4) and w_B;
//                 deployer: L [m] (unstretched length), L_dot [m/s]
// Discrete state (SpatialModes): per tether taut/slack, per reel paying/stopped/held, thrust
// on/off. They change only in located events (sim/spatial_formation_system).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models {

using math::Mat3;
using math::Vec3;

/// Gravity on every body (paper eq. (12): the point mass G = -mu m R / R^3), optionally with the
/// J2 term of models/orbit (off by default: the paper does not include it). One function,
/// gravity_acceleration_I, is the hook for richer fields.
struct GravityModel {
  double mu_m3ps2 = 3.986004418e14;  ///< WGS-84 / IERS GM of the Earth (the paper gives no value)
  bool enabled = true;
  bool j2_enabled = false;
  /// Gravity-gradient torque on the hub and the rigid satellites (book §2.8.1,
  /// models/disturbances/gravity_gradient.hpp). The paper neglects it (digest §9, item 21).
  bool gravity_gradient = false;
  double j2 = 1.08262668e-3;   ///< EGM2008 (models/orbit/central_body.hpp)
  double radius_m = 6378137.0;  ///< J2 reference radius (WGS-84)
};
Vec3 gravity_acceleration_I(const GravityModel& g, const Vec3& r_I);
/// Gravitational potential energy per unit mass [J/kg].
double gravity_potential(const GravityModel& g, const Vec3& r_I);

struct SpatialHub {
  double mass_kg = 200.0;      ///< m_c, paper Table 1
  Mat3 J_B = Mat3::Identity() * 320.0;  ///< about the CM, hub axes, paper Table 2
  double k_theta_Nms = -100.0;  ///< alignment torque gain, paper eq. (11), Table 1
  /// Geometric centre of the (spherical, paper Table 1 "radius r") hub relative to its CM, hub
  /// axes: -offset of the CM (paper §7: the CM shifted along x_c). The outward surface normal
  /// at attachment k is unit(r_ck - centre_B); the tether touches the hub when it leans past
  /// 90 deg from that normal (hub_surface_angle).
  Vec3 centre_B = Vec3::Zero();
};

/// How a point-mass satellite's thrust is oriented: at angle phi to its tether, in the plane of
/// the tether and the unit vector normal x tether (paper §1: "relative to the tether").
enum class PointThrustPlane : std::uint8_t {
  InertialSpinAxis,  ///< normal = the nominal spin axis (orbit normal), fixed in OXYZ
  HubZ,              ///< normal = the hub's body z axis e_zc
};

struct SpatialSatellite {
  double mass_kg = 20.0;  ///< m, paper Table 1
  bool rigid = false;
  Mat3 J_B = Mat3::Identity() * 0.32;  ///< paper Table 2 (rigid only)
  Vec3 attach_B = Vec3::Zero();        ///< r_k: tether attachment rel. to the satellite CM, body axes
  Vec3 hub_attach_B = Vec3::Zero();    ///< r_ck: attachment on the hub rel. to the hub CM, hub axes
  double stiffness_N = 7070.0;         ///< C = ES, paper Table 2
  double reel_inertia_kg = 0.2;        ///< m_in, paper Table 2
  double thrust_N = 2.0;               ///< F_0 when on, paper Table 1
  double thrust_angle_rad = 1.0471975511965976;  ///< phi (point mass: to the tether), Table 1
  Vec3 thrust_dir_B = Vec3::UnitX();   ///< unit thrust direction, body axes (rigid only)
  Vec3 thrust_point_B = Vec3::Zero();  ///< where the thrust acts rel. to the CM (rigid only)
  double rate_damping_Nms = 0.0;       ///< K_omega <= 0 of paper eq. (25) (rigid only)
};

struct SpatialFormationModel {
  GravityModel gravity;
  SpatialHub hub;
  std::vector<SpatialSatellite> satellites;
  PointThrustPlane point_thrust_plane = PointThrustPlane::InertialSpinAxis;
  Vec3 spin_axis_I = Vec3::UnitZ();  ///< nominal spin axis (unit), OXYZ
};

/// Throws std::invalid_argument with the offending field unless the model is physical
/// (positive masses, symmetric positive-definite inertias, unit thrust directions, ...).
void validate(const SpatialFormationModel& model);

/// Offsets of the state blocks. Built once from the model.
struct SpatialLayout {
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  struct Hub {
    std::size_t r, v, q, w;  ///< q: the attitude quaternion q_BI (4 entries)
  } hub{};
  struct Sat {
    std::size_t r, v, q = npos, w = npos, L, L_dot;
  };
  std::vector<Sat> sat;
  std::size_t size = 0;
};
SpatialLayout make_spatial_layout(const SpatialFormationModel& model);

enum class ReelMode : std::uint8_t {
  Paying,   ///< eq. (15) integrates L
  Stopped,  ///< brake-only stop: L_dot <= 0 or tension 0 (paper §4); may release
  Held,     ///< locked for good (after t2, digest §10.2)
};

struct SpatialModes {
  std::vector<std::uint8_t> taut;  ///< 1: tension C (d - L)/L, 0: slack, zero tension (eq. (13))
  std::vector<ReelMode> reel;
  bool thrust_on = true;
};

/// Inputs decided outside the physics (flight software): the brake force of each deployer.
struct SpatialInputs {
  const double* brake_force_N = nullptr;  ///< U_k, size N; read only while a reel pays out
};

/// Intermediate results, preallocated for N satellites; each block says which stage fills it.
struct SpatialWorkspace {
  explicit SpatialWorkspace(std::size_t n = 0) { resize(n); }
  void resize(std::size_t n);
  // -- kinematics (spatial_kinematics)
  Mat3 C_hub_BI;                      ///< hub attitude, rows e_xc, e_yc, e_zc
  Vec3 w_hub_I;                       ///< hub rate, OXYZ
  std::vector<Mat3> C_sat_BI;         ///< satellite attitudes (identity for point masses)
  std::vector<Vec3> w_sat_I;          ///< satellite rates, OXYZ (zero for point masses)
  std::vector<Vec3> hub_attach_I;     ///< r_ck in OXYZ
  std::vector<Vec3> sat_attach_I;     ///< r_k in OXYZ
  std::vector<Vec3> dr_I;             ///< Delta r_k, eq. (14): hub attachment -> satellite attachment
  std::vector<Vec3> dr_dot_I;         ///< d/dt Delta r_k
  std::vector<double> d_m;            ///< |Delta r_k|
  std::vector<double> tension_N;      ///< T_ck, eq. (13) with the mode
  // -- forces (spatial_forces)
  std::vector<Vec3> thrust_I;         ///< F_k
  /// cos and sin of each satellite's thrust angle, for the angle in thrust_angle_cached_rad
  /// (recomputed only when the model's angle differs from it).
  std::vector<double> thrust_angle_cached_rad, cos_phi, sin_phi;
  /// Inverse inertias for Euler's equation, for the inertias in *_cached (as the angles above).
  Mat3 J_hub_cached = Mat3::Zero(), J_hub_inv = Mat3::Identity();
  std::vector<Mat3> J_sat_cached, J_sat_inv;
  double hub_spin_rate = 0, tether_spin_rate = 0;  ///< theta_dot, theta_t dot (digest §10.7)
  double M_theta_Nm = 0;              ///< hub alignment torque about e_zc, eq. (11)
  Vec3 M_hub_B;                       ///< eq. (19), hub axes
  std::vector<Vec3> M_sat_B;          ///< eq. (19) + (25), satellite axes
};

// ---- the pieces (each a free function, tested alone) ----------------------------------------

/// One-sided elastic tether, paper eq. (13): C (d - L)/L on the taut branch. The slack branch
/// (zero) is chosen by the mode, which changes only at a located event d - L = 0.
inline double tether_tension_taut(double stiffness_N, double d_m, double L_m) {
  return stiffness_N * (d_m - L_m) / L_m;
}
/// Elastic energy of a taut tether of fixed unstretched length: C (d - L)^2 / (2 L).
inline double tether_elastic_energy(double stiffness_N, double d_m, double L_m) {
  return 0.5 * stiffness_N * (d_m - L_m) * (d_m - L_m) / L_m;
}

/// Thrust of a point-mass satellite: F (cos(phi) u + sin(phi) t), u = unit tether direction
/// (hub -> satellite), t = unit(normal x u) the in-plane perpendicular in the spin sense.
/// If normal is parallel to u the tangential part is dropped (measure-zero configuration).
Vec3 point_mass_thrust_I(double thrust_N, double phi_rad, const Vec3& u_I, const Vec3& normal_I);
/// The same with cos(phi) and sin(phi) given (the right-hand side keeps them per satellite:
/// a sincos per call was 8 % of the Fig. 5 right-hand side).
inline Vec3 point_mass_thrust_I(double thrust_N, double cos_phi, double sin_phi, const Vec3& u_I,
                                const Vec3& normal_I) {
  Vec3 t = normal_I.cross(u_I);
  const double tn = t.norm();
  if (tn > 1e-12) t /= tn;
  else t.setZero();
  return thrust_N * (cos_phi * u_I + sin_phi * t);
}

/// Nominal thrust direction of a rigid satellite in its body axes, with e_x toward the hub
/// (alpha_k = 0 in eq. (21), digest §10.8) and e_z along the spin axis: the thrust
/// F (cos(phi) u + sin(phi) t) of point_mass_thrust_I is (-cos(phi), -sin(phi), 0) there.
Vec3 nominal_rigid_thrust_dir_B(double phi_rad);

/// Hub spin rate about e_zc and the mean tether spin rate about e_zc (digest §10.7):
/// theta_dot = w_c . e_zc, theta_t dot = mean over the TAUT tethers k of
/// ((dr_k x dr_dot_k) . e_zc) / |dr_k|^2 (M_theta = 0 while all are slack).
double hub_spin_rate(const Vec3& w_hub_I, const Vec3& e_zc_I);
double tether_spin_rate(const Vec3& dr_I, const Vec3& dr_dot_I, const Vec3& e_zc_I);

/// Monitoring angles of eq. (21): alpha_k = pi - acos(dr . e_xk / |dr|) (satellite relative to
/// its tether) and alpha_ck = acos(dr . r_ck / (|dr| |r_ck|)) (tether relative to the hub
/// attachment radius). Arguments are clamped to [-1, 1] against round-off.
double alpha_satellite(const Vec3& dr_I, const Vec3& e_xk_I);
double alpha_hub(const Vec3& dr_I, const Vec3& r_ck_I);
/// Angle between tether k and the outward normal of the hub surface at its attachment,
/// n = r_ck - centre (hub axes rotated to OXYZ by C_BI). Unlike alpha_ck of eq. (21) (measured
/// from the CM), this is the contact geometry: the straight tether leaves the surface point at
/// this angle, so it lies on the surface at 90 deg and would pass through the hub beyond, at
/// any length. Equals alpha_ck when the CM is at the centre. 0 for an attachment at the centre.
double hub_surface_angle(const SpatialHub& hub, const SpatialSatellite& sat, const Mat3& C_hub_BI, const Vec3& dr_I);

/// Gap between the bodies of rigid satellite k and the hub, both taken as spheres (paper Table 1:
/// the hub's "radius r"; Table 2: r_k the satellite's "characteristic size"): the hub's radius
/// is |r_ck - centre| (its attachment lies on the surface), the satellite's |attach_B| (the
/// tether leaves its surface at r_k from its CM). gap = |r_SH - C^T centre| - (R_hub + R_sat),
/// r_SH the satellite CM relative to the hub CM in OXYZ. Negative: the bodies overlap. A point
/// mass has no body (and its attachment entering the hub turns its tether past 90 deg from the
/// surface normal, hub_surface_angle): +infinity.
double hub_body_gap_m(const SpatialHub& hub, const SpatialSatellite& sat, const Mat3& C_hub_BI, const Vec3& r_SH_I);

/// Gap between the bodies of two rigid satellites, spheres of radius |attach_B| about their CMs
/// at r_a, r_b (relative to the hub CM, OXYZ): |r_a - r_b| - (R_a + R_b). +infinity when either
/// is a point mass or has no size.
double satellite_body_gap_m(const SpatialSatellite& a, const Vec3& r_a_I, const SpatialSatellite& b, const Vec3& r_b_I);

/// Formation spin rate: Omega = sum m_k (rho_k x rho_dot_k) / sum m_k |rho_k|^2, rho_k the
/// satellite CMs relative to the system CM. Exact for a rigid planar formation spinning about its
/// normal; its component along the spin axis is the recorded "formation spin rate".
Vec3 formation_spin_rate_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x);

/// Stage 1: attitudes, attachment points, Delta r_k and its rate, tensions (with the modes).
/// Returns false if a tether length is zero or non-finite (the RHS then asks for a retry).
bool spatial_kinematics(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                        const double* x, SpatialWorkspace& ws);

/// Full right-hand side: kinematics, forces and torques (eq. (11), (19), (25)), translational
/// (12), rotational (17) and kinematic (18) equations, deployer dynamics (15). Returns false if
/// the state is outside the model's domain (zero tether length, non-finite values).
bool spatial_derivatives(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                         const SpatialInputs& inputs, const double* x, double* xdot, SpatialWorkspace& ws);

// ---- invariants (audit and tests) ----------------------------------------------------------------

/// Total linear momentum in OXYZ [N s] (reel inertia carries none: it is internal to the hub).
Vec3 linear_momentum_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x);
/// Total angular momentum about the OXYZ origin [N m s], bodies' spins included.
Vec3 angular_momentum_origin_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x);
/// Total angular momentum (hub, satellites, their spins) about the system CM, OXYZ. Built from
/// the relative coordinates, not as H_origin - M R_cm x V_cm (that difference of 1e13 kg m^2/s
/// terms would cost ~1e-3 of a 6e6 kg m^2/s formation). Its direction is the axis the formation
/// spins about (issue 18 §3).
Vec3 angular_momentum_cm_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x);
/// Kinetic + gravitational + elastic (taut tethers) + reel kinetic energy [J].
double total_energy(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                    const double* x);

// ---- quaternion attitude state (issue 18 §5)
/// The attitude quaternion q_BI stored at x + offset (scalar first).
inline math::Quat load_quat(const double* p) { return math::Quat(p[0], p[1], p[2], p[3]); }
/// The attitude the physics uses: C_BI(q / |q|) = C_BI(q) / |q|^2 (math::dcm_from_quat is a
/// quadratic form in q). The stored q is integrated by the linear dq/dt = q (x) (0, w) / 2, whose
/// exact flow keeps |q|; the integration error changes |q| a little, and that changes nothing
/// physical here, so no re-normalisation event is needed (the nine-entry DCMs the state held
/// until issue 18 §5 needed one, and were read after a Bjorck-Bowie step).
inline Mat3 attitude_dcm(const math::Quat& q) { return math::dcm_from_quat(q) / q.squaredNorm(); }
inline Mat3 load_attitude(const double* p) { return attitude_dcm(load_quat(p)); }
/// Stores the attitude C_BI (a rotation) as its quaternion (math::quat_from_dcm, q0 >= 0).
inline void store_attitude(const Mat3& C_BI, double* p) {
  const math::Quat q = math::quat_from_dcm(C_BI);
  for (int i = 0; i < 4; ++i) p[i] = q[i];
}
inline void store_quat(const math::Quat& q, double* p) {
  for (int i = 0; i < 4; ++i) p[i] = q[i];
}

inline Vec3 load3(const double* p) { return Vec3(p[0], p[1], p[2]); }
inline void store3(const Vec3& v, double* p) {
  p[0] = v.x();
  p[1] = v.y();
  p[2] = v.z();
}

}  // namespace kosmodyn::models
