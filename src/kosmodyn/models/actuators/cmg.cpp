#include "kosmodyn/models/actuators/cmg.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kosmodyn::models::actuators {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string("models::actuators::") + function + ": " + what);
}
void require_positive(const char* function, const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    std::ostringstream os;
    os.precision(17);
    os << name << " must be finite and > 0, got " << v;
    fail(function, os.str());
  }
}
void require_unit(const char* function, const char* name, const Vec3& v) {
  if (!v.allFinite() || std::abs(v.norm() - 1.0) > 1e-9) {
    std::ostringstream os;
    os.precision(17);
    os << name << " must be a finite unit vector, got norm " << v.norm();
    fail(function, os.str());
  }
}
void require_perpendicular(const char* function, const char* a, const char* b, const Vec3& u, const Vec3& v) {
  if (std::abs(u.dot(v)) > 1e-9) {
    std::ostringstream os;
    os.precision(17);
    os << a << " must be perpendicular to " << b << ", got dot product " << u.dot(v);
    fail(function, os.str());
  }
}
// Rodrigues rotation of v about the unit axis a by angle t.
Vec3 rotate(const Vec3& a, double t, const Vec3& v) {
  const double c = std::cos(t), s = std::sin(t);
  return c * v + s * a.cross(v) + (1.0 - c) * a.dot(v) * a;
}

}  // namespace

void validate(const CmgParams& p) {
  require_positive("validate(CmgParams)", "momentum_Nms", p.momentum_Nms);
  require_positive("validate(CmgParams)", "gimbal_rate_limit_rad_s", p.gimbal_rate_limit_rad_s);
  require_unit("validate(CmgParams)", "gimbal_axis_B", p.gimbal_axis_B);
  require_unit("validate(CmgParams)", "spin_ref_B", p.spin_ref_B);
  require_perpendicular("validate(CmgParams)", "spin_ref_B", "gimbal_axis_B", p.spin_ref_B, p.gimbal_axis_B);
  if (!std::isfinite(p.gimbal_inertia_kgm2) || p.gimbal_inertia_kgm2 < 0.0)
    fail("validate(CmgParams)", "gimbal_inertia_kgm2 must be finite and >= 0");
  if (!std::isfinite(p.rotor_speed_rad_s) || p.rotor_speed_rad_s < 0.0)
    fail("validate(CmgParams)", "rotor_speed_rad_s must be finite and >= 0");
}

Vec3 cmg_spin_direction_B(const CmgParams& p, double beta) {
  return std::cos(beta) * p.spin_ref_B + std::sin(beta) * p.gimbal_axis_B.cross(p.spin_ref_B);
}
Vec3 cmg_momentum_B(const CmgParams& p, double beta) { return p.momentum_Nms * cmg_spin_direction_B(p, beta); }
Vec3 cmg_spin_direction_derivative_B(const CmgParams& p, double beta) {
  return p.gimbal_axis_B.cross(cmg_spin_direction_B(p, beta));
}
Vec3 cmg_torque_direction_B(const CmgParams& p, double beta) { return -cmg_spin_direction_derivative_B(p, beta); }

double cmg_limit_gimbal_rate(const CmgParams& p, double rate) {
  if (std::isnan(rate)) fail("cmg_limit_gimbal_rate", "rate_cmd_rad_s must not be NaN");
  return std::clamp(rate, -p.gimbal_rate_limit_rad_s, p.gimbal_rate_limit_rad_s);
}

Vec3 cmg_body_torque_B(const CmgParams& p, double beta, double rate, const Vec3& w_B) {
  const Vec3 G = cmg_momentum_B(p, beta);
  // M = -lambda x G - omega x G, lambda = rate h (book §5.2).
  return -(rate * p.gimbal_axis_B).cross(G) - w_B.cross(G);
}

Vec3 cmg_body_torque_with_gimbal_inertia_B(const CmgParams& p, double beta, double rate, double accel, const Vec3& w_B) {
  if (!std::isfinite(accel)) fail("cmg_body_torque_with_gimbal_inertia_B", "gimbal_accel_rad_s2 must be finite");
  const Vec3 hg = p.gimbal_inertia_kgm2 * rate * p.gimbal_axis_B;
  return cmg_body_torque_B(p, beta, rate, w_B) - p.gimbal_inertia_kgm2 * accel * p.gimbal_axis_B - w_B.cross(hg);
}

double rotor_speed_loop_acceleration(double J, double speed, double ref, double k, double Mmax) {
  const char* f = "rotor_speed_loop_acceleration";
  require_positive(f, "J_rotor_kgm2", J);
  require_positive(f, "gain_1_s", k);
  require_positive(f, "max_motor_torque_Nm", Mmax);
  if (!std::isfinite(speed) || !std::isfinite(ref)) fail(f, "speeds must be finite");
  return std::clamp(k * (ref - speed), -Mmax / J, Mmax / J);
}

double cmg_gimbal_load_torque_Nm(const CmgParams& p, double beta, const Vec3& w_B) {
  return p.gimbal_axis_B.dot(-w_B.cross(cmg_momentum_B(p, beta)));
}

double cmg_max_torque_Nm(const CmgParams& p) { return p.momentum_Nms * p.gimbal_rate_limit_rad_s; }

double cmg_rotor_inertia_kgm2(const CmgParams& p) {
  if (!(p.rotor_speed_rad_s > 0.0)) fail("cmg_rotor_inertia_kgm2", "rotor_speed_rad_s must be > 0 (not given)");
  return p.momentum_Nms / p.rotor_speed_rad_s;
}

CmgParams gyrodyne_preset() {
  CmgParams p;
  p.momentum_Nms = 1000.0;                       // book §1.12: G = 1000 N m s
  p.gimbal_rate_limit_rad_s = 12.0 * kPi / 180;  // book §1.12: 12 deg/s
  p.rotor_speed_rad_s = 10000.0 * 2.0 * kPi / 60.0;  // book §1.12: 10 000 rpm
  p.rated_torque_Nm = 200.0;                     // book §1.12: "200 N m" (G lambda* = 209.4)
  return p;
}

// ---------------------------------------------------------------------------------------------

void validate(const DgcmgParams& p) {
  require_positive("validate(DgcmgParams)", "momentum_Nms", p.momentum_Nms);
  require_positive("validate(DgcmgParams)", "gimbal_rate_limit_rad_s", p.gimbal_rate_limit_rad_s);
  require_unit("validate(DgcmgParams)", "outer_axis_B", p.outer_axis_B);
  require_unit("validate(DgcmgParams)", "inner_axis0_B", p.inner_axis0_B);
  require_unit("validate(DgcmgParams)", "spin_ref_B", p.spin_ref_B);
  require_perpendicular("validate(DgcmgParams)", "inner_axis0_B", "outer_axis_B", p.inner_axis0_B, p.outer_axis_B);
  require_perpendicular("validate(DgcmgParams)", "spin_ref_B", "outer_axis_B", p.spin_ref_B, p.outer_axis_B);
  require_perpendicular("validate(DgcmgParams)", "spin_ref_B", "inner_axis0_B", p.spin_ref_B, p.inner_axis0_B);
}

Vec3 dgcmg_inner_axis_B(const DgcmgParams& p, double outer) { return rotate(p.outer_axis_B, outer, p.inner_axis0_B); }

Vec3 dgcmg_spin_direction_B(const DgcmgParams& p, double outer, double inner) {
  return rotate(p.outer_axis_B, outer, rotate(p.inner_axis0_B, inner, p.spin_ref_B));
}

Vec3 dgcmg_body_torque_B(const DgcmgParams& p, double outer, double inner, double outer_rate, double inner_rate,
                         const Vec3& w_B) {
  const Vec3 g = dgcmg_spin_direction_B(p, outer, inner);
  const Vec3 ai = dgcmg_inner_axis_B(p, outer);
  const Vec3 gdot = outer_rate * p.outer_axis_B.cross(g) + inner_rate * ai.cross(g);
  return -p.momentum_Nms * gdot - w_B.cross(p.momentum_Nms * g);
}

double dgcmg_lock_measure(const DgcmgParams& p, double outer, double inner) {
  const Vec3 g = dgcmg_spin_direction_B(p, outer, inner);
  return p.outer_axis_B.cross(g).cross(dgcmg_inner_axis_B(p, outer).cross(g)).norm();
}

Eigen::Vector2d dgcmg_steering_rates(const DgcmgParams& p, double outer, double inner, const Vec3& u_B,
                                     const Vec3& w_B) {
  if (!u_B.allFinite() || !w_B.allFinite()) fail("dgcmg_steering_rates", "u_B and w_B must be finite");
  const Vec3 g = dgcmg_spin_direction_B(p, outer, inner);
  Eigen::Matrix<double, 3, 2> C;
  C.col(0) = p.outer_axis_B.cross(g);
  C.col(1) = dgcmg_inner_axis_B(p, outer).cross(g);
  // Required dg/dt from -G dg/dt - omega x G g = u.
  const Vec3 gdot = -(u_B + w_B.cross(p.momentum_Nms * g)) / p.momentum_Nms;
  const Eigen::Matrix2d N = C.transpose() * C;
  if (std::abs(N.determinant()) < 1e-14) fail("dgcmg_steering_rates", "the gimbals are locked (a_o parallel to g)");
  return N.ldlt().solve(C.transpose() * gdot);
}

DgcmgParams skylab_dgcmg_preset() {
  DgcmgParams p;
  p.momentum_Nms = 2500.0;  // book §1.12: Skylab, three 3-DOF CMGs of 2500 N m s
  return p;
}

RotorSuspensionFrequencies rotor_suspension_frequencies(double n) {
  if (!std::isfinite(n) || !(n >= 0.0)) fail("rotor_suspension_frequencies", "n must be finite and >= 0");
  const double r = std::sqrt(n * n + 4.0);  // n (1 + 4/n^2)^(1/2), finite at n = 0
  return {0.5 * (r - n), 0.5 * (r + n)};
}

// ---------------------------------------------------------------------------------------------

Eigen::Vector4d rotor_suspension_derivative(const Eigen::Vector4d& x, double rho1, double nu) {
  require_positive("rotor_suspension_derivative", "rho1_rad_s", rho1);
  if (!std::isfinite(nu) || nu < 0) fail("rotor_suspension_derivative", "nu_rad_s must be finite and >= 0");
  Eigen::Vector4d d;
  d << x[1], -rho1 * rho1 * x[0] - nu * x[3], x[3], -rho1 * rho1 * x[2] + nu * x[1];
  return d;
}

EmBearingRates em_bearing_rates(const EmBearingParams& p, const Eigen::Vector4d& x, double beta_rate, double lambda,
                                double sensitivity_rate) {
  require_positive("em_bearing_rates", "g_rad_s", p.g_rad_s);
  if (!std::isfinite(p.T_s) || p.T_s < 0) fail("em_bearing_rates", "T_s must be finite and >= 0");
  if (!std::isfinite(p.T0_s) || p.T0_s < 0) fail("em_bearing_rates", "T0_s must be finite and >= 0");
  const double g = p.g_rad_s, T = p.T_s;
  const double i1 = p.T0_s > 0 ? x[2] / p.T0_s : 0.0, i2 = p.T0_s > 0 ? x[3] / p.T0_s : 0.0;
  // a1' - g (a2 + i2 + T a2') = u,  a2' + g (a1 + i1 + T a1') = -w_s,  u = lambda - beta' (w_s: the base's
  // rate about the sensitivity axis, 0 in (5.2) as printed)
  const double u = lambda - beta_rate;
  const double r1 = u + g * (x[1] + i2), r2 = -g * (x[0] + i1) - sensitivity_rate;
  // [1, -gT; gT, 1] [a1'; a2'] = [r1; r2]
  const double det = 1.0 + g * g * T * T;
  const double a1d = (r1 + g * T * r2) / det, a2d = (r2 - g * T * r1) / det;
  EmBearingRates out;
  out.derivative << a1d, a2d, x[0], x[1];
  out.W_alpha1 = x[0] + i1 + T * a1d;
  out.W_alpha2 = x[1] + i2 + T * a2d;
  return out;
}

double drive_linear_zone(const GimbalDriveParams& p) {
  require_positive("drive_linear_zone", "k", p.k);
  require_positive("drive_linear_zone", "z_max", p.z_max);
  return std::sqrt(p.z_max / p.k);
}

double drive_acceleration_law(const GimbalDriveParams& p, double x2) {
  const double xs = drive_linear_zone(p);
  if (std::abs(x2) <= xs) return p.k * std::abs(x2) * x2;
  return x2 > 0 ? p.z_max : -p.z_max;
}

double drive_backlash_torque(const GimbalDriveParams& p, double d) {
  if (std::abs(d) <= p.backlash_rad) return 0.0;
  return p.rho_rad_s * p.rho_rad_s * (d - (d > 0 ? p.backlash_rad : -p.backlash_rad));
}

namespace {
// Coulomb friction with sticking: acceleration = drive - d sign(v); at v = 0 it holds while |drive| <= d.
double with_dry_friction(double v, double drive, double d) {
  if (v > 0) return drive - d;
  if (v < 0) return drive + d;
  if (std::abs(drive) <= d) return 0.0;
  return drive - (drive > 0 ? d : -d);
}
}  // namespace

Eigen::Matrix<double, 5, 1> gimbal_drive_derivative(const GimbalDriveParams& p, const Eigen::Matrix<double, 5, 1>& x,
                                                    double lambda, double reaction) {
  require_positive("gimbal_drive_derivative", "T2_s", p.T2_s);
  if (!x.allFinite() || !std::isfinite(lambda) || !std::isfinite(reaction))
    fail("gimbal_drive_derivative", "state, rate command and reaction must be finite");
  const double w = x[0], gamma = x[1], gammad = x[2], beta = x[3], betad = x[4];
  const double x1 = lambda - gammad;
  const double x2 = w + (p.T3_s / p.T2_s) * x1;
  const double z = drive_acceleration_law(p, x2);
  const double eps = drive_backlash_torque(p, gamma - beta);
  Eigen::Matrix<double, 5, 1> d;
  d << (x1 - x2) / p.T2_s, gammad, with_dry_friction(gammad, z - p.h * eps, p.d1), betad,
      with_dry_friction(betad, eps + reaction, p.d2);
  return d;
}

double cmg_freewheel_gimbal_acceleration(const CmgParams& p, double beta, double beta_rate, const Vec3& w_B,
                                         const Vec3& w_dot_B, double brake_coeff, double brake_activation) {
  if (!(p.gimbal_inertia_kgm2 > 0.0)) fail("cmg_freewheel_gimbal_acceleration", "gimbal_inertia_kgm2 must be > 0");
  if (!std::isfinite(brake_coeff) || brake_coeff < 0) fail("cmg_freewheel_gimbal_acceleration", "brake_coeff must be >= 0");
  double brake = 0.0;
  if (std::abs(beta_rate) > brake_activation) brake = brake_coeff * beta_rate * std::abs(beta_rate);
  return (cmg_gimbal_load_torque_Nm(p, beta, w_B) - brake) / p.gimbal_inertia_kgm2 - p.gimbal_axis_B.dot(w_dot_B);
}

}  // namespace kosmodyn::models::actuators
