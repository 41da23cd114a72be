#pragma once
// Mass properties of rigid bodies: inertia tensors, primitives, parallel axes, composites,
// principal axes (book ch. 2 §2.1 and §2.2.1; digest reference/book_ch2.md).
//
// Conventions
//  * Products of inertia are the book's sums, POSITIVE as defined: I_xy = sum m x y,
//    I_xz = sum m x z, I_yz = sum m y z (book §2.1; the printed "sum m z y_i" for I_yz is read
//    sum m y z, digest §5 item 1). The tensor carries them with a minus sign:
//        | I_x   -I_xy  -I_xz |
//    J = | -I_xy  I_y   -I_yz |
//        | -I_xz -I_yz   I_z  |
//  * A tensor is "about a point, in axes": names say which (J_C_B: about the centre of mass C,
//    in body axes B). SI: kg, m, kg m^2.
//  * Frame changes use the project's passive matrices (docs/conventions.md): C_BP takes P
//    components to B components, v_B = C_BP v_P, and J_B = C_BP J_P C_BP^T (book §2.2.1,
//    I = A I0 A^T with A the base-to-body matrix).
//
// Validity (book §2.1 "properties", digest §5 item 2): every mass distribution gives a
// symmetric, positive semi-definite tensor whose principal moments obey the triangle
// inequalities I_a + I_b >= I_c. The book prints strict ">", but a planar lamina gives
// equality (I_z = I_x + I_y), so the check is ">= with a tolerance". Positive DEFINITE is a
// further requirement of the dynamics (a point mass or a thin rod about its own axis has a
// zero moment and cannot be a rigid body's tensor): see RigidBodyModel.
#include <cstddef>
#include <span>
#include <string>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models {

using math::Mat3;
using math::Vec3;

/// Default relative tolerance of the validity checks, relative to the trace of the tensor.
/// Large enough for tensors typed from data sheets with ~12 significant digits, small enough
/// to reject a genuinely unphysical tensor.
inline constexpr double kInertiaRelTol = 1e-9;

/// Result of checking a 3x3 matrix as an inertia tensor. All flags use the tolerance
/// rel_tol * max(trace, tiny).
struct InertiaCheck {
  bool finite = false;
  bool symmetric = false;
  bool positive_semidefinite = false;
  bool positive_definite = false;
  bool triangle_inequalities = false;  ///< I_a + I_b >= I_c for the principal moments
  Vec3 principal_moments = Vec3::Zero();  ///< ascending
  std::string message;  ///< empty when physically realisable, else what failed and by how much

  /// Symmetric, PSD and triangle inequalities: some mass distribution has this tensor.
  bool physically_realisable() const { return finite && symmetric && positive_semidefinite && triangle_inequalities; }
};

InertiaCheck check_inertia(const Mat3& J, double rel_tol = kInertiaRelTol);

/// A physically realisable inertia tensor (checked on construction). Stored exactly symmetric.
class InertiaTensor {
 public:
  /// Zero tensor (a point mass about itself).
  InertiaTensor() = default;
  /// From the 3x3 matrix (off-diagonal = MINUS the book's products). Throws
  /// std::invalid_argument with the check's message when not physically realisable.
  explicit InertiaTensor(const Mat3& J, double rel_tol = kInertiaRelTol);
  /// From the book's moments and positive products I_xy = sum m x y etc. (book §2.1).
  static InertiaTensor from_moments_and_products(double I_x, double I_y, double I_z, double I_xy, double I_xz,
                                                 double I_yz, double rel_tol = kInertiaRelTol);
  /// Principal (diagonal) tensor diag(I_x, I_y, I_z).
  static InertiaTensor diagonal(double I_x, double I_y, double I_z, double rel_tol = kInertiaRelTol);

  const Mat3& matrix() const { return J_; }
  double I_x() const { return J_(0, 0); }
  double I_y() const { return J_(1, 1); }
  double I_z() const { return J_(2, 2); }
  /// Book products, positive as sums: I_xy = sum m x y = -J(0,1).
  double I_xy() const { return -J_(0, 1); }
  double I_xz() const { return -J_(0, 2); }
  double I_yz() const { return -J_(1, 2); }
  /// Polar moment about the origin, I_O = sum m r^2 = (I_x + I_y + I_z) / 2 (book §2.1).
  double polar_moment() const { return 0.5 * J_.trace(); }

 private:
  Mat3 J_ = Mat3::Zero();
};

/// Mass, centre of mass and central inertia of a body, all in one set of axes (call them B).
struct MassProperties {
  double mass_kg = 0.0;
  Vec3 r_C_B = Vec3::Zero();  ///< centre of mass relative to the frame origin, B axes [m]
  InertiaTensor J_C_B;        ///< about the centre of mass, B axes [kg m^2]
};

/// Axis of symmetry of an axisymmetric primitive. The book takes the spin (symmetry) axis as
/// Ox (Example 2.1, Fig. 2.5), hence the default.
enum class Axis { X = 0, Y = 1, Z = 2 };

// ---- primitives (centre of mass at the origin, symmetry axes = frame axes) ----------------
// Each throws std::invalid_argument for a non-positive mass or a negative / inconsistent size.

MassProperties point_mass(double mass_kg);
/// Solid homogeneous sphere: I = (2/5) m R^2 about every axis.
MassProperties solid_sphere(double mass_kg, double radius_m);
/// Solid homogeneous cylinder (a disc when length << radius), radius R, length (axial
/// thickness) H: axial I = m R^2 / 2 (book §2.1, eq. (2.3) with R0 = 0), transverse
/// I = m (3 R^2 + H^2) / 12.
MassProperties solid_cylinder(double mass_kg, double radius_m, double length_m, Axis axis = Axis::X);
/// Annular ring / hollow cylinder (the book's ring flywheel of Example 2.1), inner radius R0,
/// outer radius R, axial thickness H: axial I = m (R^2 + R0^2) / 2 (book eq. (2.3)), transverse
/// I = m (3 (R^2 + R0^2) + H^2) / 12. 0 <= R0 < R.
MassProperties annular_cylinder(double mass_kg, double inner_radius_m, double outer_radius_m, double length_m,
                                Axis axis = Axis::X);
/// The same from density and geometry: m = pi rho H (R^2 - R0^2) (book eq. (2.2)).
MassProperties annular_cylinder_from_density(double density_kg_m3, double inner_radius_m, double outer_radius_m,
                                             double length_m, Axis axis = Axis::X);
/// Thin-walled open tube of radius R and length H (wall thickness -> 0; the book's model of a
/// spacecraft shell, §2.1): axial I = m R^2, transverse I = m R^2 / 2 + m H^2 / 12.
MassProperties thin_walled_cylinder(double mass_kg, double radius_m, double length_m, Axis axis = Axis::X);
/// Rectangular box (parallelepiped) h1 x h2 x h3 along x, y, z (book Example 2.2):
/// I_x = m (h2^2 + h3^2)/12, I_y = m (h1^2 + h3^2)/12, I_z = m (h1^2 + h2^2)/12.
/// A plate is a box with one size zero (then the triangle inequality holds with equality).
MassProperties box(double mass_kg, double size_x_m, double size_y_m, double size_z_m);

// ---- closed-form helpers of book §2.1 (used by sizing tools and the worked examples) -------
/// Mass of the annular flywheel, book eq. (2.2): M = pi rho H (R^2 - R0^2).
double annular_flywheel_mass(double density_kg_m3, double inner_radius_m, double outer_radius_m, double thickness_m);
/// Axial moment of the annular flywheel from density, book eq. (2.1): I = pi rho H (R^4 - R0^4) / 2.
double annular_flywheel_axial_inertia(double density_kg_m3, double inner_radius_m, double outer_radius_m,
                                      double thickness_m);
/// Radius of gyration r = sqrt(I / M) (book §2.1).
double radius_of_gyration(double moment_kgm2, double mass_kg);

// ---- transformations -----------------------------------------------------------------------
/// Moment of inertia about the axis through the reference point with direction `axis`
/// (normalised here; throws for a zero vector): I_r = r^T J r (book eq. (2.5)).
double moment_about_axis(const InertiaTensor& J, const Vec3& axis);
/// Same tensor in other axes: J_B = C_BA J_A C_BA^T (book §2.2.1, I = A I0 A^T). C_BA must be a
/// rotation (checked to 1e-9; throws otherwise).
InertiaTensor rotate_inertia(const InertiaTensor& J_A, const Mat3& C_BA);
/// Parallel-axis (Huygens-Steiner) theorem with products, book eq. (2.4):
/// J_O = J_C + m (|d|^2 1 - d d^T), d = r_C - r_O, i.e. I_X = I_x + m (d_y^2 + d_z^2) and
/// I_XY = I_xy + m d_x d_y for the book's positive products.
InertiaTensor inertia_about_point(const MassProperties& body, const Vec3& r_O_B);
/// Inverse direction: the central tensor from a tensor about a point O.
InertiaTensor central_inertia_from_point(const InertiaTensor& J_O_B, double mass_kg, const Vec3& r_C_B,
                                         const Vec3& r_O_B);

/// A part placed in the assembly frame B: its own mass properties in its axes P, the position
/// of the P origin in B and the orientation C_BP (v_B = C_BP v_P).
struct PlacedPart {
  MassProperties part_P;
  Vec3 r_P_B = Vec3::Zero();
  Mat3 C_BP = Mat3::Identity();
};
/// The part's mass properties expressed in the assembly frame B.
MassProperties place_part(const PlacedPart& part);
/// Sum of parts already expressed in the same frame (book §2.1 additivity plus eq. (2.4)):
/// total mass, mass-weighted centre, and the central tensor of the assembly. Throws for an
/// empty list or a non-positive total mass.
MassProperties combine(std::span<const MassProperties> parts_B);
/// place_part on each part, then combine.
MassProperties composite(std::span<const PlacedPart> parts);

/// Principal axes. moments ascending (minor, intermediate, major); C_PB has the principal
/// axes as rows (in B components), so J_P = C_PB J_B C_PB^T = diag(moments) and C_PB is a
/// proper rotation (det = +1; Eigen's eigenvectors are re-signed to make it right-handed).
struct PrincipalAxes {
  Vec3 moments = Vec3::Zero();
  Mat3 C_PB = Mat3::Identity();
};
PrincipalAxes principal_axes(const InertiaTensor& J_B);

}  // namespace kosmodyn::models
