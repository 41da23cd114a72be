#pragma once
// A cluster of identical single-gimbal CMGs (book §5.1, §5.5.1, §5.7; digest
// reference/book_ch5.md §1.1, §1.13, G2, G3, G5): any geometry given by the gimbal axes h_i and
// the reference rotor directions g_ref,i (beta_i = 0), and the presets the book uses.
//
// Conventions (digest §0): g_i(beta_i) = cos beta_i g_ref,i + sin beta_i (h_i x g_ref,i),
// dg_i/dbeta_i = h_i x g_i, torque direction m_i = -h_i x g_i (5.30). The cluster momentum is
// H = G sum g_i = G g, and the torque on the body (5.4), (5.7):
//   M = G A lambda - omega x H,   A = [m_1 ... m_n]   (3 x n, "B" in (5.7), "A" in (5.28)).
// The steering laws realise a commanded body torque u by solving A lambda = u/G + omega x g
// (digest A1, the fixed-base rate "m_fixed").
//
// Per-step calls allocate nothing: the matrices have a fixed maximum size kMaxCmgs (Eigen's
// MaxColsAtCompileTime), so a 4- or 6-CMG cluster lives on the stack.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

inline constexpr int kMaxCmgs = 12;  ///< Mir carried 12 (two 6-CMG systems, book §5.1)
using CmgMatrix = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxCmgs>;
using CmgVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCmgs, 1>;

struct CmgCluster {
  CmgMatrix gimbal_axes_B;   ///< h_i, unit, columns
  CmgMatrix spin_refs_B;     ///< g_ref,i, unit, perpendicular to h_i
  double momentum_Nms = 1.0;                               ///< G of each CMG
  double gimbal_rate_limit_rad_s = 0.20943951023931956;    ///< lambda*, each gimbal (12 deg/s)
  int size() const { return static_cast<int>(gimbal_axes_B.cols()); }
};

/// Builds and checks a cluster: 1 <= n <= kMaxCmgs columns, unit axes (normalised when within 1e-6
/// of unit length, else thrown), g_ref,i perpendicular to h_i (to 1e-9), G and lambda* > 0.
CmgCluster make_cmg_cluster(const Eigen::Matrix3Xd& gimbal_axes_B, const Eigen::Matrix3Xd& spin_refs_B,
                            double momentum_Nms, double gimbal_rate_limit_rad_s);

/// Throws std::invalid_argument when beta has the wrong size or a non-finite entry.
void check_gimbal_angles(const CmgCluster& c, const CmgVector& beta_rad, const char* function);

/// g_i (columns).
CmgMatrix spin_directions(const CmgCluster& c, const CmgVector& beta_rad);
/// g = sum g_i (normalised momentum, H / G).
Vec3 normalised_momentum(const CmgCluster& c, const CmgVector& beta_rad);
/// H = G sum g_i [N m s].
Vec3 cluster_momentum_B(const CmgCluster& c, const CmgVector& beta_rad);
/// A = [m_1 ... m_n], m_i = -h_i x g_i (normalised: the body torque is G A lambda - omega x H).
CmgMatrix torque_jacobian(const CmgCluster& c, const CmgVector& beta_rad);
/// dH/dt in body axes for gimbal rates lambda: G sum lambda_i h_i x g_i = -G A lambda [N m].
Vec3 cluster_momentum_rate_B(const CmgCluster& c, const CmgVector& beta_rad, const CmgVector& rates_rad_s);
/// Torque on the body M = -dH*/dt - omega x H (5.4) [N m].
Vec3 cluster_body_torque_B(const CmgCluster& c, const CmgVector& beta_rad, const CmgVector& rates_rad_s,
                           const Vec3& w_B);
/// The fixed-base rate the steering must realise: m = u/G + omega x g, so that
/// G A lambda - omega x H = u (digest A1) [1/s].
Vec3 required_fixed_base_torque(const CmgCluster& c, const CmgVector& beta_rad, const Vec3& u_B, const Vec3& w_B);
/// Every rate scaled by one factor so that max |lambda_i| <= lambda* (keeps the torque direction;
/// digest A5 item 6); returns the factor applied (1 when within the limit).
double scale_to_rate_limit(const CmgCluster& c, CmgVector& rates_rad_s);

/// Variable-speed CMGs (VSCMG, as Basilisk models them; not in the book): the rotor momentum of CMG i
/// is J_s Omega_i g_i, so the body torque gains the wheel-mode term:
///   M = -sum J_s Omega_i' g_i + sum J_s Omega_i beta_i' m_i - omega x H   [N m].
/// (c.momentum_Nms is not used: the momenta come from J_s Omega_i.)
Vec3 vscmg_body_torque_B(const CmgCluster& c, const CmgVector& beta_rad, const CmgVector& wheel_speed_rad_s,
                         double spin_inertia_kgm2, const CmgVector& gimbal_rates_rad_s, const CmgVector& wheel_accel_rad_s2,
                         const Vec3& w_B);

// ---- presets (angles: the book's; G and lambda* are arguments) --------------------------------
/// The pair (book §5.5.1, §5.8; book_ch1 §2.8): gimbals along +z, g_ref = +x, so
/// g_i = (cos beta_i, sin beta_i, 0). The scissored pair of book_ch1 T3 starts at beta = (pi/2, -pi/2).
CmgCluster pair_cluster(double G, double lambda_max);
/// n CMGs with parallel gimbals along +z ("typical group", book §5.7.2), g_ref = +x.
CmgCluster parallel_cluster(int n, double G, double lambda_max);
/// The two-pair ("square", "kratnaya") system of Fig. 5.48 (digest §0, §1.13): CMGs 1, 2 with
/// h = +z, CMGs 3, 4 with h = -y, all g_ref = +x, so g_1,2 = (cos, sin, 0), g_3,4 = (cos, 0, sin).
CmgCluster two_pair_cluster(double G, double lambda_max);
/// The four-CMG pyramid: gimbal axes at the skew angle theta from +z (theta = 54.7356 deg =
/// arccos(1/sqrt3) is the octahedron, digest §1.1), azimuths azimuth0 + k 90 deg; g_ref,i =
/// unit(z x h_i) (horizontal, summing to zero at beta = 0).
CmgCluster pyramid_cluster(double G, double lambda_max, double skew_rad = 0.95531661812450919,
                           double azimuth0_rad = 0.78539816339744831);
/// Regular-polyhedron layouts (digest §1.1, G3): gimbal axes perpendicular to the non-parallel faces.
/// 4: octahedron (cube diagonals (+-1, +-1, 1)/sqrt3 = the 54.74 deg pyramid); 6: dodecahedron as on
/// Mir (one gimbal along Ox, five at arctan 2 = 63.435 deg from Ox, 72 deg apart); 10: icosahedron
/// (the ten 3-fold axes). g_ref,i = unit(e x h_i) with e the coordinate axis least aligned with h_i.
CmgCluster polyhedral_cluster(int faces_n, double G, double lambda_max);
/// "pair", "parallel3", "two_pair", "pyramid", "octahedron", "dodecahedron", "icosahedron".
CmgCluster named_cmg_cluster(const std::string& name, double G, double lambda_max);
std::vector<std::string> named_cmg_cluster_names();

}  // namespace kosmodyn::control
