#include "kosmodyn/sim/orbit_attitude_system.hpp"

#include <cmath>
#include <stdexcept>

#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"

namespace kosmodyn::sim {

using math::Mat3;
using math::Vec3;

namespace env = models::environment;
namespace dist = models::disturbances;
namespace orb = models::orbit;

void validate(const OrbitAttitudeModel& m) {
  orb::validate(m.environment.body);
  dist::validate(m.disturbance);
  if ((m.disturbance.I_B - m.rigid.J_B).cwiseAbs().maxCoeff() > 1e-9 * m.rigid.J_B.cwiseAbs().maxCoeff())
    throw std::invalid_argument("orbit_attitude: the disturbance model's inertia differs from the rigid body's");
  if (!(m.mass_kg > 0.0) || !std::isfinite(m.mass_kg)) throw std::invalid_argument("orbit_attitude: mass must be finite and > 0 kg");
  env::validate(m.environment.dipole);
  if (m.held_C_BA && (!m.held_C_BA->allFinite() || math::dcm_orthonormality_error(*m.held_C_BA) > 1e-9 ||
                      m.held_C_BA->determinant() < 0.0))
    throw std::invalid_argument("orbit_attitude: the held attitude must be a rotation matrix");
}

OrbitAttitudeEvaluation evaluate_orbit_attitude(const OrbitAttitudeModel& m, const OrbitAttitudeBlocks& blocks, double t,
                                                const Vector& x) {
  OrbitAttitudeEvaluation e;
  e.r_I = blocks.r_I.of(x);
  e.v_I = blocks.v_I.of(x);
  // 1. kinematics
  if (m.held_C_BA) {
    e.C_BI = *m.held_C_BA * orb::book_a_from_inertial(e.r_I, e.v_I);
    e.w_B = e.C_BI * orb::orbital_frame_rate_I(e.r_I, e.v_I);
  } else {
    e.w_B = blocks.w_B.of(x);
    e.C_BI = models::dcm_from_attitude_state(m.attitude, blocks.attitude.of(x));
  }
  // 2.-4. environment, disturbance torques (book §2.8), acceleration of the centre of mass
  orbit_environment_and_forces(m, t, e.r_I, e.v_I, e.C_BI, e.env, e.torque, e.a_I);
  if (!m.held_C_BA) e.w_dot_B = models::angular_acceleration_B(m.rigid, e.w_B, e.torque.total_B);
  return e;
}

OrbitAttitudeSystem::OrbitAttitudeSystem(OrbitAttitudeModel model) : model_(std::move(model)) {
  validate(model_);
  blocks_.r_I = layout_.add_fixed_block<3>("sc.r_I", 1e6);  // metres: atol scaled to the orbit size
  blocks_.v_I = layout_.add_fixed_block<3>("sc.v_I", 1e3);
  if (!model_.held_C_BA) {
    blocks_.attitude = layout_.add_block("sc." + models::attitude_block_suffix(model_.attitude),
                                         models::attitude_state_size(model_.attitude));
    blocks_.w_B = layout_.add_fixed_block<3>("sc.w_B");
  }
  auto vec = [&](const std::string& n, const std::string& unit) {
    for (const char* c : {"x", "y", "z"}) signals_.push_back({n + "." + c, unit});
  };
  vec("r_I", "m");
  vec("v_I", "m/s");
  signals_.push_back({"altitude", "m"});
  for (const char* c : {"q0", "q1", "q2", "q3"}) signals_.push_back({std::string("q_BI.") + c, "1"});
  vec("w_B", "rad/s");
  signals_.push_back({"book_a.roll", "rad"});
  signals_.push_back({"book_a.yaw", "rad"});
  signals_.push_back({"book_a.pitch", "rad"});
  for (const char* t : {"torque.gravity_gradient", "torque.aerodynamic", "torque.solar_pressure", "torque.magnetic", "torque.total"}) {
    vec(std::string(t) + "_B", "N m");
    signals_.push_back({std::string(t) + ".norm", "N m"});
  }
  vec("B_B", "T");
  signals_.push_back({"density", "kg/m^3"});
  signals_.push_back({"illumination", "1"});
  vec("sun_B", "1");
}

Vector OrbitAttitudeSystem::initial_state(const orb::CartesianState& s, const math::Quat& q_BI, const Vec3& w_B) const {
  Vector x = Vector::Zero(static_cast<Eigen::Index>(layout_.size()));
  blocks_.r_I.of(x) = s.r_I;
  blocks_.v_I.of(x) = s.v_I;
  if (model_.held_C_BA) return x;
  models::set_attitude(model_.attitude, q_BI, blocks_.attitude.of(x));
  blocks_.w_B.of(x) = w_B;
  return x;
}

Vector OrbitAttitudeSystem::initial_state_orbital(const orb::CartesianState& s, const Mat3& C_BA, const Vec3& w_BA_B) const {
  const Mat3 C_AI = orb::book_a_from_inertial(s.r_I, s.v_I);
  const Mat3 C_BI = C_BA * C_AI;
  const Vec3 w_B = C_BI * orb::orbital_frame_rate_I(s.r_I, s.v_I) + w_BA_B;
  return initial_state(s, math::quat_from_dcm(C_BI), w_B);
}

RhsStatus OrbitAttitudeSystem::derivatives(double t, const Vector& x, Vector& xdot) const {
  OrbitAttitudeEvaluation e;
  try {
    e = evaluate_orbit_attitude(model_, blocks_, t, x);
  } catch (const std::domain_error& err) {
    throw IntegrationError(t, std::string("orbit_attitude: ") + err.what());
  }
  blocks_.r_I.of(xdot) = e.v_I;
  blocks_.v_I.of(xdot) = e.a_I;
  if (model_.held_C_BA) return RhsStatus::Ok;
  auto att_dot = blocks_.attitude.of(xdot);
  models::attitude_derivative(model_.attitude, blocks_.attitude.of(x), e.w_B, att_dot);
  blocks_.w_B.of(xdot) = e.w_dot_B;
  return RhsStatus::Ok;
}

Mat3 OrbitAttitudeSystem::attitude_dcm(const Vector& x) const {
  if (model_.held_C_BA) return *model_.held_C_BA * orb::book_a_from_inertial(blocks_.r_I.of(x), blocks_.v_I.of(x));
  return models::dcm_from_attitude_state(model_.attitude, blocks_.attitude.of(x));
}

void OrbitAttitudeSystem::event_functions(double, const Vector& x, Vector& g) const {
  const orb::CentralBody& b = model_.environment.body;
  g[0] = env::altitude_above_ellipsoid(blocks_.r_I.of(x), model_.environment.earth.pole_I, b.radius_m, b.flattening);
}

math::KrylovAngles OrbitAttitudeSystem::attitude_book_a(const Vector& x) const {
  const Mat3 C_BI = attitude_dcm(x);
  const Mat3 C_AI = orb::book_a_from_inertial(blocks_.r_I.of(x), blocks_.v_I.of(x));
  return math::krylov_from_dcm(C_BI * C_AI.transpose());
}

void OrbitAttitudeSystem::outputs(double t, const Vector& x, Vector& y) const {
  const OrbitAttitudeEvaluation e = evaluate_orbit_attitude(model_, blocks_, t, x);
  Eigen::Index k = 0;
  auto put3 = [&](const Vec3& v) {
    y.segment<3>(k) = v;
    k += 3;
  };
  put3(e.r_I);
  put3(e.v_I);
  const orb::CentralBody& b = model_.environment.body;
  y[k++] = env::altitude_above_ellipsoid(e.r_I, model_.environment.earth.pole_I, b.radius_m, b.flattening);
  y.segment<4>(k) = model_.held_C_BA ? math::quat_from_dcm(e.C_BI) : models::quat_from_attitude_state(model_.attitude, blocks_.attitude.of(x));
  k += 4;
  put3(e.w_B);
  const math::KrylovAngles a = attitude_book_a(x);
  y[k++] = a.roll_phi;
  y[k++] = a.yaw_psi;
  y[k++] = a.pitch_theta;
  for (const Vec3* v : {&e.torque.gravity_gradient_B, &e.torque.aerodynamic_B, &e.torque.solar_pressure_B,
                        &e.torque.magnetic_B, &e.torque.total_B}) {
    put3(*v);
    y[k++] = v->norm();
  }
  put3(e.C_BI * e.env.B_I);
  y[k++] = e.env.density_kg_m3;
  y[k++] = e.env.illumination;
  put3(e.C_BI * e.env.s_I);
}

bool OrbitAttitudeSystem::has_invariants() const {
  const auto& s = model_.torques;
  return !s.gravity_gradient && !s.aerodynamic && !s.solar_pressure && !s.magnetic && !model_.j2 && !model_.held_C_BA &&
         !model_.surface_forces_on_orbit;
}

double OrbitAttitudeSystem::energy(double, const Vector& x) const {
  const Vec3 r = blocks_.r_I.of(x), v = blocks_.v_I.of(x);
  const Vec3 w = model_.held_C_BA ? Vec3(attitude_dcm(x) * orb::orbital_frame_rate_I(r, v)) : Vec3(blocks_.w_B.of(x));
  return model_.mass_kg * (0.5 * v.squaredNorm() - model_.environment.body.mu_m3_s2 / r.norm()) +
         models::rotational_kinetic_energy(model_.rigid, w);
}

Eigen::Vector3d OrbitAttitudeSystem::angular_momentum_I(double, const Vector& x) const {
  const Vec3 r = blocks_.r_I.of(x), v = blocks_.v_I.of(x);
  const Mat3 C_BI = attitude_dcm(x);
  const Vec3 w = model_.held_C_BA ? Vec3(C_BI * orb::orbital_frame_rate_I(r, v)) : Vec3(blocks_.w_B.of(x));
  return model_.mass_kg * r.cross(v) + C_BI.transpose() * models::angular_momentum_B(model_.rigid, w);
}

}  // namespace kosmodyn::sim
