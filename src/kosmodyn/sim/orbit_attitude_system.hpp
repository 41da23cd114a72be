#pragma once
// One rigid spacecraft on its orbit: the centre of mass (r_I, v_I, two-body + optional J2, and
// optionally the aerodynamic and solar-pressure forces) and the attitude (q_BI, w_B, full
// inertia tensor) integrated together as one state vector, with the switchable disturbance
// torques of book §2.8 (gravity gradient, aerodynamic, solar pressure, magnetic) and a signal
// for every torque component and for the environment.
//
// State blocks (StateLayout): "sc.r_I" [m], "sc.v_I" [m/s], "sc.q_BI" (or "sc.C_BI"), "sc.w_B" [rad/s].
// The right-hand side is a pipeline of pure model functions (design.md convention 5):
//   kinematics (C_BI) -> environment sample -> disturbance torques -> translational and
//   rotational dynamics -> attitude kinematics.
// No allocation, no hidden state; an altitude below the surface is a fatal IntegrationError.
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/models/disturbances/disturbance_torques.hpp"
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"
#include "kosmodyn/models/orbit/gravity.hpp"
#include "kosmodyn/models/environment/environment.hpp"
#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/models/orbit/elements.hpp"
#include "kosmodyn/models/rigid_body.hpp"
#include "kosmodyn/sim/state_layout.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::sim {

struct OrbitAttitudeModel {
  models::environment::EnvironmentModel environment;  ///< constants, epoch, Sun, air, field
  bool j2 = true;                                     ///< J2 in the orbit (environment.body.j2)
  models::RigidBodyModel rigid;                       ///< inertia J_B about the centre of mass
  models::disturbances::DisturbanceBody disturbance;  ///< I_B must equal rigid.J_B (checked)
  models::disturbances::DisturbanceSwitches torques;  ///< which torques act
  double mass_kg = 1000.0;                            ///< for the surface forces and the energy
  bool surface_forces_on_orbit = false;               ///< aerodynamic + solar-pressure forces move the orbit
  models::AttitudeRepresentation attitude = models::AttitudeRepresentation::Quaternion;
  /// Ideal stabilisation: when set, the body is held at this attitude C_BA relative to the
  /// book's orbital frame F_orb-A (turning with it) and only the orbit is integrated; the
  /// torques are those an attitude controller must reject (book §2.8: disturbances size the
  /// actuators). The state then has only the blocks "sc.r_I" and "sc.v_I".
  std::optional<math::Mat3> held_C_BA;
};
/// Throws std::invalid_argument for an inconsistent model.
void validate(const OrbitAttitudeModel& m);

/// Everything one evaluation computes (what derivatives() uses and outputs() records).
struct OrbitAttitudeEvaluation {
  math::Vec3 r_I = math::Vec3::Zero(), v_I = math::Vec3::Zero(), w_B = math::Vec3::Zero();
  math::Mat3 C_BI = math::Mat3::Identity();
  models::environment::EnvironmentSample env;
  models::disturbances::DisturbanceBreakdown torque;
  math::Vec3 a_I = math::Vec3::Zero();      ///< acceleration of the centre of mass [m/s^2]
  math::Vec3 w_dot_B = math::Vec3::Zero();  ///< angular acceleration [rad/s^2]
};

/// Where the blocks of one spacecraft are in the state vector (from its StateLayout).
struct OrbitAttitudeBlocks {
  FixedBlock<3> r_I, v_I, w_B;  ///< w_B unused when the attitude is held
  Block attitude;               ///< size 0 when the attitude is held
};

/// Steps 2-4 of the pipeline for a body at (t, r_I, v_I) with attitude C_BI: the environment
/// sample (only what the switched-on torques and forces need, and none at all when nothing needs
/// one: env keeps its defaults, altitude 0), the disturbance torques and the acceleration of the
/// centre of mass. Shared by this kind and the spacecraft assembly (sim/spacecraft/).
// inline: it sits in the right-hand side of both systems
inline void orbit_environment_and_forces(const OrbitAttitudeModel& m, double t, const math::Vec3& r_I, const math::Vec3& v_I, const math::Mat3& C_BI,
                                  models::environment::EnvironmentSample& sample, models::disturbances::DisturbanceBreakdown& torque, math::Vec3& a_I) {
  const models::disturbances::DisturbanceSwitches& on = m.torques;
  const models::orbit::CentralBody& b = m.environment.body;
  if (on.gravity_gradient && !on.aerodynamic && !on.solar_pressure && !on.magnetic && !m.surface_forces_on_orbit) {
    // The gravity gradient alone, without the general sum and with no environment sample (it sits
    // in every right-hand side): |r| once for the torque and the two-body pull (|C_BI r_I| = |r_I|
    // for the orthonormal C_BI of a quaternion state). The other fields of `torque` and `sample`
    // are left as they are (zero and the defaults for a caller that never set them); the ground
    // is watched by the "sc.ground" event, not by the sample's altitude.
    const double r2 = r_I.squaredNorm();
    const double mu_over_r3 = b.mu_m3_s2 / (r2 * std::sqrt(r2));
    const math::Vec3 r_B = C_BI * r_I;
    torque.gravity_gradient_B = (3.0 * mu_over_r3 / r2) * r_B.cross(m.disturbance.I_B * r_B);  // book §2.8.1
    torque.total_B = torque.gravity_gradient_B;
    a_I = -mu_over_r3 * r_I;  // book §8.1 [8.1-c]
    if (m.j2) a_I += models::orbit::j2_acceleration(r_I, b, m.environment.earth.pole_I);
    return;
  }
  models::environment::EnvironmentNeeds needs = models::disturbances::needs_of(m.torques);
  if (m.surface_forces_on_orbit) {
    needs.atmosphere = needs.atmosphere || m.torques.aerodynamic;
    needs.sun = needs.sun || m.torques.solar_pressure;
  }
  // With nothing to sample the sample, and its altitude, is skipped.
  if (needs.atmosphere || needs.sun || needs.field) sample = models::environment::sample_environment(m.environment, needs, t, r_I, v_I);
  torque = models::disturbances::disturbance_torques(m.disturbance, m.torques, m.environment, sample, r_I, C_BI);
  a_I = models::orbit::two_body_acceleration(r_I, b.mu_m3_s2);
  if (m.j2) a_I += models::orbit::j2_acceleration(r_I, b, m.environment.earth.pole_I);
  if (m.surface_forces_on_orbit) a_I += C_BI.transpose() * (torque.aerodynamic_force_B + torque.solar_pressure_force_B) / m.mass_kg;
}

/// The pipeline as a pure function of (model, t, x). Throws std::domain_error below the surface.
OrbitAttitudeEvaluation evaluate_orbit_attitude(const OrbitAttitudeModel& m, const OrbitAttitudeBlocks& blocks, double t,
                                                const Vector& x);

class OrbitAttitudeSystem final : public HybridSystem {
 public:
  explicit OrbitAttitudeSystem(OrbitAttitudeModel model);

  const OrbitAttitudeModel& model() const { return model_; }
  const StateLayout& layout() const { return layout_; }
  const OrbitAttitudeBlocks& blocks() const { return blocks_; }

  /// State from an orbit state, an attitude q_BI and a body rate w_B (both ignored when the
  /// attitude is held).
  Vector initial_state(const models::orbit::CartesianState& orbit, const math::Quat& q_BI, const math::Vec3& w_B) const;
  /// State with the body at attitude C_BA relative to the book's orbital frame F_orb-A (y0
  /// radial, z0 = -normal) and turning with that frame, plus an extra rate w_BA_B.
  Vector initial_state_orbital(const models::orbit::CartesianState& orbit, const math::Mat3& C_BA, const math::Vec3& w_BA_B) const;

  std::size_t state_size() const override { return layout_.size(); }
  std::string state_name(std::size_t i) const override { return layout_.state_name(i); }
  void absolute_tolerance_scale(Vector& scale) const override { layout_.absolute_tolerance_scale(scale); }
  RhsStatus derivatives(double t, const Vector& x, Vector& xdot) const override;

  /// One event, "sc.ground": the altitude above the ellipsoid falls through zero; the run stops
  /// there (re-entry or a mistyped orbit), instead of integrating through the Earth.
  std::size_t event_count() const override { return 1; }
  EventDecl event_decl(std::size_t) const override { return {"sc.ground", Crossing::Falling}; }
  void event_functions(double t, const Vector& x, Vector& g) const override;
  EventOutcome handle_event(std::size_t, double, Vector&) override { return EventOutcome::Stop; }

  std::vector<SignalDecl> signals() const override { return signals_; }
  void outputs(double t, const Vector& x, Vector& y) const override;

  /// Invariants hold when no torque acts, J2 is off, no surface force moves the orbit and the
  /// attitude is free:
  /// E = m (v^2/2 - mu/r) + w.J w / 2 and H_I = m r x v + C_IB J w.
  bool has_invariants() const override;
  double energy(double t, const Vector& x) const override;
  Eigen::Vector3d angular_momentum_I(double t, const Vector& x) const override;

  /// Body attitude relative to the book's orbital frame F_orb-A, as the book's Krylov angles
  /// (roll phi about x, yaw psi about y1, pitch theta about z2; book §2.2).
  math::KrylovAngles attitude_book_a(const Vector& x) const;
  /// C_BI at state x (the held attitude when held).
  math::Mat3 attitude_dcm(const Vector& x) const;

 private:
  OrbitAttitudeModel model_;
  StateLayout layout_;
  OrbitAttitudeBlocks blocks_;
  std::vector<SignalDecl> signals_;
};

}  // namespace kosmodyn::sim
