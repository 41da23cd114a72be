#pragma once
// Magnetorquers (rod electromagnets, "электромагниты") as plain data and pure functions.
//
// Physics (book §1.9 [E9.1], [E9.2] and §6.2, eq. (6.2); digest book_ch1 §2.5, book_ch6_8 §1.7):
//   * a current loop has the magnetic moment P_m = I S n [A m^2]; the moments of several coils add
//     as vectors, so a set of coils with unit axes a_k and signed moments m_k gives
//         P_B = sum_k m_k a_k  (+ the spacecraft's residual dipole, book §2.8.3);
//   * the torque in the geomagnetic induction B [T] is M = P x B [N m] (eq. (6.2)), computed by the
//     same function as the residual-dipole disturbance (models/disturbances/magnetic.hpp);
//   * M is perpendicular to B: "no torque can be produced parallel to B" ([E9.2]). Of a commanded
//     torque M_c only the part M_c - b (b . M_c), b = B/|B|, can be made; the dipole of least norm
//     that makes it is P = (B x M_c)/|B|^2 (then P x B = M_c - b (b . M_c), P . B = 0).
// Each coil has a dipole limit |m_k| <= m_max,k (book §6.2.1: the first Meteor torquer 560 A m^2,
// later 400 A m^2; the small-spacecraft torquer 100 A m^2). A wanted dipole beyond the limits is
// scaled down as a whole, so its direction (and with it the torque's direction) is kept.
//
// Electrical power (not in the book): a rod's current is proportional to its moment below
// saturation and the coil is resistive, so p_k = p_max,k (m_k/m_max,k)^2 with p_max,k the power at
// the full moment (a parameter; 0 when unknown).
//
// SI inside; body axes (suffix _B). Nothing here keeps state.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::actuators {

using math::Vec3;

struct MagnetorquerCoil {
  std::string name;
  Vec3 axis_B = Vec3::UnitX();     ///< unit axis (normalised by validate)
  double max_dipole_Am2 = 0.0;     ///< m_max > 0 [A m^2]
  double max_power_W = 0.0;        ///< electrical power at m_max (>= 0; 0: not modelled)
  double core_length_m = 0.0;      ///< informational (book §6.2.1), >= 0
  double mass_kg = 0.0;            ///< informational (book §6.2.1), >= 0
  std::string core_material;       ///< informational
};

struct MagnetorquerSet {
  std::vector<MagnetorquerCoil> coils;
  Vec3 residual_dipole_B_Am2 = Vec3::Zero();  ///< the spacecraft's own dipole (book §2.8.3)
};

/// Checks a coil (finite non-zero axis, m_max finite and > 0, power, length and mass finite and
/// >= 0) and normalises its axis. Throws std::invalid_argument naming the coil and the field.
void validate(MagnetorquerCoil& c);
/// Checks every coil and the residual dipole (finite); at least one coil.
void validate(MagnetorquerSet& s);

/// Book presets (§6.2.1, digest book_ch6_8 §3.1 items 6-9, 6-11, 6-12), axis +x:
///  * "meteor_560": first Meteor torquer, core 0.8 m, 560 A m^2, electrical steel 10850;
///  * "meteor_400": the same rod at its later nominal 400 A m^2;
///  * "small_100": small-spacecraft torquer, core 0.7 m, mass 1.3 kg, 100 A m^2.
/// Throws std::invalid_argument for another name, listing the names.
MagnetorquerCoil magnetorquer_preset(const std::string& name, const Vec3& axis_B = Vec3::UnitX());
std::vector<std::string> magnetorquer_preset_names();

/// Three orthogonal coils along body x, y, z with the given limits (the book's three-magnet
/// system, §6.2.4 Fig. 6.9).
MagnetorquerSet orthogonal_magnetorquers(const Vec3& max_dipole_Am2, const Vec3& residual_dipole_B_Am2 = Vec3::Zero());

/// Vector sum of the coils' signed moments m_k [A m^2] (no limit applied, no residual).
Vec3 coil_dipole_B(const MagnetorquerSet& s, const Eigen::VectorXd& moments_Am2);
/// The spacecraft's whole dipole: the coils' sum plus the residual dipole.
Vec3 spacecraft_dipole_B(const MagnetorquerSet& s, const Eigen::VectorXd& moments_Am2);

/// M = P x B, eq. (6.2) [N m] (the same function as the residual-dipole disturbance).
Vec3 magnetic_torque_B(const Vec3& P_B_Am2, const Vec3& B_B_T);

/// The part of a commanded torque along B, which no dipole can make: b (b . M_c). Throws for B = 0.
Vec3 unrealisable_torque_B(const Vec3& M_cmd_B_Nm, const Vec3& B_B_T);
/// The part perpendicular to B, M_c - b (b . M_c): the most a dipole can make of M_c.
Vec3 realisable_torque_B(const Vec3& M_cmd_B_Nm, const Vec3& B_B_T);
/// Least-norm dipole for a commanded torque: P = (B x M_c)/|B|^2, so that P x B is the realisable
/// part and P . B = 0. Throws for B = 0 or a non-finite input.
Vec3 dipole_for_torque_B(const Vec3& M_cmd_B_Nm, const Vec3& B_B_T);

/// Coil moments for a wanted dipole P_B (least squares over the coils, minimum norm when there are
/// more than three; exact when the axes span P_B), scaled as a whole by s in (0, 1] so that every
/// |m_k| <= m_max,k: the direction of the dipole made is kept.
struct DipoleAllocation {
  Eigen::VectorXd moments_Am2;   ///< per coil, within the limits
  Vec3 dipole_B_Am2 = Vec3::Zero();  ///< sum of the coils (without the residual)
  double scale = 1.0;            ///< the common factor applied (1: not saturated)
  bool saturated = false;
};
DipoleAllocation allocate_dipole(const MagnetorquerSet& s, const Vec3& wanted_dipole_B_Am2);

/// Electrical power of the coils [W]: sum p_max,k (m_k/m_max,k)^2 (see the header comment).
double coil_power_W(const MagnetorquerSet& s, const Eigen::VectorXd& moments_Am2);

}  // namespace kosmodyn::models::actuators
