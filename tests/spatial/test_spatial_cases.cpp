// The paper's spatial cases, run end to end through the scenario files (paper §7; digest §7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

using namespace kosmodyn;

namespace {

// Tracks alpha_c1, alpha_1 and the hub-tether rate difference over time windows.
class Windows final : public sim::Observer {
 public:
  explicit Windows(const sim::SpatialFormationSystem& s) : sys_(s) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason) override {
    const auto ts = sys_.tether_state(x, 0);
    if (t >= 1000 && t < 1700) a_c_mid = std::max(a_c_mid, ts.alpha_hub);
    if (t >= 1800) a_c_late = std::max(a_c_late, ts.alpha_hub);
    if (t < 600) a_sat_early = std::max(a_sat_early, ts.alpha_sat);
    if (t >= 2400) a_sat_late = std::max(a_sat_late, ts.alpha_sat);
  }
  double a_c_mid = 0, a_c_late = 0, a_sat_early = 0, a_sat_late = 0;

 private:
  const sim::SpatialFormationSystem& sys_;
};

struct CaseRun {
  nlohmann::json row;
  double a_c_mid, a_c_late, a_sat_early, a_sat_late;
};

CaseRun run_case(const std::string& file) {
  const auto c = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/" + file);
  auto p = scenario::prepare_tether_spatial_run(c, 0);
  Windows w(p.job->formation());
  CaseRun r;
  r.row = scenario::run_prepared(p, {&w});
  r.a_c_mid = w.a_c_mid;
  r.a_c_late = w.a_c_late;
  r.a_sat_early = w.a_sat_early;
  r.a_sat_late = w.a_sat_late;
  return r;
}

double metric(const CaseRun& r, const char* k) { return r.row["metrics"][k].get<double>(); }

}  // namespace

TEST(SpatialCases, NominalWithoutGravityTracksTheProgramAndStaysSymmetric) {
  // Reference: the nominal program (the planar model run of part 1). Without gravity nothing
  // breaks the 3-fold symmetry, so the triangle stays exact to round-off.
  const auto r = run_case("spatial_nominal_free.yaml");
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  EXPECT_LT(metric(r, "max_tracking_error_m"), 0.15);  // 0.015 % of 1 km
  EXPECT_LT(metric(r, "final_length_error_m"), 0.01);
  EXPECT_LT(metric(r, "max_symmetry_error_rad"), 1e-9);
  // An elastic tether under the planar (inextensible) program: at t_end the tension m (l+r) w^2
  // = 186 N stretches each tether by T L / C = 26 m, so the inertia is larger by
  // ((l+r) / (l+r+26))^2 = 1 / 0.9495; the thrust lever arm grows with the stretch too, on
  // average by ~9 m (the stretch grows like w^2, w rising linearly in arc 3: mean w^2 = w_end^2/3),
  // which raises H by 1.009. Expected w_final / omega_end = 0.9495 * 1.009 = 0.958.
  EXPECT_NEAR(metric(r, "final_spin_rate_radps") / 0.1, 0.958, 0.003);
  EXPECT_EQ(metric(r, "slack_events"), 0.0);
}

TEST(SpatialCases, NominalOnOrbitGravityGradientBreaksTheSymmetryMildly) {
  const auto r = run_case("spatial_nominal.yaml");
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  EXPECT_LT(metric(r, "max_tracking_error_m"), 1.0);
  // The slow spin at the end of arc 2 (0.004 1/s, only 3.5 times the orbit rate) lets the
  // gravity gradient (3 n^2 l = 3.6e-3 m/s^2 against w^2 l = 1.6e-2 m/s^2) skew the triangle.
  EXPECT_GT(metric(r, "max_symmetry_error_rad"), 1e-3);
  EXPECT_LT(metric(r, "max_symmetry_error_rad"), 0.25);
}

TEST(SpatialCases, Fig5FormsWithBoundedNearlyConstantAlphaC) {
  // paper Fig. 5e: alpha_c1 oscillates, bounded, with nearly constant amplitude after deployment.
  const auto r = run_case("fig5.yaml");
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  EXPECT_LT(metric(r, "max_alpha_hub_rad"), 1.0);
  EXPECT_GT(r.a_c_mid, 0.01);  // disturbed: it does oscillate
  EXPECT_GT(r.a_c_late / r.a_c_mid, 0.5);
  EXPECT_LT(r.a_c_late / r.a_c_mid, 2.0);
}

TEST(SpatialCases, Fig6RateDampingMakesAlpha1Decay) {
  // paper Fig. 6d: alpha_1 tends to zero thanks to the rate damping (25).
  const auto r = run_case("fig6.yaml");
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  EXPECT_GT(r.a_sat_early, 0.01);
  EXPECT_LT(r.a_sat_late, 1e-3);
  EXPECT_LT(r.a_sat_late, 0.05 * r.a_sat_early);
}

TEST(SpatialCases, Fig6WithoutDampingFails) {
  // paper §7: without (25) the satellites' attitude relative to the tethers is unstable, phi
  // is lost and the formation fails.
  const auto r = run_case("fig6_no_damping.yaml");
  EXPECT_FALSE(r.row["success"].get<bool>());
  EXPECT_GT(metric(r, "max_alpha_sat_rad"), 1.0);  // attitude lost
  EXPECT_GT(metric(r, "slack_events"), 10.0);
}

TEST(SpatialCases, LiteralBrakeLawDoesNotTrack) {
  // Law (16) as printed (no nominal tension fed forward): the free reel outruns the satellite,
  // the tethers go slack and the deployment does not follow the program; the feed-forward form
  // tracks to < 1 m (spatial_nominal).
  const auto r = run_case("spatial_literal_law.yaml");
  EXPECT_FALSE(r.row["success"].get<bool>());
  EXPECT_GT(metric(r, "slack_events"), 10.0);
  EXPECT_GT(metric(r, "max_tracking_error_m"), 10.0);
}
