// issue 18 §1 and §3: the tethers' initial state (deployer.initial_state), the literal law (16)
// run from each, the reels' lock at t2 and the tension minimum after it, the spin about the
// formation's angular momentum (docs/tether_spatial.md).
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

// Table 1 (paper; digest §3) and Table 2.
constexpr double kM = 20, kR = 2, kF = 2, kCosPhi = 0.5, kSinPhi = 0.86602540378443865, kW0 = 0.1, kVr = 0.1;
constexpr double kL0 = 0.01, kMin = 0.2, kKv = 0.202, kC = 7070, kJ = 320;

// Records L - l at t1 and t2 (tether 1), the reel and tether events before 30 s, and the state at t2-.
class Probe final : public sim::Observer {
 public:
  explicit Probe(const sim::SpatialFormationSystem& s) : sys_(s) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    const auto ts = sys_.tether_state(x, 0);
    const double l = sys_.program().at(t).l_m;
    if (std::abs(t - 200.0) < 1e-9) lag_t1 = ts.L - l;
    if (std::abs(t - 600.0) < 1e-9 && !at_t2) {  // the first sample at t2: before the lock's event
      lag_t2 = ts.L - l;
      at_t2 = true;
      T_t2 = ts.tension;
      L_t2 = ts.L;
      d_t2 = ts.d;
      d_dot_t2 = ts.d_dot;
      L_dot_t2 = ts.L_dot;
      w_t2 = models::formation_spin_rate_I(sys_.model(), sys_.layout(), x.data()).dot(sys_.model().spin_axis_I);
    }
    // Reel events: a reel mode (paying / stopped / held) that changed since the last sample.
    const auto& reel = sys_.modes().reel;
    if (reason == sim::OutputReason::EventAfter && t < 30.0 && reel_last.size() == reel.size())
      for (std::size_t k = 0; k < reel.size(); ++k) events_before_30 += reel[k] != reel_last[k];
    reel_last = reel;
    if (t > 600.0 && t < 640.0 && ts.tension < T_min) {
      T_min = ts.tension;
      t_min = t - 600.0;
    }
  }
  double lag_t1 = NAN, lag_t2 = NAN, T_t2 = NAN, L_t2 = NAN, d_t2 = NAN, d_dot_t2 = NAN, L_dot_t2 = NAN, w_t2 = NAN;
  double T_min = 1e9, t_min = NAN;
  long events_before_30 = 0;
  bool at_t2 = false;
  std::vector<models::ReelMode> reel_last;

 private:
  const sim::SpatialFormationSystem& sys_;
};

struct CaseRun {
  nlohmann::json row;
  Probe probe;
};

CaseRun run(scenario::TetherSpatialCampaign c, const std::string& start, double t_final_s = 0, double output_s = 0,
            double lock_time_s = 0) {
  c.spec.deployer.initial_state = start;
  c.spec.deployer.lock_time_s = lock_time_s;
  if (t_final_s > 0) c.common.run.t_final_s = t_final_s;
  if (output_s > 0) c.common.run.output_interval_s = output_s;
  auto p = scenario::prepare_tether_spatial_run(c, 0);
  CaseRun r{{}, Probe(p.job->formation())};
  r.row = scenario::run_prepared(p, {&r.probe});
  return r;
}

double metric(const CaseRun& r, const char* k) { return r.row["metrics"][k].get<double>(); }

// The initial state of a compiled case: tension of tether 1 and the residual d'' - L''.
struct Start {
  double T0, L, d, L_dot, d_dot, residual;
};
Start start_of(scenario::TetherSpatialSpec spec, const std::string& start, const std::string& law) {
  spec.deployer.initial_state = start;
  spec.deployer.law = law;
  const auto c = scenario::compile_tether_spatial(spec);
  sim::SpatialFormationSystem sys(c.model, c.program, c.deployers);
  const sim::Vector x = sys.initial_state(c.ic);
  const auto ts = sys.tether_state(x, 0);
  const auto [dd, LL] = sys.stretch_accelerations(0.0, x, 0);
  return {ts.tension, ts.L, ts.d, ts.L_dot, ts.d_dot, dd - LL};
}

// The 1-DOF oscillator after the lock (no gravity, symmetric): a satellite of mass m on a spring
// C / L(t), driven by the thrust's radial part F cos(phi) and the centrifugal force m w^2 (d + r),
// w rising at the arc-3 rate 3 F sin(phi) (l + r) / (J + 3 m (l + r)^2) (digest §11); the reel
// speed L' = v2 (1 - t / tau) until it reaches 0 (tau = 0: at once). RK4 from the state at t2.
struct OscillatorMin {
  double T, t;
};
OscillatorMin oscillator_min(const Probe& p, double tau) {
  double L = p.L_t2, d = p.d_t2, v = p.d_dot_t2, t = 0.0;
  const double alpha = 3 * kF * kSinPhi * (L + kR) / (kJ + 3 * kM * (L + kR) * (L + kR));
  auto reel = [&](double tt) { return tau > 0 && tt < tau ? p.L_dot_t2 * (1 - tt / tau) : 0.0; };
  auto acc = [&](double tt, double dd, double LL) {
    const double w = p.w_t2 + alpha * tt;
    return (kF * kCosPhi + kM * w * w * (dd + kR) - kC * (dd - LL) / LL) / kM;
  };
  OscillatorMin best{kC * (d - L) / L, 0.0};
  const double h = 1e-3;
  while (t < 20.0) {
    const double k1d = v, k1v = acc(t, d, L), k1L = reel(t);
    const double k2d = v + h / 2 * k1v, k2v = acc(t + h / 2, d + h / 2 * k1d, L + h / 2 * k1L), k2L = reel(t + h / 2);
    const double k3d = v + h / 2 * k2v, k3v = acc(t + h / 2, d + h / 2 * k2d, L + h / 2 * k2L), k3L = k2L;
    const double k4d = v + h * k3v, k4v = acc(t + h, d + h * k3d, L + h * k3L), k4L = reel(t + h);
    d += h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    L += h / 6 * (k1L + 2 * k2L + 2 * k3L + k4L);
    t += h;
    const double T = kC * (d - L) / L;
    if (T < best.T) best = {T, t};
  }
  return best;
}

}  // namespace

TEST(TetherInitialState, EachStartIsItsClosedForm) {
  // No gravity, no disturbance: at t = 0 each tether is radial at d = l0 from its attachment on
  // the hub, which spins at omega0; the satellite moves out at V_r. Its opening acceleration
  // under a tension T is d'' = F cos(phi)/m + omega0^2 (r + l0) - T/m (the symmetric tensions
  // neither move the hub nor turn it). The reel (15): m_in L'' = T - U.
  const auto spec = load("spatial_nominal_free.yaml").spec;
  const double a0 = kF * kCosPhi / kM + kW0 * kW0 * (kR + kL0);
  // preloaded: the program's F_c(0) of (10), m (l0 + r)(2 omega0)^2 / 4 + k_v V_r = 0.4222 N.
  const double Fc0 = kM * (kL0 + kR) * 4 * kW0 * kW0 / 4 + kKv * kVr;
  const Start pre = start_of(spec, "preloaded", "literal");
  EXPECT_NEAR(pre.T0, Fc0, 1e-12);
  EXPECT_NEAR(pre.L, pre.d / (1 + Fc0 / kC), 1e-15);
  EXPECT_NEAR(pre.L_dot, kVr, 1e-15);
  // Literal law: U(0) = K_l (L - l0) + K_v (L' - l0') ~ 0 (L - l0 = -l0 T/C), so the stretch is
  // steady (L'' = d'') at T = m_in a0 / (1 + m_in / m) = 0.013881 N ("about 0.014 N", issue 18).
  const Start eq = start_of(spec, "reel_equilibrium", "literal");
  EXPECT_NEAR(eq.T0, kMin * a0 / (1 + kMin / kM), 1e-8);
  EXPECT_NEAR(eq.T0, 0.013881, 1e-6);
  EXPECT_LT(std::abs(eq.residual), 1e-8);  // m/s^2; the finite difference of d' is good to ~1e-10
  EXPECT_NEAR(eq.L_dot, eq.d_dot, 1e-15);
  // Feed-forward: U(0) = F_c(0), so T = (F_c(0) + m_in a0) / (1 + m_in / m) = 0.43190 N.
  const Start ff = start_of(spec, "reel_equilibrium", "feedforward");
  // 1e-6 N: the closed form drops the O(T / C) = 6e-5 relative geometry of the stretch (up to
  // 3e-5 N here); measured 1.2e-7 N.
  EXPECT_NEAR(ff.T0, (Fc0 + kMin * a0) / (1 + kMin / kM), 1e-6);
  EXPECT_LT(std::abs(ff.residual), 1e-8);
  // The paper's reading: L(0) = l(0) = l0 = d(0), L'(0) = l'(0) = V_r: unstretched.
  const Start pa = start_of(spec, "paper", "literal");
  EXPECT_EQ(pa.T0, 0.0);
  EXPECT_EQ(pa.L, pa.d);
  EXPECT_NEAR(pa.L_dot, kVr, 1e-15);
  // The residual d'' - L'' of the preloaded start: the reel runs 2.06 m/s^2 ahead (the stick-slip).
  EXPECT_NEAR(pre.residual, (a0 - Fc0 / kM) - (Fc0 - 0.0) / kMin, 1e-6);
}

TEST(TetherInitialState, LiteralLawFormsFromEquilibriumAndStickSlipsWhenPreloaded) {
  // issue 18 §1: an independent implementation ran (16) as printed from a tether in equilibrium
  // with its reel and found the formation forming, the length ahead of the program by about
  // T / K_l: "about 11 m at t1, 1.4-2.2 m at t2"; preloaded to 0.42 N with the reel at rest it
  // found the stick-slip: thousands of reel events in the first 30 s.
  const auto c = load("spatial_literal_law.yaml");
  const CaseRun eq = run(c, "reel_equilibrium");
  EXPECT_TRUE(eq.row["success"].get<bool>()) << eq.row.dump();
  EXPECT_NEAR(eq.probe.lag_t1, 11.0, 1.0);
  EXPECT_GT(eq.probe.lag_t2, 1.3);
  EXPECT_LT(eq.probe.lag_t2, 2.3);
  EXPECT_EQ(eq.probe.events_before_30, 0);
  EXPECT_EQ(metric(eq, "slack_events"), 0.0);
  // Quasi-static law (16) at t2-, where L' - l' and L'' are small: L - l = (T - K_v (L' - l')) / K_l
  // ~ T / K_l to the K_v term; T(t2) = 0.33 N / 0.2 N/m = 1.6 m.
  EXPECT_NEAR(eq.probe.lag_t2, eq.probe.T_t2 / 0.2, 0.3);
  // The paper's unstretched start converges to the same motion: the 0.014 N difference is a
  // reel-tether oscillation damped by K_v / (2 m_in) = 19.5 1/s, gone long before t1.
  const CaseRun pa = run(c, "paper", 200.0);
  EXPECT_NEAR(pa.probe.lag_t1, eq.probe.lag_t1, 1e-6);
  EXPECT_EQ(pa.probe.events_before_30, 0);
  // Preloaded (the behaviour before issue 18): stick-slip from the start.
  const CaseRun pre = run(c, "preloaded", 30.0);
  EXPECT_GT(pre.probe.events_before_30, 1000);
  EXPECT_LT(pre.probe.events_before_30, 100000);
}

TEST(TetherLock, TensionMinimumAfterTheLockIsTheOneDegreeOfFreedomOscillator) {
  // No gravity, symmetric: after the reels lock at t2 (L fixed) each satellite is a mass m on a
  // spring C / L, driven by the thrust's radial part F cos(phi) (on again at t2) and the
  // centrifugal force m w^2 (L + r + s), with w rising at the arc-3 rate 3 F sin(phi) (l + r) /
  // (J + 3 m (l + r)^2) (digest §11). Integrated here by RK4 from the state at t2-; the stretch
  // rate s' = d'(t2) because the reel stops and the satellite does not (the arrest is the
  // reel's, 0.2 kg: the tether then stops the satellite over a quarter period, 2.6 s).
  const auto c = load("spatial_nominal_free.yaml");
  const CaseRun r = run(c, "reel_equilibrium", 640.0, 0.02);
  ASSERT_TRUE(r.probe.at_t2);
  const OscillatorMin osc = oscillator_min(r.probe, 0.0);
  const double T_min = osc.T, t_min = osc.t;
  RecordProperty("T_min_model_N", std::to_string(metric(r, "min_tension_after_lock_N")));
  RecordProperty("T_min_oscillator_N", std::to_string(T_min));
  // 0.1034 N at 9.29 s after the lock. Tolerance 1 mN: the oscillator takes w linear in time;
  // the satellite's 0.3 m excursion changes w by 2 ds / l = 6e-4 relative, i.e. the
  // centrifugal 0.43 N by 5e-4 N.
  EXPECT_NEAR(T_min, 0.1034, 2e-4);
  EXPECT_NEAR(r.probe.T_min, T_min, 1e-3);
  EXPECT_NEAR(r.probe.t_min, t_min, 0.05);
  // The summary's metric on this 0.02 s grid (parabolic vertex between samples).
  EXPECT_NEAR(metric(r, "min_tension_after_lock_N"), T_min, 1e-3);
  EXPECT_NEAR(metric(r, "min_tension_after_lock_dt_s"), t_min, 0.05);
  // On the default 1 s grid the vertex of the parabola through the three samples around the
  // smallest keeps the metric within 3 mN (the samples alone miss it by 20 mN).
  const CaseRun coarse = run(c, "reel_equilibrium", 640.0, 1.0);
  EXPECT_NEAR(metric(coarse, "min_tension_after_lock_N"), T_min, 3e-3);
}

TEST(TetherSpin, SpinAboutTheAngularMomentumIsTheRotationRateOfATiltedFormation) {
  // fig6 (rigid satellites, tilted omega0) ends with its angular momentum tilted from the orbit
  // normal; the rotation rate of the formation about it is that of the untilted cases (the
  // tilt does not change the inertia or the spin-up): 0.958 omega_end from the elastic stretch
  // (SpatialCases.NominalWithoutGravityTracksTheProgramAndStaysSymmetric), and the orbit-normal
  // component is that rate times cos(tilt) for a planar formation.
  const auto c = load("fig6.yaml");
  const CaseRun r = run(c, "reel_equilibrium");
  ASSERT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  const double w = metric(r, "final_spin_rate_radps"), wn = metric(r, "final_spin_rate_normal_radps");
  const double tilt = metric(r, "final_spin_axis_tilt_rad");
  EXPECT_NEAR(w / 0.1, 0.958, 0.003);
  EXPECT_GT(tilt, 0.1);  // 14 deg (issue 18: "about 13 deg")
  EXPECT_LT(tilt, 0.35);
  EXPECT_NEAR(wn / w, std::cos(tilt), 1e-3);
  EXPECT_GT(1.0 - wn / w, 0.02);  // the orbit-normal component understates the rotation by 3 %
}

TEST(TetherSpatialVsPlanar, FreeSymmetricCaseFollowsThePlanarProgramToTheReelInertia) {
  // Without gravity and disturbances the spatial model is the planar one with elastic tethers
  // and inertial reels. At t2 the planar program (the planar model's run: l(t2) = 1000.07797388 m,
  // theta_t'(t2-) reproduced by an independent RK4 to 4e-9 m and 1e-12 1/s,
  // PlanarIndependent.Table1ProgramMatchesAnIndependentRk4Integration) and the spatial run must
  // differ only by what the feed-forward law leaves: quasi-statically K_l (L - l) = m_in l'' +
  // (elastic tension excess m w^2 s) = 0.2 * 7.8e-4 + 20 * 1.5e-5 * 0.044 N, i.e. 0.8 mm; the
  // spin differs by the stretch's share of the inertia and of the thrust lever, 2 s / l ~ 1e-4.
  const auto c = load("spatial_nominal_free.yaml");
  const CaseRun r = run(c, "reel_equilibrium", 601.0, 1.0);
  ASSERT_TRUE(r.probe.at_t2);
  const auto& prog = *c.nominal_program;
  const double l_t2 = prog.at(600.0).l_m, w_t2 = prog.spin_rate(600.0 - 1e-9);
  RecordProperty("L_minus_l_t2_m", std::to_string(r.probe.L_t2 - l_t2));
  RecordProperty("spin_rel_t2", std::to_string(r.probe.w_t2 / w_t2 - 1.0));
  EXPECT_NEAR(l_t2, 1000.07797388, 1e-7);
  EXPECT_NEAR(r.probe.L_t2, l_t2, 5e-3);  // measured 1.6 mm
  EXPECT_NEAR(r.probe.w_t2 / w_t2, 1.0, 3e-4);  // measured 1.0e-4
}

TEST(TetherLock, AFiniteBrakeRampMatchesTheOscillatorAndCanSlackenTheTethers) {
  // deployer.lock_time: the reel's speed ramped to zero over tau instead of at once. The same
  // oscillator with the ramp (the brake imposes the reel speed; its rate loop of 1e4 N s/m
  // tracks to (T - T(t2)) / 1e4 = 0.3 mm/s). A ramp short against the 10.6 s period adds its
  // payout to the swing: tau = 0.5 s leaves 0.0105 N, tau = 2 s slackens the tethers, tau = 10 s
  // (about one period) keeps the tension above T(t2) (docs/tether_spatial.md, "A finite brake").
  const auto c = load("spatial_nominal_free.yaml");
  const CaseRun half = run(c, "reel_equilibrium", 640.0, 0.02, 0.5);
  const OscillatorMin o_half = oscillator_min(half.probe, 0.5);
  EXPECT_NEAR(o_half.T, 0.0105, 2e-4);
  // 1 mN as for the instant lock (the oscillator's linear w), plus the loop's 0.15 mm of payout (1 mN).
  EXPECT_NEAR(metric(half, "min_tension_after_lock_N"), o_half.T, 2e-3);
  EXPECT_NEAR(metric(half, "min_tension_after_lock_dt_s"), o_half.t, 0.05);
  EXPECT_EQ(metric(half, "slack_events"), 0.0);
  const CaseRun two = run(c, "reel_equilibrium", 640.0, 0.02, 2.0);
  EXPECT_LT(oscillator_min(two.probe, 2.0).T, -0.1);  // the spring would have to push: slack
  EXPECT_GE(metric(two, "slack_events"), 1.0);
  EXPECT_EQ(metric(two, "min_tension_after_lock_N"), 0.0);
  const CaseRun ten = run(c, "reel_equilibrium", 640.0, 0.02, 10.0);
  EXPECT_NEAR(oscillator_min(ten.probe, 10.0).T, ten.probe.T_t2, 1e-6);  // never below T(t2)
  EXPECT_NEAR(metric(ten, "min_tension_after_lock_N"), ten.probe.T_t2, 1e-5);
}
