#pragma once
// Reaction-wheel sizing calculators (book §4.8; digest reference/book_ch3_4.md §2.11, A7, V10,
// feature F22): the momentum H and torque M a wheel needs for
//   * slews (§4.8.1):          H >= I omega_n = I phi_n/(t_n - t1),  M >= I omega_n/t1;
//   * stabilisation (§4.8.2):  M_max = I nu^2 phi_lin (sensor and wheel saturating together,
//                              nu from the transient time), the threshold step M_min = M_max/n and
//                              its static error M_min/(k1 k_m), the static error M_b/(k1 k_m);
//   * orbital-frame hold (§4.8.3, A7): the x-y momentum circle driven by the gravity gradient of
//     the products of inertia, and the secular H_z growth 3 omega0^2 I_xy t between unloadings.
// Inputs and results in SI units; wheel_sizing_report renders a short text report.
//
// The orbital part uses the book's orbital frame F_orb-A (models/orbit/frames.hpp): y0 radial
// (up), x0 along the flight, z0 = -orbit normal, so the frame turns at (0, 0, -omega0); the body
// is held in it (ideal stabilisation), on a circular orbit. Book products of inertia I_xy = sum m
// x y etc. (the tensor carries them with a minus, book §2.1). The digest's corrections are used
// (§7 items 21-24): dH_z/dt = 3 omega0^2 I_xy (the book prints I_xz), the radius
// omega0 sqrt(16 I_yz^2 + I_xz^2) (the book prints omega0^2 and no root), H_z,max > M_gz t_p.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/control/slew_design.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"

namespace kosmodyn::control {

// ---- slews (§4.8.1) ----------------------------------------------------------------------------

struct SlewSizingRequest {
  double inertia_kgm2 = 0.0;   ///< I about the slew axis
  double angle_rad = 0.0;      ///< phi_n
  double duration_s = 0.0;     ///< t_n
  /// The profile the requirement is taken from; bang-bang and minimum peak power are always
  /// tabulated, the trapezoid when accel_time_s is given.
  SlewKind kind = SlewKind::MinimumPeakPower;
  std::optional<double> accel_time_s;        ///< t1 of the trapezoid
  std::optional<double> wheel_inertia_kgm2;  ///< I_M, for the energy and power figures
};
struct SlewCase {
  SlewPlan plan;
  SlewLoads loads;
};
struct SlewSizing {
  SlewSizingRequest request;
  std::vector<SlewCase> cases;   ///< bang_bang, minimum_peak_power, then the trapezoid if given
  std::size_t chosen = 0;        ///< index in cases of request.kind
  double required_momentum_Nms = 0.0;  ///< H >= I omega_n of the chosen profile
  double required_torque_Nm = 0.0;     ///< M >= I omega_n / t1 of the chosen profile
};
SlewSizing size_for_slew(const SlewSizingRequest& r);

// ---- stabilisation (§4.8.2) --------------------------------------------------------------------

struct StabilisationRequest {
  double inertia_kgm2 = 0.0;             ///< I of the channel
  double natural_frequency_rad_s = 0.0;  ///< nu, from the transient time (nu^2 = k1 k_m / I)
  double linear_zone_rad = 0.0;          ///< phi_lin, the angle sensor's linear zone (half width)
  double damping = 0.70710678118654752;  ///< xi, for the transient time only (book: sqrt2/2)
  std::optional<double> torque_ratio;    ///< n = M_max/M_min (book: 100-1000 and more)
  std::optional<double> disturbance_Nm;  ///< M_b, incl. the wheel's dry friction (book §4.8.2)
};
struct StabilisationSizing {
  StabilisationRequest request;
  double stiffness_Nm_per_rad = 0.0;  ///< k1 k_m = I nu^2
  double max_torque_Nm = 0.0;         ///< M_max = I nu^2 phi_lin
  double settling_time_s = 0.0;       ///< 5 % settling time of the ideal loop at (nu, xi) (linear_loop)
  std::optional<double> transient_time_s;     ///< the book's t_n (first reach of the set point; xi < 1)
  std::optional<double> threshold_torque_Nm;  ///< the step M_min = M_max / n
  std::optional<double> threshold_error_rad;  ///< Delta phi = M_min/(k1 k_m) = phi_lin / n
  std::optional<double> static_error_rad;     ///< phi_st = M_b/(k1 k_m)
};
StabilisationSizing size_for_stabilisation(const StabilisationRequest& r);

// ---- orbital-frame hold (§4.8.3, A7) -----------------------------------------------------------

struct OrbitalMomentumRequest {
  double orbital_rate_rad_s = 0.0;  ///< omega0 of the circular orbit
  double Ixy_kgm2 = 0.0, Ixz_kgm2 = 0.0, Iyz_kgm2 = 0.0;  ///< book products of inertia
  double unload_interval_s = 0.0;   ///< t_p, the time between unloadings (>= 0)
};
struct OrbitalMomentumSizing {
  OrbitalMomentumRequest request;
  double A_Nms = 0.0;             ///< A = -4 I_yz omega0  (4.14)
  double B_Nms = 0.0;             ///< B = I_xz omega0
  Eigen::Vector2d centre_Nms{0, 0};  ///< circle centre (-B, A) in (H_x, H_y)
  double radius_Nms = 0.0;        ///< sqrt(A^2 + B^2) = omega0 sqrt(16 I_yz^2 + I_xz^2): the book's requirement
  double peak_x_Nms = 0.0;        ///< |B| + radius: the x peak from H(0) = 0 (digest §7 item 24)
  double peak_y_Nms = 0.0;        ///< |A| + radius: the y peak from H(0) = 0
  double xy_torque_Nm = 0.0;      ///< omega0 * radius: the peak |dH_x/dt|, |dH_y/dt|
  double z_torque_Nm = 0.0;       ///< M_gz = 3 omega0^2 I_xy (signed)
  double z_growth_Nms = 0.0;      ///< |M_gz| t_p: H_z,max > M_gz t_p
  double orbit_period_s = 0.0;    ///< 2 pi / omega0
};
OrbitalMomentumSizing size_for_orbital_hold(const OrbitalMomentumRequest& r);

/// A7: the wheel momentum (relative to the body, body axes = F_orb-A) at time t of a body held in
/// the orbital frame from H(0) = 0 under the gravity gradient of its products of inertia:
///   H_x = B cos w0t + A sin w0t - B,  H_y = B sin w0t - A cos w0t + A,  H_z = 3 w0^2 I_xy t.
Eigen::Vector3d orbital_wheel_momentum_book_a(const OrbitalMomentumRequest& r, double t_s);

/// omega0 = sqrt(mu / r^3) of a circular orbit at altitude h above the body's reference radius,
/// r = R + h (book eq. (2.20)).
double circular_orbit_rate_rad_s(double altitude_m, const models::orbit::CentralBody& body);

// ---- all together -------------------------------------------------------------------------------

struct WheelSizingRequest {
  std::optional<SlewSizingRequest> slew;
  std::optional<StabilisationRequest> stabilisation;
  std::optional<OrbitalMomentumRequest> orbital;
};
struct WheelSizing {
  std::optional<SlewSizing> slew;
  std::optional<StabilisationSizing> stabilisation;
  std::optional<OrbitalMomentumSizing> orbital;
  /// The largest momentum and torque any mode asks for, and which mode: the modes are sized one
  /// by one, as the book does; momentum stored between unloadings adds to a slew's in the worst case.
  double required_momentum_Nms = 0.0;
  double required_torque_Nm = 0.0;
  std::string momentum_driver, torque_driver;  ///< "slew", "stabilisation", "orbital"
};
/// At least one mode must be given.
WheelSizing size_wheels(const WheelSizingRequest& r);

/// A short text report of the inputs and results (SI, angles also in deg).
std::string wheel_sizing_report(const WheelSizing& s);

}  // namespace kosmodyn::control
