#pragma once
// Momentum unloading by the gravity-gradient torque (book §6.3, Figs. 6.10-6.13; digest
// reference/book_ch6_8.md §1.9, §2.8, §5 items 4, 14, 15; feature F22).
//
// The body (principal axes, I = diag(I_x, I_y, I_z), book §6.3's elongated cylinder) is held in
// the orbital frame F_orb-A (y0 radial, z0 = -orbit normal, models/orbit/frames.hpp) on a circular
// orbit; the pitch wheel on z has stored H_z. Turned by theta about z, the radius has the direction
// cosines (sin theta, cos theta, 0) in body axes [6.3-a] and the gravity gradient (2.19)-(2.21)
// gives about z
//   M_rz = 3 omega0^2 (I_y - I_x) sin theta cos theta = 1.5 omega0^2 (I_y - I_x) sin 2 theta  [6.3-b]
// (computed here through models/disturbances/gravity_gradient.hpp with mu/r0^3 = omega0^2 (2.20)).
// Held there by the wheel (theta'' = 0), dH_z/dt = M_rz (book (4.2)); the offset is chosen with
// sign M_rz = -sign H_z (digest §5 item 14: for I_y > I_x, sign theta = -sign H_z), and the wheel
// dumps |H_z| in t_p = |H_z|/|M_rz| [6.3-c] (magnitudes). The largest rate is at 45 deg:
// 1.5 omega0^2 |I_y - I_x|. The manoeuvre (§2.8): (a) turn to theta with the wheel at the rate
// theta'_n = |dH|/I_z [6.3-d] (only if |H_z| + |dH| is within the wheel's limit), (b) hold for
// t_p, (c) turn back. The disturbance and the gravity torque during the turns are neglected, as in
// the book; the turns take t_n = |theta|/theta'_n + t_1 each (t_1 the wheel's spin-up time).
#include <optional>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

/// M_rz at the pitch offset theta [N m], through the full gravity-gradient formula (2.19) with the
/// radius (sin theta, cos theta, 0) in body axes. I_B symmetric with a positive diagonal;
/// omega0 > 0.
double gravity_unloading_torque_Nm(const Mat3& I_B, double orbital_rate_rad_s, double offset_rad);

/// The largest dumping rate, at |theta| = 45 deg: 1.5 omega0^2 |I_y - I_x| [N m].
double max_gravity_dump_rate_Nm(const Mat3& I_B, double orbital_rate_rad_s);

/// The signed offset that dumps H_z in hold_time: |sin 2 theta| = |H_z|/(1.5 omega0^2 |I_y - I_x| T),
/// |theta| <= 45 deg, the sign from sign M_rz = -sign H_z. Throws std::invalid_argument when even
/// 45 deg cannot dump it in that time, or for bad inputs (I_y = I_x, products of inertia, T <= 0).
double gravity_unloading_offset_rad(const Mat3& I_B, double orbital_rate_rad_s, double stored_momentum_Nms, double hold_time_s);

/// The hold time t_p = |H_z|/|M_rz(theta)| [6.3-c]. Throws when theta does not dump H_z (wrong
/// sign, or theta a multiple of 90 deg).
double gravity_unloading_time_s(const Mat3& I_B, double orbital_rate_rad_s, double stored_momentum_Nms, double offset_rad);

struct GravityUnloadingRequest {
  Mat3 I_B = Mat3::Identity();         ///< principal axes (products of inertia 0)
  double orbital_rate_rad_s = 0.0;     ///< omega0 > 0
  double stored_momentum_Nms = 0.0;    ///< H_z of the pitch wheel (signed, != 0)
  double wheel_limit_Nms = 0.0;        ///< the pitch wheel's momentum limit > |H_z|
  double turn_momentum_Nms = 0.0;      ///< |dH| used to turn, > 0, |H_z| + |dH| <= limit
  double spin_up_time_s = 0.0;         ///< t_1 >= 0
  std::optional<double> hold_time_s;   ///< dump in this time (offset from it); none: 45 deg
};
struct GravityUnloadingPlan {
  double offset_rad = 0.0;          ///< theta, signed, about body z (F_orb-A)
  double torque_Nm = 0.0;           ///< M_rz at theta (opposite to H_z)
  double dump_rate_Nm = 0.0;        ///< |M_rz| = |dH_z/dt| in the hold
  double hold_time_s = 0.0;         ///< t_p
  double turn_rate_rad_s = 0.0;     ///< theta'_n = |dH|/I_z [6.3-d]
  double turn_time_s = 0.0;         ///< each of the two turns
  double total_time_s = 0.0;        ///< turn + hold + turn
  double peak_wheel_momentum_Nms = 0.0;  ///< |H_z| + |dH|
};
GravityUnloadingPlan plan_gravity_gradient_unloading(const GravityUnloadingRequest& r);

}  // namespace kosmodyn::control
