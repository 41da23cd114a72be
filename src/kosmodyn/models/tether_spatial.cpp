#include "kosmodyn/models/tether_spatial.hpp"

#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace kosmodyn::models {

namespace {

bool finite3(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

void check_inertia(const Mat3& J, const std::string& who) {
  if (!J.allFinite() || (J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * J.cwiseAbs().maxCoeff())
    throw std::invalid_argument(who + ": expected a finite symmetric inertia tensor");
  Eigen::SelfAdjointEigenSolver<Mat3> es(J);
  const Vec3 ev = es.eigenvalues();
  if (!(ev.minCoeff() > 0.0)) throw std::invalid_argument(who + ": expected a positive-definite inertia tensor");
  // Triangle inequality of principal moments (a physical body).
  if (ev[0] + ev[1] < ev[2] * (1.0 - 1e-12))
    throw std::invalid_argument(who + ": principal moments violate the triangle inequality J1 + J2 >= J3");
}

// Euler's equation (paper eq. (17), the "x" restored, digest §9.12): J w' = M - w x J w.
// J_inv is J's inverse, kept in the workspace (InverseCache).
inline Vec3 euler_rate(const Mat3& J, const Mat3& J_inv, const Vec3& w, const Vec3& M) {
  return J_inv * (M - w.cross(J * w));
}

// J^-1 recomputed only when the model's J differs from the one it was computed for (the
// right-hand side must not depend on a set-up call; the comparison costs 9 compares).
const Mat3& inverse_of(const Mat3& J, Mat3& J_cached, Mat3& J_inv_cached) {
  if (J != J_cached) {
    J_inv_cached = J.inverse();  // 3x3 closed form
    J_cached = J;
  }
  return J_inv_cached;
}

}  // namespace

namespace {
orbit::CentralBody central_body(const GravityModel& g) {
  orbit::CentralBody b;
  b.mu_m3_s2 = g.mu_m3ps2;
  b.radius_m = g.radius_m;
  b.j2 = g.j2;
  return b;
}
}  // namespace

Vec3 gravity_acceleration_I(const GravityModel& g, const Vec3& r_I) {
  if (!g.enabled) return Vec3::Zero();
  const double r2 = r_I.squaredNorm();
  const double r = std::sqrt(r2);
  Vec3 a = (-g.mu_m3ps2 / (r2 * r)) * r_I;  // paper eq. (12): G = -mu m R / R^3
  if (g.j2_enabled) a += orbit::j2_acceleration(r_I, central_body(g));  // pole = OXYZ z (equator plane OXY)
  return a;
}

double gravity_potential(const GravityModel& g, const Vec3& r_I) {
  if (!g.enabled) return 0.0;
  double u = -g.mu_m3ps2 / r_I.norm();
  if (g.j2_enabled) u += orbit::j2_potential(r_I, central_body(g));
  return u;
}

void validate(const SpatialFormationModel& model) {
  if (!(model.hub.mass_kg > 0.0)) throw std::invalid_argument("hub.mass: expected > 0 kg");
  check_inertia(model.hub.J_B, "hub.inertia");
  if (!finite3(model.hub.centre_B)) throw std::invalid_argument("hub.centre: expected a finite vector");
  if (!std::isfinite(model.hub.k_theta_Nms) || model.hub.k_theta_Nms > 0.0)
    throw std::invalid_argument("hub.k_theta: expected <= 0 (paper eq. (11): k_theta < 0 or off)");
  if (model.satellites.empty()) throw std::invalid_argument("satellites: expected at least one satellite");
  if (!(std::abs(model.spin_axis_I.norm() - 1.0) < 1e-9))
    throw std::invalid_argument("spin_axis: expected a unit vector");
  if (!(model.gravity.mu_m3ps2 > 0.0)) throw std::invalid_argument("gravity.mu: expected > 0");
  for (std::size_t k = 0; k < model.satellites.size(); ++k) {
    const auto& s = model.satellites[k];
    const std::string who = "satellites[" + std::to_string(k) + "]";
    if (!(s.mass_kg > 0.0)) throw std::invalid_argument(who + ".mass: expected > 0 kg");
    if (!(s.stiffness_N > 0.0)) throw std::invalid_argument(who + ".stiffness: expected C = ES > 0 N");
    if (!(s.reel_inertia_kg > 0.0)) throw std::invalid_argument(who + ".reel_inertia: expected m_in > 0 kg");
    if (!(s.thrust_N >= 0.0)) throw std::invalid_argument(who + ".thrust: expected >= 0 N");
    if (!std::isfinite(s.thrust_angle_rad)) throw std::invalid_argument(who + ".thrust_angle: expected finite");
    if (!finite3(s.hub_attach_B) || !finite3(s.attach_B) || !finite3(s.thrust_point_B))
      throw std::invalid_argument(who + ": attachment and thrust points must be finite");
    if (s.rigid) {
      check_inertia(s.J_B, who + ".inertia");
      if (!(std::abs(s.thrust_dir_B.norm() - 1.0) < 1e-9))
        throw std::invalid_argument(who + ".thrust_direction: expected a unit vector");
      if (!std::isfinite(s.rate_damping_Nms) || s.rate_damping_Nms > 0.0)
        throw std::invalid_argument(who + ".rate_damping: expected K_omega <= 0 (paper eq. (25))");
    }
  }
}

SpatialLayout make_spatial_layout(const SpatialFormationModel& model) {
  SpatialLayout L;
  std::size_t o = 0;
  L.hub = {0, 3, 6, 10};  // r, v, q_BI (4), w_B
  o = 13;
  L.sat.resize(model.satellites.size());
  for (std::size_t k = 0; k < model.satellites.size(); ++k) {
    auto& s = L.sat[k];
    s.r = o;
    s.v = o + 3;
    o += 6;
    if (model.satellites[k].rigid) {
      s.q = o;
      s.w = o + 4;
      o += 7;
    }
    s.L = o;
    s.L_dot = o + 1;
    o += 2;
  }
  L.size = o;
  return L;
}

void SpatialWorkspace::resize(std::size_t n) {
  C_sat_BI.assign(n, Mat3::Identity());
  w_sat_I.assign(n, Vec3::Zero());
  hub_attach_I.assign(n, Vec3::Zero());
  sat_attach_I.assign(n, Vec3::Zero());
  dr_I.assign(n, Vec3::Zero());
  dr_dot_I.assign(n, Vec3::Zero());
  d_m.assign(n, 0.0);
  tension_N.assign(n, 0.0);
  thrust_I.assign(n, Vec3::Zero());
  J_hub_cached.setZero();  // zero is never a valid inertia: the first call computes
  J_sat_cached.assign(n, Mat3::Zero());
  J_sat_inv.assign(n, Mat3::Identity());
  thrust_angle_cached_rad.assign(n, std::numeric_limits<double>::quiet_NaN());  // NaN != any angle
  cos_phi.assign(n, 1.0);
  sin_phi.assign(n, 0.0);
  M_sat_B.assign(n, Vec3::Zero());
  C_hub_BI.setIdentity();
  w_hub_I.setZero();
  M_hub_B.setZero();
}

Vec3 point_mass_thrust_I(double thrust_N, double phi_rad, const Vec3& u_I, const Vec3& normal_I) {
  return point_mass_thrust_I(thrust_N, std::cos(phi_rad), std::sin(phi_rad), u_I, normal_I);
}

Vec3 nominal_rigid_thrust_dir_B(double phi_rad) { return Vec3(-std::cos(phi_rad), -std::sin(phi_rad), 0.0); }

double hub_spin_rate(const Vec3& w_hub_I, const Vec3& e_zc_I) { return w_hub_I.dot(e_zc_I); }

double tether_spin_rate(const Vec3& dr_I, const Vec3& dr_dot_I, const Vec3& e_zc_I) {
  const double d2 = dr_I.squaredNorm();
  if (!(d2 > 0.0)) return 0.0;
  return dr_I.cross(dr_dot_I).dot(e_zc_I) / d2;
}

double alpha_satellite(const Vec3& dr_I, const Vec3& e_xk_I) {
  const double c = std::clamp(dr_I.dot(e_xk_I) / (dr_I.norm() * e_xk_I.norm()), -1.0, 1.0);
  return math::kPi - std::acos(c);  // paper eq. (21)
}

double alpha_hub(const Vec3& dr_I, const Vec3& r_ck_I) {
  const double n = dr_I.norm() * r_ck_I.norm();
  if (!(n > 0.0)) return 0.0;
  return std::acos(std::clamp(dr_I.dot(r_ck_I) / n, -1.0, 1.0));  // paper eq. (21)
}

double hub_surface_angle(const SpatialHub& hub, const SpatialSatellite& sat, const Mat3& C_hub_BI, const Vec3& dr_I) {
  return alpha_hub(dr_I, C_hub_BI.transpose() * (sat.hub_attach_B - hub.centre_B));
}

double hub_body_gap_m(const SpatialHub& hub, const SpatialSatellite& sat, const Mat3& C_hub_BI, const Vec3& r_SH_I) {
  if (!sat.rigid) return std::numeric_limits<double>::infinity();
  const double R_hub = (sat.hub_attach_B - hub.centre_B).norm();
  const double R_sat = sat.attach_B.norm();
  return (r_SH_I - C_hub_BI.transpose() * hub.centre_B).norm() - (R_hub + R_sat);
}

double satellite_body_gap_m(const SpatialSatellite& a, const Vec3& r_a_I, const SpatialSatellite& b, const Vec3& r_b_I) {
  const double R_a = a.attach_B.norm(), R_b = b.attach_B.norm();
  if (!a.rigid || !b.rigid || !(R_a > 0.0) || !(R_b > 0.0)) return std::numeric_limits<double>::infinity();
  return (r_a_I - r_b_I).norm() - (R_a + R_b);
}

Vec3 formation_spin_rate_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x) {
  // System CM and its velocity.
  double M = model.hub.mass_kg;
  Vec3 p = Vec3::Zero(), q = Vec3::Zero();  // relative to the hub: sum m r_SH, sum m v_SH
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const double m = model.satellites[k].mass_kg;
    M += m;
    p += m * load3(x + layout.sat[k].r);
    q += m * load3(x + layout.sat[k].v);
  }
  const Vec3 rho_cm = p / M, v_cm = q / M;  // system CM relative to the hub CM
  Vec3 H = Vec3::Zero();
  double I = 0.0;
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const double m = model.satellites[k].mass_kg;
    const Vec3 rho = load3(x + layout.sat[k].r) - rho_cm, rho_dot = load3(x + layout.sat[k].v) - v_cm;
    H += m * rho.cross(rho_dot);
    I += m * rho.squaredNorm();
  }
  return I > 0.0 ? Vec3(H / I) : Vec3::Zero();
}

bool spatial_kinematics(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                        const double* x, SpatialWorkspace& ws) {
  // Attitudes: C_BI(q / |q|) of the integrated quaternions (load_attitude).
  ws.C_hub_BI = load_attitude(x + layout.hub.q);
  const Vec3 w_hub_B = load3(x + layout.hub.w);
  ws.w_hub_I = ws.C_hub_BI.transpose() * w_hub_B;
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const auto& s = model.satellites[k];
    const auto& o = layout.sat[k];
    ws.hub_attach_I[k] = ws.C_hub_BI.transpose() * s.hub_attach_B;
    if (s.rigid) {
      ws.C_sat_BI[k] = load_attitude(x + o.q);
      ws.w_sat_I[k] = ws.C_sat_BI[k].transpose() * load3(x + o.w);
      ws.sat_attach_I[k] = ws.C_sat_BI[k].transpose() * s.attach_B;
    } else {
      ws.sat_attach_I[k] = s.attach_B;  // a point mass has no attitude: attach_B read in OXYZ (normally 0)
    }
    const Vec3 r_SH = load3(x + o.r), v_SH = load3(x + o.v);
    // paper eq. (14): Delta r = (R_k + r_k) - (R_c + r_ck), with R_k - R_c = r_SH.
    ws.dr_I[k] = r_SH + ws.sat_attach_I[k] - ws.hub_attach_I[k];
    ws.dr_dot_I[k] = v_SH + ws.w_sat_I[k].cross(ws.sat_attach_I[k]) - ws.w_hub_I.cross(ws.hub_attach_I[k]);
    ws.d_m[k] = ws.dr_I[k].norm();
    const double L = x[o.L];
    if (!(ws.d_m[k] > 0.0) || !std::isfinite(ws.d_m[k]) || !(L > 0.0)) return false;
    ws.tension_N[k] = modes.taut[k] ? tether_tension_taut(s.stiffness_N, ws.d_m[k], L) : 0.0;
  }
  return true;
}

bool spatial_derivatives(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                         const SpatialInputs& inputs, const double* x, double* xdot, SpatialWorkspace& ws) {
  if (!spatial_kinematics(model, layout, modes, x, ws)) return false;
  const auto& hub = model.hub;
  const std::size_t n = layout.sat.size();
  const Vec3 r_hub_I = load3(x + layout.hub.r);
  const Vec3 g_hub_I = gravity_acceleration_I(model.gravity, r_hub_I);
  const Vec3 e_zc_I = ws.C_hub_BI.row(2).transpose();

  // Hub alignment torque (paper eq. (11); 3D form of digest §10.7), along e_zc (paper §5).
  // Only taut tethers have a direction to measure (a slack tether is a loose curve, and the
  // chord of a slack centimetre-long tether turns arbitrarily fast); with none taut the torque
  // is off. The set changes only at the located slack/taut events.
  ws.hub_spin_rate = hub_spin_rate(ws.w_hub_I, e_zc_I);
  double tether_rate_sum = 0.0;
  int taut = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (modes.taut[k]) {
      tether_rate_sum += tether_spin_rate(ws.dr_I[k], ws.dr_dot_I[k], e_zc_I);
      ++taut;
    }
  ws.tether_spin_rate = taut ? tether_rate_sum / taut : ws.hub_spin_rate;
  ws.M_theta_Nm = taut ? hub.k_theta_Nms * (ws.hub_spin_rate - ws.tether_spin_rate) : 0.0;

  // Tether forces on the hub, eq. (12)-(13), and its torque, eq. (19).
  Vec3 F_hub_I = Vec3::Zero();
  Vec3 M_hub_I = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 T_ck_I = (ws.tension_N[k] / ws.d_m[k]) * ws.dr_I[k];  // on the hub, toward satellite k
    F_hub_I += T_ck_I;
    M_hub_I += ws.hub_attach_I[k].cross(T_ck_I);
  }
  ws.M_hub_B = ws.C_hub_BI * M_hub_I + Vec3(0.0, 0.0, ws.M_theta_Nm);
  if (model.gravity.enabled && model.gravity.gravity_gradient)
    ws.M_hub_B += disturbances::gravity_gradient_torque_B(model.gravity.mu_m3ps2, ws.C_hub_BI * r_hub_I, hub.J_B);
  const Vec3 a_hub_I = g_hub_I + F_hub_I / hub.mass_kg;

  // Hub: translation (12), kinematics (18) as dq_BI/dt = q_BI (x) (0, w_B) / 2, Euler (17).
  store3(load3(x + layout.hub.v), xdot + layout.hub.r);
  store3(a_hub_I, xdot + layout.hub.v);
  const Vec3 w_hub_B = load3(x + layout.hub.w);
  // The kinematics (18) of the stored quaternion itself, the same equation as dC/dt = -[w x] C
  // (math/rotation.hpp); linear in q (the implicit stage solve of imex-ark relies on that).
  store_quat(math::quat_derivative(load_quat(x + layout.hub.q), w_hub_B), xdot + layout.hub.q);
  store3(euler_rate(hub.J_B, inverse_of(hub.J_B, ws.J_hub_cached, ws.J_hub_inv), w_hub_B, ws.M_hub_B),
         xdot + layout.hub.w);

  for (std::size_t k = 0; k < n; ++k) {
    const auto& s = model.satellites[k];
    const auto& o = layout.sat[k];
    const Vec3 r_SH_I = load3(x + o.r);
    const Vec3 T_kc_I = -(ws.tension_N[k] / ws.d_m[k]) * ws.dr_I[k];  // on satellite k, toward the hub
    // Thrust: fixed in body axes (rigid) or at phi to the tether (point mass), paper §4.
    Vec3 F_I = Vec3::Zero();
    if (modes.thrust_on && s.thrust_N > 0.0) {
      if (s.rigid) {
        F_I = ws.C_sat_BI[k].transpose() * (s.thrust_N * s.thrust_dir_B);
      } else {
        const Vec3 normal_I = model.point_thrust_plane == PointThrustPlane::HubZ ? e_zc_I : model.spin_axis_I;
        if (ws.thrust_angle_cached_rad[k] != s.thrust_angle_rad) {
          ws.thrust_angle_cached_rad[k] = s.thrust_angle_rad;
          ws.cos_phi[k] = std::cos(s.thrust_angle_rad);
          ws.sin_phi[k] = std::sin(s.thrust_angle_rad);
        }
        F_I = point_mass_thrust_I(s.thrust_N, ws.cos_phi[k], ws.sin_phi[k], ws.dr_I[k] / ws.d_m[k], normal_I);
      }
    }
    ws.thrust_I[k] = F_I;
    // Relative translation: satellite acceleration (12) minus the hub's. The gravity difference
    // is formed from two full accelerations; its round-off (~1e-15 m/s^2) is far below the
    // tidal term (~1e-6 m/s^2 per km).
    const Vec3 a_sat_I = gravity_acceleration_I(model.gravity, r_hub_I + r_SH_I) + (T_kc_I + F_I) / s.mass_kg;
    store3(load3(x + o.v), xdot + o.r);
    store3(a_sat_I - a_hub_I, xdot + o.v);
    if (s.rigid) {
      const Vec3 w_B = load3(x + o.w);
      const Mat3& C = ws.C_sat_BI[k];
      // eq. (19): tether torque at r_k, thrust torque when the thrust line misses the CM,
      // and the rate damping (25) M = K_omega w in body axes.
      const Vec3 F_B = C * F_I;
      ws.M_sat_B[k] = s.attach_B.cross(C * T_kc_I) + s.thrust_point_B.cross(F_B) + s.rate_damping_Nms * w_B;
      if (model.gravity.enabled && model.gravity.gravity_gradient)
        ws.M_sat_B[k] += disturbances::gravity_gradient_torque_B(model.gravity.mu_m3ps2, C * (r_hub_I + r_SH_I), s.J_B);
      store_quat(math::quat_derivative(load_quat(x + o.q), w_B), xdot + o.q);
      store3(euler_rate(s.J_B, inverse_of(s.J_B, ws.J_sat_cached[k], ws.J_sat_inv[k]), w_B, ws.M_sat_B[k]),
             xdot + o.w);
    }
    // Deployer, eq. (15): m_in L'' = T - U while paying out; stopped or held: L' = L'' = 0.
    if (modes.reel[k] == ReelMode::Paying) {
      xdot[o.L] = x[o.L_dot];
      xdot[o.L_dot] = (ws.tension_N[k] - inputs.brake_force_N[k]) / s.reel_inertia_kg;
    } else {
      xdot[o.L] = 0.0;
      xdot[o.L_dot] = 0.0;
    }
  }
  return true;
}

Vec3 linear_momentum_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x) {
  const Vec3 v_hub = load3(x + layout.hub.v);
  Vec3 p = model.hub.mass_kg * v_hub;
  for (std::size_t k = 0; k < layout.sat.size(); ++k)
    p += model.satellites[k].mass_kg * (v_hub + load3(x + layout.sat[k].v));
  return p;
}

Vec3 angular_momentum_origin_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x) {
  const Vec3 r_hub = load3(x + layout.hub.r), v_hub = load3(x + layout.hub.v);
  const Mat3 C_hub = load_attitude(x + layout.hub.q);
  Vec3 H = model.hub.mass_kg * r_hub.cross(v_hub) + C_hub.transpose() * (model.hub.J_B * load3(x + layout.hub.w));
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const auto& s = model.satellites[k];
    const auto& o = layout.sat[k];
    const Vec3 r = r_hub + load3(x + o.r), v = v_hub + load3(x + o.v);
    H += s.mass_kg * r.cross(v);
    if (s.rigid) H += load_attitude(x + o.q).transpose() * (s.J_B * load3(x + o.w));
  }
  return H;
}

Vec3 angular_momentum_cm_I(const SpatialFormationModel& model, const SpatialLayout& layout, const double* x) {
  double M = model.hub.mass_kg;
  Vec3 p = Vec3::Zero(), q = Vec3::Zero();  // sum m r_SH, sum m v_SH (relative to the hub)
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    M += model.satellites[k].mass_kg;
    p += model.satellites[k].mass_kg * load3(x + layout.sat[k].r);
    q += model.satellites[k].mass_kg * load3(x + layout.sat[k].v);
  }
  const Vec3 rho_cm = p / M, v_cm = q / M;  // system CM relative to the hub CM
  const Mat3 C_hub = load_attitude(x + layout.hub.q);
  Vec3 H = model.hub.mass_kg * rho_cm.cross(v_cm) + C_hub.transpose() * (model.hub.J_B * load3(x + layout.hub.w));
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const auto& s = model.satellites[k];
    const auto& o = layout.sat[k];
    const Vec3 r = load3(x + o.r) - rho_cm, v = load3(x + o.v) - v_cm;
    H += s.mass_kg * r.cross(v);
    if (s.rigid) H += load_attitude(x + o.q).transpose() * (s.J_B * load3(x + o.w));
  }
  return H;
}

double total_energy(const SpatialFormationModel& model, const SpatialLayout& layout, const SpatialModes& modes,
                    const double* x) {
  const Vec3 r_hub = load3(x + layout.hub.r), v_hub = load3(x + layout.hub.v);
  const Vec3 w_hub = load3(x + layout.hub.w);
  double E = 0.5 * model.hub.mass_kg * v_hub.squaredNorm() + 0.5 * w_hub.dot(model.hub.J_B * w_hub) +
             model.hub.mass_kg * gravity_potential(model.gravity, r_hub);
  const Mat3 C_hub = load_attitude(x + layout.hub.q);
  for (std::size_t k = 0; k < layout.sat.size(); ++k) {
    const auto& s = model.satellites[k];
    const auto& o = layout.sat[k];
    const Vec3 r_SH = load3(x + o.r);
    const Vec3 v = v_hub + load3(x + o.v);
    E += 0.5 * s.mass_kg * v.squaredNorm() + s.mass_kg * gravity_potential(model.gravity, r_hub + r_SH);
    Vec3 attach_I = s.attach_B;
    if (s.rigid) {
      const Vec3 w = load3(x + o.w);
      E += 0.5 * w.dot(s.J_B * w);
      attach_I = load_attitude(x + o.q).transpose() * s.attach_B;
    }
    const double d = (r_SH + attach_I - C_hub.transpose() * s.hub_attach_B).norm();
    if (modes.taut[k]) E += tether_elastic_energy(s.stiffness_N, d, x[o.L]);
    E += 0.5 * s.reel_inertia_kg * x[o.L_dot] * x[o.L_dot];
  }
  return E;
}

}  // namespace kosmodyn::models
