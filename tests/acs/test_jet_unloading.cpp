// The jet_unloading flight-software module in the assembly (issue 16; book §6.1, digest
// book_ch6_8 §1.2-§1.4, §2.1-§2.4): scenarios/acs/jet_unloading.yaml against the book's times.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/scenario/registry.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::run;
using testing::scenario_text;

using testing::load;
using testing::RowKeeper;

TEST(JetUnloadingModule, OpenLoopUnloadingHasTheBooksJetTimeAndPeriod) {
  // Book §6.1 (Fig. 6.2, [6.1-d]): with the trigger k_c = J w + H, which only the external torques
  // change (k_c' = M_b while the jets are off, M_b - M_p while they fire), the jets fire when k_c
  // passes H_p = 2 N m s (first at H_p / M_b = 1000 s), for (H_p - H_0)/(M_p - M_b) = 187.5 s, and
  // come back after (H_p - H_0)/M_b = 750 s more. The module samples at the 0.1 s tick and the
  // thrusters open at its command (no delays), so each switching lies within one tick after the
  // closed-form crossing. The A2 pair (rcs_A2a, rcs_A2b: the -x couple) does the work; fuel per
  // firing: 2 m_c t_on.
  std::string text = scenario_text("jet_unloading.yaml");
  const std::string grid = "output_interval: 1 s";
  ASSERT_NE(text.find(grid), std::string::npos);
  text.replace(text.find(grid), grid.size(), "output_interval: 0.1 s");  // a row at every tick
  auto r = load(text);
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  const auto& th = r.system->model().thrusters;
  ASSERT_EQ(th.size(), 12u);
  std::size_t a2a = 0;
  for (std::size_t k = 0; k < th.size(); ++k)
    if (th[k].params.name == "rcs_A2a") a2a = k;
  const auto rec = r.system->thruster_record(a2a, res.t_end_s);
  for (std::size_t k = 0; k < th.size(); ++k) {
    if (th[k].params.name == "rcs_A2a" || th[k].params.name == "rcs_A2b") continue;
    EXPECT_EQ(r.system->thruster_record(k, res.t_end_s).pulses, 0) << th[k].params.name;  // no other jet fires
  }
  // the firings from the valve's rows: on at the first tick past each crossing, off likewise
  const std::vector<double> valve = rows.series("rcs_A2a.valve");
  std::vector<double> on, off;
  for (std::size_t i = 1; i < valve.size(); ++i) {
    if (valve[i] > 0.5 && valve[i - 1] < 0.5) on.push_back(rows.t()[i]);
    if (valve[i] < 0.5 && valve[i - 1] > 0.5) off.push_back(rows.t()[i]);
  }
  ASSERT_EQ(on.size(), 3u);
  ASSERT_EQ(off.size(), 2u);
  EXPECT_EQ(rec.pulses, 3);
  const double tick = 0.1, t_jets = 1.5 / (0.01 - 2e-3), t_coast = 1.5 / 2e-3;
  EXPECT_NEAR(t_jets, 187.5, 1e-12);
  EXPECT_NEAR(t_coast, 750.0, 1e-12);
  // each switching comes up to one tick (plus the row's own tick) after its crossing, and a late
  // switch-off leaves k below H_0 by at most (M_p - M_b) tick, which lengthens the next coast
  EXPECT_GE(on[0], 1000.0 - 1e-9);
  EXPECT_LE(on[0], 1000.0 + 2 * tick + 1e-9);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(off[i] - on[i], t_jets, 2 * tick + 1e-9) << "firing " << i;
    EXPECT_NEAR(on[i + 1] - off[i], t_coast, 2 * tick + (0.01 - 2e-3) * tick / 2e-3 + 1e-9) << "coast " << i;
  }
  // the valve's record agrees with the rows to a tick per switching
  EXPECT_NEAR(rec.on_time_s, (off[0] - on[0]) + (off[1] - on[1]) + (3000.0 - on[2]), 5 * tick);
  // The momentum budget, independent of the sampling: body + wheel momentum at the end equals the
  // disturbance's impulse M_b t plus the jets' angular impulse, and that is -M_p times the time the
  // -x couple was open. Tolerance 1e-5: the body holds x only to the PD's steady offset
  // M_b / (J wn^2) = 2e-3 rad, which tilts the body-fixed torques by a cosine of 1 - 2e-6.
  const Eigen::Vector3d H_I = r.system->attitude_momentum_I(res.x_end);
  const Eigen::Vector3d jets_I = r.system->jets_body_angular_impulse_I(res.x_end);
  EXPECT_NEAR(jets_I.x(), -0.01 * rec.on_time_s, 1e-5 * 0.01 * rec.on_time_s);
  EXPECT_NEAR(H_I.x() - jets_I.x(), 2e-3 * 3000.0, 1e-5 * 6.0);
  // at the end the third firing is on: k_c = H_p - (M_p - M_b)(3000 s - its onset), to the onset's tick
  EXPECT_NEAR(H_I.x(), 2.0 - (0.01 - 2e-3) * (3000.0 - on[2]), (0.01 - 2e-3) * 2 * tick + 2e-3 * 2 * tick);
  // the stored momentum stays within [H_0, H_p] after the first onset (the wheel set's budget)
  EXPECT_LT(std::abs(H_I.x()), 2.0 + 2e-3 * 0.1 + 1e-9);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(JetUnloadingModule, BadKeysAreNamed) {
  const std::string base = scenario_text("jet_unloading.yaml");
  auto message = [&](const std::string& from, const std::string& to) { return testing::load_error(testing::replace_once(base, from, to)); };
  // H_0 must be below H_p (control::validate), named at the element
  EXPECT_NE(message("off_level: [0.5 N m s, 0.5 N m s, 0.5 N m s]", "off_level: [0.5 N m s, 3 N m s, 0.5 N m s]").find("flight_software[1]: expected consistent unloading levels and torques"),
            std::string::npos);
  // the total-momentum trigger needs the body rate
  EXPECT_NE(message("momentum: truth.h_wheels_B, rate: truth.w_B}", "momentum: truth.h_wheels_B}").find("an input `rate` wired to a signal"), std::string::npos);
  // a wheel-momentum trigger takes no rate
  EXPECT_NE(message("trigger: total_momentum", "trigger: wheel_momentum").find("flight_software[1].rate: expected no `rate`"), std::string::npos);
  EXPECT_NE(message("scheme: open_loop", "scheme: open").find("flight_software[1].scheme"), std::string::npos);
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

/// jet_unloading.yaml with three wheels on the body axes under an attitude_pd and a
/// wheel_distribution (which takes the unloading module's feed-forward), scheme as given.
std::string three_wheel_unloading(const std::string& scheme, bool feed_forward) {
  return testing::three_wheel_jet_unloading(
      "ju3", "scheme: " + scheme + ", trigger: wheel_momentum, " + testing::kJetUnloadingLevels + ", momentum: truth.h_wheels_B", feed_forward);
}

TEST(JetUnloadingModule, FeedForwardKeepsTheAttitudeWhereOpenLoopTakesTheJetsStep) {
  // Book §6.1, Figs. 6.2 and 6.4. Open loop: at switch-on the x loop (J = 100 kg m^2, wn = 0.1
  // rad/s, zeta = 1/sqrt 2) takes the jets' -M_p = -10 mN m as a step: the angle moves from
  // M_b / (J wn^2) = 2e-3 rad toward (M_b - M_p) / (J wn^2) = -8e-3 rad and overshoots it by
  // exp(-pi zeta / sqrt(1 - zeta^2)) = exp(-pi) of the step, a minimum of 2e-3 - 1e-2 (1 + e^-pi)
  // = -8.432e-3 rad, and at switch-off it overshoots back to 2e-3 + 1e-2 e^-pi (tolerance 1e-3 of
  // the step: the PD is sampled at 0.1 s, wn T = 0.01, and reads 2 q_x for phi). Feed-forward with
  // k_M = -1: the wheels take the jets' torque at the same tick, so the body sees none and the
  // angle stays at M_b / (J wn^2) (1e-6 rad), while the
  // wheel momentum falls at M_p - M_b as in open loop.
  auto angle_x = [](const std::string& text, double* h_min_after) {
    auto r = testing::load(text);
    testing::RowKeeper rows(*r.system);
    run(r, {&rows});
    const std::vector<double> ex = rows.series("pd.error_B.x"), hx = rows.series("h_wheels_B.x");
    double lo = 1e9, hi = -1e9;
    *h_min_after = 1e9;
    for (std::size_t i = 0; i < ex.size(); ++i) {
      if (rows.t()[i] < 900.0) continue;  // settled at M_b / (J wn^2) before the first onset (1000 s)
      lo = std::min(lo, ex[i]);
      hi = std::max(hi, ex[i]);
      if (rows.t()[i] > 1000.5) *h_min_after = std::min(*h_min_after, hx[i]);
    }
    return std::pair{lo, hi};
  };
  double h_open = 0, h_ff = 0;
  const auto [open_lo, open_hi] = angle_x(three_wheel_unloading("open_loop", false), &h_open);
  const auto [ff_lo, ff_hi] = angle_x(three_wheel_unloading("feed_forward", true), &h_ff);
  // pd.error_B is the attitude error as the law reads it (2 q_vec of the error: phi to O(phi^3));
  // its sign is the body's angle from the reference
  const double steady = 2e-3 / (100 * 0.01), step = 1e-2 / (100 * 0.01);
  const double overshoot = std::exp(-3.14159265358979323846);
  EXPECT_NEAR(open_lo, steady - step * (1 + overshoot), 1e-3 * step);  // the jets on
  EXPECT_NEAR(open_hi, steady + step * overshoot, 1e-3 * step);        // and off again: the step back
  EXPECT_NEAR(ff_lo, steady, 1e-6);
  EXPECT_NEAR(ff_hi, steady, 1e-6);
  // both unload to H_0 = 0.5 N m s. Feed-forward: the wheel stops there (within a tick of
  // M_p - M_b). Open loop: at switch-off the loop takes the +M_p step back, and the body's rate
  // peak J step wn exp(-pi/4) = 0.0456 N m s (second-order step response, zeta = 1/sqrt 2) comes
  // out of the wheel: its momentum dips below H_0 by at most that
  std::printf("[measured] open loop: angle in [%.6e, %.6e] rad, wheel min %.5f N m s; feed-forward: [%.6e, %.6e] rad, wheel min %.5f\n",
              open_lo, open_hi, h_open, ff_lo, ff_hi, h_ff);
  EXPECT_NEAR(h_ff, 0.5, 0.01 * 0.1 + 2e-3);
  EXPECT_LT(h_open, 0.5);
  EXPECT_GT(h_open, 0.5 - 100 * step * 0.1 * std::exp(-3.14159265358979323846 / 4) - 0.01 * 0.1);
}

}  // namespace
}  // namespace kosmodyn
