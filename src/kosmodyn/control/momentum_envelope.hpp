#pragma once
// Momentum (and torque) envelopes of a set of reaction wheels: the zonotope
//   S = { sum_k H_k a_k : -h_k <= H_k <= h_k }
// of the wheels' unit spin axes a_k (body axes) and per-wheel limits h_k (book §4.6.2, digest
// reference/book_ch3_4.md §2.9, A4 item 7, V6, V7, §7 items 14-18). With h_k = the wheels'
// momentum limits J_k Omega_max,k it is the momentum envelope; with h_k = their torque limits it is
// the torque envelope (the same set of wheel torques m_k, |m_k| <= M_max,k, book (4.4)). One
// function computes both; EnvelopeQuantity only names the unit.
//
// The geometry (a zonotope is the Minkowski sum of the segments [-h_k a_k, h_k a_k]):
//  * every face is parallel to at least two non-parallel axes a_i, a_j; its outward normal is
//    n = +-(a_i x a_j)/|a_i x a_j| and its plane is n.x = sum_k h_k |n.a_k| (the support value):
//    the wheels in the face's plane (n.a_k = 0) are free on the face, every other wheel is
//    saturated at sign(n.a_k) h_k (the book's "faces: 2 wheels saturated" for 4 wheels);
//  * a face parallel to three or more axes (coplanar axes) is one polygon with 2m sides, not
//    m(m-1)/2 rhombi, and axes that are parallel (or opposite) act as one segment with the summed
//    limit; both are merged here, so faces, edges and vertices are the polytope's own;
//  * the volume is 8 sum_{i<j<k} h_i h_j h_k |det(a_i, a_j, a_k)| (the zonotope's
//    parallelepiped tiling; digest §7 item 16, the corrected 4-wheel value 128 sqrt3/9 H*^3);
//  * the inscribed radius is the smallest support value over the faces, the circumscribed radius
//    the largest vertex norm (digest §2.9: r and R);
//  * the directional capacity H(r) is the largest s with s r in S (the radial function): the
//    smallest support/(n.r) over the faces with n.r > 0;
//  * the book's momentum utilisation coefficients (digest §2.9, its ref. [92]):
//    chi_r = H_r / sum_k h_k, chi_min = r / sum h_k, chi_max = R / sum h_k.
//
// Wheels with a zero limit (failed wheels, digest §2.9: the 6-wheel envelope after failures) are
// left out of the geometry; the remaining ones must still span three dimensions.
//
// Pure functions of plain data; arguments are checked and std::invalid_argument names what was
// wrong. SI: momentum in N m s, torque in N m, directions as unit vectors in body axes.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

/// What the limits are: it changes only the unit the envelope is reported in.
enum class EnvelopeQuantity {
  Momentum,  ///< h_k = J_k Omega_max,k [N m s]
  Torque,    ///< h_k = M_max,k [N m]
};
/// "momentum" or "torque".
std::string quantity_name(EnvelopeQuantity q);
/// "N m s" or "N m".
std::string quantity_unit(EnvelopeQuantity q);

/// One segment of the Minkowski sum: the wheels whose axes are parallel (or opposite) to
/// `direction_B`, with their limits added.
struct EnvelopeGenerator {
  Vec3 direction_B = Vec3::UnitX();  ///< unit; the axis of the first of its wheels
  double limit = 0.0;                ///< sum of the wheels' limits [unit of the quantity]
  std::vector<std::size_t> wheels;   ///< wheel indices (columns of the axes matrix)
  std::vector<int> orientation;      ///< per wheel of `wheels`: +1 axis along direction_B, -1 opposite
};

/// One face of the zonotope: a centrally symmetric convex polygon with 2m sides, m = the number of
/// generators parallel to it (m = 2: a parallelogram, a rhombus for equal limits).
struct EnvelopeFace {
  Vec3 normal_B = Vec3::UnitX();            ///< outward unit normal
  double support = 0.0;                     ///< n . x on the face: its distance from the centre
  std::vector<std::size_t> generators;      ///< the generators in the face's plane (free on it)
  std::vector<std::size_t> vertices;        ///< into Envelope::vertices, counter-clockwise about normal_B
  Vec3 centre_B = Vec3::Zero();             ///< the face's centre (every free wheel at 0)
};

/// One edge: a translate of the segment 2 h_g d_g of one generator g.
struct EnvelopeEdge {
  std::array<std::size_t, 2> vertices{};  ///< into Envelope::vertices
  std::size_t generator = 0;              ///< the generator it is parallel to (the one free wheel group on it)
};

struct Envelope {
  EnvelopeQuantity quantity = EnvelopeQuantity::Momentum;
  Eigen::Matrix3Xd axes_B;  ///< the wheels' unit axes as given, one column a wheel
  Eigen::VectorXd limits;   ///< the wheels' limits as given (0: a failed wheel)
  std::vector<EnvelopeGenerator> generators;
  std::vector<EnvelopeFace> faces;
  std::vector<Vec3> vertices_B;
  /// Per vertex: the saturation sign of every generator (+1, -1) that gives it,
  /// vertex = sum_g sign_g limit_g direction_g.
  std::vector<std::vector<int>> vertex_signs;
  std::vector<EnvelopeEdge> edges;
  double volume = 0.0;                ///< [unit^3]
  double inscribed_radius = 0.0;      ///< r = min face support [unit]
  double circumscribed_radius = 0.0;  ///< R = max vertex norm [unit]
  double total_limit = 0.0;           ///< sum_k h_k [unit] (the chi denominator)
  double chi_min = 0.0;               ///< r / sum h_k (book §4.6.2, its ref. [92])
  double chi_max = 0.0;               ///< R / sum h_k
  std::size_t working_wheels = 0;     ///< wheels with a limit > 0
};

/// The envelope of the wheels with unit axes `axes_B` (3 x N, N >= 3, body axes) and limits
/// `limits` (N values >= 0, 0 marks a failed wheel). Throws std::invalid_argument when an axis is
/// not a finite unit vector, a limit is negative or not finite, the sizes differ, or the axes of
/// the working wheels do not span three dimensions (the envelope would be flat).
Envelope compute_envelope(const Eigen::Matrix3Xd& axes_B, const Eigen::VectorXd& limits,
                          EnvelopeQuantity quantity = EnvelopeQuantity::Momentum);

/// Support value h(d) = max over S of d.x = sum_k h_k |d.a_k| for a direction d (normalised here;
/// non-zero). The book's axis "capacity" formulas H_x* = 4H* cos(alpha), H_y* = 2H* sin(alpha)
/// (sin b1 + cos b1) (digest §2.9, corrected) are this width; it equals the capacity along d only
/// where the farthest point of S in d lies on the line through d (beta1 = pi/4 for the pyramid).
double support(const Envelope& e, const Vec3& direction_B);

/// Directional capacity H(d): the largest s with s d/|d| in S [unit]. Throws for d = 0.
double capacity(const Envelope& e, const Vec3& direction_B);

/// The book's chi_d = H(d) / sum_k h_k.
double chi(const Envelope& e, const Vec3& direction_B);

/// True when x is in S, with a tolerance rel_tol * sum h_k on every face plane.
bool contains(const Envelope& e, const Vec3& x_B, double rel_tol = 1e-12);

/// Where a point lies relative to S.
enum class PointClass { Interior, Face, Edge, Vertex, Outside };
std::string point_class_name(PointClass c);  ///< "interior", "face", ...

struct PointClassification {
  PointClass kind = PointClass::Interior;
  std::vector<std::size_t> active_faces;  ///< faces whose plane the point lies on (within the tolerance)
  /// Per wheel: +1 / -1 saturated at +h_k / -h_k, 0 free (or failed, or not on the boundary).
  std::vector<int> wheel_saturation;
  std::size_t saturated_wheels = 0;
};

/// Classifies x: outside, interior, or on the boundary on a face (one active face plane), an edge
/// (two) or a vertex (three or more), a plane counting as active when |n.x - support| <=
/// rel_tol * sum h_k. On the boundary it names the saturated wheels: every wheel not in the
/// plane of all active faces is at its limit (digest A4 item 7: for 4 wheels a face has 2
/// saturated, an edge 3, a vertex 4).
PointClassification classify_point(const Envelope& e, const Vec3& x_B, double rel_tol = 1e-9);

// ---- axis sets of the book (unit axes as columns, body axes) -----------------------------------

/// The book's cone half-angle alpha* = arctan sqrt 2 = 54.7356 deg: equal axial capacities of the
/// 4-wheel pyramid (digest §2.9), and the 5- and 6-wheel cones of the same section.
double book_cone_half_angle_rad();

/// Wheels on a cone: a_k = cos(alpha) c + sin(alpha) (cos(b_k) u + sin(b_k) w), b_k = beta1 +
/// 2 pi k / n, with (c, u, w) = (x, y, z) for cone_axis 0 (book §4.6.2: h_i1 = cos alpha,
/// h_i2 = sin alpha cos b_i, h_i3 = sin alpha sin b_i), (y, z, x) for 1 and (z, x, y) for 2 (the
/// 6-wheel cone of book §4.1 lies along Oy; digest §7 item 20). n >= 3, 0 < alpha < pi/2.
Eigen::Matrix3Xd cone_axes(int n, double alpha_rad, double beta1_rad = 0.0, int cone_axis = 0);

/// The 4-wheel pyramid of book §4.6.2 about x: cone_axes(4, alpha, beta1). The book's layout is
/// alpha = arctan sqrt 2, beta1 = pi/4: A = (1/sqrt3)[[1,1,1,1],[1,-1,-1,1],[1,1,-1,-1]] (4.9).
Eigen::Matrix3Xd pyramid4_axes(double alpha_rad, double beta1_rad);

/// Three wheels along the body axes (book §4.1, Fig. 4.1).
Eigen::Matrix3Xd orthogonal3_axes();

/// The "3 + 1" standby scheme (book §4.1, Fig. 4.2): three wheels along the body axes and a fourth
/// at equal angles to them, (1, 1, 1)/sqrt 3.
Eigen::Matrix3Xd standby_3_plus_1_axes();

/// A named axis set: "orthogonal3", "pyramid4" (alpha*, beta1 = pi/4), "cone5", "cone6" (alpha*,
/// beta1 = 0, cone along x), "standby3+1". Throws std::invalid_argument for another name, listing
/// the names.
Eigen::Matrix3Xd named_axis_set(const std::string& name);
std::vector<std::string> named_axis_set_names();

}  // namespace kosmodyn::control
