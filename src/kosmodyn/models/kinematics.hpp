#pragma once
// Attitude kinematics as a state block: quaternion or direction cosines, selectable.
//
//  * Quaternion: 4 numbers q_BI (Hamilton, scalar first, docs/conventions.md),
//    dq_BI/dt = 0.5 q_BI (x) (0, w_B) (math::quat_derivative).
//  * Direction cosines: 9 numbers, C_BI stored ROW-MAJOR, i.e. the body unit vectors
//    e_x, e_y, e_z in inertial components one after the other: exactly the paper's matrix
//    E_k = (e_xk, e_yk, e_zk) of eq. (20). Euler-Poisson kinematics, paper eq. (18):
//    de/dt = w_I x e for each body axis, the same as dC_BI/dt = -[w_B x] C_BI
//    (math::dcm_derivative).
//
// Both right-hand sides are linear in the attitude numbers and never normalise: the unit norm
// of q and the orthonormality of C are invariants of the exact flow, so a drift measures the
// integration error. Re-normalisation (normalize_attitude) belongs at output and handling
// points only (a located event, a sample tick), never inside a right-hand side, where it would
// make the vector field non-smooth and hide the error (design.md, models never keep hidden
// corrections).
#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models {

using math::Mat3;
using math::Quat;
using math::Vec3;

enum class AttitudeRepresentation { Quaternion, Dcm };

/// 4 for a quaternion, 9 for a direction-cosine matrix.
constexpr std::size_t attitude_state_size(AttitudeRepresentation rep) {
  return rep == AttitudeRepresentation::Quaternion ? 4u : 9u;
}
/// Name suffix of the state block: "q_BI" or "C_BI".
std::string attitude_block_suffix(AttitudeRepresentation rep);
/// "quaternion" / "dcm" (for scenario keys and messages); parse_attitude_representation is its
/// inverse and throws std::invalid_argument listing the accepted names.
std::string to_string(AttitudeRepresentation rep);
AttitudeRepresentation parse_attitude_representation(const std::string& name);

using AttitudeView = Eigen::Ref<Eigen::VectorXd>;
using ConstAttitudeView = Eigen::Ref<const Eigen::VectorXd>;

/// Writes the attitude q_BI into an attitude block of representation rep (q is normalised).
void set_attitude(AttitudeRepresentation rep, const Quat& q_BI, AttitudeView att);
/// C_BI as stored in the block (the quaternion's DCM is that of the NORMALISED quaternion; a
/// stored DCM is returned as it is, drift included).
Mat3 dcm_from_attitude_state(AttitudeRepresentation rep, const ConstAttitudeView& att);
/// The nearest proper attitude: normalised quaternion, or the orthonormal polar factor of the
/// stored DCM (math::orthonormalize) converted to a quaternion (scalar part >= 0).
Quat quat_from_attitude_state(AttitudeRepresentation rep, const ConstAttitudeView& att);
/// The attitude defect: | |q| - 1 | or the largest entry of |C^T C - I|.
double attitude_defect(AttitudeRepresentation rep, const ConstAttitudeView& att);
/// Re-normalises the block in place (output / handling points only). Throws std::domain_error
/// when the block is too far from an attitude to be repaired (|q| = 0, |C^T C - I| >= 1).
void normalize_attitude(AttitudeRepresentation rep, AttitudeView att);

/// d(att)/dt for body rate w_B (rad/s, body axes, relative to the inertial frame). No
/// allocation; never normalises.
void attitude_derivative(AttitudeRepresentation rep, const ConstAttitudeView& att, const Vec3& w_B, AttitudeView att_dot);

}  // namespace kosmodyn::models
