// The paper's spatial cases, run end to end through the scenario files (paper §7; digest §7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kosmodyn/scenario/tether_spatial_scenario.hpp"

using namespace kosmodyn;

namespace {

// Tracks alpha_c1, alpha_1 and the hub-tether rate difference over time windows, the
// invariant "a slack tether is not stretched", the satellites' roll rates and the formation spin.
class Windows final : public sim::Observer {
 public:
  explicit Windows(const sim::SpatialFormationSystem& s) : sys_(s) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    const auto ts = sys_.tether_state(x, 0);
    if (reason == sim::OutputReason::Final) final_rate_and_lever(x);
    if (t >= 1000 && t < 1700) a_c_mid = std::max(a_c_mid, ts.alpha_hub);
    if (t >= 1800) a_c_late = std::max(a_c_late, ts.alpha_hub);
    if (t < 600) a_sat_early = std::max(a_sat_early, ts.alpha_sat);
    if (t >= 2400) a_sat_late = std::max(a_sat_late, ts.alpha_sat);
    const auto& L = sys_.layout();
    const std::size_t n = L.sat.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (!sys_.modes().taut[k]) {
        const auto tk = sys_.tether_state(x, k);
        worst_slack_stretch = std::max(worst_slack_stretch, tk.d - tk.L);
      }
      if (L.sat[k].w != models::SpatialLayout::npos) {
        const double wx = x[static_cast<Eigen::Index>(L.sat[k].w)];
        if (roll0.size() < n) roll0.push_back(wx);
        else if (t <= 1000) roll_drift = std::max(roll_drift, std::abs(wx - roll0[k]));
      }
    }
    if (std::abs(t - 200.0) < 1e-9)
      spin_t1 = models::formation_spin_rate_I(sys_.model(), L, x.data()).dot(sys_.model().spin_axis_I);
    // Hub libration (k_theta = 0): upward crossings of theta_dot - theta_t_dot through its mean
    // (the mean is < 3e-3 of the amplitude: taken as 0) and its amplitude in two late windows.
    sim::Vector y(static_cast<Eigen::Index>(sys_.signals().size()));
    sys_.outputs(t, x, y);
    const double dw = y[3] - y[4];  // hub.spin_rate - tethers.spin_rate
    if (t >= 1800) {
      if (dw_prev < 0 && dw >= 0) up_crossings.push_back(t);
      if (t < 2100) amp_a = std::max(amp_a, std::abs(dw));
      if (t >= 2300) amp_b = std::max(amp_b, std::abs(dw));
    }
    dw_prev = dw;
  }
  double a_c_mid = 0, a_c_late = 0, a_sat_early = 0, a_sat_late = 0;
  double worst_slack_stretch = 0, roll_drift = 0, spin_t1 = 0;
  std::vector<double> roll0, up_crossings;
  double dw_prev = 0, amp_a = 0, amp_b = 0;
  // At the end: the formation's rate from its angular momentum and inertia about the system CM,
  // w = H . h / I_h (hub, satellites and their spins, h = H / |H|), the hub's inertia about h,
  // and sum_k m r_ck (l_k + r_ck) from the tethers' geometry (l_k = d_k + r_k, r_ck = |hub attachment|).
  double w_H = 0, J_hub_h = 0, lever = 0;

 private:
  void final_rate_and_lever(const sim::Vector& x) {
    const auto& m = sys_.model();
    const auto& L = sys_.layout();
    const Eigen::Vector3d H = models::angular_momentum_cm_I(m, L, x.data());
    const Eigen::Vector3d h = H.normalized();
    auto dcm = [&](std::size_t off) { return models::load_attitude(x.data() + off); };
    const Eigen::Vector3d h_hub = dcm(L.hub.q) * h;
    J_hub_h = h_hub.dot(m.hub.J_B * h_hub);
    double I = J_hub_h, M = m.hub.mass_kg;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < L.sat.size(); ++k) {
      M += m.satellites[k].mass_kg;
      p += m.satellites[k].mass_kg * x.segment<3>(static_cast<Eigen::Index>(L.sat[k].r));
    }
    const Eigen::Vector3d rho_cm = p / M;
    I += m.hub.mass_kg * (rho_cm - rho_cm.dot(h) * h).squaredNorm();
    for (std::size_t k = 0; k < L.sat.size(); ++k) {
      const auto& s = m.satellites[k];
      const Eigen::Vector3d rho = x.segment<3>(static_cast<Eigen::Index>(L.sat[k].r)) - rho_cm;
      I += s.mass_kg * (rho - rho.dot(h) * h).squaredNorm();
      if (s.rigid) {
        const Eigen::Vector3d hk = dcm(L.sat[k].q) * h;
        I += hk.dot(s.J_B * hk);
      }
      const double r_ck = s.hub_attach_B.norm();  // the attachment's distance from the hub CM
      lever += s.mass_kg * r_ck * (sys_.tether_state(x, k).d + s.attach_B.norm() + r_ck);
    }
    w_H = H.dot(h) / I;
  }
  const sim::SpatialFormationSystem& sys_;
};

struct CaseRun {
  nlohmann::json row;
  double a_c_mid, a_c_late, a_sat_early, a_sat_late;
  double worst_slack_stretch, roll_drift, spin_t1;
  std::vector<double> roll0, up_crossings;
  double amp_a, amp_b;
  double w_H, J_hub_h, lever;
};

CaseRun run_case(const std::string& file, double output_interval_s = 0.0, double t_final_s = 0.0) {
  auto c = scenario::load_tether_spatial_campaign(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/paper/" + file);
  if (output_interval_s > 0.0) c.common.run.output_interval_s = output_interval_s;
  if (t_final_s > 0.0) c.common.run.t_final_s = t_final_s;
  auto p = scenario::prepare_tether_spatial_run(c, 0);
  Windows w(p.job->formation());
  CaseRun r;
  r.row = scenario::run_prepared(p, {&w});
  r.a_c_mid = w.a_c_mid;
  r.a_c_late = w.a_c_late;
  r.a_sat_early = w.a_sat_early;
  r.a_sat_late = w.a_sat_late;
  r.worst_slack_stretch = w.worst_slack_stretch;
  r.roll_drift = w.roll_drift;
  r.spin_t1 = w.spin_t1;
  r.roll0 = w.roll0;
  r.up_crossings = w.up_crossings;
  r.amp_a = w.amp_a;
  r.amp_b = w.amp_b;
  r.w_H = w.w_H;
  r.J_hub_h = w.J_hub_h;
  r.lever = w.lever;
  return r;
}

double metric(const CaseRun& r, const char* k) { return r.row["metrics"][k].get<double>(); }

}  // namespace

TEST(SpatialCases, NominalWithoutGravityTracksTheProgramAndStaysSymmetric) {
  // Reference: the nominal program (the planar model run of part 1). Without gravity nothing
  // breaks the 3-fold symmetry, so the triangle stays exact to round-off.
  const auto r = run_case("spatial_nominal_free.yaml");
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  // The feed-forward law (16) leaves a quasi-static lag K_l (L - l) = m_in l'' (+ the elastic
  // tension excess, 1e-5 N): at most m_in max|l''| / K_l = 0.2 * 0.049 / 0.2 = 0.049 m (l'' =
  // F cos(phi)/m - k_v l'/m at t = 0, the largest of the program). Measured 0.027 m.
  EXPECT_LT(metric(r, "max_tracking_error_m"), 0.05);
  EXPECT_LT(metric(r, "final_length_error_m"), 0.01);
  EXPECT_LT(metric(r, "max_symmetry_error_rad"), 1e-9);
  // An elastic tether under the planar (inextensible) program: at t_end the tension m (l+r) w^2
  // = 186 N stretches each tether by T L / C = 26 m, so the inertia is larger by
  // ((l+r) / (l+r+26))^2 = 1 / 0.9495; the thrust lever arm grows with the stretch too, on
  // average by ~9 m (the stretch grows like w^2, w rising linearly in arc 3: mean w^2 = w_end^2/3),
  // which raises H by 1.009. Expected w_final / omega_end = 0.9495 * 1.009 = 0.958.
  EXPECT_NEAR(metric(r, "final_spin_rate_radps") / 0.1, 0.958, 0.003);
  EXPECT_EQ(metric(r, "slack_events"), 0.0);
  EXPECT_LE(r.worst_slack_stretch, 1e-6);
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
  // is lost and the formation fails. How, in this model: each spherical satellite keeps the roll
  // rate about its tether axis e_x that the tilted omega_0 gave it, w_x = omega_0 . e_x(0) =
  // -0.05, +0.0683, -0.0183 1/s (Euler's equation with J = 0.32 I and no torque about e_x: the
  // tether acts at r_k on e_x, the thrust through the CM). The thrust, fixed in body axes at phi
  // to e_x, turns about the tether with it, so its tangential part averages out over arc 1 and
  // the spin-up is lost; the centrifugal tension goes with it, the tethers go slack after t2,
  // the satellites tumble and a tether lies down on the hub (docs/tether_spatial.md).
  const auto r = run_case("fig6_no_damping.yaml");
  EXPECT_FALSE(r.row["success"].get<bool>());
  EXPECT_NE(r.row["reason"].get<std::string>().find("touches the hub"), std::string::npos) << r.row.dump();
  ASSERT_EQ(r.roll0.size(), 3u);
  EXPECT_NEAR(r.roll0[0], -0.05, 1e-12);
  EXPECT_NEAR(r.roll0[1], 0.025 + 0.05 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(r.roll0[2], 0.025 - 0.05 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_LT(r.roll_drift, 1e-9);  // conserved to the integration error up to t = 1000 s
  // Spin at t1 = 200 s: fig6 (damped) reaches 0.0111 1/s; with the thrust turning about the
  // tethers (periods 126, 92 and 343 s against a 200 s arc) well under half of that is left.
  EXPECT_GT(r.spin_t1, 0.0);
  EXPECT_LT(r.spin_t1, 0.5 * 0.0111);
  EXPECT_GT(metric(r, "max_alpha_sat_rad"), 1.0);  // attitude lost
  EXPECT_GT(metric(r, "t_end_s"), 600.0);           // after the reels are held at t2
  // A slack tether is never stretched (before the mode fix tether 2 was "slack" from 567 s with
  // d - L growing to 16 km), and slack_events counts transitions (was 253579: every event,
  // mostly re-orthonormalisations, while a tether was slack).
  EXPECT_LE(r.worst_slack_stretch, 1e-6);
  EXPECT_GT(metric(r, "slack_events"), 0.0);
  EXPECT_LT(metric(r, "slack_events"), 200.0);
  // ... and a taut tether never pushes: a slack crossing found late (inside a step with another
  // tether's crossing) read -1.1 mN here before the fix of issue 18 (SpatialSlackCrossings.*).
  EXPECT_GE(metric(r, "min_tension_after_lock_N"), -1e-6);
}

TEST(SpatialCases, KThetaZeroFormsWithABoundedHubLibration) {
  // paper §7 reports the spatial case with k_theta = 0 unstable; this model forms
  // (docs/tether_spatial.md, "k_theta = 0"). Without M_theta the hub is a centrifugal pendulum
  // on the tether tensions, digest §11: Omega = w sqrt(3 m r (l + r) / J), here
  // w sqrt(sum_k m r_ck (l_k + r_ck) / J) for the offset CM (r_ck = 1.8, 2.11, 2.11 m). Every input is taken
  // from the final state's geometry and momentum, not from the run's verdict: w = H . h / I_h
  // from the angular momentum about the system CM and the inertia about its axis, J the hub's
  // inertia about that axis (J_zc = 352 kg m^2 in the Fig. 6 data), l + r = d + r_k + r.
  // The pendulum is undamped: its amplitude must neither grow nor decay.
  const auto r = run_case("spatial_ktheta0.yaml", 0.05);
  EXPECT_TRUE(r.row["success"].get<bool>()) << r.row.dump();
  EXPECT_LT(metric(r, "max_alpha_surface_rad"), 1.0);  // far from contact (90 deg), at any length
  ASSERT_GT(r.up_crossings.size(), 100u);
  const double period = (r.up_crossings.back() - r.up_crossings.front()) / static_cast<double>(r.up_crossings.size() - 1);
  EXPECT_NEAR(r.J_hub_h, 352.0, 1.0);  // the hub's z axis stays within a few deg of the angular momentum
  const double Omega = r.w_H * std::sqrt(r.lever / r.J_hub_h);
  RecordProperty("period_s", std::to_string(period));
  RecordProperty("pendulum_period_s", std::to_string(2.0 * math::kPi / Omega));
  // 1 %: the formula is the planar, inextensible small-swing limit (swing 0.066 rad: +3e-4); the
  // hub nutates (|w_x|, |w_y| up to 0.13 1/s against Omega = 1.8 1/s: (0.13/1.8)^2 = 0.5 %).
  // Measured 3.504 s against 3.508 s. (Until issue 18 this test took w from the orbit-normal
  // spin, 0.0925 1/s, J = 320 and a hard-coded d = 1027 m: two 3-5 % errors that cancelled.)
  EXPECT_NEAR(period, 2.0 * math::kPi / Omega, 0.01 * 2.0 * math::kPi / Omega);
  EXPECT_GT(r.amp_a, 0.01);
  EXPECT_NEAR(r.amp_b / r.amp_a, 1.0, 0.05);
  EXPECT_LE(r.worst_slack_stretch, 1e-6);
}

TEST(SpatialCases, LiteralBrakeLawPreloadedDoesNotTrack) {
  // Law (16) as printed (no nominal tension fed forward) from the preloaded start (0.42 N, the
  // reel far from its equilibrium): the free reel outruns the satellite, stick-slips, the tethers
  // go slack and the deployment does not follow the program. From the reel's equilibrium (the
  // default) the same law forms: TetherInitialState.LiteralLawFormsFromEquilibriumAndStickSlipsWhenPreloaded.
  const auto r = run_case("spatial_literal_preloaded.yaml", 0.0, 650.0);  // to just after t2: 0.2 s, not 0.7 s
  EXPECT_FALSE(r.row["success"].get<bool>());
  EXPECT_GT(metric(r, "slack_events"), 10.0);
  EXPECT_GT(metric(r, "max_tracking_error_m"), 10.0);
  EXPECT_LE(r.worst_slack_stretch, 1e-6);  // a slack tether is never stretched
}
