// The attitude_pd slew section's profile keys (scenario/spacecraft_scenario.cpp): a planned
// profile reaches the module as the plan of control/slew_design, and every inconsistent
// combination is refused at its key with the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../acs/spacecraft_fixture.hpp"
#include "kosmodyn/control/slew_design.hpp"
#include "kosmodyn/scenario/node.hpp"

namespace kosmodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string scenario_with_slew(const std::string& slew) {
  return testing::spacecraft_head("{method: rk4, fixed_step: 0.1}", 10, 1, "[10, 20, 30]") +
         "actuators:\n  - {type: reaction_wheel, name: rw, axis: [1, 0, 0], inertia: 0.01, command: \"d.wheel_torque[0]\"}\n"
         "  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.01, command: \"d.wheel_torque[1]\"}\n"
         "  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.01, command: \"d.wheel_torque[2]\"}\n"
         "sensors: [{type: truth, name: truth}]\n"
         "flight_software:\n"
         "  - {type: attitude_pd, name: ap, reference: inertial, natural_frequency: 0.1, damping: 0.7, attitude: truth.q_BI, rate: truth.w_B,\n"
         "     slew: {axis: [0, 0, 1], angle: 30 deg, " +
         slew + "}}\n  - {type: wheel_distribution, name: d, wheels: [rw, rwy, rwz], torque: ap.torque_B}\n";
}

std::string error_of(const std::string& text) { return testing::load_error<scenario::ScenarioError>(text); }

TEST(SlewKeys, PlannedProfilesReachTheModule) {
  const double phi = 30.0 * kPi / 180.0;
  struct Case {
    std::string keys;
    double t1;
  };
  for (const Case& c : {Case{"duration: 120 s, profile: bang_bang", 60.0}, Case{"duration: 120 s, profile: minimum_peak_power", 40.0},
                        Case{"duration: 120 s, profile: trapezoid, accel_time: 15 s", 15.0}}) {
    auto r = testing::load(scenario_with_slew(c.keys));
    const control::SlewProfile& p = r.system->model().attitude_pds.at(0).slew_profile;
    // book §4.7: omega_n = phi/(t_n - t1), eps = omega_n/t1 (by hand, not through plan_slew)
    EXPECT_NEAR(p.angle_rad, phi, 1e-15) << c.keys;
    EXPECT_NEAR(p.max_rate_rad_s, phi / (120.0 - c.t1), 1e-15) << c.keys;
    EXPECT_NEAR(p.accel_rad_s2, phi / ((120.0 - c.t1) * c.t1), 1e-15) << c.keys;
    EXPECT_NEAR(control::slew_duration_s(p), 120.0, 1e-9) << c.keys;
  }
  // the limits form is unchanged
  auto r = testing::load(scenario_with_slew("max_rate: 1 deg/s, max_acceleration: 0.1 deg/s^2"));
  EXPECT_NEAR(r.system->model().attitude_pds.at(0).slew_profile.max_rate_rad_s, kPi / 180.0, 1e-15);
}

TEST(SlewKeys, InconsistentCombinationsAreRefusedAtTheirKey) {
  struct Bad {
    std::string keys, needle;
  };
  for (const Bad& b : {Bad{"duration: 120 s", "flight_software[0].slew.duration: expected no duration with profile: limits"},
                       Bad{"max_rate: 1 deg/s", "expected a key max_acceleration (profile: limits)"},
                       Bad{"profile: bang_bang", "expected a key duration (profile: bang_bang)"},
                       Bad{"profile: bang_bang, duration: 120 s, max_rate: 1 deg/s", "slew.max_rate: expected no max_rate with profile: bang_bang"},
                       Bad{"profile: trapezoid, duration: 120 s", "expected a key accel_time (profile: trapezoid)"},
                       Bad{"profile: minimum_peak_power, duration: 120 s, accel_time: 10 s", "slew.accel_time: expected no accel_time"},
                       Bad{"profile: trapezoid, duration: 120 s, accel_time: 61 s", "slew.accel_time: expected at most duration/2"},
                       Bad{"profile: bang-bang, duration: 120 s", "slew.profile"}}) {
    const std::string e = error_of(scenario_with_slew(b.keys));
    EXPECT_NE(e.find("test.yaml:"), std::string::npos) << b.keys << ": " << e;
    EXPECT_NE(e.find(b.needle), std::string::npos) << b.keys << ": " << e;
  }
  // a zero angle cannot be planned in a given time
  std::string zero = scenario_with_slew("profile: bang_bang, duration: 120 s");
  zero.replace(zero.find("angle: 30 deg"), 13, "angle: 0 deg");
  EXPECT_NE(error_of(zero).find("slew.angle: expected a non-zero angle"), std::string::npos) << error_of(zero);
}

}  // namespace
}  // namespace kosmodyn
