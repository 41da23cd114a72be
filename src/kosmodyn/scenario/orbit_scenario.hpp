#pragma once
// Scenario kind `orbit_attitude`: one rigid spacecraft on an orbit with its environment and the
// switchable disturbance torques of book §2.8 (sim/orbit_attitude_model.hpp, built as a preset of sim/spacecraft/). Results in
// summary.json: the disturbance breakdown along the run (max, mean and RMS of each torque and
// the dominant one, book §2.8.4), attitude statistics relative to the book's orbital frame
// F_orb-A (incl. the pitch oscillation frequency from zero crossings) and the final elements.
#include "kosmodyn/models/disturbances/survey.hpp"
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/orbit_attitude_model.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_model.hpp"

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
/// Reads the kind's keys from a scenario root (already accepting the common keys). run_end_s:
/// how long the run lasts (for checking that time-bounded models, the WMM, cover it).
OrbitAttitudeSetup read_orbit_attitude_setup(const Node& root, double run_end_s = 0.0);

/// The kind as a preset of the spacecraft assembly: the model for a body on its orbit (no
/// components, no clock; the state layout and the recorded signals of the kind).
sim::spacecraft::SpacecraftModel orbit_attitude_preset_model(const sim::OrbitAttitudeModel& m);

/// The body attitude relative to the book's orbital frame F_orb-A that the setup starts with
/// (std::nullopt for an inertial reference).
std::optional<math::Mat3> initial_attitude_book_a(const OrbitAttitudeSetup& setup);

/// Book §2.8.4 breakdown for an `orbit_attitude` scenario file without integrating: the
/// disturbances it switches on, sampled along one Kepler orbit from its initial elements with the
/// body held at its initial attitude relative to F_orb-A. Throws ScenarioError for a bad file,
/// another kind, an inertial attitude reference or an open orbit.
struct DisturbanceSurveyReport {
  models::disturbances::BreakdownAccumulator breakdown;
  double period_s = 0.0;
  double altitude_m = 0.0;  ///< initial altitude above the reference ellipsoid
  std::string text;         ///< the table, one line per torque, and the dominant one
};
DisturbanceSurveyReport survey_scenario_file(const std::string& file, int samples = 360);
/// The table of a breakdown (for the CLI and logs).
std::string format_breakdown(const models::disturbances::BreakdownAccumulator& b);

}  // namespace kosmodyn::scenario
