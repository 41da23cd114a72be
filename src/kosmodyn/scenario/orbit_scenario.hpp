#pragma once
// Scenario kind `orbit_attitude`: one rigid spacecraft on an orbit with its environment and the
// switchable disturbance torques of book §2.8 (sim/orbit_attitude_system.hpp). Results in
// summary.json: the disturbance breakdown along the run (max, mean and RMS of each torque and
// the dominant one, book §2.8.4), attitude statistics relative to the book's orbital frame
// F_orb-A (incl. the pitch oscillation frequency from zero crossings) and the final elements.
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/orbit_attitude_system.hpp"

namespace kosmodyn::scenario {

KindInfo orbit_attitude_kind();

/// The model and initial state a scenario file describes (for tests and bindings).
struct OrbitAttitudeSetup {
  sim::OrbitAttitudeModel model;
  models::orbit::CartesianState orbit;
  math::Mat3 C_BR = math::Mat3::Identity();  ///< body relative to the reference frame of `attitude`
  std::string reference;                     ///< "orbital_book_a", "orbital_book_b" or "inertial"
  math::Vec3 w_rel_B = math::Vec3::Zero();   ///< body rate relative to the reference frame
};
/// Reads the kind's keys from a scenario root (already accepting the common keys).
OrbitAttitudeSetup read_orbit_attitude_setup(const Node& root);

}  // namespace kosmodyn::scenario
