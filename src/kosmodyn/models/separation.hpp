#pragma once
// Separation of the satellites from a rigid spinning assembly (paper eq. (22)-(24), digest §6
// and §10.9).
//
// Before separation hub and satellites form one rigid body: every CM moves with
// V_s + w0 x rho (rho from the system CM) and every body spins at w0. The paper's eq. (22)
// writes only the translational part; the rotational velocities w0 x rho (0.22 m/s at 2.2 m for
// w0 = 0.1 1/s, larger than V_r) are added here (digest §10.9). The separation springs then add
// the relative velocity V_rk of satellite k's CM with respect to the hub CM while conserving
// momentum:
//   dv_c = -(sum_k m_k V_rk) / m_s,  dv_k = dv_c + V_rk,          eq. (22)
//   S_k = m_k dv_k (impulse on satellite k, -S_k on the hub)       eq. (23) S_k = m (V_k - V_s)
//   dK_k = r_k x S_k,  dK_c = sum_k r_ck x (-S_k),                 eq. (23), the "x" restored
//   dw_c = J_c^-1 dK_c,  dw_k = J_k^-1 dK_k (body axes)             eq. (24)
// r_k, r_ck are the contact points (the tether attachments) relative to each body's CM. Linear
// momentum is conserved exactly; angular momentum about the system CM changes by
// sum_k (contact_k - contact_ck) x S_k, zero when the contact points coincide or each impulse is
// along the line joining them (reported as angular_momentum_change_I).
#include <vector>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::models {

struct SeparationBody {
  double mass_kg = 0.0;
  bool rigid = true;              ///< false: a point mass (no spin, no dK)
  math::Mat3 J_B = math::Mat3::Identity();
  math::Mat3 C_BI = math::Mat3::Identity();  ///< attitude at separation
  math::Vec3 rho_I = math::Vec3::Zero();     ///< CM position rel. to any common assembly point, OXYZ
};

struct SeparationSatellite {
  SeparationBody body;
  math::Vec3 contact_B = math::Vec3::Zero();      ///< r_k: contact on the satellite rel. to its CM, its axes
  math::Vec3 hub_contact_B = math::Vec3::Zero();  ///< r_ck: contact on the hub rel. to the hub CM, hub axes
  math::Vec3 V_r_I = math::Vec3::Zero();          ///< relative separation velocity V_rk, OXYZ
};

struct SeparationInput {
  math::Vec3 R_s_I = math::Vec3::Zero();  ///< system CM position before separation
  math::Vec3 V_s_I = math::Vec3::Zero();  ///< system CM velocity before separation
  math::Vec3 w0_I = math::Vec3::Zero();   ///< assembly angular velocity omega_0, OXYZ
  SeparationBody hub;
  std::vector<SeparationSatellite> satellites;
};

struct SeparatedBody {
  math::Vec3 R_I, V_I;  ///< CM position and velocity after separation
  math::Vec3 w_B;       ///< body rate after separation, own axes (zero for a point mass)
  math::Vec3 dK_I;      ///< angular-momentum increment from the impulses, OXYZ
};

struct SeparationResult {
  SeparatedBody hub;
  std::vector<SeparatedBody> satellites;
  std::vector<math::Vec3> impulse_I;  ///< S_k on satellite k
  math::Vec3 angular_momentum_change_I = math::Vec3::Zero();
};

/// Throws std::invalid_argument for non-positive masses or inertias, or no satellites.
SeparationResult separate(const SeparationInput& in);

/// Linear momentum and angular momentum about the OXYZ origin of the rigid assembly before
/// separation, and of the separated bodies afterwards (for tests and the audit).
math::Vec3 assembly_momentum_I(const SeparationInput& in);
math::Vec3 assembly_angular_momentum_I(const SeparationInput& in);
math::Vec3 separated_momentum_I(const SeparationInput& in, const SeparationResult& out);
math::Vec3 separated_angular_momentum_I(const SeparationInput& in, const SeparationResult& out);

}  // namespace kosmodyn::models
