#pragma once
// Magnetorquer interference in the magnetometer as a coupling matrix (issue 13; the form S2E's
// magnetometer offers beside the point dipoles of magnetometer.hpp): the magnetorquers' dipole m
// [A m^2, body axes] adds a field linear in it to what the magnetometer sees,
//   B_seen_B = B_B + sum_k C_k m_k                [T; C_k in T/(A m^2), body axes -> body axes]
// with C_k a measured (or computed) 3x3 matrix per magnetorquer. It is what the point-dipole form
// becomes for one fixed geometry (C = mu0/4pi (3 r_hat r_hat^T - I)/|r|^3 for one coil at r) but
// holds any geometry a ground calibration gives, e.g. the field of a rod's core at short range,
// which no point dipole fits. A magnetometer uses one form or the other, never both.
#include <string>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models::sensors {

using math::Mat3;
using math::Vec3;

/// Throws std::invalid_argument naming `who` unless every element of C is finite.
void validate_coupling_matrix(const Mat3& C_T_per_Am2, const std::string& who);

/// C m: the field the coupling puts at the magnetometer [T, body axes].
inline Vec3 coupling_field_B(const Mat3& C_T_per_Am2, const Vec3& m_B_Am2) { return C_T_per_Am2 * m_B_Am2; }

/// The point-dipole form's matrix for one coil at offset r (coil centre minus magnetometer, body
/// axes, m): C = mu0/4pi (3 r_hat r_hat^T - I) / |r|^3 (Jackson eq. 5.56, linear in m), so that the
/// two forms can be compared on one geometry. r must be non-zero.
Mat3 point_dipole_coupling_matrix(const Vec3& r_B_m);

}  // namespace kosmodyn::models::sensors
