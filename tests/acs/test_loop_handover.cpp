// The hand-over inputs on the control loops (review of issue 16; docs/unloading.md, "Hand-over
// inputs on the loops"): the switching_curve's `enable` and the tachometric loop's `hold`, against
// closed forms derived independently of the program:
//  * scenarios/acs/jet_acquisition_handover.yaml: the time-optimal switching curve (book §3.5,
//    control/jet_slew.hpp; digest book_ch3_4 §1.6) takes x from the wheels while the wheel brakes.
//    The disturbance about x cancels the brake, so the handed body is free: phi'' = -+eps with
//    eps = M/(J - I_a), and the sampled law switches at the first tick past the closed-form
//    switching time and stops at the first tick inside its dead band. Exactly one pulse of each
//    couple, both inside the window; none outside;
//  * scenarios/acs/tachometric_handover.yaml: the book's tachometric loop (§4.5.3) behind an
//    axis_select: with `hold` its integral is bit-for-bit constant over the hand-over, and the
//    hand-back transient is the exact sampled response of the book's plant and law from the held
//    integral; without `hold` the integral grows by the rectangle sum of the recorded angle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::load;
using testing::replace_once;
using testing::RowKeeper;
using testing::run;
using testing::scenario_text;

constexpr double kTick = 0.1;  // clock.base_period [s]
constexpr double kIa = 0.02;   // each wheel's axial inertia [kg m^2]

using testing::handed_over;
using testing::Interval;

/// A scenario's text with an output row every `dt` (the shipped files record every 0.5 s).
std::string with_rows_every(const std::string& file, const std::string& dt) {
  return replace_once(scenario_text(file), "output_interval: 0.5 s", "output_interval: " + dt);
}

/// Thruster records by the couple: the summed pulses and on-time of the members whose name starts
/// with `prefix` (rcs_A1: +x, rcs_A2: -x).
struct Couple {
  long pulses = 0;
  double on_time_s = 0.0;
  int members = 0;
};
Couple couple(const testing::LoadedRun& r, const sim::RunResult& res, const std::string& prefix) {
  Couple c;
  const auto& th = r.system->model().thrusters;
  for (std::size_t k = 0; k < th.size(); ++k) {
    if (th[k].params.name.rfind(prefix, 0) != 0) continue;
    const auto rec = r.system->thruster_record(k, res.t_end_s);
    c.pulses += rec.pulses;
    c.on_time_s += rec.on_time_s;
    ++c.members;
  }
  return c;
}
long all_pulses(const testing::LoadedRun& r, const sim::RunResult& res) {
  long n = 0;
  for (std::size_t k = 0; k < r.system->model().thrusters.size(); ++k) n += r.system->thruster_record(k, res.t_end_s).pulses;
  return n;
}

// ---- the switching curve's enable -------------------------------------------------------------------

// jet_acquisition_handover.yaml
constexpr double kTheta0 = 0.05, kRate0 = 5e-3;     // the initial angle [rad] and rate [rad/s] about x
constexpr double kEps = 0.05 / (100.0 - kIa);       // M / (J_x - I_a): the jets on the free axis [rad/s^2]
constexpr double kAngleBand = 2e-3, kRateBand = 6e-5;

/// The law's s = phi_m + phi'|phi'|/(2 eps) with the measured angle phi_m = 2 sin(theta/2) (the
/// quaternion error of attitude_error_B) and the target 0 (book §3.5, digest §1.6).
double law_s(double theta, double rate) { return 2.0 * std::sin(0.5 * theta) + rate * std::abs(rate) / (2.0 * kEps); }

/// The predicted acquisition: the sampled law from (theta0, rate0) on the free axis.
struct Acquisition {
  double t_s = 0.0;       ///< when the continuous trajectory meets the curve (the law's s = 0)
  double t_switch = 0.0;  ///< the first tick with s < 0: the -x couple off, the +x couple on
  double t_stop = 0.0;    ///< the first tick inside the dead band: the +x couple off
  double margin = 1.0;    ///< the closed-form times' distance from the nearest tick [s]
  double theta_stop = 0.0, rate_stop = 0.0;
};
double theta_at(double t, double t_sw) {  // the closed-form motion, a parabola either side of t_sw
  if (t <= t_sw) return kTheta0 + kRate0 * t - 0.5 * kEps * t * t;
  const double v = kRate0 - kEps * t_sw, u = t - t_sw;
  return theta_at(t_sw, t_sw) + v * u + 0.5 * kEps * u * u;
}
double rate_at(double t, double t_sw) { return t <= t_sw ? kRate0 - kEps * t : kRate0 - kEps * t_sw + kEps * (t - t_sw); }
Acquisition predicted_acquisition() {
  Acquisition a;
  // The book's closed form (jet_slew.hpp, digest §1.6) for the switching time, s > 0:
  // t_s = (phi' + sqrt(eps x + phi'^2/2))/eps; refined by bisection on the law's own measured
  // angle 2 sin(theta/2) (it moves the time by 2e-4 s).
  const double book_t_s = (kRate0 + std::sqrt(kEps * kTheta0 + 0.5 * kRate0 * kRate0)) / kEps;
  double lo = book_t_s - 0.01, hi = book_t_s + 0.01;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (law_s(theta_at(mid, 1e300), rate_at(mid, 1e300)) > 0.0 ? lo : hi) = mid;
  }
  a.t_s = 0.5 * (lo + hi);
  EXPECT_NEAR(a.t_s, book_t_s, 1e-3);
  a.t_switch = std::ceil(a.t_s / kTick) * kTick;
  a.margin = std::min(a.t_switch - a.t_s, a.t_s - (a.t_switch - kTick));
  // braking along the curve: s stays at its overshoot (< 0: no chatter) until the dead band
  for (int k = static_cast<int>(std::lround(a.t_switch / kTick)) + 1; k < 10000; ++k) {
    const double t = k * kTick, th = theta_at(t, a.t_switch), w = rate_at(t, a.t_switch);
    if (std::abs(2.0 * std::sin(0.5 * th)) <= kAngleBand && std::abs(w) <= kRateBand) {
      a.t_stop = t;
      a.theta_stop = th;
      a.rate_stop = w;
      break;
    }
    EXPECT_LT(law_s(th, w), 0.0) << "the sampled law would switch back at t = " << t;
  }
  return a;
}

TEST(LoopHandover, TheSwitchingCurveFiresOnePulseOfEachCoupleInsideTheWindowAtTheClosedFormTicks) {
  auto r = load(with_rows_every("jet_acquisition_handover.yaml", "0.1 s"));
  RowKeeper rows(*r.system);
  const sim::RunResult res = run(r, {&rows});
  ASSERT_TRUE(res.ok);
  const Acquisition a = predicted_acquisition();
  ASSERT_GT(a.t_stop, a.t_switch);
  ASSERT_GT(a.margin, 1e-4);  // the closed-form switching time is not within the run's accuracy of a tick
  std::printf("t_s %.6f s (book formula %.6f), switch tick %.1f, stop tick %.1f, theta %.6e rate %.6e\n", a.t_s,
              (kRate0 + std::sqrt(kEps * kTheta0 + 0.5 * kRate0 * kRate0)) / kEps, a.t_switch, a.t_stop, a.theta_stop, a.rate_stop);
  // the window: x is handed over from the first tick until |H_x| <= H_0, after about
  // (2.2 - 1.8)/M_brake = 40 s (H_x = I_a Omega relative to the body: its part I_a w < 2e-4 N m s
  // moves the tick by at most 0.02 s)
  const auto& t = rows.t();
  const std::vector<Interval> iv = handed_over(rows.series("hand.selected[0]"));
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_EQ(iv[0].first, 0u);
  const double t_end = t[iv[0].last + 1];  // the first row with the axis back on the wheels
  EXPECT_NEAR(t_end, 40.0, 2 * kTick + 0.02);
  // exactly one pulse of each x couple (two members each), on for the closed-form times; no other
  // thruster fires; the burn ends inside the window
  const Couple minus = couple(r, res, "rcs_A2"), plus = couple(r, res, "rcs_A1");
  ASSERT_EQ(minus.members, 2);
  ASSERT_EQ(plus.members, 2);
  EXPECT_EQ(minus.pulses, 2);
  EXPECT_EQ(plus.pulses, 2);
  EXPECT_EQ(all_pulses(r, res), 4);
  EXPECT_NEAR(minus.on_time_s, 2 * a.t_switch, 1e-9);
  EXPECT_NEAR(plus.on_time_s, 2 * (a.t_stop - a.t_switch), 1e-9);
  EXPECT_LT(a.t_stop, t_end);
  // the motion inside the window is the closed form's (the free axis: the brake and the
  // disturbance cancel)
  // the measured angle 2 q1 (q0 > 0) from the state's quaternion: the module's `angle` output is
  // held from its tick, and a row at a tick may show either side of it
  const std::vector<double> q1 = rows.series("q_BI.q1"), w = rows.series("w_B.x");
  std::vector<double> phi;
  for (double q : q1) phi.push_back(2.0 * q);
  double worst_phi = 0.0, worst_w = 0.0;
  for (std::size_t i = 0; i <= iv[0].last && t[i] <= a.t_stop; ++i) {
    worst_phi = std::max(worst_phi, std::abs(phi[i] - 2.0 * std::sin(0.5 * theta_at(t[i], a.t_switch))));
    worst_w = std::max(worst_w, std::abs(w[i] - rate_at(t[i], a.t_switch)));
  }
  EXPECT_LT(worst_phi, 1e-12);  // the motion is piecewise quadratic, which dop853 integrates to rounding
  EXPECT_LT(worst_w, 1e-12);
  std::printf("window 0 .. %.1f s; on-times -x %.3f s, +x %.3f s; closed form residual phi %.3e rad, rate %.3e rad/s\n", t_end,
              minus.on_time_s / 2, plus.on_time_s / 2, worst_phi, worst_w);
  // after the window the jets are idle and the PD holds the steady offset M_b / k_p
  const std::vector<double> state = rows.series("cx.state");
  for (std::size_t i = iv[0].last + 2; i < t.size(); ++i) ASSERT_EQ(state[i], 0.0) << "t = " << t[i];
  EXPECT_NEAR(phi.back(), -1e-2 / (100.0 * 0.09), 1e-9);
}

/// The tick at which a 0/1 bus signal fell: the output rows at a tick show the bus before the
/// tick's modules ran, so with rows every 0.05 s the first mid-tick row showing 0 is 0.05 s after it.
double tick_it_fell(const RowKeeper& rows, const std::vector<double>& selected, std::size_t last_on) {
  for (std::size_t i = last_on + 1; i < rows.t().size(); ++i) {
    const double n = rows.t()[i] / 0.05;  // a grid row at an odd multiple of 0.05 s (not an event's row)
    if (std::abs(n - std::round(n)) < 1e-6 && std::lround(n) % 2 == 1) {
      EXPECT_LT(selected[i], 0.5);
      return rows.t()[i] - 0.05;
    }
  }
  ADD_FAILURE() << "no row after the window";
  return 0.0;
}

TEST(LoopHandover, TheCurveStopsAtTheFirstTickTheEnableFallsAndBurnsOnWithoutIt) {
  // The same acquisition with H_0 = 1.9 N m s: the window ends after about 30 s, inside the +x
  // braking pulse (22.3 .. 34.5 s). With `enable` the +x couple is open exactly until the tick the
  // enable falls, and nothing fires again (the PD takes the axis). Without `enable` (always enabled)
  // the curve burns on after the hand-back, against the PD.
  const Acquisition a = predicted_acquisition();
  for (const bool wired : {true, false}) {
    SCOPED_TRACE(wired ? "enable wired" : "no enable");
    std::string text = with_rows_every("jet_acquisition_handover.yaml", "0.05 s");
    text = replace_once(text, "off_level: [1.8 N m s, 1.8 N m s, 1.8 N m s]", "off_level: [1.9 N m s, 1.9 N m s, 1.9 N m s]");
    if (!wired) text = replace_once(text, ", enable: \"unload.state[0]\"", "");
    auto r = load(text);
    RowKeeper rows(*r.system);
    const sim::RunResult res = run(r, {&rows});
    ASSERT_TRUE(res.ok);
    const std::vector<double> sel = rows.series("hand.selected[0]");
    const std::vector<Interval> iv = handed_over(sel);
    ASSERT_EQ(iv.size(), 1u);
    const double t_off = tick_it_fell(rows, sel, iv[0].last);
    const Couple minus = couple(r, res, "rcs_A2"), plus = couple(r, res, "rcs_A1");
    std::printf("the enable fell at the tick %.1f s; -x on %.3f s (%ld pulses), +x on %.3f s (%ld pulses), all %ld pulses\n", t_off,
                minus.on_time_s / 2, minus.pulses, plus.on_time_s / 2, plus.pulses, all_pulses(r, res));
    EXPECT_NEAR(t_off, 30.0, 2 * kTick + 0.02);
    ASSERT_GT(t_off, a.t_switch);
    ASSERT_LT(t_off, a.t_stop);
    if (wired) {
      // one pulse of each couple: -x to the closed-form switching tick, +x cut at the tick the
      // enable fell; nothing after (the PD takes the axis)
      EXPECT_EQ(minus.pulses, 2);
      EXPECT_NEAR(minus.on_time_s, 2 * a.t_switch, 1e-9);
      EXPECT_EQ(plus.pulses, 2);
      EXPECT_NEAR(plus.on_time_s, 2 * (t_off - a.t_switch), 1e-9);
      EXPECT_EQ(all_pulses(r, res), 4);
    } else {
      // the +x burn goes on past the window, and then the curve and the PD fight
      const std::vector<double> valve = rows.series("rcs_A1a.valve");
      bool burning_after = false;
      for (std::size_t i = 0; i < valve.size(); ++i) burning_after = burning_after || (rows.t()[i] > t_off + 1.0 && valve[i] > 0.5);
      EXPECT_TRUE(burning_after);
      EXPECT_GT(all_pulses(r, res), 4);
    }
  }
}

// ---- the tachometric loop's hold ------------------------------------------------------------------

// tachometric_handover.yaml: triple root v = 0.3 1/s on J_x = 100, I_M = 0.02 (book §4.5.3, A3)
constexpr double kJx = 100.0, kV = 0.3, kMb = 2e-3;
constexpr double kK = 3.0 * kV * kV * kJx, kT = 3.0 / kV, kR = kIa / (kJx * kV);

struct TachoRun {
  testing::LoadedRun r;
  RowKeeper* rows = nullptr;
  sim::RunResult res;
  Interval window;
};
/// The scenario with rows every tick and at mid-tick (0.05 s), with or without the hold.
TachoRun run_tacho(bool hold) {
  std::string text = with_rows_every("tachometric_handover.yaml", "0.05 s");
  if (!hold) text = replace_once(text, ",\n     hold: \"unload.state[0]\"", "");
  TachoRun t{load(text), nullptr, {}, {}};
  t.rows = new RowKeeper(*t.r.system);
  t.res = run(t.r, {t.rows});
  const std::vector<Interval> iv = handed_over(t.rows->series("handx.selected[0]"));
  for (const Interval& i : iv) std::printf("%s: x handed over %.2f .. %.2f s\n", hold ? "hold" : "no hold", t.rows->t()[i.first], t.rows->t()[i.last]);
  // with the hold one hand-over; without it the wound-up loop's hand-back swing drives |H_x| back
  // over H_p within 1.3 s and x is handed over again (the problem, at its worst)
  EXPECT_EQ(iv.size(), hold ? 1u : 2u);
  if (!iv.empty()) t.window = iv[0];
  return t;
}

class TachoHandover : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    held_ = new TachoRun(run_tacho(true));
    free_ = new TachoRun(run_tacho(false));
  }
  static void TearDownTestSuite() {
    delete held_->rows;
    delete free_->rows;
    delete held_;
    delete free_;
  }
  static TachoRun* held_;
  static TachoRun* free_;
};
TachoRun* TachoHandover::held_ = nullptr;
TachoRun* TachoHandover::free_ = nullptr;

/// The row of time t (the rows are 0.05 s apart).
std::size_t row_at(const RowKeeper& rows, double t) {
  const auto& ts = rows.t();
  const auto it = std::lower_bound(ts.begin(), ts.end(), t - 1e-9);
  EXPECT_NE(it, ts.end());
  EXPECT_NEAR(*it, t, 1e-9);
  return static_cast<std::size_t>(it - ts.begin());
}

TEST_F(TachoHandover, TheGainsAreTheBooksTripleRoot) {
  const auto& tm = held_->r.system->model().tachometrics.at(0);
  EXPECT_NEAR(tm.k, kK, 1e-12);  // 27 N m/rad
  EXPECT_NEAR(tm.T_s, kT, 1e-12);  // 10 s
  EXPECT_NEAR(tm.R_s, kR, 1e-15);  // 6.667e-4 s
  EXPECT_TRUE(tm.hold.wired());
  EXPECT_FALSE(free_->r.system->model().tachometrics.at(0).hold.wired());
}

TEST_F(TachoHandover, WithHoldTheIntegralIsConstantToTheLastBitOverTheHandOver) {
  ASSERT_TRUE(held_->res.ok);
  const RowKeeper& rows = *held_->rows;
  const std::vector<double> S = rows.series("tx.integral");
  const Interval w = held_->window;
  // one hand-over of about (H_p - H_0)/M_brake = 150 s, from about H_p/M_b = 1000 s
  EXPECT_NEAR(rows.t()[w.first], 1000.0, 0.5);
  EXPECT_NEAR(rows.t()[w.last + 1] - rows.t()[w.first], 150.0, 0.5);
  // the rows from the one after the first handed row (the tick may show either side) to the last
  const double S0 = S[w.first + 1];
  std::size_t differing = 0;
  for (std::size_t i = w.first + 1; i <= w.last; ++i) differing += S[i] != S0;
  EXPECT_EQ(differing, 0u);
  // and it is the integral before the hand-over: the last tick before it still integrated
  std::printf("held integral %.17g rad s over %zu rows (%.1f .. %.1f s)\n", S0, w.last - w.first, rows.t()[w.first], rows.t()[w.last]);
  EXPECT_GT(S0, 0.6);  // phi_st = T R M_b / I_M = 6.67e-4 rad integrated over 1000 s
}

/// The measured angle 2 sin(theta/2) = 2 q1 (q0 > 0) from the state's quaternion at each row (the
/// modules' outputs are held from their tick: a row at a tick may show either side of it).
std::vector<double> measured_angle(const RowKeeper& rows) {
  std::vector<double> phi;
  for (double q : rows.series("q_BI.q1")) phi.push_back(2.0 * q);
  return phi;
}

TEST_F(TachoHandover, WithoutHoldTheIntegralGrowsByTheRectangleSumOfTheRecordedAngle) {
  // The problem the hold solves: behind the selector the loop keeps integrating the angle the jet
  // relay holds (its one-sided cycle at phi ~ 1.9 mrad), so over the hand-over the integral grows
  // by sum phi(t_k) dt over the ticks, computed here from the recorded attitude at the tick rows.
  ASSERT_TRUE(free_->res.ok);
  const RowKeeper& rows = *free_->rows;
  const std::vector<double> S = rows.series("tx.integral"), phi = measured_angle(rows);
  const Interval w = free_->window;
  // between two mid-tick rows t_a and t_b (no tick there: the integral after the last tick) the
  // ticks t_k in (t_a, t_b) each add phi(t_k) dt (the rows are looked up by time: the relay's
  // switchings add rows between the 0.05 s grid)
  const double t_a = (std::round(rows.t()[w.first] / kTick) + 1.0) * kTick + 0.05;
  const double t_b = (std::round(rows.t()[w.last] / kTick) - 1.0) * kTick + 0.05;
  const std::size_t a = row_at(rows, t_a), b = row_at(rows, t_b);
  double sum = 0.0;
  const long n = std::lround((t_b - t_a) / kTick);
  for (long k = 1; k <= n; ++k) sum += phi[row_at(rows, t_a - 0.05 + k * kTick)] * kTick;
  const double grown = S[b] - S[a];
  EXPECT_NEAR(grown, sum, 1e-12);
  EXPECT_GT(grown, 0.25);  // about 1.9e-3 rad x 150 s: the wind-up
  std::printf("without hold: the integral grew by %.12f rad s (sum of phi dt %.12f) from %.2f to %.2f s; k dS/T = %.4f N m\n", grown, sum,
              rows.t()[a], rows.t()[b], kK * grown / kT);
}

/// The exact sampled response of the book's loop (§4.5.3) on the free x axis: the plant
/// I theta'' = M + M_b (I = J - I_a, the rotor apart), I_a (Omega + theta')' = -M (Omega the wheel
/// speed relative to the body, as truth.wheel_speed), the law M_k = -k (phi_k + S_k/T - R Omega_k)
/// held over the tick (zero-order hold), phi_k = 2 sin(theta_k/2) the measured angle, and the
/// rectangle rule S_{k+1} = S_k + phi_k dt. Between ticks the motion is a parabola, so the
/// recurrence is the closed-form solution, exact (no linearisation of the angle either).
struct TachoState {
  double theta = 0.0, rate = 0.0, Omega = 0.0, S = 0.0;
};
double tacho_law(const TachoState& x) { return -kK * (2.0 * std::sin(0.5 * x.theta) + x.S / kT - kR * x.Omega); }
TachoState tacho_tick(const TachoState& x) {
  const double I = kJx - kIa, phi = 2.0 * std::sin(0.5 * x.theta);
  const double M = tacho_law(x);
  const double acc = (M + kMb) / I;
  TachoState y;
  y.theta = x.theta + x.rate * kTick + 0.5 * acc * kTick * kTick;
  y.rate = x.rate + acc * kTick;
  y.Omega = x.Omega - M * kTick / kIa - acc * kTick;
  y.S = x.S + phi * kTick;
  return y;
}

TEST_F(TachoHandover, TheHandBackTransientIsTheClosedFormResponseFromTheHeldIntegral) {
  ASSERT_TRUE(held_->res.ok);
  const RowKeeper& rows = *held_->rows;
  const std::vector<double> q0 = rows.series("q_BI.q0"), q1 = rows.series("q_BI.q1"), w = rows.series("w_B.x"),
                            Om = rows.series("rwx.Omega"), S = rows.series("tx.integral"), M = rows.series("tx.torque");
  // the hand-back tick (the first tick with the axis back on the wheels); the row after the tick
  // before it shows the held integral, the same as early in the window
  const double t_back = tick_it_fell(rows, rows.series("handx.selected[0]"), held_->window.last);
  const std::size_t b = row_at(rows, t_back);
  const double held = S[row_at(rows, t_back - 0.05)];
  ASSERT_EQ(held, S[row_at(rows, (std::round(rows.t()[held_->window.first] / kTick) + 1.0) * kTick + 0.05)]);
  const double t_b = rows.t()[b];
  TachoState x{2.0 * std::atan2(q1[b], q0[b]), w[b], Om[b], held};
  const double M_back = tacho_law(x);
  std::printf("hand-back at %.1f s: phi %.6e rad, rate %.3e rad/s, Omega %.6f rad/s, held S %.12f rad s, torque %.6f N m\n", t_b,
              2.0 * q1[b], x.rate, x.Omega, x.S, M_back);
  EXPECT_NEAR(M[row_at(rows, t_b + 0.05)], M_back, 1e-12);  // the mid-tick row after the tick shows the tick's torque
  // then the transient, tick by tick over 60 s (18 time constants 1/v)
  double worst_phi = 0.0, worst_w = 0.0, worst_Om = 0.0, peak = 0.0;
  for (int k = 1; k <= 600; ++k) {
    x = tacho_tick(x);
    const std::size_t i = row_at(rows, t_b + k * kTick);
    worst_phi = std::max(worst_phi, std::abs(2.0 * q1[i] - 2.0 * std::sin(0.5 * x.theta)));
    worst_w = std::max(worst_w, std::abs(w[i] - x.rate));
    worst_Om = std::max(worst_Om, std::abs(Om[i] - x.Omega));
    peak = std::max(peak, std::abs(2.0 * q1[i]));
  }
  EXPECT_LT(worst_phi, 1e-12);  // piecewise quadratic between ticks: integrated to rounding
  EXPECT_LT(worst_w, 1e-12);
  EXPECT_LT(worst_Om, 1e-9);    // Omega ~ 25 .. 50 rad/s
  std::printf("closed form vs run over 60 s: phi %.3e rad, rate %.3e rad/s, Omega %.3e rad/s; peak |phi| %.6e rad\n", worst_phi, worst_w, worst_Om, peak);
  // 60 s later the loop is back at its static error phi_st = T R M_b / I_M (book §4.5.3)
  EXPECT_NEAR(2.0 * q1[row_at(rows, t_b + 60.0)], kT * kR * kMb / kIa, 1e-5);
}

// ---- bumpless hand-back (review): hold_mode bumpless ------------------------------------------------
//
// tachometric_handover.yaml with `hold_mode: bumpless`: while held, S follows S_held + T R (Omega -
// Omega_at_hold), so Q = S/T - R Omega (the wheel-speed part of the law) is constant over the
// window and at the release tick; the torque at the release then differs from the torque at the hold
// only by -k (phi_release - phi_hold) (docs/unloading.md, "Bumpless hand-back").

/// The tick at which a 0/1 bus signal rose: the first mid-tick row (odd multiple of 0.05 s) that shows
/// 1 is 0.05 s after it (the rows at a tick show the bus before the tick's modules ran).
double tick_it_rose(const RowKeeper& rows, const std::vector<double>& selected) {
  for (std::size_t i = 0; i < rows.t().size(); ++i) {
    const double n = rows.t()[i] / 0.05;
    if (std::abs(n - std::round(n)) < 1e-6 && std::lround(n) % 2 == 1 && selected[i] > 0.5) return rows.t()[i] - 0.05;
  }
  ADD_FAILURE() << "never rose";
  return 0.0;
}

struct HoldTicks {
  double t_hold = 0.0, t_release = 0.0;  ///< the first held tick; the first tick not held after it
};
HoldTicks hold_ticks(const TachoRun& r) {
  const std::vector<double> sel = r.rows->series("handx.selected[0]");
  return {tick_it_rose(*r.rows, sel), tick_it_fell(*r.rows, sel, r.window.last)};
}

class TachoBumpless : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string text = replace_once(with_rows_every("tachometric_handover.yaml", "0.05 s"), "hold: \"unload.state[0]\"",
                                    "hold: \"unload.state[0]\", hold_mode: bumpless");
    bumpless_ = new TachoRun{load(text), nullptr, {}, {}};
    bumpless_->rows = new RowKeeper(*bumpless_->r.system);
    bumpless_->res = run(bumpless_->r, {bumpless_->rows});
    const std::vector<Interval> iv = handed_over(bumpless_->rows->series("handx.selected[0]"));
    EXPECT_EQ(iv.size(), 1u);  // one hand-over, as with the freeze
    if (!iv.empty()) bumpless_->window = iv[0];
    freeze_ = new TachoRun(run_tacho(true));  // the default: hold_mode freeze
  }
  static void TearDownTestSuite() {
    delete bumpless_->rows;
    delete freeze_->rows;
    delete bumpless_;
    delete freeze_;
  }
  static TachoRun* bumpless_;
  static TachoRun* freeze_;
};
TachoRun* TachoBumpless::bumpless_ = nullptr;
TachoRun* TachoBumpless::freeze_ = nullptr;

/// Q = S/T - R Omega at the tick t: S after the tick's modules ran (the mid-tick row after it), Omega
/// the wheel speed at the tick (the state at the tick row: the loop reads the ideal truth sensor).
double held_quantity(const RowKeeper& rows, const std::vector<double>& S, const std::vector<double>& Om, double t) {
  return S[row_at(rows, t + 0.05)] / kT - kR * Om[row_at(rows, t)];
}

TEST_F(TachoBumpless, TheHeldQuantityIsConstantToRoundOffOverTheWindow) {
  ASSERT_TRUE(bumpless_->res.ok);
  ASSERT_TRUE(freeze_->res.ok);
  EXPECT_EQ(bumpless_->r.system->model().tachometrics.at(0).hold_mode, sim::spacecraft::TachometricModule::HoldMode::Bumpless);
  EXPECT_EQ(freeze_->r.system->model().tachometrics.at(0).hold_mode, sim::spacecraft::TachometricModule::HoldMode::Freeze);
  for (const bool bumpless : {true, false}) {
    const TachoRun& r = bumpless ? *bumpless_ : *freeze_;
    const RowKeeper& rows = *r.rows;
    const std::vector<double> S = rows.series("tx.integral"), Om = rows.series("rwx.Omega");
    const HoldTicks h = hold_ticks(r);
    // every held tick, t_hold .. t_release - dt (the release tick re-references, then integrates phi)
    const double Q0 = held_quantity(rows, S, Om, h.t_hold);
    double worst = 0.0;
    const long n = std::lround((h.t_release - h.t_hold) / kTick);
    for (long k = 0; k < n; ++k) worst = std::max(worst, std::abs(held_quantity(rows, S, Om, h.t_hold + k * kTick) - Q0));
    const double dOmega = Om[row_at(rows, h.t_release)] - Om[row_at(rows, h.t_hold)];
    const double dS = S[row_at(rows, h.t_release - 0.05)] - S[row_at(rows, h.t_hold + 0.05)];
    std::printf("%s: held %.1f .. %.1f s (%ld ticks); Q = S/T - R Omega = %.12f rad, worst move %.3e rad; dOmega %.6f rad/s (R dOmega %.6f rad), "
                "dS %.9f rad s\n",
                bumpless ? "bumpless" : "freeze", h.t_hold, h.t_release, n, Q0, worst, dOmega, kR * dOmega, dS);
    // the unloading moved the wheel by -(H_p - H_0)/I_M = -75 rad/s (the body's rate, < 1e-4 rad/s, and
    // the tick's granularity M_brake dt / I_M = 0.05 rad/s apart)
    EXPECT_NEAR(dOmega, -75.0, 0.2);
    if (bumpless) {
      // S, S/T <= 0.12 and R Omega <= 0.07 rad: each Q is a fresh sum of terms of 0.1 with a few ulps
      // (1.4e-17) of rounding, not an accumulation: 1e-15 rad is 70 ulps
      EXPECT_LT(worst, 1e-15);
      // S re-referenced by T R dOmega = -0.5 rad s, dOmega to the last held tick
      EXPECT_NEAR(dS, kT * kR * (Om[row_at(rows, h.t_release - kTick)] - Om[row_at(rows, h.t_hold)]), 1e-12);
    } else {
      // the freeze keeps S (dS = 0 exactly), so Q moves by -R dOmega = +0.05 rad: the step to remove
      EXPECT_EQ(dS, 0.0);
      EXPECT_NEAR(worst, std::abs(kR * dOmega), 1e-3);
    }
  }
}

TEST_F(TachoBumpless, TheTorqueAtReleaseStepsOnlyByTheAngle) {
  ASSERT_TRUE(bumpless_->res.ok);
  for (const bool bumpless : {true, false}) {
    const TachoRun& r = bumpless ? *bumpless_ : *freeze_;
    const RowKeeper& rows = *r.rows;
    const std::vector<double> M = rows.series("tx.torque"), phi = rows.series("tx.angle"), Om = rows.series("rwx.Omega");
    const HoldTicks h = hold_ticks(r);
    // the law's torque and angle at a tick are on the mid-tick row after it
    const double M_h = M[row_at(rows, h.t_hold + 0.05)], M_r = M[row_at(rows, h.t_release + 0.05)];
    const double phi_h = phi[row_at(rows, h.t_hold + 0.05)], phi_r = phi[row_at(rows, h.t_release + 0.05)];
    const double dOmega = Om[row_at(rows, h.t_release)] - Om[row_at(rows, h.t_hold)];
    std::printf("%s: torque at the hold %.9f N m (phi %.6e rad), at the release %.9f N m (phi %.6e rad); jump %.9f N m, -k dphi %.9f N m\n",
                bumpless ? "bumpless" : "freeze", M_h, phi_h, M_r, phi_r, M_r - M_h, -kK * (phi_r - phi_h));
    if (bumpless) {
      EXPECT_NEAR(M_r - M_h, -kK * (phi_r - phi_h), 1e-12);  // the wheel-speed part gone
    } else {
      // the freeze's jump has the wheel-speed part k R dOmega = -1.35 N m on top (the tick's
      // granularity aside: the hold's and the release's Omega are read at their ticks)
      EXPECT_NEAR(M_r - M_h, -kK * (phi_r - phi_h) + kK * kR * dOmega, 1e-12);
      EXPECT_LT(M_r - M_h, -1.0);
    }
  }
}

TEST_F(TachoBumpless, TheHandBackTransientIsTheClosedFormResponseFromTheRereferencedState) {
  ASSERT_TRUE(bumpless_->res.ok);
  const RowKeeper& rows = *bumpless_->rows;
  const std::vector<double> q0 = rows.series("q_BI.q0"), q1 = rows.series("q_BI.q1"), w = rows.series("w_B.x"),
                            Om = rows.series("rwx.Omega"), S = rows.series("tx.integral"), M = rows.series("tx.torque");
  const HoldTicks h = hold_ticks(*bumpless_);
  const std::size_t b = row_at(rows, h.t_release);
  // the re-referenced state: S_held (after the first held tick: T R (Omega - Omega) = 0 added) plus
  // T R (Omega_release - Omega_at_hold), the wheel speeds at the two ticks
  const double S_held = S[row_at(rows, h.t_hold + 0.05)], Om_hold = Om[row_at(rows, h.t_hold)];
  TachoState x{2.0 * std::atan2(q1[b], q0[b]), w[b], Om[b], S_held + kT * kR * (Om[b] - Om_hold)};
  EXPECT_NEAR(M[row_at(rows, h.t_release + 0.05)], tacho_law(x), 1e-12);
  double worst_phi = 0.0, worst_w = 0.0, worst_Om = 0.0, peak = 0.0, peak_closed = 0.0;
  for (int k = 1; k <= 600; ++k) {
    x = tacho_tick(x);
    const std::size_t i = row_at(rows, h.t_release + k * kTick);
    worst_phi = std::max(worst_phi, std::abs(2.0 * q1[i] - 2.0 * std::sin(0.5 * x.theta)));
    worst_w = std::max(worst_w, std::abs(w[i] - x.rate));
    worst_Om = std::max(worst_Om, std::abs(Om[i] - x.Omega));
    peak = std::max(peak, std::abs(2.0 * q1[i]));
    peak_closed = std::max(peak_closed, std::abs(2.0 * std::sin(0.5 * x.theta)));
  }
  std::printf("bumpless hand-back at %.1f s: S_held %.12f, re-referenced S %.12f rad s; closed form vs run over 60 s: phi %.3e rad, "
              "rate %.3e rad/s, Omega %.3e rad/s; peak |phi| %.6e rad (closed form %.6e)\n",
              h.t_release, S_held, S_held + kT * kR * (Om[b] - Om_hold), worst_phi, worst_w, worst_Om, peak, peak_closed);
  EXPECT_LT(worst_phi, 1e-12);  // piecewise quadratic between ticks: integrated to rounding
  EXPECT_LT(worst_w, 1e-12);
  EXPECT_LT(worst_Om, 1e-9);  // Omega ~ 25 rad/s
  EXPECT_NEAR(2.0 * q1[row_at(rows, h.t_release + 60.0)], kT * kR * kMb / kIa, 1e-5);  // phi_st = T R M_b / I_M
}

/// The largest |phi| = |2 q1| over the rows of [t0, t1].
double peak_angle(const RowKeeper& rows, double t0, double t1) {
  const std::vector<double> q1 = rows.series("q_BI.q1");
  double peak = 0.0;
  for (std::size_t i = 0; i < q1.size(); ++i)
    if (rows.t()[i] >= t0 && rows.t()[i] <= t1) peak = std::max(peak, std::abs(2.0 * q1[i]));
  return peak;
}

TEST_F(TachoBumpless, ThePeakExcursionAfterTheReleaseIsTheAnglesNotTheWheelSpeeds) {
  ASSERT_TRUE(bumpless_->res.ok);
  const HoldTicks hb = hold_ticks(*bumpless_), hf = hold_ticks(*freeze_);
  const double peak_b = peak_angle(*bumpless_->rows, hb.t_release, hb.t_release + 60.0);
  const double peak_f = peak_angle(*freeze_->rows, hf.t_release, hf.t_release + 60.0);
  const double phi_r = bumpless_->rows->series("tx.angle")[row_at(*bumpless_->rows, hb.t_release + 0.05)];
  std::printf("peak |phi| in the 60 s after the release: bumpless %.6e rad, freeze %.6e rad (phi at the release %.6e rad)\n", peak_b, peak_f,
              phi_r);
  // the freeze: the step -1.39 N m swings the body to 40.3 mrad (TachoHandover.TheHandBackTransient...);
  // bumpless: what is left is the relay's angle at the release (|phi_r| <= the relay's band 2 mrad
  // plus its overshoot), which the loop only has to bring back to phi_st = 0.67 mrad
  EXPECT_NEAR(peak_f, 40.3e-3, 0.1e-3);
  EXPECT_LT(peak_b, 4e-3);
  EXPECT_GE(peak_b, std::abs(phi_r) - 1e-12);
  EXPECT_EQ(bumpless_->rows->t().back(), freeze_->rows->t().back());
}

TEST_F(TachoBumpless, AnExplicitFreezeIsTheDefaultToTheBit) {
  std::string text = replace_once(with_rows_every("tachometric_handover.yaml", "0.05 s"), "hold: \"unload.state[0]\"",
                                  "hold: \"unload.state[0]\", hold_mode: freeze");
  auto r = load(text);
  RowKeeper rows(*r.system);
  ASSERT_TRUE(run(r, {&rows}).ok);
  ASSERT_EQ(rows.t(), freeze_->rows->t());
  for (const char* name : {"tx.integral", "tx.torque", "q_BI.q1", "rwx.Omega"}) EXPECT_EQ(rows.series(name), freeze_->rows->series(name)) << name;
}

TEST_F(TachoBumpless, TheShippedVariantIsTheHandOverWithTheKey) {
  // scenarios/acs/tachometric_bumpless.yaml: tachometric_handover.yaml with hold_mode: bumpless (rows
  // every 0.5 s): the same release torque (the hold's -M_b plus -k (phi_r - phi_h)) to 1e-9 N m
  auto r = load(scenario_text("tachometric_bumpless.yaml"));
  EXPECT_EQ(r.system->model().tachometrics.at(0).hold_mode, sim::spacecraft::TachometricModule::HoldMode::Bumpless);
  RowKeeper rows(*r.system);
  ASSERT_TRUE(run(r, {&rows}).ok);
  const HoldTicks h = hold_ticks(*bumpless_);
  const std::vector<double> M = rows.series("tx.torque"), Mb = bumpless_->rows->series("tx.torque");
  const double t = std::round(h.t_release) + 1.0;  // a row of both, after the release
  EXPECT_NEAR(M[row_at(rows, t)], Mb[row_at(*bumpless_->rows, t)], 1e-9);
  EXPECT_EQ(handed_over(rows.series("handx.selected[0]")).size(), 1u);
}

TEST(LoopHandoverWiring, ABadHoldModeAndAHoldModeWithoutHoldAreRefused) {
  const std::string text = scenario_text("tachometric_handover.yaml");
  testing::expect_load_fails_with_all(replace_once(text, "hold: \"unload.state[0]\"", "hold: \"unload.state[0]\", hold_mode: smooth"),
                                      {"hold_mode", "one of freeze, bumpless"}, true);
  testing::expect_load_fails_with_all(replace_once(text, ",\n     hold: \"unload.state[0]\"", ", hold_mode: bumpless"),
                                      {"hold_mode", "a `hold` input"}, true);
}

TEST(LoopHandoverWiring, BadInputsAreRefusedWithTheFileTheKeyAndWhatWasExpected) {
  // a 3-value signal for the curve's enable
  testing::expect_load_fails(replace_once(scenario_text("jet_acquisition_handover.yaml"), "enable: \"unload.state[0]\"", "enable: unload.state"),
                             "1 value(s) for `enable`", true);
  // a rate for the tachometric's hold
  testing::expect_load_fails(replace_once(scenario_text("tachometric_handover.yaml"), "hold: \"unload.state[0]\"", "hold: \"truth.w_B[0]\""),
                             "a signal in 1 for `hold`", true);
  // an unknown signal
  testing::expect_load_fails(replace_once(scenario_text("tachometric_handover.yaml"), "hold: \"unload.state[0]\"", "hold: unload.stat"), "hold",
                             true);
  // a signal computed later in the tick (the curve before the unloading that enables it)
  std::string text = scenario_text("jet_acquisition_handover.yaml");
  const std::string curve = text.substr(text.find("  - {type: switching_curve"));
  text = replace_once(text, curve, "");
  text = replace_once(text, "  - {type: jet_unloading", curve + "  - {type: jet_unloading");
  testing::expect_load_fails(text, "computed earlier in the tick", true);
}

}  // namespace
}  // namespace kosmodyn
