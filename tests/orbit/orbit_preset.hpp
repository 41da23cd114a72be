#pragma once
// Test support: the orbit_attitude kind's preset of the spacecraft assembly
// (scenario::orbit_attitude_preset_model) for a body on its orbit, with the initial states the
// retired hand-written OrbitAttitudeSystem offered (an attitude relative to F_orb-A is turned
// into q_BI and w_B here, from the frame functions of models/orbit/frames).
#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/scenario/orbit_scenario.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::test {

class OrbitPreset {
 public:
  explicit OrbitPreset(const sim::OrbitAttitudeModel& m) : sys_(scenario::orbit_attitude_preset_model(m)) {}

  sim::spacecraft::SpacecraftSystem& system() { return sys_; }
  const sim::spacecraft::SpacecraftSystem& system() const { return sys_; }
  operator sim::HybridSystem&() { return sys_; }
  operator const sim::HybridSystem&() const { return sys_; }

  const sim::OrbitAttitudeModel& model() const { return sys_.model().base; }
  const sim::OrbitAttitudeBlocks& blocks() const { return sys_.body_blocks(); }

  /// State from an orbit state, an attitude q_BI and a body rate w_B (ignored when held).
  sim::Vector initial_state(const models::orbit::CartesianState& orbit, const math::Quat& q_BI, const math::Vec3& w_B) {
    return sys_.initial_state(orbit, q_BI, w_B);
  }
  /// The body at attitude C_BA relative to F_orb-A and turning with that frame, plus w_BA_B.
  sim::Vector initial_state_orbital(const models::orbit::CartesianState& s, const math::Mat3& C_BA, const math::Vec3& w_BA_B) {
    const math::Mat3 C_BI = C_BA * models::orbit::book_a_from_inertial(s.r_I, s.v_I);
    const math::Vec3 w_B = C_BI * models::orbit::orbital_frame_rate_I(s.r_I, s.v_I) + w_BA_B;
    return sys_.initial_state(s, math::quat_from_dcm(C_BI), w_B);
  }

  std::size_t state_size() const { return sys_.state_size(); }
  std::string state_name(std::size_t i) const { return sys_.state_name(i); }
  std::vector<sim::SignalDecl> signals() const { return sys_.signals(); }
  void outputs(double t, const sim::Vector& x, sim::Vector& y) const { sys_.outputs(t, x, y); }
  sim::RhsStatus derivatives(double t, const sim::Vector& x, sim::Vector& xdot) const { return sys_.derivatives(t, x, xdot); }
  bool has_invariants() const { return sys_.has_invariants(); }
  double energy(double t, const sim::Vector& x) const { return sys_.energy(t, x); }
  Eigen::Vector3d angular_momentum_I(double t, const sim::Vector& x) const { return sys_.angular_momentum_I(t, x); }
  math::KrylovAngles attitude_book_a(const sim::Vector& x) const { return sys_.attitude_book_a(x); }

 private:
  sim::spacecraft::SpacecraftSystem sys_;
};

}  // namespace kosmodyn::test
