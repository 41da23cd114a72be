// Closed-loop jet unloading with the axis handed to the jet attitude loop (issue 16, F18; book
// §6.1, Fig. 6.3; digest book_ch6_8 §2.2): scenarios/acs/jet_unloading_handover.yaml against
// closed forms derived independently of the program (docs/unloading.md, "Closed-loop jet
// unloading in the assembly"):
//  * while handed over the wheel's command is the brake alone, so its absolute axial momentum
//    I_a (Omega + w_i) falls at exactly M_brake (reaction_wheel.hpp: the rotor gets -command);
//  * the jets take the disturbance too, so the axis is handed back after (H_p - H_0)/M_brake
//    whatever M_b (not the open-loop (H_p - H_0)/(M_p - M_b) of [6.1-d], digest §5 item 13);
//  * the jet relay holds the axis on its one-sided cycle (docs/phase_plane.md, the finite-pulse
//    one-sided cycle, from the relay's parameters alone) and is idle while the wheels hold it;
//  * propellant = sum P t_on / (q g), and the jets' angular impulse closes the momentum budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kosmodyn/control/phase_plane.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::load_error;
using testing::run;
using testing::RowKeeper;
using testing::scenario_text;

// The scenario's numbers (jet_unloading_handover.yaml)
constexpr double kTick = 0.1;                        // clock.base_period [s]
constexpr double kHp = 2.0, kH0 = 0.5;               // on and off levels [N m s]
constexpr double kBrake = 0.01;                      // M_brake [N m]
constexpr double kMbX = 2e-3, kMbZ = -1e-3;          // the disturbance [N m]
constexpr double kJetTorque = 0.05;                  // P L = 0.05 N x 1 m per couple [N m]
constexpr double kIa = 0.02;                         // each wheel's axial inertia [kg m^2]
constexpr double kPhi0 = 2e-3, kTau = 2.0, kMinOn = 0.2;  // the relays: sigma_on/k1, k2/k1, min_on

std::string text_with_rows_every_tick(std::string text) {
  const std::string grid = "output_interval: 0.5 s";
  const auto at = text.find(grid);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, grid.size(), "output_interval: 0.1 s");
  return text;
}

using testing::handed_over;
using testing::Interval;

/// The relay's one-sided finite-pulse cycle under the brake and the disturbance on an axis of
/// reduced inertia J (the wheel's rotor turns with the wheel, not with the body).
control::FinitePulseOneSidedCycle predicted_cycle(double J, double net_disturbance_Nm) {
  control::FinitePulseRelay relay;
  relay.gains.k1 = 1.0;
  relay.gains.k2 = kTau;
  relay.gains.sigma_on = kPhi0;
  relay.gains.sigma_off = kPhi0;
  relay.accel_rad_s2 = kJetTorque / J;
  relay.min_on_s = kMinOn;
  return control::one_sided_cycle_finite_pulse(relay, net_disturbance_Nm / J, 1.0);
}

class JetHandover : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new testing::LoadedRun(load(text_with_rows_every_tick(scenario_text("jet_unloading_handover.yaml"))));
    rows_ = new RowKeeper(*run_->system);
    result_ = new sim::RunResult(run(*run_, {rows_}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete rows_;
    delete run_;
  }
  static testing::LoadedRun* run_;
  static RowKeeper* rows_;
  static sim::RunResult* result_;
};
testing::LoadedRun* JetHandover::run_ = nullptr;
RowKeeper* JetHandover::rows_ = nullptr;
sim::RunResult* JetHandover::result_ = nullptr;

TEST_F(JetHandover, TheWheelBrakesAtExactlyMBrakeAndHandsBackAfterTheClosedFormTime) {
  ASSERT_TRUE(result_->ok);
  const auto& t = rows_->t();
  struct Axis {
    const char* sel;
    const char* wheel;
    const char* w;
    double Mb;
    std::size_t expected;
  };
  for (const Axis ax : {Axis{"hand.selected[0]", "rwx.Omega", "w_B.x", kMbX, 2}, Axis{"hand.selected[2]", "rwz.Omega", "w_B.z", kMbZ, 1}}) {
    SCOPED_TRACE(ax.sel);
    const std::vector<double> sel = rows_->series(ax.sel), Om = rows_->series(ax.wheel), w = rows_->series(ax.w);
    const std::vector<Interval> iv = handed_over(sel);
    ASSERT_EQ(iv.size(), ax.expected);
    for (const Interval& h : iv) {
      // inside the hand-over (a tick in from either end, where the row may show either side of
      // the tick) the absolute axial momentum falls at M_brake: I_a(Omega + w) + M_brake t = const
      const std::size_t a = h.first + 1, b = h.last - 1;
      const double s = Om[a] > 0 ? 1.0 : -1.0;  // the latched sign of H
      const double c0 = kIa * (Om[a] + w[a]) + s * kBrake * t[a];
      double worst = 0.0;
      for (std::size_t i = a; i <= b; ++i) worst = std::max(worst, std::abs(kIa * (Om[i] + w[i]) + s * kBrake * t[i] - c0));
      EXPECT_LT(worst, 1e-9);  // the integrator's error on I_a Omega ~ 2 N m s at rtol 1e-11
      // the time from switch-on to hand-back: |H| crosses H_p within a tick before the on tick
      // (it rises at |M_b|) and H_0 within a tick before the off tick (it falls at M_brake); the
      // relative part I_a w of the trigger is below 0.02 x 1e-4 N m s
      const double T = t[h.last + 1] - t[h.first];
      const double T_closed = (kHp - kH0) / kBrake;  // 150 s, M_b does not enter
      EXPECT_NEAR(T_closed, 150.0, 1e-12);
      EXPECT_GE(T, T_closed - kTick - 1e-3);
      EXPECT_LE(T, T_closed + kTick + std::abs(ax.Mb) * kTick / kBrake + 1e-3);
      EXPECT_GT(std::abs(T - (kHp - kH0) / (kBrake - std::abs(ax.Mb))), 10.0);  // not the open-loop time (187.5 s for x, 166.7 s for z)
      std::printf("%s: hand-over at %.1f s for %.3f s, brake residual %.3e N m s\n", ax.sel, t[h.first], T, worst);
    }
    if (iv.size() == 2) {
      // back on the wheels the momentum grows at M_b again: the next hand-over (H_0 -> H_p) after
      // (H_p - H_0)/M_b = 750 s, to the ticks of both ends and the off tick's undershoot
      const double coast = t[iv[1].first] - t[iv[0].last + 1];
      EXPECT_NEAR(coast, (kHp - kH0) / std::abs(ax.Mb), 2 * kTick + kBrake * kTick / std::abs(ax.Mb) + 1e-2);
      std::printf("coast %.3f s\n", coast);
    }
  }
  // y is never handed over
  EXPECT_TRUE(handed_over(rows_->series("hand.selected[1]")).empty());
}

TEST_F(JetHandover, TheJetRelayHoldsTheAxisOnItsOneSidedCycleAndIsIdleOtherwise) {
  ASSERT_TRUE(result_->ok);
  const auto& t = rows_->t();
  const auto& model = run_->system->model();
  struct Axis {
    const char* sel;
    const char* angle;
    const char* firing;   // a member of the couple against the brake
    const char* other;    // a member of the opposite couple
    double J, net;        // reduced inertia, brake + disturbance on the body
  };
  // x: H_x > 0, the brake +M_brake, with M_b: the -x couple (A2) fires on the right line
  // z: H_z < 0, the brake -M_brake, with M_b = -1 mN m: the +z couple (C1) on the left line
  const double Jx = model.base.rigid.J_B(0, 0) - kIa, Jz = model.base.rigid.J_B(2, 2) - kIa;
  for (const Axis ax : {Axis{"hand.selected[0]", "rx.angle", "rcs_A2a.valve", "rcs_A1a.valve", Jx, kBrake + kMbX},
                        Axis{"hand.selected[2]", "rz.angle", "rcs_C1a.valve", "rcs_C2a.valve", Jz, -kBrake + kMbZ}}) {
    SCOPED_TRACE(ax.angle);
    const control::FinitePulseOneSidedCycle c = predicted_cycle(ax.J, ax.net);
    ASSERT_TRUE(c.exists) << c.why_not;
    ASSERT_TRUE(c.attracting);
    const double side = ax.net > 0 ? 1.0 : -1.0;
    const std::vector<double> sel = rows_->series(ax.sel), phi = rows_->series(ax.angle);
    const std::vector<double> valve = rows_->series(ax.firing), other = rows_->series(ax.other);
    for (const Interval& h : handed_over(sel)) {
      // over the whole hand-over the attitude stays on the relay's side of the centre, and never
      // beyond the cycle's outer vertex (the transient from the wheels' steady offset slides along
      // the line phi + tau phi' = phi0 from inside: docs/unloading.md), 1e-7 rad for the rows
      double outer = -1e300, inner = 1e300, far_side = -1e300;
      for (std::size_t i = h.first; i <= h.last; ++i) {
        outer = std::max(outer, side * phi[i]);
        far_side = std::max(far_side, -side * phi[i]);
      }
      EXPECT_LE(outer, side * c.phi_outer_rad + 1e-7);
      std::printf("%s: max %.9e (outer %.9e inner %.9e), far side %.3e\n", ax.angle, outer, side * c.phi_outer_rad, side * c.phi_inner_rad, far_side);
      EXPECT_LT(far_side, kPhi0);
      // in its last 50 s it is on the cycle: the outer and inner vertices of the prediction, to
      // what rows 0.1 s apart can miss of a vertex, (eps - eps_B)(0.05 s)^2/2 = 1.6e-7 rad (inside
      // a pulse) or eps_B (0.05 s)^2/2 = 1.5e-7 rad (a coast; over 60 cycles a row comes closer)
      outer = -1e300;
      for (std::size_t i = h.last - 500; i <= h.last; ++i) {
        outer = std::max(outer, side * phi[i]);
        inner = std::min(inner, side * phi[i]);
      }
      EXPECT_NEAR(outer, side * c.phi_outer_rad, 2e-7);
      EXPECT_NEAR(inner, side * c.phi_inner_rad, 2e-7);
      std::printf("  settled: outer %.9e inner %.9e\n", outer, inner);
    }
    // the jets fire only while the axis is handed over (their valve closes at the hand-back tick),
    // and the opposite couple never
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (valve[i] < 0.5) continue;
      bool near = false;
      for (std::size_t j = (i >= 2 ? i - 2 : 0); j <= std::min(i + 2, t.size() - 1); ++j) near = near || sel[j] > 0.5;
      ASSERT_TRUE(near) << "a jet open at t = " << t[i] << " s while the wheels hold the axis";
    }
    for (double v : other) ASSERT_LT(v, 0.5);
  }
}

TEST_F(JetHandover, TheAxisGoesBackToTheWheelsWithoutATransient) {
  // After the hand-back the quaternion PD (nu = 0.3 1/s, xi = 0.707, k1 = J nu^2) takes the
  // attitude from inside the jets' band to its steady offset M_b / k1 (book §4.5.1): it never
  // leaves the band |phi| <= phi0 the jets held, and 60 s later (12.7 time constants 1/(xi nu))
  // it is at M_b / k1 to 2e-8 rad (the transient's residue e^-12.7 x 1.7 mrad = 5e-9 rad).
  ASSERT_TRUE(result_->ok);
  const auto& t = rows_->t();
  const std::vector<double> sel = rows_->series("hand.selected[0]"), phi = rows_->series("rx.angle");
  const double k1 = 100.0 * 0.3 * 0.3;
  const std::vector<Interval> iv = handed_over(sel);
  ASSERT_EQ(iv.size(), 2u);
  for (const Interval& h : iv) {
    const std::size_t back = h.last + 1;
    double worst = 0.0;
    std::size_t at60 = back;
    while (at60 < t.size() && t[at60] < t[back] + 60.0) ++at60;
    ASSERT_LT(at60, t.size());
    for (std::size_t i = back; i <= at60; ++i) worst = std::max(worst, std::abs(phi[i]));
    EXPECT_LT(worst, kPhi0);
    EXPECT_NEAR(phi[at60], kMbX / k1, 2e-8);
    std::printf("hand-back: max |phi| %.6e, phi(+60 s) %.9e vs %.9e\n", worst, phi[at60], kMbX / k1);
  }
}

TEST_F(JetHandover, PropellantAndTheMomentumBudgetClose) {
  ASSERT_TRUE(result_->ok);
  const auto& sys = *run_->system;
  const auto& th = sys.model().thrusters;
  const double t_end = result_->t_end_s;
  // propellant: sum of P t_on / (q g) over the thrusters, against the tank (1e-10 relative)
  double expected = 0.0, on_x = 0.0, on_z = 0.0;
  for (std::size_t k = 0; k < th.size(); ++k) {
    const auto rec = sys.thruster_record(k, t_end);
    expected += th[k].params.thrust_N * rec.on_time_s / (th[k].params.isp_s * th[k].params.isp_gravity_m_s2);
    if (th[k].params.name == "rcs_A2a") on_x = rec.on_time_s;
    if (th[k].params.name == "rcs_C1a") on_z = rec.on_time_s;
  }
  const double used = 5.0 - sys.tank_propellant_kg(result_->x_end, 0);
  EXPECT_GT(used, 0.0);
  EXPECT_NEAR(used, expected, 1e-10 * used);
  // the momentum budget: C_IB (J w + h) at the end = at the start + M_I t + the jets' angular
  // impulse (the disturbance is given in inertial axes, so its impulse is exactly M_I t)
  const Eigen::Vector3d H0 = sys.attitude_momentum_I(run_->loaded.job->initial_state());
  const Eigen::Vector3d H1 = sys.attitude_momentum_I(result_->x_end);
  const Eigen::Vector3d L = sys.jets_body_angular_impulse_I(result_->x_end);
  const Eigen::Vector3d M_I(kMbX, 0.0, kMbZ);
  EXPECT_LT((H1 - H0 - M_I * t_end - L).norm(), 1e-10 * H0.norm());
  std::printf("propellant %.9e vs %.9e kg; budget residual %.3e of %.6f\n", used, expected,
              (H1 - H0 - M_I * t_end - L).norm(), H0.norm());
  // the jets' impulse: the couples' torque times their on-time, about x (A2, negative) and z (C1,
  // positive), to the body's tilt (phi < 3 mrad: a cosine of 1 - 5e-6)
  EXPECT_NEAR(L.x(), -kJetTorque * on_x, 1e-5 * kJetTorque * on_x);
  EXPECT_NEAR(L.z(), kJetTorque * on_z, 1e-5 * kJetTorque * on_z);
  // and what the jets had to give: (|M_b| + M_brake) per second handed over, less J w at the ends
  const std::vector<double> selx = rows_->series("hand.selected[0]"), selz = rows_->series("hand.selected[2]");
  double Tx = 0.0, Tz = 0.0;
  for (const Interval& h : handed_over(selx)) Tx += rows_->t()[h.last + 1] - rows_->t()[h.first];
  for (const Interval& h : handed_over(selz)) Tz += rows_->t()[h.last + 1] - rows_->t()[h.first];
  // each hand-over's ends: a tick of (|M_b| + M_brake) and J |w| <= 140 x 5e-5 N m s
  EXPECT_NEAR(kJetTorque * on_x, (kMbX + kBrake) * Tx, 2 * (0.012 * kTick + 7e-3));
  EXPECT_NEAR(kJetTorque * on_z, (-kMbZ + kBrake) * Tz, 1 * (0.011 * kTick + 7e-3));
  std::printf("jets: x %.6f N m s over %.3f s (closed form %.6f), z %.6f over %.3f s (%.6f)\n", kJetTorque * on_x, Tx, (kMbX + kBrake) * Tx,
              kJetTorque * on_z, Tz, (-kMbZ + kBrake) * Tz);
  // propellant from the momentum: each couple burns 2 P t_on = 2 |L_i| / L_arm of thrust time
  const double w = th[0].params.isp_s * th[0].params.isp_gravity_m_s2;
  EXPECT_NEAR(used, 2.0 * (std::abs(L.x()) + std::abs(L.z())) / (1.0 * w), 1e-5 * used);
}

TEST(JetHandoverWiring, AnUnwiredRelayFightsTheWheelsAndAnEnabledOneWaitsForTheHandOver) {
  // With a soft PD (nu = 0.05 1/s: steady offset M_b/(J nu^2) = 8 mrad, outside the relay's 2 mrad
  // band) a relay without `enable` fires from the first minute; the same relay with `enable` wired
  // fires only once x is handed over (not before about 100 s, when H_x reaches H_p).
  for (const bool wired : {false, true}) {
    SCOPED_TRACE(wired ? "enable wired" : "no enable");
    std::string text = scenario_text("jet_unloading_handover.yaml");
    const std::string pd = "natural_frequency: 0.3 1/s";
    ASSERT_NE(text.find(pd), std::string::npos);
    text.replace(text.find(pd), pd.size(), "natural_frequency: 0.05 1/s");
    const std::string en = ", enable: \"unload.state[0]\"";
    ASSERT_NE(text.find(en), std::string::npos);
    if (!wired) text.replace(text.find(en), en.size(), "");
    const std::string end = "t_final: 1300 s";
    text.replace(text.find(end), end.size(), "t_final: 90 s");
    auto r = load(text);
    const sim::RunResult res = run(r);
    ASSERT_TRUE(res.ok);
    long pulses = 0;
    for (std::size_t k = 0; k < r.system->model().thrusters.size(); ++k) pulses += r.system->thruster_record(k, res.t_end_s).pulses;
    if (wired) EXPECT_EQ(pulses, 0);
    else EXPECT_GT(pulses, 0);
  }
}

TEST(JetHandoverWiring, BadWiringIsRefusedWithTheFileTheKeyAndWhatWasExpected) {
  const std::string base = scenario_text("jet_unloading_handover.yaml");
  auto with = [&](const std::string& from, const std::string& to) { return testing::replace_once(base, from, to); };
  // the primary in the wrong unit (a rate for a torque selector)
  std::string e = load_error(with("primary: pd.torque_B", "primary: truth.w_B"));
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("primary"), std::string::npos) << e;
  EXPECT_NE(e.find("N m"), std::string::npos) << e;
  // a 3-value signal for a relay's enable
  e = load_error(with("enable: \"unload.state[0]\"", "enable: unload.state"));
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("enable"), std::string::npos) << e;
  EXPECT_NE(e.find("1 value(s)"), std::string::npos) << e;
  // a select mask that is not 3 values
  e = load_error(with("select: unload.state", "select: unload.active"));
  EXPECT_NE(e.find("select"), std::string::npos) << e;
  EXPECT_NE(e.find("3 value(s)"), std::string::npos) << e;
  // a missing secondary
  e = load_error(with(", secondary: unload.wheel_torque_B", ""));
  EXPECT_NE(e.find("secondary"), std::string::npos) << e;
  // an unknown unit
  e = load_error(with("name: hand,", "name: hand, unit: furlong,"));
  EXPECT_NE(e.find("unit"), std::string::npos) << e;
  EXPECT_NE(e.find("N m"), std::string::npos) << e;
}

TEST(JetHandoverReport, ModePerAxisWheelMomentumWithLevelsAndAttitudeWithTheDeadBand) {
  // The report's plots from the recorded signal names (the loaded system's own) and a summary
  // with the scenario's jet_unloading levels and relays (src/kosmodyn/report/attitude.cpp)
  auto r = load(scenario_text("jet_unloading_handover.yaml"));
  const report::TimeSeries ts = testing::columns_of(*r.system);
  const auto summary = nlohmann::ordered_json::parse(R"({"scenario": {"kind": "spacecraft"}, "results": {
      "unloading": [{"name": "unload", "kind": "jet", "on_level_Nms": [2, 2, 2], "off_level_Nms": [0.5, 0.5, 0.5]}],
      "relays": [{"name": "rx", "k1": 1, "k2_s": 2, "sigma_on": 0.002, "sigma_off": 0.002},
                 {"name": "ry", "k1": 1, "k2_s": 2, "sigma_on": 0.002, "sigma_off": 0.002},
                 {"name": "rz", "k1": 1, "k2_s": 2, "sigma_on": 0.002, "sigma_off": 0.002}]}})");
  const auto s = report::extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  auto plot = [&](const std::string& id) { return testing::plot(*s, id); };
  auto names = [&](const report::AttitudePlot& p) { return testing::names(ts, p.columns); };
  const auto* mode = plot("axis_handover");
  ASSERT_NE(mode, nullptr);
  EXPECT_EQ(names(*mode), (std::vector<std::string>{"hand.selected[0]", "hand.selected[1]", "hand.selected[2]"}));
  const auto* band = plot("handover_attitude");
  ASSERT_NE(band, nullptr);
  EXPECT_EQ(names(*band), (std::vector<std::string>{"rx.angle", "ry.angle", "rz.angle"}));
  ASSERT_EQ(band->limits.size(), 6u);
  EXPECT_DOUBLE_EQ(band->limits[0].value, 0.002);
  EXPECT_DOUBLE_EQ(band->limits[1].value, -0.002);
  EXPECT_EQ(band->display_unit, "deg");
  const auto* momentum = plot("unloading");  // h_wheels_B with +-H_p, +-H_0 per axis
  ASSERT_NE(momentum, nullptr);
  EXPECT_EQ(momentum->limits.size(), 12u);
  // a scenario without an axis_select has neither plot
  auto plain = load(scenario_text("jet_unloading.yaml"));
  const report::TimeSeries ts2 = testing::columns_of(*plain.system);
  const auto s2 = report::extract_attitude(ts2, &summary, 10);
  ASSERT_TRUE(s2.has_value());
  for (const auto& p : s2->plots) EXPECT_NE(p.id, "axis_handover");
}

}  // namespace
}  // namespace kosmodyn
