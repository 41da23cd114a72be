#include "kosmodyn/models/tether_planar.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace kosmodyn::models {

namespace {
constexpr double kPi = 3.14159265358979323846;

// ---- sin/cos once per evaluation (issue 18 §5): the same std::sin / std::cos of the same
// arguments as before, taken once and passed on, so every result keeps its bits.
struct DeltaTrig {
  double s, c;  // sin(delta), cos(delta), delta = theta - theta_t
};

DeltaTrig delta_trig(const Eigen::Vector3d& q) {
  const double d = q[1] - q[2];
  return {std::sin(d), std::cos(d)};
}

// cos phi, sin phi: the caller's pair when it belongs to this angle (same bits), else computed.
void thrust_cos_sin(const TetherPlanarInputs& u, double& cos_phi, double& sin_phi) {
  if (std::memcmp(&u.thrust_trig.angle_rad, &u.thrust_angle_rad, sizeof(double)) == 0) {
    cos_phi = u.thrust_trig.cos_phi;
    sin_phi = u.thrust_trig.sin_phi;
  } else {
    cos_phi = std::cos(u.thrust_angle_rad);
    sin_phi = std::sin(u.thrust_angle_rad);
  }
}

Eigen::Matrix3d mass_matrix_of(const TetherPlanarModel& model, const Eigen::Vector3d& q, const DeltaTrig& t);
Eigen::Vector3d velocity_terms_of(const TetherPlanarModel& model, const TetherPlanarState& x, const DeltaTrig& t);
Eigen::Vector3d generalized_forces_of(const TetherPlanarModel& model, const Eigen::Vector3d& q,
                                      const TetherPlanarInputs& u, double cos_phi, double sin_phi);

void require_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("tether_planar: ") + name +
                                " must be a finite positive number, got " + std::to_string(v));
  }
}
}  // namespace

void validate(const TetherPlanarModel& model) {
  if (model.satellite_count < 2) {
    throw std::invalid_argument("tether_planar: satellite_count must be >= 2 (a symmetric star), got " +
                                std::to_string(model.satellite_count));
  }
  require_positive(model.hub_inertia_kgm2, "hub_inertia (J)");
  require_positive(model.hub_radius_m, "hub_radius (r)");
  require_positive(model.satellite_mass_kg, "satellite_mass (m)");
}

double satellites_mass_kg(const TetherPlanarModel& model) {
  return model.satellite_count * model.satellite_mass_kg;
}

ThrustAngleTrig thrust_angle_trig(double angle_rad) {
  return {angle_rad, std::cos(angle_rad), std::sin(angle_rad)};
}

Eigen::Matrix3d mass_matrix(const TetherPlanarModel& model, const Eigen::Vector3d& q) {
  return mass_matrix_of(model, q, delta_trig(q));
}

namespace {
Eigen::Matrix3d mass_matrix_of(const TetherPlanarModel& model, const Eigen::Vector3d& q, const DeltaTrig& t) {
  const double M = satellites_mass_kg(model);
  const double r = model.hub_radius_m;
  const double l = q[0];
  const double s = t.s;
  const double c = t.c;
  Eigen::Matrix3d A;
  A << M, -M * r * s, 0.0,
       -M * r * s, M * r * r + model.hub_inertia_kgm2, M * l * r * c,
       0.0, M * l * r * c, M * l * l;
  return A;
}

Eigen::Vector3d velocity_terms_of(const TetherPlanarModel& model, const TetherPlanarState& x, const DeltaTrig& t) {
  const double M = satellites_mass_kg(model);
  const double r = model.hub_radius_m;
  const double l = x.q[0];
  const double s = t.s;
  const double c = t.c;
  const double ld = x.q_dot[0];
  const double thd = x.q_dot[1];
  const double ttd = x.q_dot[2];
  return {M * (r * thd * thd * c + l * ttd * ttd),
          -M * ttd * (2.0 * r * ld * c + l * r * ttd * s),
          -M * l * (2.0 * ld * ttd - r * thd * thd * s)};
}

Eigen::Vector3d generalized_forces_of(const TetherPlanarModel& model, const Eigen::Vector3d& q,
                                      const TetherPlanarInputs& u, double cos_phi, double sin_phi) {
  const double N = model.satellite_count;
  const double d = q[1] - q[2];
  return {N * (u.thrust_N * cos_phi - u.tension_N),
          N * u.thrust_N * model.hub_radius_m * std::sin(u.thrust_angle_rad - d) + u.hub_torque_Nm,
          N * u.thrust_N * q[0] * sin_phi};
}
}  // namespace

Eigen::Vector3d velocity_terms(const TetherPlanarModel& model, const TetherPlanarState& x) {
  return velocity_terms_of(model, x, delta_trig(x.q));
}

Eigen::Vector3d generalized_forces(const TetherPlanarModel& model, const Eigen::Vector3d& q,
                                   const TetherPlanarInputs& u) {
  double cos_phi, sin_phi;
  thrust_cos_sin(u, cos_phi, sin_phi);
  return generalized_forces_of(model, q, u, cos_phi, sin_phi);
}

Eigen::Vector3d accelerations(const TetherPlanarModel& model, const TetherPlanarState& x,
                              const TetherPlanarInputs& u) {
  const DeltaTrig t = delta_trig(x.q);
  const Eigen::Matrix3d A = mass_matrix_of(model, x.q, t);
  const Eigen::Vector3d B = generalized_forces(model, x.q, u) + velocity_terms_of(model, x, t);
  // A is symmetric positive definite for l > 0 (det A = J M^2 l^2); fixed-size LDLT allocates nothing.
  return A.ldlt().solve(B);
}

double kinetic_energy(const TetherPlanarModel& model, const TetherPlanarState& x) {
  return 0.5 * x.q_dot.dot(mass_matrix(model, x.q) * x.q_dot);
}

Eigen::Vector3d generalized_momenta(const TetherPlanarModel& model, const TetherPlanarState& x) {
  return mass_matrix(model, x.q) * x.q_dot;
}

double angular_momentum(const TetherPlanarModel& model, const TetherPlanarState& x) {
  const Eigen::Vector3d p = generalized_momenta(model, x);
  return p[1] + p[2];
}

double generalized_power(const TetherPlanarModel& model, const TetherPlanarState& x,
                         const TetherPlanarInputs& u) {
  return generalized_forces(model, x.q, u).dot(x.q_dot);
}

double hub_tether_torque(const TetherPlanarModel& model, const Eigen::Vector3d& q, double tension_N) {
  // Tether k pulls the hub rim point r e(theta + theta_0k) along e(theta_t + theta_0k):
  // torque r F_c (e(theta) x e(theta_t)) = r F_c sin(theta_t - theta), the same for every k.
  return -model.satellite_count * model.hub_radius_m * tension_N * std::sin(q[1] - q[2]);
}

LockedReelAccelerations locked_reel_accelerations(const TetherPlanarModel& model,
                                                  const TetherPlanarState& x,
                                                  const TetherPlanarInputs& u) {
  TetherPlanarState held = x;
  held.q_dot[0] = 0.0;
  const DeltaTrig t = delta_trig(held.q);
  double cos_phi, sin_phi;
  thrust_cos_sin(u, cos_phi, sin_phi);
  const Eigen::Matrix3d A = mass_matrix_of(model, held.q, t);
  TetherPlanarInputs u0 = u;
  u0.tension_N = 0.0;  // rows 2 and 3 do not contain F_c
  const Eigen::Vector3d B = generalized_forces_of(model, held.q, u0, cos_phi, sin_phi) + velocity_terms_of(model, held, t);
  const Eigen::Matrix2d A2 = A.bottomRightCorner<2, 2>();
  const Eigen::Vector2d acc = A2.ldlt().solve(B.tail<2>());
  LockedReelAccelerations out;
  out.theta_ddot = acc[0];
  out.theta_t_ddot = acc[1];
  // Row 1 with l_ddot = 0:  -M r s theta_ddot = N (F cos phi - F_c) + M (r thd^2 c + l ttd^2).
  const double m = model.satellite_mass_kg;
  const double thd = held.q_dot[1];
  const double ttd = held.q_dot[2];
  out.tension_N = u.thrust_N * cos_phi +
                  m * (held.q[0] * ttd * ttd + model.hub_radius_m * t.c * thd * thd +
                       model.hub_radius_m * t.s * acc[0]);
  return out;
}

ReelArrest arrest_reel(const TetherPlanarModel& model, const TetherPlanarState& before) {
  const Eigen::Matrix3d A = mass_matrix(model, before.q);
  const Eigen::Vector3d p = A * before.q_dot;
  ReelArrest out;
  out.after = before;
  out.after.q_dot[0] = 0.0;
  const Eigen::Matrix2d A2 = A.bottomRightCorner<2, 2>();
  out.after.q_dot.tail<2>() = A2.ldlt().solve(p.tail<2>());
  const double p_l_after = A.row(0).dot(out.after.q_dot);
  out.impulse_Ns = -(p_l_after - p[0]) / model.satellite_count;
  return out;
}

Eigen::Vector2d satellite_position(const TetherPlanarModel& model, const Eigen::Vector3d& q, int k) {
  const double a0 = 2.0 * kPi * k / model.satellite_count;
  return {model.hub_radius_m * std::cos(q[1] + a0) + q[0] * std::cos(q[2] + a0),
          model.hub_radius_m * std::sin(q[1] + a0) + q[0] * std::sin(q[2] + a0)};
}

}  // namespace kosmodyn::models
