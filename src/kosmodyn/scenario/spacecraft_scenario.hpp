#pragma once
// Scenario kind `spacecraft`: the attitude-control assembly (sim/spacecraft/). The keys of
// `orbit_attitude` (orbit, spacecraft body, attitude, environment, disturbances) plus
//   clock:            the flight-software base period,
//   actuators:        a list, each element with `type:` (reaction_wheel) and `name:`,
//   sensors:          a list (truth),
//   flight_software:  a list in tick order (attitude_pd, axis_pd, tachometric,
//                     wheel_distribution, relay),
// wired by name: an input is "component.port" or "component.port[i]", or
// {signal: component.port, delay: one_tick} to read the previous tick's value.
#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::scenario {

KindInfo spacecraft_kind();

/// The model and initial state a spacecraft scenario describes (tests, bindings, benchmarks).
struct SpacecraftSetup {
  sim::spacecraft::SpacecraftModel model;
  models::orbit::CartesianState orbit;
  math::Quat q_BI = math::quat_identity();
  math::Vec3 w_B = math::Vec3::Zero();
};
/// Reads a scenario root of kind spacecraft (the common keys already accepted).
SpacecraftSetup read_spacecraft_setup(const Node& root, double run_end_s);
/// Reads a whole file (checked as `kosmodyn check` does) into a setup and its run options.
SpacecraftSetup load_spacecraft_file(const std::string& file, sim::RunOptions* options = nullptr);

}  // namespace kosmodyn::scenario
