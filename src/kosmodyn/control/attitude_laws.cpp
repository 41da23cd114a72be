#include "kosmodyn/control/attitude_laws.hpp"

#include <algorithm>
#include <cmath>

namespace kosmodyn::control {

Vec3 attitude_error_B(const Mat3& C_BI, const Mat3& C_CI) {
  const Mat3 C_BC = C_BI * C_CI.transpose();
  math::Quat q = math::quat_from_dcm(C_BC);
  if (q[0] < 0.0) q = -q;
  return 2.0 * Vec3(q[1], q[2], q[3]);
}

Vec3 quaternion_pd_torque_B(const Vec3& kp, const Vec3& kd, const Vec3& e, const Vec3& de, const Vec3& ff) {
  return -kp.cwiseProduct(e) - kd.cwiseProduct(de) + ff;
}

void distribute_minimum_norm(const Eigen::MatrixXd& pinv, const Vec3& M_B, const Eigen::VectorXd& limit, Eigen::Ref<Eigen::VectorXd> m) {
  // Written out: the rows are few (the wheels) and the columns three, where Eigen's general
  // dynamic product costs more than the arithmetic.
  double worst = 1.0;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m[i] = pinv(i, 0) * M_B[0] + pinv(i, 1) * M_B[1] + pinv(i, 2) * M_B[2];
    worst = std::max(worst, std::abs(m[i]) / limit[i]);
  }
  if (worst > 1.0) m /= worst;
}

double slew_duration_s(const SlewProfile& p) {
  const double phi = std::abs(p.angle_rad);
  if (phi == 0.0) return 0.0;
  const double t1 = p.max_rate_rad_s / p.accel_rad_s2;  // spin-up time
  if (p.accel_rad_s2 * t1 * t1 >= phi) return 2.0 * std::sqrt(phi / p.accel_rad_s2);  // triangle (§3.5 t_min)
  return phi / p.max_rate_rad_s + t1;  // t_n = phi/w_n + t_1 (book §4.7)
}

SlewSample slew_sample(const SlewProfile& p, double tau) {
  SlewSample s;
  const double phi = std::abs(p.angle_rad);
  const double sign = p.angle_rad < 0.0 ? -1.0 : 1.0;
  // Each segment is [start, end): at a corner the sample is the segment that begins there, which
  // is what a module sampled at that tick must hold until the next one (zero-order hold). Taking
  // the segment that ends there held the start's zero acceleration and the coast's zero braking
  // for one tick, and the PD answered with a torque spike k_d eps dt (4.5 % of the slew torque at
  // nu = 0.5 rad/s, xi = 0.9, dt = 0.05 s; tests/sizing).
  if (tau < 0.0 || phi == 0.0) return s;
  const double T = slew_duration_s(p);
  const double eps = p.accel_rad_s2;
  // Peak rate: w_n, or sqrt(eps phi) for the triangle.
  const double w_peak = std::min(p.max_rate_rad_s, std::sqrt(eps * phi));
  const double t1 = w_peak / eps;
  if (tau >= T) {
    s.angle = sign * phi;
    return s;
  }
  if (tau < t1) {
    s.accel = eps;
    s.rate = eps * tau;
    s.angle = 0.5 * eps * tau * tau;
  } else if (tau < T - t1) {
    s.rate = w_peak;
    s.angle = 0.5 * eps * t1 * t1 + w_peak * (tau - t1);
  } else {
    const double r = T - tau;  // time to the end
    s.accel = -eps;
    s.rate = eps * r;
    s.angle = phi - 0.5 * eps * r * r;
  }
  s.angle *= sign;
  s.rate *= sign;
  s.accel *= sign;
  return s;
}

}  // namespace kosmodyn::control
