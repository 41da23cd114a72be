// The VSCMG steering's null motion and failure handling in the assembly (review after issue 15;
// sim/spacecraft/spacecraft_cmg_steering_ext.cpp run_vscmg_steering, control/cmg_steering.hpp
// VscmgSteeringOptions; scenarios/acs/vscmg_null_motion.yaml): the rotor speeds return to their reference after
// a slew while the attitude response stays the one without null motion, and a CMG that fails (its gimbal stops
// or free-wheels, or its rotor's command is lost) leaves the law: its outputs are 0 from the next tick, the
// others realise the torque, and body + CMG momentum is conserved through the failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Vec3;
using testing::replace_once;

const std::string kNull = ", null_gain: 0.1 1/s, speed_reference: 1000 rad/s";

double max_speed_error(const testing::RowKeeper& keep, std::size_t row) {
  double e = 0;
  for (const char* c : {"c1", "c2", "c3", "c4"}) e = std::max(e, std::abs(keep.series(std::string(c) + ".rotor_speed")[row] - 1000.0));
  return e;
}
std::size_t row_at(const testing::RowKeeper& keep, double t) {
  const auto& ts = keep.t();
  return static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), t - 1e-9) - ts.begin());
}

// The shipped scenario (the 60 deg slew of vscmg_singularity with the wheels taking a few per cent of the torque,
// W_s = 3e4, mu = 0) with and without `null_gain: 0.1 1/s`:
//  * without: the rotor speeds drift during the slew (by tens of rad/s) and end off 1000 rad/s, and stay there
//    (the last 100 s change the error by less than 1 %);
//  * with: after the slew (t = 80 s) the error decays at about 0.92 k (the pyramid's range modes, tests/cmg
//    VscmgNullMotionLaw.TheWheelSpeedErrorDecaysAtTheRateOfTheProjector): by t = 300 s it is below 1e-3 of its
//    value at 80 s (exp(-0.92 0.1 220) = 2e-9 expected; the bound leaves room for the gimbals' wander);
//  * the attitude: the null motion changes no body torque at the ticks (the law's Q P = 0), so the two runs differ
//    only by the held commands' in-tick torque error. Within a tick of T = 0.1 s the held rates leave at most
//    T max|beta'| |u| of torque error (the columns turn by beta' T), in each run; through the PD loop
//    (J w_n^2 = 1e4 x 0.01 = 100 N m/rad) that moves the attitude error by at most 2 T max|beta'| max|u| / (J w_n^2),
//    the tolerance on max |pd.error_B(with) - pd.error_B(without)| (computed from the run's maxima).
TEST(VscmgNullMotion, TheRotorSpeedsReturnAndTheAttitudeIsUnchanged) {
  const std::string text = testing::scenario_text("vscmg_null_motion.yaml");
  auto with = testing::load(text);
  auto without = testing::load(replace_once(text, kNull, ""));
  testing::RowKeeper kw(*with.system), ko(*without.system);
  testing::run(with, {&kw});
  testing::run(without, {&ko});
  ASSERT_EQ(kw.t().size(), ko.t().size());
  const std::size_t r80 = row_at(kw, 80.0), r200 = row_at(kw, 200.0), rend = kw.t().size() - 1;
  double peak_no = 0, peak_with = 0;
  for (std::size_t k = 0; k <= r80; ++k) {
    peak_no = std::max(peak_no, max_speed_error(ko, k));
    peak_with = std::max(peak_with, max_speed_error(kw, k));
  }
  const double end_no = max_speed_error(ko, rend), end_with = max_speed_error(kw, rend);
  EXPECT_GT(peak_no, 10.0);
  EXPECT_GT(peak_with, 1.0);  // the wheels do take part of the torque with the null motion on
  EXPECT_GT(end_no, 0.05);
  EXPECT_LT(std::abs(end_no - max_speed_error(ko, r200)), 0.01 * end_no);
  EXPECT_LT(end_with, 1e-3 * max_speed_error(kw, r80));
  EXPECT_LT(end_with, 1e-3 * end_no);
  // the attitude response
  double dmax = 0, rate_max = 0, u_max = 0;
  const char* ax[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const auto a = kw.series(std::string("pd.error_B.") + ax[i]), b = ko.series(std::string("pd.error_B.") + ax[i]);
    const auto u1 = kw.series(std::string("pd.torque_B.") + ax[i]), u2 = ko.series(std::string("pd.torque_B.") + ax[i]);
    for (std::size_t k = 0; k < a.size(); ++k) {
      dmax = std::max(dmax, std::abs(a[k] - b[k]));
      u_max = std::max({u_max, std::abs(u1[k]), std::abs(u2[k])});
    }
  }
  for (const auto* keep : {&kw, &ko})
    for (const char* c : {"c1", "c2", "c3", "c4"})
      for (double v : keep->series(std::string(c) + ".rate")) rate_max = std::max(rate_max, std::abs(v));
  const double bound = 2 * 0.1 * rate_max * (std::sqrt(3.0) * u_max) / (1e4 * 0.01);
  EXPECT_LT(dmax, bound);
  std::printf("null motion: peak drift %.2f (without %.2f) rad/s, end error %.3e (without %.3e) rad/s; attitude difference %.3e rad "
              "(bound %.3e)\n",
              peak_with, peak_no, end_with, end_no, dmax, bound);
}

// A failure of c4 at t = 40.05 s (between ticks: a located event) during a 20 deg slew (max rate 0.5 deg/s) on a
// tight integrator, for each mode: from the first tick after it (40.1 s) the law's outputs for c4 are exactly 0;
// stop: the gimbal is locked (rate 0) and from that tick the rotor keeps its speed; rotor_loss: the rotor speed is
// constant from the failure itself (Omega' = 0), the gimbal at rest (commanded 0); free_wheel (a rate-loop gimbal
// of I_g = 0.5 kg m^2): the gimbal turns under its load, the law still gives it nothing. In every mode the three
// others realise the PD torque at the ticks (torque.cmgs_B = pd.torque_B to 1e-10 relative: -dh/dt of the units in
// the law, the failed unit's share being zero for stop and rotor_loss) and body + CMG momentum C_IB (J w + h_cmg)
// stays at its initial 0 to 1e-12 of the largest |h_cmg| (the failure's torques are internal), and the slew ends on
// target (error below 1e-6 rad; stop and rotor_loss). torque.cmgs_B is -dh/dt with the wheel mode J_s Omega' g
// (that term joined the output in this change: before, torque.cmgs_B had the gimbal part only).
TEST(VscmgFailures, AFailedUnitLeavesTheLawTheOthersRealiseTheTorqueAndMomentumIsConserved) {
  std::string base = testing::scenario_text("vscmg_null_motion.yaml");
  base = replace_once(base, "angle: 60 deg", "angle: 20 deg");
  base = replace_once(base, "max_rate: 1.5 deg/s", "max_rate: 0.5 deg/s");
  base = replace_once(base, "integrator: {method: rk4, fixed_step: 0.05 s}", "integrator: {method: dop853, rtol: 1e-13, atol: 1e-15}");
  const std::string c4 = "command: \"steer.rates[3]\",";
  for (const std::string mode : {"stop", "rotor_loss", "free_wheel"}) {
    const std::string extra = mode == "free_wheel" ? " gimbal_inertia: 0.5, drive: {model: rate_loop, time_constant: 0.05 s}, failure: {mode: free_wheel, time: 40.05 s},"
                                                   : " failure: {mode: " + mode + ", time: 40.05 s},";
    auto r = testing::load(replace_once(base, c4, c4 + extra));
    testing::RowKeeper keep(*r.system);
    testing::run(r, {&keep});
    const auto& t = keep.t();
    const auto rates3 = keep.series("steer.rates[3]"), acc3 = keep.series("steer.wheel_accels[3]");
    const auto gimbal3 = keep.series("c4.rate"), speed3 = keep.series("c4.rotor_speed");
    bool before_nonzero = false;
    double speed_at_tick = 0, speed_at_failure = 0, max_rel_torque = 0, max_rel_torque_before = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] > 10.0 && t[k] < 40.0 && rates3[k] != 0.0) before_nonzero = true;
      if (t[k] >= 40.1 - 1e-9) {
        EXPECT_EQ(rates3[k], 0.0) << mode << " t " << t[k];
        EXPECT_EQ(acc3[k], 0.0) << mode << " t " << t[k];
        if (speed_at_tick == 0) speed_at_tick = speed3[k];
        if (mode != "rotor_loss") {
          EXPECT_EQ(speed3[k], speed_at_tick) << mode << " t " << t[k];
        }
        if (mode == "stop") {
          EXPECT_EQ(gimbal3[k], 0.0) << t[k];
        }
      }
      if (t[k] >= 40.05 && speed_at_failure == 0) speed_at_failure = speed3[k];
      if (mode == "rotor_loss" && t[k] >= 40.05) {
        EXPECT_EQ(speed3[k], speed_at_failure) << t[k];
      }
    }
    EXPECT_TRUE(before_nonzero) << mode;
    // the torque: the output rows hold the previous tick's commands at the new state (the in-tick drift), so each
    // recorded state on a tick is ticked again (the law runs at that state, the commands latch) and the outputs
    // read then: -dh/dt of the units in the law against the PD's request
    sim::HybridSystem& sys = *r.system;
    sim::Vector y(static_cast<Eigen::Index>(sys.signals().size()));
    const std::size_t iu = keep.signal("pd.torque_B.x"), im = keep.signal("torque.cmgs_B.x");
    int checked = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double tick = std::round(t[k] / 0.1);
      if (std::abs(t[k] - 0.1 * tick) > 1e-9 || t[k] < 10.0) continue;
      sim::Vector x = keep.x()[k];
      sys.on_sample(0, static_cast<std::int64_t>(tick), t[k], x);
      sys.outputs(t[k], x, y);
      const Vec3 uk = y.segment<3>(static_cast<Eigen::Index>(iu)), mk = y.segment<3>(static_cast<Eigen::Index>(im));
      if (uk.norm() < 1e-3) continue;
      const double rel = (mk - uk).norm() / uk.norm();
      if (t[k] >= 40.1 - 1e-9) {
        max_rel_torque = std::max(max_rel_torque, rel);
        ++checked;
      } else {
        max_rel_torque_before = std::max(max_rel_torque_before, rel);
      }
    }
    EXPECT_GT(checked, 10) << mode;
    if (mode != "free_wheel") {
      EXPECT_LT(max_rel_torque, 1e-10) << mode;
    }
    double dH = 0, hmax = 0;
    for (const auto& x : keep.x()) {
      dH = std::max(dH, r.system->attitude_momentum_I(x).norm());
      hmax = std::max(hmax, r.system->cmg_momentum_B(x).norm());
    }
    EXPECT_GT(hmax, 50.0) << mode;
    EXPECT_LT(dH / hmax, 1e-12) << mode;
    const auto ex = keep.series("pd.error_B.x");
    // (free_wheel: the free gimbal goes on turning at the rate it had, unknown to the law, so the PD holds a
    // small steady error against its momentum's turning; not checked)
    if (mode != "free_wheel") {
      EXPECT_LT(std::abs(ex.back()), 1e-6) << mode;
    }
    std::printf("%s: torque error after the failure %.2e (before %.2e) relative, |H| drift %.2e of %.1f N m s, final error %.2e rad\n",
                mode.c_str(), max_rel_torque, max_rel_torque_before, dH / hmax, hmax, ex.back());
  }
}

// The loader names what is wrong with the new keys (file, key, what was expected).
TEST(VscmgNullMotion, BadNullMotionAndFailureKeysAreNamed) {
  const std::string text = testing::scenario_text("vscmg_null_motion.yaml");
  auto fails_with = [](const std::string& t, const std::string& what) { testing::expect_load_fails(t, what, true); };
  fails_with(replace_once(text, "null_gain: 0.1 1/s", "null_gain: -0.1 1/s"), "null_gain");
  fails_with(replace_once(text, "null_gain: 0.1 1/s, ", ""), "a null_gain > 0 with a speed_reference");
  fails_with(replace_once(replace_once(text, "law: vscmg", "law: pseudo_inverse"), ", rotor_speeds: truth.cmg_rotor_speeds", ""),
             "no `null_gain` or `speed_reference` unless law: vscmg");
  fails_with(replace_once(text, "speed_reference: 1000 rad/s,", "speed_reference: fast,"), "speed_reference");
  fails_with(replace_once(text, "command: \"steer.rates[3]\",\n     rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: \"steer.wheel_accels[3]\"}}",
                          "command: \"steer.rates[3]\", momentum: 100 N m s, failure: {mode: rotor_loss, time: 1 s}}"),
             "for mode: rotor_loss");
  fails_with(replace_once(text, "command: \"steer.rates[3]\",", "command: \"steer.rates[3]\", failure: {mode: jammed},"), "rotor_loss");
}

}  // namespace
}  // namespace kosmodyn
