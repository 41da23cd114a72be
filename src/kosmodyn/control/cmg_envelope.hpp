#pragma once
// Envelopes of a CMG cluster (book §5.6; digest reference/book_ch5.md §1.10–§1.12, G12–G15, V1, V5):
//  * the momentum envelope S = { G sum g_i(beta_i) }: its support function
//      h_S(r) = G sum_i (1 - (h_i . r)^2)^(1/2)   (each g_i sweeps the unit circle perpendicular to h_i),
//    the momentum-utilisation coefficient chi_r = h_S(r)/(n G) (book §4.6.2/§5.6.1), the closed form
//    of the two-pair surface, saturation detection;
//  * the torque envelope W (book §5.6.2): the zonotope sum_i [-G lambda*, G lambda*] m_i at the
//    current beta (built by the wheel-set zonotope code, momentum_envelope.hpp);
//  * moment characteristics (book §5.6.3, §5.7.2, §5.9): the largest torque along r as the momentum
//    moves along a path;
//  * singular surfaces (internal and external) as point sets for plotting: at a singular state every
//    torque direction m_i is perpendicular to a direction u, so g_i = e_i unit(u - (h_i.u) h_i) with
//    e_i = +-1; all e_i = +1 is the envelope (saturation), mixed signs the internal surfaces.
#include <Eigen/Core>
#include <vector>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/momentum_envelope.hpp"

namespace kosmodyn::control {

/// h_S(r) [N m s]; r non-zero (normalised here).
double cmg_support_function(const CmgCluster& c, const Vec3& direction_B);
/// chi_r = h_S(r) / (n G).
double cmg_chi(const CmgCluster& c, const Vec3& direction_B);
struct CapacityRange {
  double min_Nms = 0, max_Nms = 0;
  Vec3 min_direction_B = Vec3::UnitX(), max_direction_B = Vec3::UnitX();
};
/// Smallest and largest support value over all directions: a Fibonacci sphere of `samples` points,
/// then a local pattern search from the best samples.
CapacityRange cmg_capacity_range(const CmgCluster& c, int samples = 20000);

/// Two-pair system (normalised, G = 1): the curved part of S, |x| = (4 - y^2)^(1/2) + (4 - z^2)^(1/2)
/// for |y|, |z| <= 2 (digest §1.10: needs x^2 + z^2 >= 4 AND x^2 + y^2 >= 4, §6 item 9).
double two_pair_envelope_x(double y, double z);
/// The book's surface equation x^2 + y^2 + z^2 - 2[(4 - y^2)(4 - z^2)]^(1/2) - 8 (0 on the curved part).
double two_pair_envelope_residual(double x, double y, double z);

enum class CmgSingularity { None, Internal, External };
struct SingularityClass {
  CmgSingularity kind = CmgSingularity::None;
  double min_singular_value = 0;  ///< sigma_min(A)
  Vec3 singular_direction_B = Vec3::UnitX();  ///< u: the eigenvector of A A^T for sigma_min^2
};
/// None when sigma_min(A) > tol; External (saturation: H on the boundary of S) when every g_i . u has
/// the same sign (or 0); Internal otherwise.
SingularityClass classify_singularity(const CmgCluster& c, const CmgVector& beta_rad, double tol = 1e-6);
/// 1 - |H| / h_S(H/|H|): 0 when the momentum is saturated along its own direction, 1 at H = 0.
double saturation_margin(const CmgCluster& c, const CmgVector& beta_rad);

/// The singular momentum for direction u and signs e (e_i = +-1), normalised (G = 1); throws when
/// some h_i is parallel to u (that CMG's g_i is then free).
Vec3 singular_momentum(const CmgCluster& c, const Vec3& u_B, const Eigen::VectorXi& signs);
struct SingularSurfacePoint {
  Vec3 H_normalised;   ///< the singular momentum / G
  Vec3 direction_B;    ///< u
  int pattern = 0;     ///< bit i set: e_i = -1 (pattern 0: the envelope)
  bool external = false;
};
/// Points of every singular surface for `directions` Fibonacci directions u and every sign pattern
/// with e_1 = +1 (the others give -H for -u); n <= 10. Directions with |h_i x u| < 1e-6 are skipped.
std::vector<SingularSurfacePoint> singular_surface_points(const CmgCluster& c, int directions);

/// The torque envelope W at beta: the zonotope of the m_i with limits G lambda* (needs the m_i to span 3-D).
Envelope cmg_torque_envelope(const CmgCluster& c, const CmgVector& beta_rad);
/// Largest torque along r at the current beta: G lambda* sum |r . m_i| (the support function of W) [N m].
double cmg_max_torque_along(const CmgCluster& c, const CmgVector& beta_rad, const Vec3& direction_B);

// Moment characteristics (normalised torque m / lambda*, momentum x = H/G):
/// The pair, symmetric motion along Ox: (M_x/(G lambda*))^2 + (H_x/G)^2 = 4 (book §5.6.3, Fig. 5.41).
double pair_moment_characteristic(double x);
/// Three parallel CMGs with the symmetric law along r = g_j: m(g) = [4 - (g - 1)^2]^(1/2) (book §5.7.2).
double three_parallel_characteristic_along_gj(double g);
/// Four CMGs, program 1 (book §5.9, Fig. 5.61, corrected (5.48)): m_x = (16 sin^2 a - x^2)^(1/2) for
/// x <= 4 sin^2 a, (4 - (x - 2)^2)^(1/2) beyond; the arcs meet at x = 4 sin^2 a, m_x = 2 sin 2a.
double four_cmg_moment_characteristic(double x, double alpha_rad);

}  // namespace kosmodyn::control
