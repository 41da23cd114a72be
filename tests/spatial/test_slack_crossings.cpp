// issue 18 (follow-up of "The lock at t2"): every zero of a tether's stretch d - L is a located
// slack/taut event. The check is independent of the event machinery: the one-sided tether (13)
// is taut exactly where d > L, so on a fine output grid the recorded mode must agree with the
// sign of d - L at every sample, and every sign change of d - L between two samples must be
// bracketed by a mode change of that tether in the same interval (docs/tether_spatial.md,
// "Mode logic", "Missed crossings").
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

using namespace kosmodyn;

namespace {

scenario::TetherSpatialCampaign load(const std::string& file) {
  return scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/" + file);
}

// Per tether: every observation's stretch d - L, mode and tension.
class StretchLog final : public sim::Observer {
 public:
  explicit StretchLog(const sim::SpatialFormationSystem& s) : samples(s.model().satellites.size()), sys_(s) {}
  struct Sample {
    double t, stretch_m, tension_N;
    bool taut, grid;
  };
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const auto ts = sys_.tether_state(x, k);
      samples[k].push_back({t, ts.d - ts.L, ts.tension, sys_.modes().taut[k] != 0, reason == sim::OutputReason::Grid});
    }
  }
  std::vector<std::vector<Sample>> samples;

 private:
  const sim::SpatialFormationSystem& sys_;
};

struct Check {
  long sign_changes = 0;       // of d - L between consecutive grid samples, all tethers
  long unbracketed = 0;        // ... without a mode change of that tether in the interval
  long inconsistent = 0;       // grid samples whose mode contradicts the sign of d - L
  double worst_push_N = 0.0;   // most negative tension of a taut tether at any observation
  double first_miss_t = NAN;
};

// tol_m: |d - L| below which the sign is not judged (the located root is within the event time
// tolerance 1e-10 s, i.e. |d'| * 1e-10 ~ 1e-11 m; 1e-7 m is 7e-7 N on the 1 km tethers).
Check check(const StretchLog& log, double t_from, double tol_m = 1e-7) {
  Check c;
  for (const auto& s : log.samples) {
    const StretchLog::Sample* prev = nullptr;
    bool flipped = false;  // a mode change since prev
    bool taut_before = false;
    for (const auto& q : s) {
      if (q.t < t_from) continue;
      if (q.taut && q.tension_N < c.worst_push_N) c.worst_push_N = q.tension_N;
      if (prev != nullptr && q.taut != taut_before) flipped = true;
      taut_before = q.taut;
      if (!q.grid) continue;
      if ((q.taut && q.stretch_m < -tol_m) || (!q.taut && q.stretch_m > tol_m)) {
        ++c.inconsistent;
        if (std::isnan(c.first_miss_t)) c.first_miss_t = q.t;
      }
      if (prev != nullptr && std::abs(prev->stretch_m) > tol_m && std::abs(q.stretch_m) > tol_m &&
          (prev->stretch_m > 0) != (q.stretch_m > 0)) {
        ++c.sign_changes;
        if (!flipped) ++c.unbracketed;
      }
      prev = &q;
      flipped = false;
    }
  }
  return c;
}

Check run_checked(scenario::TetherSpatialCampaign c, double t_final_s, double output_s, double lock_time_s,
                  double t_from, nlohmann::json* row = nullptr) {
  c.common.run.t_final_s = t_final_s;
  c.common.run.output_interval_s = output_s;
  c.spec.deployer.lock_time_s = lock_time_s;
  auto p = scenario::prepare_tether_spatial_run(c, 0);
  StretchLog log(p.job->formation());
  const nlohmann::json r = scenario::run_prepared(p, {&log});
  if (row != nullptr) *row = r;
  return check(log, t_from);
}

}  // namespace

TEST(SpatialSlackCrossings, EveryZeroOfTheStretchAfterAFiniteBrakeLockIsALocatedEvent) {
  // fig6 with the 2 s brake at t2: the three tethers go slack near 609-610 s within one step of
  // the explicit integrator (about 1 s there). Before the fix tether 2's crossing at 609.25 s lay
  // in the same step as tether 3's located crossing at 610.04 s and was not located: tether 2 was
  // recorded taut with d < L (a push of -0.076 N) for 0.8 s, then fired late.
  nlohmann::json row;
  const Check c = run_checked(load("fig6.yaml"), 640.0, 0.02, 2.0, 603.0, &row);
  RecordProperty("sign_changes", std::to_string(c.sign_changes));
  EXPECT_GE(c.sign_changes, 6);  // each tether goes slack and taut again at least once
  EXPECT_EQ(c.unbracketed, 0) << "first at t = " << c.first_miss_t;
  EXPECT_EQ(c.inconsistent, 0) << "first at t = " << c.first_miss_t;
  EXPECT_GE(c.worst_push_N, -1e-6);
  EXPECT_GE(row["metrics"]["min_tension_after_lock_N"].get<double>(), -1e-6);
}

TEST(SpatialSlackCrossings, FreeCaseWithA2sBrakeOnTheDefaultGrid) {
  // The same check on the default 1 s grid of the paper cases and on a symmetric case whose three
  // tethers cross together (spatial_nominal_free, tau = 2 s: three slack transitions 9 s after t2,
  // TetherLock.AFiniteBrakeRampMatchesTheOscillatorAndCanSlackenTheTethers).
  nlohmann::json row;
  const Check c = run_checked(load("spatial_nominal_free.yaml"), 640.0, 0.02, 2.0, 603.0, &row);
  EXPECT_GE(c.sign_changes, 3);
  EXPECT_EQ(c.unbracketed, 0);
  EXPECT_EQ(c.inconsistent, 0);
  EXPECT_GE(c.worst_push_N, -1e-6);
  const Check f6 = run_checked(load("fig6.yaml"), 640.0, 1.0, 2.0, 603.0, &row);
  EXPECT_EQ(f6.inconsistent, 0) << "first at t = " << f6.first_miss_t;
  EXPECT_GE(f6.worst_push_N, -1e-6);
}
