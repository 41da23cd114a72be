// The finite-pulse two-sided cycle (docs/phase_plane.md, derived there) and the one-sided cycle
// against an independent exact integration of J phi'' = M(t) + M_B with the A1 relay
// (relay_integrator.hpp: located switchings, no time step). The integration's only error is
// rounding (each located root is exact to ~1e-16 relative), so periods agree to 1e-9 relative,
// a margin of 10^4-10^5 over the accumulated rounding of ~100 located events.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "kosmodyn/control/phase_plane.hpp"
#include "relay_integrator.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::testing::RelayEvent;
using kosmodyn::testing::RelayPlant;
using kosmodyn::testing::RelaySim;

// J = 1000 kg m^2, M = 10 N m (eps = 0.01 rad/s^2), Delta t = 0.02 s (Delta phi' = 2e-4 rad/s),
// phi2 = 1e-3 rad, tau = 2 s: the tilt and the pulse shift the period by -4 tau + 2 Delta t = -7.96 s
// out of 40 s, so the impulsive formula is 20 % off here.
constexpr double kEps = 0.01, kDt = 0.02, kPhi2 = 1e-3, kTau = 2.0, kUm = 1.0;

FinitePulseRelay relay(double tau, double h, double sigma_off_ratio = 1.0, double h1 = -1.0) {
  FinitePulseRelay r{{1.0, tau, kPhi2, kPhi2 * sigma_off_ratio}, kEps, kDt, h, std::nullopt};
  if (h1 >= 0.0) r.closing_delay_s = h1;
  return r;
}
RelayPlant plant(const FinitePulseRelay& r, double eps_dist = 0.0) {
  return {r.accel_rad_s2,      eps_dist,   r.gains.k1, r.gains.k2, r.gains.sigma_on, r.gains.sigma_off,
          r.min_on_s,          r.delay_s,  r.closing_delay_s.value_or(-1.0)};
}
/// The relay's switch-on commands of sign r (+1: left line) after time t0.
std::vector<RelayEvent> ons(const RelaySim& s, int r, double t0) {
  std::vector<RelayEvent> v;
  for (const auto& e : s.events)
    if (e.r == r && e.t > t0) v.push_back(e);
  return v;
}

struct Case {
  double tau, h, sigma_off_ratio, a_fraction;  // a = a_fraction * Delta phi'
  double h1 = -1.0;                            // closing delay (< 0: = h)
};

TEST(FinitePulseCycle, PeriodAndSwingMatchAnExactIntegration) {
  for (const Case c : {Case{2.0, 0.0, 1.0, 0.5}, Case{2.0, 0.005, 1.0, 0.5}, Case{2.0, 0.0, 0.8, 0.5}, Case{2.0, 0.0, 1.0, 0.3},
                       Case{1.0, 0.01, 0.95, 0.7}, Case{5.0, 0.0, 1.0, 0.5}, Case{2.0, 0.008, 1.0, 0.4, 0.003},
                       Case{2.0, 0.002, 0.9, 0.6, 0.015}}) {
    SCOPED_TRACE(testing::Message() << "tau " << c.tau << " h " << c.h << " sigma1/sigma2 " << c.sigma_off_ratio << " a/dw "
                                    << c.a_fraction << " h1 " << c.h1);
    const FinitePulseRelay r = relay(c.tau, c.h, c.sigma_off_ratio, c.h1);
    const double dw = kEps * finite_pulse_torque_time_s(r), a = c.a_fraction * dw;
    const FinitePulseCycle f = two_sided_cycle_finite_pulse(r, a, kUm);
    ASSERT_TRUE(f.exists) << f.why_not;
    // start on the cycle: at phi = 0 coasting left at -a
    RelaySim sim(plant(r), 0.0, -a);
    sim.run(3.0 * f.period_s);
    const auto left = ons(sim, +1, 0.0);
    ASSERT_GE(left.size(), 3u);
    sim.reset_stats();
    const double t_start = sim.t();
    sim.run(t_start + 10.0 * f.period_s);
    const auto all = ons(sim, +1, 0.0);
    const double T_sim = (all.back().t - all[1].t) / static_cast<double>(all.size() - 2);
    EXPECT_NEAR(T_sim, f.period_s, 1e-9 * f.period_s);
    // the switch-on points and the coast rate are those of the derivation
    EXPECT_NEAR(all.back().phi, f.phi_on_left_rad, 1e-12 * kPhi2);
    EXPECT_NEAR(all.back().w, -a, 1e-12 * dw);
    const auto right = ons(sim, -1, 0.0);
    EXPECT_NEAR(right.back().phi, f.phi_on_right_rad, 1e-12 * kPhi2);
    EXPECT_NEAR(right.back().w, dw - a, 1e-12 * dw);
    // the swing: the vertices of the pulse parabolas
    EXPECT_NEAR(sim.phi_max, f.phi_max_rad, 1e-12 * kPhi2);
    EXPECT_NEAR(sim.phi_min, f.phi_min_rad, 1e-12 * kPhi2);
    // fuel: the torque's on-time is two pulses of p per period (U_m dphi' each, book §3.3)
    // (the window is 10 periods, so it holds exactly 20 pulses whatever its phase: rounding only)
    EXPECT_NEAR(sim.on_time * kEps * kUm / (sim.t() - t_start), f.mean_fuel_rate_kg_s, 1e-9 * f.mean_fuel_rate_kg_s);
  }
}

TEST(FinitePulseCycle, SymmetricClosedFormAndTheImpulsiveError) {
  const FinitePulseCycle f = symmetric_two_sided_cycle_finite_pulse(relay(kTau, 0.004), kUm);
  ASSERT_TRUE(f.exists) << f.why_not;
  // T = 8 phi2/dphi' - 4 tau + 4 h + 2 dt, by hand: 40 - 8 + 0.016 + 0.04 = 32.056 s
  EXPECT_NEAR(f.period_s, 32.056, 1e-12);
  EXPECT_NEAR(f.impulsive_period_s, 40.0, 1e-12);
  EXPECT_NEAR(f.fuel_per_cycle_kg, 2.0 * kUm * kEps * kDt, 1e-18);
  // phi_max = phi2 - tau dw/2 + h dw/2 + dw dt/8 = 1e-3 - 2e-4 + 4e-7 + 5e-7
  EXPECT_NEAR(f.phi_max_rad, 1e-3 - 2e-4 + 4e-7 + 5e-7, 1e-18);
  EXPECT_NEAR(f.phi_min_rad, -f.phi_max_rad, 1e-18);
}

TEST(FinitePulseCycle, ConvergedCycleFromALargeRatePredictedAtItsMeasuredCoastRate) {
  // from a large rate the relay damps (k2 > 0), slides, and ends in some two-sided single-pulse
  // cycle whose coast rate depends on the transient (book §3.3): the library, given the coast rate
  // the integration settles at, predicts its period
  const FinitePulseRelay r = relay(kTau, 0.0);
  RelaySim sim(plant(r), 0.0, 3e-3);
  sim.run(2000.0);
  const auto left = ons(sim, +1, 1000.0);
  ASSERT_GE(left.size(), 4u);
  const double a = -left.back().w;
  ASSERT_GT(a, 0.0);
  ASSERT_LT(a, kEps * kDt);
  const FinitePulseCycle f = two_sided_cycle_finite_pulse(r, a, kUm);
  ASSERT_TRUE(f.exists) << f.why_not;
  const double T_sim = left.back().t - left[left.size() - 2].t;
  EXPECT_NEAR(T_sim, f.period_s, 1e-9 * f.period_s);
  EXPECT_NEAR(left.back().w, left[left.size() - 2].w, 1e-12 * kEps * kDt);  // a neutral cycle: the rate repeats
}

TEST(FinitePulseCycle, RefusedWhereThePulseIsNotOneMinimumPulse) {
  // tau = 0: the pulse returns sigma to the line it fired on, so the relay holds on (no single pulse)
  const FinitePulseCycle f0 = symmetric_two_sided_cycle_finite_pulse(relay(0.0, 0.0), kUm);
  EXPECT_FALSE(f0.exists);
  EXPECT_NE(f0.why_not.find("off command"), std::string::npos) << f0.why_not;
  // hysteresis wider than the pulse's sigma gain eps tau dt = 4e-4 rad: sigma1 = 0.5 sigma2
  EXPECT_FALSE(symmetric_two_sided_cycle_finite_pulse(relay(kTau, 0.0, 0.5), kUm).exists);
  // a delay longer than the pulse
  EXPECT_FALSE(symmetric_two_sided_cycle_finite_pulse(relay(kTau, 0.03), kUm).exists);
  // the independent integration agrees that tau = 0 has no single-pulse cycle: from a coast rate
  // a < dphi'/2 the left pulse is a minimum one, the right one (incoming b > dphi'/2) lasts longer
  RelaySim sim(plant(relay(0.0, 0.0)), 0.0, -0.6e-4);
  sim.run(60.0);
  double longest = 0.0;
  for (std::size_t i = 0; i + 1 < sim.events.size(); ++i)
    if (sim.events[i].r != 0 && sim.events[i + 1].r == 0) longest = std::max(longest, sim.events[i + 1].t - sim.events[i].t);
  EXPECT_GT(longest, kDt * (1.0 + 1e-6));
  const FinitePulseCycle fa = two_sided_cycle_finite_pulse(relay(0.0, 0.0), 0.6e-4, kUm);
  EXPECT_FALSE(fa.exists);
  EXPECT_EQ(fa.why_not.rfind("at the right line", 0), 0u) << fa.why_not;
}

TEST(OneSidedCycle, MeanFuelAndPeriodMatchAnExactIntegration) {
  // M_B = 0.5 N m against the onset threshold 1/4 J dw^2/phi0 = 0.01 N m (J = 1000)
  const double J = 1000.0, M = kEps * J, MB = 0.5, dw = kEps * kDt;
  const OneSidedCycle c = one_sided_cycle(J, M, MB, dw, kPhi2, 0.5 * dw, kUm);
  ASSERT_TRUE(c.exists) << c.why_not;
  EXPECT_EQ(c.line_side, +1);
  const FinitePulseRelay r = relay(kTau, 0.0);
  RelaySim sim(plant(r, MB / J), 0.0, 0.0);
  sim.run(200.0);
  auto right = ons(sim, -1, 100.0);
  ASSERT_GE(right.size(), 3u);
  EXPECT_TRUE(ons(sim, +1, 100.0).empty()) << "the left jets fire: not a one-sided cycle";
  const double t0 = right.back().t;
  sim.run(t0 + 2000.0 * c.period_s);
  right = ons(sim, -1, t0 - 1e-9);
  // window between two right switch-ons at the same rate (the cycle has settled: checked): the
  // rate balance over it, eps t_on = eps_B T_w, is exact, whatever the pulse shape, so the measured
  // mean fuel U_m eps t_on/T_w, the duty t_on/T_w and the period per two pulses must equal the
  // impulsive closed forms U_m eps_B, M_B/M and 2 dphi'/eps_B to rounding: tolerance 1e-9
  const double T_w = right.back().t - right.front().t;
  ASSERT_GT(right.size(), 1000u);
  // the on-time in the window from the commands (the delay shifts both edges alike)
  double on = 0.0, t_on = -1.0;
  for (const auto& e : sim.events) {
    if (e.t < right.front().t - 1e-9 || e.t >= right.back().t) continue;
    if (e.r != 0) t_on = e.t;
    else if (t_on >= 0.0) on += e.t - t_on, t_on = -1.0;
  }
  EXPECT_NEAR(right.back().w, right.front().w, 1e-12 * dw);
  EXPECT_NEAR(kUm * kEps * on / T_w, c.mean_fuel_rate_kg_s, 1e-9 * c.mean_fuel_rate_kg_s);
  EXPECT_NEAR(c.mean_fuel_rate_kg_s, kUm * MB / J, 1e-15);
  const double T2 = T_w / (0.5 * static_cast<double>(right.size() - 1));
  EXPECT_NEAR(T2, c.period_s, 1e-9 * c.period_s);
  EXPECT_NEAR(on / T_w, c.duty, 1e-9 * c.duty);
}

}  // namespace

namespace {

TEST(OneSidedFinitePulse, SettledCycleMatchesAnExactIntegration) {
  // eps = 0.01, dt = 0.02 (dphi' = 2e-4), phi2 = 1e-3; eps_B = +-5e-4 (M_B = 0.5 N m for J = 1000)
  struct Case {
    double tau, h, eB, h1 = -1.0;
  };
  for (const Case k : {Case{2.0, 0.0, 5e-4}, Case{2.0, 0.004, 5e-4}, Case{1.0, 0.01, -5e-4}, Case{0.2, 0.0, 2e-4},
                       Case{2.0, 0.006, 5e-4, 0.002}}) {
    SCOPED_TRACE(testing::Message() << "tau " << k.tau << " h " << k.h << " eps_B " << k.eB << " h1 " << k.h1);
    const FinitePulseRelay r = relay(k.tau, k.h, 1.0, k.h1);
    const FinitePulseOneSidedCycle c = one_sided_cycle_finite_pulse(r, k.eB, kUm);
    ASSERT_TRUE(c.exists) << c.why_not;
    ASSERT_TRUE(c.attracting) << c.multiplier;
    // by hand: r = (eps - |eps_B|) p/2 - |eps_B| h0, p = dt + h1 - h0
    const double p = kDt + (k.h1 >= 0.0 ? k.h1 : k.h) - k.h;
    EXPECT_NEAR(c.switch_on_rate_rad_s, 0.5 * (kEps - std::abs(k.eB)) * p - std::abs(k.eB) * k.h, 1e-18);
    RelaySim sim(plant(r, k.eB), 0.0, 0.0);
    sim.run(400.0);
    const int r_on = k.eB > 0 ? -1 : +1;
    const double t0 = ons(sim, r_on, 0.0).back().t;
    sim.reset_stats();
    sim.run(t0 + 50.0 * c.elementary_period_s + 1e-6);
    const auto on = ons(sim, r_on, t0 - 1e-9);
    ASSERT_GE(on.size(), 50u);
    EXPECT_TRUE(ons(sim, -r_on, 200.0).empty()) << "the other line fires";
    // settled: each switch-on at the predicted point and rate (|mu|^n of the start has died out)
    EXPECT_NEAR(on.back().phi, c.phi_on_rad, 1e-12 * kPhi2);
    EXPECT_NEAR(std::abs(on.back().w), c.switch_on_rate_rad_s, 1e-12 * kEps * kDt);
    const double Te = (on.back().t - on.front().t) / static_cast<double>(on.size() - 1);
    EXPECT_NEAR(Te, c.elementary_period_s, 1e-9 * c.elementary_period_s);
    const double outer = k.eB > 0 ? sim.phi_max : sim.phi_min, inner = k.eB > 0 ? sim.phi_min : sim.phi_max;
    EXPECT_NEAR(outer, c.phi_outer_rad, 1e-12 * kPhi2);
    EXPECT_NEAR(inner, c.phi_inner_rad, 1e-12 * kPhi2);
  }
}

TEST(OneSidedFinitePulse, MultiplierAgainstTheIntegrationAndTheExactOnset) {
  // the return map's multiplier: perturb the switch-on rate by d and compare the next one's
  // deviation (mu d, to O(d^2)). For tau < dt/2 (h = 0) |mu| > 1: near the book's neutral
  // involution (tau = 0, mu = -1 in the impulsive limit) the finite pulse tips it to repelling
  const FinitePulseRelay r = relay(kTau, 0.0);
  const double eB = 5e-4;
  const FinitePulseOneSidedCycle c = one_sided_cycle_finite_pulse(r, eB, kUm);
  ASSERT_TRUE(c.exists) << c.why_not;
  const double d = 1e-8;
  // start just before the right line at rate r + d, on the coast parabola under +eB
  const double w0 = c.switch_on_rate_rad_s + d, dt_back = 1.0;
  const double w_start = w0 - eB * dt_back;
  const double phi_on = kPhi2 - kTau * w0;  // the line point at rate w0
  const double phi_start = phi_on - (w_start * dt_back + 0.5 * eB * dt_back * dt_back);
  RelaySim sim(plant(r, eB), phi_start, w_start);
  sim.run(dt_back + 1.5 * c.elementary_period_s);
  const auto on = ons(sim, -1, 0.0);
  ASSERT_GE(on.size(), 2u);
  EXPECT_NEAR(on[0].w - c.switch_on_rate_rad_s, d, 1e-3 * d);
  EXPECT_NEAR((on[1].w - c.switch_on_rate_rad_s) / d, c.multiplier, 1e-3);  // O(d/r) = 1e-4
  EXPECT_NEAR(c.multiplier, (eB * (kTau - kDt) - 0.5 * (kEps - eB) * kDt) / (c.switch_on_rate_rad_s + eB * kTau), 1e-15);
  const FinitePulseOneSidedCycle c0 = one_sided_cycle_finite_pulse({{1.0, 0.005, kPhi2, kPhi2}, kEps, kDt, 0.0, std::nullopt}, eB, kUm);
  ASSERT_TRUE(c0.exists) << c0.why_not;
  EXPECT_FALSE(c0.attracting);
  EXPECT_LT(c0.multiplier, -1.0);
  // the symmetric cycle needs only its own coast, (dphi'/2)^2/(2 eps_B) roughly, inside the dead
  // zone: it exists at eps_B = 5e-6, below the book's onset 1/4 dphi'^2/phi0 = 1e-5 rad/s^2 (which is
  // for leaving a two-sided cycle whose rate may reach dphi'); at 1e-6 the coast reaches the other line
  EXPECT_TRUE(one_sided_cycle_finite_pulse(r, 5e-6, kUm).exists);
  const FinitePulseOneSidedCycle weak = one_sided_cycle_finite_pulse(r, 1e-6, kUm);
  EXPECT_FALSE(weak.exists);
  EXPECT_NE(weak.why_not.find("opposite on-line"), std::string::npos) << weak.why_not;
  EXPECT_THROW(one_sided_cycle_finite_pulse(r, 0.0, kUm), std::invalid_argument);
  EXPECT_THROW(one_sided_cycle_finite_pulse(r, 0.02, kUm), std::invalid_argument);  // |eps_B| > eps
}

}  // namespace

namespace {

TEST(OneSidedFinitePulse, BelowTheBooksOnsetItCoexistsWithTwoSidedMotion) {
  // Example 3.1's axis (eps = 1e-4, dt = 1 s, phi0 = 1e-3, tau = 5 s) under M_B = 0.1 N m
  // (eps_B = 1e-6), below the book's onset 0.25 N m: the one-pulse one-sided cycle exists and
  // attracts, and a run from rest settles on it; a run started on the symmetric two-sided cycle
  // keeps firing both lines. The book's criterion is about the latter.
  const FinitePulseRelay r{{1.0, 5.0, 1e-3, 1e-3}, 1e-4, 1.0, 0.0, std::nullopt};
  const double eB = 1e-6;
  const FinitePulseOneSidedCycle c = one_sided_cycle_finite_pulse(r, eB, 1.0);
  ASSERT_TRUE(c.exists) << c.why_not;
  EXPECT_TRUE(c.attracting);
  EXPECT_FALSE(one_sided_cycle(1e5, 10.0, 0.1, 1e-4, 1e-3, 5e-5, 1.0).exists);
  auto count = [&](double w0, int side) {
    RelaySim s(plant(r, eB), 0.0, w0);
    s.run(20000.0);
    return ons(s, side, 10000.0).size();
  };
  EXPECT_EQ(count(0.0, +1), 0u);             // from rest: the left jets never fire after 10^4 s
  EXPECT_NEAR(count(0.0, -1), 100.0, 1.0);   // the right ones once per dphi'/eps_B = 100 s
  EXPECT_GT(count(-5e-5, +1), 50u);          // from the two-sided cycle: both lines
}

}  // namespace
