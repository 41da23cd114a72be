#pragma once
// CMG steering and tuning laws (book §5.5.1, §5.7; digest reference/book_ch5.md §1.8, §1.13,
// A1–A9, G5–G12): the maps from a commanded torque to gimbal-rate commands lambda_i.
//
// All laws here solve for the normalised fixed-base torque m (1/s, digest A1):
//   A(beta) lambda = m,   m = u/G + omega x g   (required_fixed_base_torque, cmg_cluster.hpp)
// so that the body receives M = G A lambda - omega x H = u. The book's own forms keep its
// right-hand sides: (5.6) takes u_x, u_y, omega_z in N m and rad/s; (5.10)/(5.12) take the
// normalised torque (u1, u2) = (m_x, m_y) of a parallel group; (5.15) takes m.
//
// Singular states are normal run-time states, not errors: every law reports its determinant or
// measure, returns zero rates (never NaN) when the determinant is below its threshold, and sets
// `singular`. Arguments that are malformed (sizes, NaN, tau <= 0) throw std::invalid_argument.
// Nothing allocates for clusters up to kMaxCmgs.
#include <Eigen/Core>
#include <array>
#include <optional>

#include "kosmodyn/control/cmg_cluster.hpp"

namespace kosmodyn::control {

struct SteeringResult {
  CmgVector rates_rad_s;     ///< lambda_i
  double determinant = 0.0;  ///< the law's own determinant or measure (see each law)
  bool singular = false;     ///< |determinant| below the threshold: rates set to zero
};

// ---- the pair, (5.6) (digest A2) -------------------------------------------------------------
/// Gimbals along +z, g_i = (cos beta_i, sin beta_i, 0). Realises M_x = u_x, M_y = u_y with the
/// gyroscopic terms of (5.5) for a body rate omega_z:
///   m1 = u_x/G - (y1 + y2) w_z,  m2 = -u_y/G - (x1 + x2) w_z,
///   lambda1 = (m1 x2 - m2 y2)/D,  lambda2 = -(m1 x1 - m2 y1)/D,  D = y1 x2 - x1 y2 = sin(beta1 - beta2).
/// determinant = D; singular when |D| < det_min.
SteeringResult pair_steering_cramer(double beta1_rad, double beta2_rad, double u_x_Nm, double u_y_Nm, double w_z_rad_s,
                                    double G_Nms, double det_min = 1e-9);

// ---- n parallel gimbals, (5.10) (digest A3, A4) ------------------------------------------------
/// [y_1 .. y_n; x_1 .. x_n] lambda = [u1; -u2] (gimbals along +z, (u1, u2) = the normalised torque
/// (m_x, m_y)); n = 2 is Cramer's rule (the corrected §5.7.2 form, digest §6 item 11), n > 2 the
/// minimum-norm solution lambda = B^T (B B^T)^-1 [u1; -u2] (the book's "min sum lambda^2" baseline,
/// A4). determinant = det(B B^T) (= D^2 for n = 2).
SteeringResult parallel_group_steering(const CmgVector& beta_rad, double u1, double u2, double det_min = 1e-12);

// ---- three parallel gimbals with symmetric-position regulation, (5.12) (digest A5) -------------
enum class GroupNumbering {
  CounterClockwise,  ///< beta_{k-1} < beta_k < beta_{k+1} about h: the printed sign is stabilising
  Clockwise,         ///< the book's stated beta1 > beta2 > beta3: the regulation sign is flipped (digest A5 warning)
};
struct SymmetricSteeringResult {
  SteeringResult steering;            ///< determinant = Delta of (5.12)
  std::array<double, 3> f{};          ///< symmetry functions f_k = g_k.g_{k+1} - g_k.g_{k-1}
  std::array<int, 3> chi{};           ///< the 0/1 selector flags (0 marks the middle vector)
  int middle = -1;                    ///< index of the middle vector, -1 when none (all chi = 1)
};
/// Rows: sum y_j lambda_j = u1, sum x_j lambda_j = -u2, sum chi_j lambda_j = f,
/// f = tau^-1 sum (1 - chi_j) f_j (+- by numbering), solved by the closed form (5.12) with the mixed
/// products [a b h] = a_x b_y - a_y b_x (the "h" the book's Delta line omits, digest §6 item 13).
SymmetricSteeringResult three_parallel_symmetric_steering(const std::array<double, 3>& beta_rad, double u1, double u2,
                                                         double tau_s,
                                                         GroupNumbering numbering = GroupNumbering::CounterClockwise,
                                                         double det_min = 1e-12);

/// n parallel CMGs with equal adjacent angles (the book's extension of (5.12), §5.7.2, described only in
/// words; digest G8): two momentum rows plus n - 2 regulation rows, each involving three adjacent rates.
/// The book gives no formula; this library's form: order the vectors counterclockwise into a fan (its
/// ends are the two vectors next to the largest gap) and, for every interior vector k with neighbours
/// p (before) and q (after), f_k = cos(beta_q - beta_k) - cos(beta_k - beta_p) (0 at equal angles) is
/// driven by f_k' = -f_k/tau:
///   sin(beta_k - beta_p)(lambda_k - lambda_p) - sin(beta_q - beta_k)(lambda_q - lambda_k) = -f_k/tau.
/// determinant = det of the n x n system.
SteeringResult parallel_group_equal_angle_steering(const CmgVector& beta_rad, double u1, double u2, double tau_s,
                                                   double det_min = 1e-12);

// ---- two-pair system (Fig. 5.48): tuning law (5.15) and the Delta* selectors (digest A6–A9) ----
/// The normalised state of the two-pair cluster (two_pair_cluster): x = sum x_i, y = y1 + y2,
/// z = z3 + z4, x12 = x1 + x2, x34 = x3 + x4, delta = x12 - x34, and the rhombus areas
/// f1 = |g1 x g2| = |sin(beta1 - beta2)|, f2 = |g3 x g4|.
struct TwoPairState {
  double x = 0, y = 0, z = 0, x12 = 0, x34 = 0, delta = 0, f1 = 0, f2 = 0;
};
TwoPairState two_pair_state(const std::array<double, 4>& beta_rad);

struct TwoPairSteeringResult {
  std::array<double, 4> rates_rad_s{};
  double D1 = 0.0, D2 = 0.0;  ///< sin(beta1 - beta2), sin(beta3 - beta4): |D1| = f1, |D2| = f2
  bool singular = false;      ///< a subsystem with |D| < det_min (its rates are zero)
};
/// (5.15): m4 = -(delta* - x12 + x34)/tau; m12 = (m_x + m4)/2, m34 = (m_x - m4)/2;
///   lambda1 = (m12 x2 + m_y y2)/D1, lambda2 = -(m12 x1 + m_y y1)/D1,
///   lambda3 = (m34 x4 + m_z z4)/D2, lambda4 = -(m34 x3 + m_z z3)/D2.
/// It realises A lambda = m exactly and makes x12 - x34 obey tau (x12 - x34)' + (x12 - x34) = delta*.
TwoPairSteeringResult two_pair_tuning_steering(const std::array<double, 4>& beta_rad, const Vec3& m, double delta_star,
                                               double tau_s, double det_min = 1e-12);

/// Inverse kinematics (g, delta) -> beta (5.31) with the corrected signs (digest §1.13, §6 item 24):
///   g1,2 = g12/2 +- a1 (y, -x12) in (x, y),  g3,4 = g34/2 +- a2 (z, -x34) in (x, z),
///   a1 = (1/2)[(4 - g12^2)/g12^2]^(1/2), x12 = (x + delta)/2, x34 = (x - delta)/2;
/// g1 and g3 take the upper sign (so beta1 < beta2, beta3 < beta4 locally). Throws when
/// g12 > 2 or g34 > 2 (delta outside the feasible interval).
std::array<double, 4> two_pair_angles(double x, double y, double z, double delta);
/// The Delta interval where both groups can hold their share: g12 <= 2 and g34 <= 2.
/// Throws when (x, y, z) is outside the envelope S (|y| > 2, |z| > 2 or no feasible delta).
std::array<double, 2> two_pair_delta_interval(double x, double y, double z);
/// Rhombus areas f1, f2 at (g, delta): f = (1/2) g_k (4 - g_k^2)^(1/2) (digest §1.13).
std::array<double, 2> two_pair_rhombus_areas(double x, double y, double z, double delta);
/// Gram determinant F = det(A A^T) by the corrected (5.34): F = F11 F22 + F21 F12,
/// F11 = (1/8) g12^2 (4 - g12^2), F12 = 2 (x1^2 + x2^2) = x12^2 + y^2 (4 - g12^2)/g12^2, etc.
double two_pair_gram(double x, double y, double z, double delta);
/// Volume of the torque envelope W for G lambda* = 1 (l = 2): 8 sum |det(m_i, m_j, m_k)|, at the
/// configuration two_pair_angles(x, y, z, delta) (digest §1.13, the corrected (5.39)–(5.43)).
double two_pair_w_volume(double x, double y, double z, double delta);
/// The book's (5.43), y = z = 0, in its sign-free form V = 4 |x12 x34| ((4 - x12^2)^(1/2) + (4 - x34^2)^(1/2))
/// (the book writes -4 x12 x34 for its x12 > 0 > x34; the absolute value makes it exact for every
/// Delta, e.g. V1 = V(x, 0) = x^2 (16 - x^2)^(1/2)).
double two_pair_w_volume_axial(double x, double delta);

/// Equal-modulus control (5.21): delta' = (z^2 - y^2)/x, when admissible (g12 <= 2 and g34 <= 2,
/// the domain V1; x != 0); std::nullopt otherwise (digest A7: not realisable in all of S).
std::optional<double> delta_equal_modulus(double x, double y, double z);
/// The equal-area switch point (5.25) with the corrected (5.24) (digest §6 item 19):
/// x_n^2 = (1/5){4 + z^2 - 3y^2 + [(4 + z^2 - 3y^2)^2 - 5(y^2 - z^2)^2]^(1/2)}.
double rhombus_switch_x(double y, double z);
/// Delta* maximising min(f1, f2) (5.16): the book's piecewise rule for x >= 0, |z| >= |y| (A7
/// summary, Delta1/Delta2/Delta3) extended by the digest's symmetry rules (x < 0: reflection,
/// |y| > |z|: group swap). At g = 0 it is 2 sqrt2 (x12 > 0 > x34, Fig. 5.48).
double delta_rhombus_area(double x, double y, double z);
/// The book's stationary point Delta2(x) = [(32 - x^2)/3]^(1/2) of F(x, Delta) for y = z = 0 (5.37).
/// NOTE (found here, not in the digest): it is feasible (x12 <= 2) only for |x| <= 3 - sqrt5 = 0.7639.
double gram_delta2_axial(double x);
/// Delta* maximising the Gram determinant over the feasible Delta (A8). y = z = 0: the book's
/// (5.37)/(5.38) (Delta2 for x^2 <= 16/5, else 0) where Delta2 is feasible; for 0.764 < |x| < 1.789
/// the constrained maximum (the end point 4 - |x|, group 1 saturated, or 0). A 1-D search otherwise.
double delta_gram(double x, double y, double z);
/// Delta* maximising the W volume (A9): for y = z = 0, Delta2(x) = the root of (5.45) in (x, 4 - x)
/// when V(x, Delta2) >= V(x, 0) = x^2 (16 - x^2)^(1/2), else 0; a 1-D search otherwise.
double delta_w_volume(double x, double y, double z);
/// The root Delta2(x) of (5.45) in (x, 4 - x), 0 <= x < 2.
double w_volume_delta2_axial(double x);
/// A 1-D numerical maximiser of `criterion` 1..3 (1 min(f1,f2), 2 Gram, 3 W volume) over the
/// feasible delta interval (grid of `samples` points, then golden-section refinement); ties go to
/// the delta with the sign of x (+ at x = 0), the branch of the initial state of Fig. 5.48.
double delta_numeric(int criterion, double x, double y, double z, int samples = 401);

enum class DeltaSelector { RhombusArea, Gram, WVolume, EqualModulus };
/// Dispatch; EqualModulus falls back to the rhombus-area rule where (5.21) is not admissible.
double select_delta(DeltaSelector s, double x, double y, double z);

// ---- general clusters: pseudo-inverse, SR inverse with dither, weighted pseudo-inverse ----------
/// Moore–Penrose minimum-norm rates lambda = A^T (A A^T)^-1 m (digest A4); determinant = det(A A^T).
SteeringResult pseudo_inverse_steering(const CmgMatrix& A, const Vec3& m, double det_min = 1e-14);

/// The singularity-robust inverse with deterministic dither (Wie's generalised SR inverse, the family
/// NASA 42 and other simulators use):
///   lambda = A^T (A A^T + k E(t))^-1 m,   k = k0 exp(-mu det(A A^T)),
///   E = [1 e3 e2; e3 1 e1; e2 e1 1],   e_i = e0 sin(w t + phase_i).
/// With e0 < 0.5, E is positive definite, so the inverse exists through every singularity and
/// |lambda| stays bounded (the torque error there is the price). determinant = det(A A^T).
struct SrInverseParams {
  double k0 = 0.01;
  double mu = 10.0;
  double dither_amplitude = 0.01;
  double dither_frequency_rad_s = 0.5 * 3.14159265358979323846;
  std::array<double, 3> dither_phase_rad{0.0, 3.14159265358979323846 / 2, 3.14159265358979323846};
};
SteeringResult sr_inverse_steering(const CmgMatrix& A, const Vec3& m, const SrInverseParams& p, double t_s);

/// Weighted minimum-norm rates (as Basilisk's VSCMG velocity steering weights its gimbal and wheel
/// modes): minimises sum lambda_i^2 / w_i subject to A lambda = m,
///   lambda = W A^T (A W A^T)^-1 m,   W = diag(w), w_i >= 0 (w_i = 0 locks gimbal i).
/// determinant = det(A W A^T).
SteeringResult weighted_pseudo_inverse_steering(const CmgMatrix& A, const Vec3& m, const CmgVector& weights,
                                                double det_min = 1e-14);

/// VSCMG velocity steering (Schaub's weighted scheme, as Basilisk's vscmgVelocitySteering uses it):
/// realise the body torque u with gimbal rates and wheel accelerations,
///   Q eta = u + omega x H,   Q = [-J_s g_i (wheel modes) | J_s Omega_i m_i (gimbal modes)],
///   eta = W Q^T (Q W Q^T)^-1 (u + omega x H),   W = diag(W_s (wheels), W_g (gimbals)),
///   W_s = W_s0 exp(-mu delta),   delta = det(D D^T)/h_bar^6   (D = the gimbal-mode columns; the
/// h_bar^6 makes delta dimensionless, a choice of this library).
/// Away from gimbal singularities (delta large) the wheels are barely used; near one they take over.
struct VscmgSteeringParams {
  double spin_inertia_kgm2 = 0.1;  ///< J_s
  double wheel_weight0 = 2.0;      ///< W_s0
  double gimbal_weight = 1.0;      ///< W_g
  double mu = 10.0;                ///< exponent scale of the dimensionless delta
  double h_bar_Nms = 1.0;          ///< nominal rotor momentum for the normalisation
};
struct VscmgSteeringResult {
  CmgVector gimbal_rates_rad_s;
  CmgVector wheel_accel_rad_s2;
  double delta = 0.0;       ///< det(D D^T)/h_bar^6
  double wheel_weight = 0.0;  ///< W_s used
  bool singular = false;    ///< Q W Q^T not invertible (rates zero)
  // ---- VSCMG null motion and failures (review): the null-motion part of the totals above (zero without
  // a null gain; vscmg_velocity_steering with VscmgSteeringOptions)
  CmgVector null_gimbal_rates_rad_s;
  CmgVector null_wheel_accel_rad_s2;
};
VscmgSteeringResult vscmg_velocity_steering(const CmgCluster& c, const CmgVector& beta_rad, const CmgVector& wheel_speed_rad_s,
                                            const Vec3& u_B, const Vec3& w_B, const VscmgSteeringParams& p);

// ---- singularity and controllability measures (G12) ---------------------------------------------
struct SingularityMeasures {
  double gram_determinant = 0.0;    ///< det(A A^T) (the book's F, §5.7.4)
  double manipulability = 0.0;      ///< det(A A^T)^(1/2)
  double min_singular_value = 0.0;  ///< sigma_min(A): the distance to the nearest singular A
  double condition_number = 0.0;    ///< sigma_max/sigma_min (inf at a singularity)
  double w_volume = 0.0;            ///< torque-envelope volume for G lambda* = 1: 8 sum_{i<j<k} |det(m_i, m_j, m_k)|
};
SingularityMeasures singularity_measures(const CmgMatrix& A);
/// The singular radii |g| of n parallel CMGs inside the disc of radius n (digest A3, V5):
/// 1, 3, ..., n - 2 for odd n; 0, 2, ..., n - 2 for even n (the boundary n is saturation).
std::vector<double> parallel_group_singular_radii(int n);
/// Area of the torque hexagon/2n-gon W of a parallel group for lambda* = 1: 4 sum_{i<j} |sin(beta_i - beta_j)|
/// (digest §1.11).
double parallel_group_w_area(const CmgVector& beta_rad);

// ---- VSCMG null motion and failures (review after issue 15) -------------------------------------
/// The two additions to the velocity steering above (Schaub & Junkins, Analytical Mechanics of Space
/// Systems, the VSCMG chapter: the weighted minimum-norm steering with null motion):
///  * null motion of the rotor speeds: the preferred rates eta_p = [Omega'_p; beta'_p] with
///    Omega'_p,i = -k_null (Omega_i - Omega_ref,i) on the wheels and beta'_p = 0 on the gimbals, projected by
///    the weighted null-space projector P = I - W Q^T (Q W Q^T)^-1 Q (Q P = 0: no body torque) and added:
///      eta = W Q^T (Q W Q^T)^-1 (u + omega x H) + P eta_p.
///    P eta_p minimises (eta - eta_p)^T W^-1 (eta - eta_p) over Q eta = 0, so the heavier the wheel
///    weight, the closer the wheels follow their preferred decay (W_s -> infinity: Omega' = -k (Omega - Omega_ref)).
///  * failed units leave the law: a column marked out gets the weight 0 (W Q^T has a zero row there, so
///    its rate or acceleration is exactly 0, and P leaves its preferred rate, set to 0, alone), the gimbal
///    columns of units out are left out of delta = det(D D^T)/h_bar^6 (the singularity measure of the
///    gimbals left), and the rotor momenta of every unit stay in H (the failed rotor still spins).
///    The remaining columns realise u wherever they span 3-D; where the reduced Q W Q^T is not of
///    rank 3 (det below 1e-15 (trace/3)^3) the result is `singular` with zero rates.
struct VscmgSteeringOptions {
  double null_gain_1_s = 0.0;           ///< k_null (0: no null motion)
  CmgVector speed_reference_rad_s;      ///< Omega_ref,i, one per unit (may be empty when null_gain_1_s = 0)
  std::array<bool, kMaxCmgs> gimbal_out{};  ///< true: unit i's gimbal column leaves the law
  std::array<bool, kMaxCmgs> wheel_out{};   ///< true: unit i's wheel column leaves the law
};
/// The velocity steering with null motion and failed columns (see above). With default options it is
/// the 6-argument form. Throws std::invalid_argument for a negative or non-finite gain, or a reference of
/// the wrong size or not finite.
VscmgSteeringResult vscmg_velocity_steering(const CmgCluster& c, const CmgVector& beta_rad, const CmgVector& wheel_speed_rad_s,
                                            const Vec3& u_B, const Vec3& w_B, const VscmgSteeringParams& p,
                                            const VscmgSteeringOptions& options);

}  // namespace kosmodyn::control
