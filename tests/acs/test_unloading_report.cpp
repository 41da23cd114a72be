// The report's plots for the unloading modules of issue 16 (src/kosmodyn/report/attitude.cpp): the
// columns and level lines drawn from a run's recorded signal names (the recorder's own, from the
// loaded system, so that they cannot drift) and summary.json's results.unloading.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using json = nlohmann::ordered_json;

using testing::columns_of;
using testing::names;
using testing::plot;

TEST(UnloadingReport, GravityManoeuvrePlotsTheCommandedOffsetBesideThePitch) {
  auto r = testing::load(testing::scenario_text("gg_unloading.yaml"));
  const report::TimeSeries ts = columns_of(*r.system);
  const json summary = json::parse(R"({"scenario": {"kind": "spacecraft"}, "results": {"unloading": [
      {"name": "gg", "kind": "gravity_gradient", "on_level_Nms": 4.0, "manoeuvres": 1}]}})");
  const auto s = report::extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  const auto* gg = plot(*s, "gravity_unloading");
  ASSERT_NE(gg, nullptr);
  EXPECT_EQ(names(ts, gg->columns), (std::vector<std::string>{"gg.offset.z", "book_a.pitch"}));
  EXPECT_EQ(gg->display_unit, "deg");
  const auto* hz = plot(*s, "gravity_unloading_momentum");
  ASSERT_NE(hz, nullptr);
  EXPECT_EQ(names(ts, hz->columns), (std::vector<std::string>{"h_wheels_B.z"}));
  EXPECT_EQ(names(ts, plot(*s, "unloading_modes")->columns), (std::vector<std::string>{"gg.phase"}));
  // a scalar on_level with no per-axis levels: no |k| plot and no Meteor plot
  EXPECT_EQ(plot(*s, "unloading_total"), nullptr);
  EXPECT_EQ(plot(*s, "unloading_meteor"), nullptr);
}

TEST(UnloadingReport, ScalarLevelsAreDrawnOnTotalMomentumAndMeteorLevelsOnHxHz) {
  // a three_magnet (trigger total_momentum) and a meteor_relay module on one spacecraft: the
  // three-magnet levels on |J w + H| (H.norm), the Meteor's +-H_p, +-H_0 on H_x and H_z
  const std::string text = testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 0.1, "[10, 12, 15]") +
                           "actuators:\n"
                           "  - {type: reaction_wheel, name: rw, axis: [0, 0, 1], inertia: 0.01, max_speed: 6000 rpm}\n"
                           "  - {type: magnetorquer, name: mtq, max_dipole: 10 A m^2, command: tm.dipole_B}\n"
                           "sensors:\n  - {type: truth, name: truth}\n"
                           "flight_software:\n"
                           "  - {type: three_magnet, name: tm, gain: 0.01 1/s, on_level: 1 N m s, off_level: 0.2 N m s,"
                           " detumbled_momentum: 0.05 N m s, field: truth.B_B, rate: truth.w_B, momentum: truth.h_wheels_B}\n"
                           "  - {type: meteor_relay, name: met, on_level: 0.5 N m s, off_level: 0.1 N m s, momentum: truth.h_wheels_B,"
                           " field: truth.B_B}\n";
  auto r = testing::load(text);
  const report::TimeSeries ts = columns_of(*r.system);
  const json summary = json::parse(R"({"scenario": {"kind": "spacecraft"}, "results": {"unloading": [
      {"name": "tm", "kind": "three_magnet", "trigger": "total_momentum", "on_level_Nms": 1.0, "off_level_Nms": 0.2},
      {"name": "met", "kind": "meteor", "on_level_Nms": 0.5, "off_level_Nms": 0.1}]}})");
  const auto s = report::extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  const auto* k = plot(*s, "unloading_total");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(names(ts, k->columns), (std::vector<std::string>{"H.norm"}));
  ASSERT_EQ(k->limits.size(), 2u);
  EXPECT_EQ(k->limits[0].value, 1.0);
  EXPECT_EQ(k->limits[0].label, "tm H_p");
  EXPECT_EQ(k->limits[1].value, 0.2);
  const auto* m = plot(*s, "unloading_meteor");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(names(ts, m->columns), (std::vector<std::string>{"h_wheels_B.x", "h_wheels_B.z"}));
  ASSERT_EQ(m->limits.size(), 8u);
  EXPECT_EQ(m->limits[0].value, 0.5);
  EXPECT_EQ(m->limits[3].value, -0.1);
  EXPECT_EQ(m->limits[7].series, 1u);
  EXPECT_EQ(names(ts, plot(*s, "unloading_modes")->columns), (std::vector<std::string>{"tm.mode"}));
  // the dipoles plot has both modules' commands beside the acting dipole
  const auto d = names(ts, plot(*s, "dipoles")->columns);
  EXPECT_NE(std::find(d.begin(), d.end(), "tm.dipole_B.x"), d.end());
  EXPECT_NE(std::find(d.begin(), d.end(), "met.dipole_B.z"), d.end());
  // the wheel-momentum trigger: no |k| line (|H| alone is not a recorded signal)
  const json wheel = json::parse(R"({"scenario": {"kind": "spacecraft"}, "results": {"unloading": [
      {"name": "tm", "kind": "three_magnet", "trigger": "wheel_momentum", "on_level_Nms": 1.0, "off_level_Nms": 0.2}]}})");
  EXPECT_EQ(plot(*report::extract_attitude(ts, &wheel, 10), "unloading_total"), nullptr);
}

}  // namespace
}  // namespace kosmodyn
