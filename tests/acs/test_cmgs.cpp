// Control moment gyros in the spacecraft assembly (issue 15): the CMG as a state component (the
// gimbal angle a state, the rate latched and limited), the body's momentum and energy with it, the
// cmg_steering module, the pyramid slew past a singularity, the loader's messages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Mat3;
using math::Vec3;
using testing::load;
using testing::RowKeeper;
using testing::scenario_text;
using testing::spacecraft_head;

constexpr double kPi = 3.14159265358979323846;
const std::string kTight = "{method: dop853, rtol: 1e-13, atol: 1e-15}";

// The 54.74 deg pyramid (testing::cmg_pyramid), every member at 20 deg, steered by module s.
const std::string kSteeredPyramid = testing::cmg_pyramid(100.0, testing::indexed_command("s.rates[", "]"), testing::same_keys(", initial_angle: 20 deg"));


// Body + CMG momentum C_IB (J w + h_cmg) and T - W (kinetic energy less the motors' work) are
// invariants with no external torque, while four gimbals swing at rates that step at the ticks.
// Run twice: CMGs alone (the right-hand side's fast path), and beside a wheel with a lag and viscous
// friction driven by a torque step (the general path; its friction work is in the energy states).
TEST(CmgAssembly, BodyAndCmgMomentumAndEnergyAreConserved) {
 for (const bool with_wheel : {false, true}) {
  SCOPED_TRACE(with_wheel ? "with a wheel" : "CMGs alone");
  std::string text = spacecraft_head(kTight, 60, 0.5, "[30, 40, 50]", "[10 deg, -20 deg, 5 deg]", "[0.02, -0.01, 0.03]") +
                     "actuators:\n" + testing::cmg_pyramid(5.0, testing::indexed_command("p", ".value")) +
                     (with_wheel ? "  - {type: reaction_wheel, name: rw, axis: [1, 2, 3], inertia: 0.05, initial_speed: 20 rad/s, lag: 0.5 s, "
                                   "friction: {viscous: 1e-4}, command: q.value}\n"
                                 : "") +
                     "flight_software:\n" +
                     (with_wheel ? "  - {type: command_profile, name: q, initial: 0.01, step_time: 30, final: -0.02}\n" : "");
  // each gimbal its own staircase of rates (rad/s), inside the 12 deg/s limit
  const char* profiles[4] = {"initial: 0.1, step_time: 0, step_times: [10, 25, 40], step_values: [-0.15, 0.05, 0.2]",
                             "initial: -0.05, step_time: 0, step_times: [12, 30], step_values: [0.18, -0.1]",
                             "initial: 0.2, step_time: 0, step_times: [20, 35, 50], step_values: [0.0, -0.2, 0.07]",
                             "initial: 0.0, step_time: 0, step_times: [5, 45], step_values: [0.12, -0.17]"};
  for (int k = 0; k < 4; ++k)
    text += "  - {type: command_profile, name: p" + std::to_string(k) + ", unit: rad/s, " + profiles[k] + "}\n";
  auto r = load(text);
  ASSERT_TRUE(r.system->has_invariants());
  RowKeeper keep(*r.system);
  sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
  const auto& xs = keep.x();
  ASSERT_GT(xs.size(), 100u);
  const Vec3 H0 = r.system->attitude_momentum_I(xs.front());
  const double E0 = r.system->rotational_kinetic_energy(xs.front()) - r.system->cmg_work_J(xs.front());
  double dH = 0, dE = 0, swing = 0, work = 0;
  for (const auto& x : xs) {
    dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
    double wheel_terms = 0.0;  // less the wheel motor's work, plus what its friction dissipated
    for (std::size_t k = 0; k < r.system->model().wheels.size(); ++k) {
      const auto en = r.system->wheel_energy(x, k);
      wheel_terms += -en[1] + en[2];
    }
    dE = std::max(dE, std::abs(r.system->rotational_kinetic_energy(x) - r.system->cmg_work_J(x) + wheel_terms - E0));
    swing = std::max(swing, std::abs(r.system->cmg_angle_rad(x, 0) - r.system->model().cmgs[0].initial_angle_rad));
    work = std::max(work, std::abs(r.system->cmg_work_J(x)));
  }
  EXPECT_GT(swing, 1.0);  // the gimbals really moved (rad)
  EXPECT_GT(r.system->cmg_momentum_B(xs.back()).norm(), 1.0);
  EXPECT_GT(work, 1e-4);  // the motors did work: the invariant is T - W, not T
  EXPECT_LT(dH / H0.norm(), 1e-12) << dH;
  EXPECT_LT(dE / E0, 1e-11) << dE;
  // the same check through the HybridSystem's own invariants (orbit included)
  const double Horb = r.system->angular_momentum_I(0, xs.front()).norm();
  EXPECT_LT((r.system->angular_momentum_I(0, xs.back()) - r.system->angular_momentum_I(0, xs.front())).norm() / Horb, 1e-12);
 }
}

// One CMG at a commanded rate above its limit: the latch clips it to lambda* (12 deg/s), beta grows
// as beta0 + lambda* t, and the torque on the body is -dh/dt = -lambda* G (h x g(beta)) from the
// closed form g(beta) = cos beta g_ref + sin beta (h x g_ref); the body's acceleration is
// J^-1 (-dh/dt - w x (J w + h)).
TEST(CmgAssembly, TheTorqueOnTheBodyIsMinusDhDt) {
  auto r = load(spacecraft_head(kTight, 20, 0.5, "[300, 400, 500]", "[0, 0, 0]", "[0.01, 0.02, -0.01]") +
                "actuators:\n  - {type: cmg, name: c, preset: gyrodyne, momentum: 50 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], "
                "initial_angle: 30 deg, command: p.value}\n"
                "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0.5}\n");
  RowKeeper keep(*r.system);
  sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
  const double lam = 12.0 * kPi / 180.0, G = 50.0, b0 = 30.0 * kPi / 180.0;
  const Mat3 J = Vec3(300, 400, 500).asDiagonal();
  sim::spacecraft::SpacecraftEvaluation e;
  std::vector<sim::spacecraft::WheelEvaluation> we;
  const auto tq = keep.series("torque.cmgs_B.x"), tqy = keep.series("torque.cmgs_B.y"), tqz = keep.series("torque.cmgs_B.z");
  int checked = 0;
  for (std::size_t i = 1; i < keep.t().size(); ++i) {
    const double t = keep.t()[i];
    const sim::Vector& x = keep.x()[i];
    const double beta = r.system->cmg_angle_rad(x, 0);
    EXPECT_NEAR(beta, b0 + lam * t, 1e-10 * (1 + lam * t));
    const Vec3 g(std::cos(beta), std::sin(beta), 0.0);
    const Vec3 torque = -lam * G * Vec3::UnitZ().cross(g);
    EXPECT_NEAR((Vec3(tq[i], tqy[i], tqz[i]) - torque).norm(), 0.0, 1e-12 * G * lam);
    r.system->evaluate(t, x, e, we);
    const Vec3 w = r.system->body_rate_B(x);
    const Vec3 wdot = J.inverse() * (torque - w.cross(J * w + G * g));
    EXPECT_LT((e.w_dot_B - wdot).norm(), 1e-13 * wdot.norm() + 1e-16);
    ++checked;
  }
  EXPECT_GT(checked, 30);
  EXPECT_NEAR(r.system->cmg_rate_rad_s(0), lam, 1e-15);  // clipped at the latch
}

// The steering realises the commanded torque: pseudo-inverse exactly (A lambda = u/G), the SR inverse
// to its regularisation (|error|/|u| <= k/(sigma_min^2) with k = k0 exp(-mu det), here < 2 %), both
// away from singular states; with `rate` wired, -dh/dt - w x h = u.
TEST(CmgAssembly, SteeringFollowsTheCommandedTorque) {
  for (const std::string law : {"pseudo_inverse", "sr_inverse", "sr_inverse_rate"}) {
    const bool with_rate = law == "sr_inverse_rate";
    const std::string l = with_rate ? "sr_inverse" : law;
    auto r = load(spacecraft_head(kTight, 1, 0.5, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, -0.02, 0.015]") + "actuators:\n" + kSteeredPyramid +
                  testing::cmg_truth_and_pd() + "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3, c4], law: " + l +
                  ", mu: 0, torque: pd.torque_B, angles: truth.cmg_angles" + (with_rate ? ", rate: truth.w_B" : "") + "}\n");
    const testing::FirstTick tick(r);
    const sim::Vector& x = tick.x();
    const Vec3 u = tick.get3("pd.torque_B");
    Vec3 realised = tick.get3("torque.cmgs_B");  // -dh/dt
    if (with_rate) realised -= r.system->body_rate_B(x).cross(tick.get3("h_cmg_B"));
    const double det = tick.get("s.gram_determinant");
    EXPECT_GT(det, 0.1) << law;  // away from singular states
    EXPECT_EQ(tick.get("s.scale"), 1.0);
    ASSERT_GT(u.norm(), 1.0);
    if (law == "pseudo_inverse") {
      EXPECT_LT((realised - u).norm() / u.norm(), 1e-12) << law;
    } else {
      // the SR inverse's closed form at t = 0 with mu = 0 (k = k0 = 0.01): the dither e_i = e0 sin(phase_i)
      // with the phases (0, pi/2, pi) gives e2 = e0 only; realised = G A A^T (A A^T + k E)^-1 m
      control::CmgCluster c = control::pyramid_cluster(100.0, 12.0 * kPi / 180.0);
      control::CmgVector beta = control::CmgVector::Constant(4, 20.0 * kPi / 180.0);
      const control::CmgMatrix A = control::torque_jacobian(c, beta);
      const Vec3 w = r.system->body_rate_B(x);
      const Vec3 m = with_rate ? control::required_fixed_base_torque(c, beta, u, w) : Vec3(u / 100.0);
      Mat3 E = Mat3::Identity();
      E(0, 1) = E(1, 0) = 0.01 * std::sin(kPi);
      E(0, 2) = E(2, 0) = 0.01;
      const Mat3 AAt = A * A.transpose();
      const Vec3 fixed_base = 100.0 * AAt * (AAt + 0.01 * E).inverse() * m;  // G A lambda
      const Vec3 expected = with_rate ? Vec3(fixed_base - w.cross(control::cluster_momentum_B(c, beta))) : fixed_base;
      EXPECT_LT((realised - expected).norm() / u.norm(), 1e-12) << law;
      const double err = (realised - u).norm() / u.norm();
      EXPECT_GT(err, 1e-4) << law;  // the regularisation is there,
      EXPECT_LT(err, 0.05) << law;  // and small away from singular states
    }
  }
}



// The shipped pyramid slew (scenarios/acs/cmg_pyramid_slew.yaml): about (1, 1, 0)/sqrt2 from beta = 0
// the pseudo-inverse is trapped at the internal elliptic singularity |h| = 1.155 G (Wie's pyramid
// example: (2/sqrt3) G along the axis between two gimbal planes), asking for rates > 100 lambda*;
// the SR inverse passes it: |h| goes beyond 1.5 G, det(A A^T) falls below 1e-6, every gimbal rate
// stays within 12 deg/s, and the body reaches its 40 deg target.
struct SlewStats {
  double max_h = 0, min_det = 1e300, min_scale = 1, max_rate = 0, max_err = 0, final_err = 0;
};
SlewStats run_pyramid(const std::string& law_line_from, const std::string& law_line_to) {
  std::string text = scenario_text("cmg_pyramid_slew.yaml");
  if (!law_line_from.empty()) {
    const auto pos = text.find(law_line_from);
    EXPECT_NE(pos, std::string::npos);
    text.replace(pos, law_line_from.size(), law_line_to);
  }
  auto r = load(text);
  RowKeeper keep(*r.system);
  sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
  SlewStats s;
  const auto det = keep.series("steer.gram_determinant"), scale = keep.series("steer.scale");
  const auto ex = keep.series("pd.error_B.x"), ey = keep.series("pd.error_B.y"), ez = keep.series("pd.error_B.z");
  for (std::size_t i = 0; i < keep.t().size(); ++i) {
    s.max_h = std::max(s.max_h, r.system->cmg_momentum_B(keep.x()[i]).norm());
    s.min_det = std::min(s.min_det, det[i]);
    s.min_scale = std::min(s.min_scale, scale[i]);
    for (int k = 1; k <= 4; ++k) s.max_rate = std::max(s.max_rate, std::abs(keep.series("c" + std::to_string(k) + ".rate")[i]));
    s.max_err = std::max(s.max_err, Vec3(ex[i], ey[i], ez[i]).norm());
  }
  s.final_err = Vec3(ex.back(), ey.back(), ez.back()).norm();
  return s;
}

TEST(CmgAssembly, PyramidSrSlewPassesTheSingularity) {
  const double G = 100.0, lam = 12.0 * kPi / 180.0;
  const SlewStats sr = run_pyramid("", "");
  EXPECT_GT(sr.max_h, 1.5 * G);          // past the 1.155 G singular surface
  EXPECT_LT(sr.min_det, 1e-6);           // through (near) the singular state
  EXPECT_LE(sr.max_rate, lam * (1 + 1e-12));
  EXPECT_LT(sr.final_err, 1e-8);         // the target reached (rad)
  const SlewStats pinv = run_pyramid("law: sr_inverse, k0: 0.01, mu: 10,", "law: pseudo_inverse,");
  EXPECT_NEAR(pinv.max_h, 2.0 / std::sqrt(3.0) * G, 0.01 * G);  // trapped at the elliptic singularity
  EXPECT_LT(pinv.min_scale, 0.01);       // it asked for more than 100 times the rate limit
  EXPECT_LE(pinv.max_rate, lam * (1 + 1e-12));  // (the latch clips)
  EXPECT_GT(pinv.max_err, 1.5 * sr.max_err);    // and it tracked worse
}

// The shipped scissored-pair slew (scenarios/acs/cmg_pair_slew.yaml): Cramer's rule (5.6) keeps the
// scissor symmetric (beta1 + beta2 = 0), the momentum along +x and, at the coast, h_x = sqrt2 G - J_x w_n
// (momentum exchange with the body: 141.421 - 5000 * 1 deg/s = 54.155 N m s; to the PD's tracking lag,
// 0.1 %); D = sin(beta1 - beta2) stays above 0.5 and the body reaches its 20 deg target.
TEST(CmgAssembly, PairSlewScissorsSymmetrically) {
  auto r = load(scenario_text("cmg_pair_slew.yaml"));
  RowKeeper keep(*r.system);
  sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
  const auto b1 = keep.series("g1.angle"), b2 = keep.series("g2.angle"), hx = keep.series("h_cmg_B.x"), hy = keep.series("h_cmg_B.y");
  const auto D = keep.series("steer.determinant"), ex = keep.series("pd.error_B.x");
  double sym = 0, min_hx = 1e300, max_hy = 0, min_D = 1e300;
  for (std::size_t i = 0; i < b1.size(); ++i) {
    sym = std::max(sym, std::abs(b1[i] + b2[i]));
    min_hx = std::min(min_hx, hx[i]);
    max_hy = std::max(max_hy, std::abs(hy[i]));
    min_D = std::min(min_D, std::abs(D[i]));
  }
  const double expected = std::sqrt(2.0) * 100.0 - 5000.0 * kPi / 180.0;
  EXPECT_LT(sym, 1e-12);
  EXPECT_LT(max_hy, 1e-9);
  EXPECT_NEAR(min_hx, expected, 1e-3 * expected);
  EXPECT_GT(min_D, 0.5);
  EXPECT_LT(std::abs(ex.back()), 1e-8);
}

// The two-pair system (Fig. 5.48) under the tuning law (5.15) with each Delta* selector, at a generic
// state (beta = -30, 50, 120, -140 deg) and a PD torque: the CMGs realise u exactly (-dh/dt = G A lambda
// = u), and Delta = x12 - x34 moves at (Delta* - Delta)/tau, Delta' = sum_{1,2} -sin(beta_i) lambda_i -
// sum_{3,4} -sin(beta_i) lambda_i, with Delta* = control::select_delta at g = H/G (the library's rules).
TEST(CmgAssembly, TwoPairTuningLawRealisesTheTorqueAndTunesDelta) {
  using control::DeltaSelector;
  const std::pair<const char*, DeltaSelector> sels[4] = {{"rhombus_area", DeltaSelector::RhombusArea},
                                                         {"gram", DeltaSelector::Gram},
                                                         {"w_volume", DeltaSelector::WVolume},
                                                         {"equal_modulus", DeltaSelector::EqualModulus}};
  const double b[4] = {-30, 50, 120, -140};
  for (const auto& [name, sel] : sels) {
    std::string text = spacecraft_head(kTight, 1, 0.5, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, -0.02, 0.015]") + "actuators:\n";
    for (int k = 0; k < 4; ++k)
      text += "  - {type: cmg, name: c" + std::to_string(k + 1) + ", momentum: 100 N m s, gimbal_axis: " + (k < 2 ? "[0, 0, 1]" : "[0, -1, 0]") +
              ", spin_ref: [1, 0, 0], initial_angle: " + std::to_string(b[k]) + " deg, command: \"s.rates[" + std::to_string(k) + "]\"}\n";
    text += testing::cmg_truth_and_pd() + "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3, c4], law: two_pair, delta_selector: " + name +
            ", tau: 30 s, scale_to_limit: false, torque: pd.torque_B, angles: truth.cmg_angles}\n";
    auto r = load(text);
    const testing::FirstTick tick(r);
    const sim::Vector& x = tick.x();
    auto get = [&](const std::string& n) { return tick.get(n); };
    const Vec3 u = tick.get3("pd.torque_B");
    const Vec3 realised = tick.get3("torque.cmgs_B");
    ASSERT_GT(u.norm(), 1.0);
    EXPECT_LT((realised - u).norm() / u.norm(), 1e-12) << name;
    double beta[4], lam[4];
    for (int k = 0; k < 4; ++k) {
      beta[k] = r.system->cmg_angle_rad(x, static_cast<std::size_t>(k));
      lam[k] = r.system->cmg_rate_rad_s(static_cast<std::size_t>(k));
    }
    const Vec3 g = r.system->cmg_momentum_B(x) / 100.0;
    const double delta = std::cos(beta[0]) + std::cos(beta[1]) - std::cos(beta[2]) - std::cos(beta[3]);
    const double delta_dot = -std::sin(beta[0]) * lam[0] - std::sin(beta[1]) * lam[1] + std::sin(beta[2]) * lam[2] + std::sin(beta[3]) * lam[3];
    const double delta_star = control::select_delta(sel, g.x(), g.y(), g.z());
    // off the axis (y, z != 0) the Gram and W-volume selectors search numerically (golden section): a
    // rounding-level change of g moves their optimum within the search's resolution, 1e-8
    EXPECT_NEAR(get("s.delta_star"), delta_star, 1e-8) << name;
    EXPECT_NEAR(delta_dot, (get("s.delta_star") - delta) / 30.0, 1e-12) << name;
    EXPECT_GT(std::abs(delta_star - delta), 0.05) << name;  // the tuning is at work
  }
}

// The shipped two-pair slew reaches its target under each selector.
TEST(CmgAssembly, TwoPairSlewReachesTheTargetWithEachSelector) {
  const std::string base = scenario_text("cmg_two_pair_slew.yaml");
  for (const char* sel : {"rhombus_area", "gram", "w_volume", "equal_modulus"}) {
    std::string text = base;
    const std::string from = "delta_selector: rhombus_area";
    text.replace(text.find(from), from.size(), std::string("delta_selector: ") + sel);
    auto r = load(text);
    RowKeeper keep(*r.system);
    sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
    const auto ex = keep.series("pd.error_B.x"), ey = keep.series("pd.error_B.y"), ez = keep.series("pd.error_B.z");
    EXPECT_LT(Vec3(ex.back(), ey.back(), ez.back()).norm(), 1e-8) << sel;
    double max_rate = 0;
    for (int k = 1; k <= 4; ++k)
      for (double v : keep.series("c" + std::to_string(k) + ".rate")) max_rate = std::max(max_rate, std::abs(v));
    EXPECT_LE(max_rate, 12.0 * kPi / 180.0 * (1 + 1e-12)) << sel;
  }
}

// The other laws at a tick, against what each can realise: weighted with w = (1, 2, 1, 0) locks CMG 4
// (its rate exactly 0) and the other three realise u; the pair's (5.6) and three parallel CMGs' (5.10)
// realise the x, y torque (their torque lies in the plane normal to the common gimbal axis).
TEST(CmgAssembly, WeightedPairAndParallelLawsRealiseWhatTheyCan) {
  auto realise = [](const std::string& actuators, const std::string& steering, std::vector<double>* rates) {
    auto r = load(spacecraft_head(kTight, 1, 0.5, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, -0.02, 0.015]") + "actuators:\n" + actuators +
                  testing::cmg_truth_and_pd() + steering);
    const testing::FirstTick tick(r);
    if (rates)
      for (std::size_t k = 0; k < r.system->model().cmgs.size(); ++k) rates->push_back(r.system->cmg_rate_rad_s(k));
    return std::make_pair(tick.get3("pd.torque_B"), tick.get3("torque.cmgs_B"));
  };
  std::vector<double> rates;
  auto [u, m] = realise(kSteeredPyramid,
                        "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3, c4], law: weighted, weights: [1, 2, 1, 0], torque: pd.torque_B, "
                        "angles: truth.cmg_angles}\n",
                        &rates);
  ASSERT_GT(u.norm(), 1.0);
  EXPECT_LT((m - u).norm() / u.norm(), 1e-12);
  EXPECT_EQ(rates[3], 0.0);
  EXPECT_NE(rates[1], 0.0);
  const std::string parallel = "  - {type: cmg, name: a, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 20 deg, command: \"s.rates[0]\"}\n"
                               "  - {type: cmg, name: b, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: 150 deg, command: \"s.rates[1]\"}\n";
  auto [u2, m2] = realise(parallel, "  - {type: cmg_steering, name: s, cmgs: [a, b], law: pair, torque: pd.torque_B, angles: truth.cmg_angles}\n", nullptr);
  EXPECT_LT(std::hypot(m2.x() - u2.x(), m2.y() - u2.y()) / std::hypot(u2.x(), u2.y()), 1e-12);
  EXPECT_EQ(m2.z(), 0.0);
  const std::string three = parallel +
                            "  - {type: cmg, name: c, momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: -100 deg, command: \"s.rates[2]\"}\n";
  auto [u3, m3] = realise(three, "  - {type: cmg_steering, name: s, cmgs: [a, b, c], law: parallel, torque: pd.torque_B, angles: truth.cmg_angles}\n", nullptr);
  EXPECT_LT(std::hypot(m3.x() - u3.x(), m3.y() - u3.y()) / std::hypot(u3.x(), u3.y()), 1e-12);
}

// The three-parallel law (5.12) at a tick (digest A5): three CMGs with gimbals along +z at a generic
// counterclockwise state; with `rate` wired the group realises the x, y torque exactly
// (-dh/dt - w x h = u in x and y), and the third row holds: the outer two rates sum to f/tau, f the
// middle vector's symmetry function g_m.g_{m+1} - g_m.g_{m-1} computed here from the angles.
TEST(CmgAssembly, ThreeParallelLawRealisesTheTorqueAndRegulatesSymmetry) {
  const double b[3] = {-80, 10, 70}, tau = 7.0;
  std::string text = spacecraft_head(kTight, 1, 0.5, "[3000, 4000, 5000]", "[0, 0, 0]", "[0.01, -0.02, 0.015]") + "actuators:\n";
  for (int k = 0; k < 3; ++k)
    text += "  - {type: cmg, name: c" + std::to_string(k + 1) + ", momentum: 100 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], initial_angle: " +
            std::to_string(b[k]) + " deg, command: \"s.rates[" + std::to_string(k) + "]\"}\n";
  text += testing::cmg_truth_and_pd() +
          "  - {type: cmg_steering, name: s, cmgs: [c1, c2, c3], law: three_parallel, tau: 7 s, scale_to_limit: false, torque: pd.torque_B, "
          "angles: truth.cmg_angles, rate: truth.w_B}\n";
  auto r = load(text);
  const testing::FirstTick tick(r);
  const sim::Vector& x = tick.x();
  auto get = [&](const std::string& n) { return tick.get(n); };
  auto get3 = [&](const std::string& n) { return tick.get3(n); };
  const Vec3 u = get3("pd.torque_B");
  const Vec3 realised = get3("torque.cmgs_B") - r.system->body_rate_B(x).cross(get3("h_cmg_B"));
  ASSERT_GT(std::hypot(u.x(), u.y()), 1.0);
  EXPECT_LT(std::hypot(realised.x() - u.x(), realised.y() - u.y()) / std::hypot(u.x(), u.y()), 1e-12);
  // the middle vector: g_1 (10 deg) between -80 and 70 deg; f = cos(60 deg) - cos(90 deg) = 0.5
  ASSERT_EQ(get("s.middle"), 1.0);
  const double f = std::cos(60 * kPi / 180) - std::cos(90 * kPi / 180);
  EXPECT_NEAR(get("s.symmetry"), f, 1e-15);
  EXPECT_NEAR(r.system->cmg_rate_rad_s(0) + r.system->cmg_rate_rad_s(2), f / tau, 1e-14);
  EXPECT_EQ(get("s.singular"), 0.0);
}

// The shipped three-parallel group (scenarios/acs/cmg_three_parallel.yaml): from beta = (-90, 20, 41.146)
// deg (H along +x, f = 1.27) the regulation makes the group symmetric about its middle vector while H
// stays put: at t = 60 s the middle vector points along h_cmg and the outer two stand at +-phi about it
// with 1 + 2 cos phi = |h_cmg|/G (closed form; 1e-5 rad: f = 1e-5 is left at 60 s), phi = 69.73 deg; through the 20 deg slew about
// x the symmetry holds (|f| < 1e-4; the law's f' = -f/tau at the ticks, the rates held between them),
// h_x falls by J_x w_n = 87.27 N m s at the coast (momentum exchange; the PD's lag 0.1 %), and the body
// reaches its target about x and y (1e-6 rad). About z the group has no torque (its momentum and rates lie
// in the x-y plane): the small yaw the sampled law's cross-coupling leaves stays (< 1e-4 rad), and it
// turns h_cmg in the body by as much (the middle vector follows it).
TEST(CmgAssembly, ThreeParallelSlewKeepsTheSymmetricPosition) {
  auto r = load(scenario_text("cmg_three_parallel.yaml"));
  RowKeeper keep(*r.system);
  sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), {&keep});
  const auto b1 = keep.series("g1.angle"), b2 = keep.series("g2.angle"), b3 = keep.series("g3.angle");
  const auto f = keep.series("steer.symmetry"), mid = keep.series("steer.middle"), hx = keep.series("h_cmg_B.x"), hy = keep.series("h_cmg_B.y");
  const auto ex = keep.series("pd.error_B.x"), ey = keep.series("pd.error_B.y"), ez = keep.series("pd.error_B.z");
  const double G = 100.0, Hx0 = G * (std::cos(-kPi / 2) + std::cos(20 * kPi / 180) + std::cos(41.14599 * kPi / 180));
  std::size_t i60 = 0;
  while (keep.t()[i60] < 60.0 - 1e-9) ++i60;
  const double psi = std::atan2(hy[i60], hx[i60]), phi = std::acos((std::hypot(hx[i60], hy[i60]) / G - 1) / 2);
  EXPECT_NEAR(b2[i60], psi, 1e-5);
  EXPECT_NEAR(b1[i60], psi - phi, 1e-5);
  EXPECT_NEAR(b3[i60], psi + phi, 1e-5);
  EXPECT_NEAR(phi * 180 / kPi, 69.73, 0.01);
  double max_f_slew = 0, min_hx = 1e300;
  for (std::size_t i = i60; i < keep.t().size(); ++i) {
    EXPECT_EQ(mid[i], 1.0);
    max_f_slew = std::max(max_f_slew, std::abs(f[i]));
    min_hx = std::min(min_hx, hx[i]);
  }
  EXPECT_LT(max_f_slew, 1e-4);
  const double expected = Hx0 - 5000.0 * kPi / 180.0;
  EXPECT_NEAR(min_hx, expected, 1e-3 * Hx0);
  EXPECT_LT(std::hypot(ex.back(), ey.back()), 1e-6);
  EXPECT_LT(std::abs(ez.back()), 1e-4);
  std::printf("three-parallel: phi %.6f deg, b(60) - closed form = %.3e %.3e %.3e, max |f| in slew %.3e, min hx %.4f (exp %.4f), "
              "error x, y %.3e, z %.3e\n",
              phi * 180 / kPi, b1[i60] - psi + phi, b2[i60] - psi, b3[i60] - psi - phi, max_f_slew, min_hx, expected,
              std::hypot(ex.back(), ey.back()), ez.back());
}

// summary.json's CMG records (scenario/spacecraft_scenario.cpp SpacecraftMonitor) on the pyramid slew:
// the largest latched rate of each gimbal against its limit, the CMGs' largest momentum, the steering
// module's smallest det(A A^T) over the ticks and its smallest rate scale.
TEST(CmgAssembly, SummaryRecordsTheGimbalsAndTheSingularity) {
  auto r = load(scenario_text("cmg_pyramid_slew.yaml"));
  std::vector<sim::Observer*> obs = r.loaded.job->observers();
  RowKeeper keep(*r.system);
  obs.push_back(&keep);
  const sim::RunResult res = sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), obs);
  ASSERT_TRUE(res.ok);
  const nlohmann::json results = testing::results_of(r, res);
  ASSERT_TRUE(results.contains("cmgs"));
  const double lam = 12.0 * kPi / 180.0;
  double max_rate_rows = 0, max_h_rows = 0, min_det_rows = 1e300;
  for (std::size_t i = 0; i < keep.t().size(); ++i) {
    max_h_rows = std::max(max_h_rows, r.system->cmg_momentum_B(keep.x()[i]).norm());
    min_det_rows = std::min(min_det_rows, keep.series("steer.gram_determinant")[i]);
  }
  for (const auto& c : results["cmgs"]) {
    EXPECT_LE(c["max_abs_rate_rad_s"].get<double>(), lam * (1 + 1e-12));
    EXPECT_DOUBLE_EQ(c["rate_limit_rad_s"].get<double>(), lam);
    max_rate_rows = std::max(max_rate_rows, c["max_abs_rate_rad_s"].get<double>());
  }
  EXPECT_NEAR(max_rate_rows, lam, 1e-15);  // the limit bites on this slew
  // every tick and step is observed: at least what the output rows show
  EXPECT_GE(results["cmg_momentum"]["max_norm_N_m_s"].get<double>(), max_h_rows * (1 - 1e-12));
  EXPECT_LE(results["cmg_steering"][0]["min_gram_determinant"].get<double>(), min_det_rows);
  EXPECT_LT(results["cmg_steering"][0]["min_scale"].get<double>(), 0.5);
}

// Bad keys are refused with the file, the line and the key (the style of ThrusterLoading).
TEST(CmgLoading, BadCmgKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.1}", 1, 0.5, "[300, 400, 500]");
  auto fails_with = [&](const std::string& body, const std::string& what) { testing::expect_load_fails(h + body, what, true); };
  const std::string& ok = testing::kCmgA;
  fails_with("actuators:\n  - {type: cmg, name: a, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]}\n", "a `momentum`");
  fails_with("actuators:\n  - {type: cmg, name: a, preset: gyrodin, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]}\n", "preset");
  fails_with("actuators:\n  - {type: cmg, name: a, momentum: 10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 1]}\n",
             "perpendicular to gimbal_axis");
  fails_with("actuators:\n  - {type: cmg, name: a, momentum: 10 N m s, gimbal_axis: [0, 0, 0], spin_ref: [1, 0, 0]}\n", "gimbal_axis");
  fails_with("actuators:\n  - {type: cmg, name: a, momentum: -10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]}\n", "momentum");
  fails_with("actuators:\n  - {type: cmg, name: a, momentum: 10 N m, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]}\n", "momentum");
  fails_with(ok + ", command: p.value}\nflight_software:\n  - {type: command_profile, name: p, unit: N m}\n", "a signal in rad/s");
  fails_with(ok + ", gimbal_rate: 1}\n", "gimbal_rate");
  const std::string two = testing::two_cmgs_and_pd("", "[0, 1, 0]");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, c], torque: pd.torque_B, angles: truth.cmg_angles}\n", "the name of a cmg");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: pair, torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "gimbal_axis [0, 0, 1]");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: two_pair, torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "four CMGs for law: two_pair");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: weighted, weights: [1], torque: pd.torque_B, angles: truth.cmg_angles}\n",
             "one weight per listed CMG");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], law: sr, torque: pd.torque_B, angles: truth.cmg_angles}\n", "law");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], torque: truth.w_B, angles: truth.cmg_angles}\n", "a signal in N m");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], torque: pd.torque_B, angles: truth.w_B}\n", "a signal in rad");
  fails_with(two + "  - {type: cmg_steering, name: s, cmgs: [a, b], torque: pd.torque_B}\n", "`angles`");
  // a good one loads
  EXPECT_NO_THROW(load(h + two + "  - {type: cmg_steering, name: s, cmgs: [a, b], torque: pd.torque_B, angles: truth.cmg_angles}\n"));
}

}  // namespace
}  // namespace kosmodyn

namespace kosmodyn {
namespace {

TEST(CmgLoading, APyramidClusterKeyIsTheListedPyramid) {
  // {type: cmg_cluster, layout: pyramid} (issue 15: a cluster preset as a scenario key) expands into
  // c_1 ... c_4 with control::pyramid_cluster's axes: those that scenarios/acs/cmg_pyramid_slew.yaml
  // writes out by hand (to their 17 digits), so the slew past the singularity is the same run.
  const std::string listed = scenario_text("cmg_pyramid_slew.yaml");
  const std::size_t from = listed.find("  - {type: cmg, name: c1"), to = listed.find("sensors:");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  std::string cluster = listed.substr(0, from) +
                        "  - {type: cmg_cluster, name: c, layout: pyramid, momentum: 100 N m s, command: steer.rates}\n" + listed.substr(to);
  const std::string steer = "cmgs: [c1, c2, c3, c4]";
  ASSERT_NE(cluster.find(steer), std::string::npos);
  cluster.replace(cluster.find(steer), steer.size(), "cmgs: [c_1, c_2, c_3, c_4]");
  auto a = load(listed);
  auto b = load(cluster);
  const auto& ca = a.system->model().cmgs;
  const auto& cb = b.system->model().cmgs;
  ASSERT_EQ(cb.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(cb[k].name, "c_" + std::to_string(k + 1));
    EXPECT_LT((cb[k].params.gimbal_axis_B - ca[k].params.gimbal_axis_B).norm(), 1e-15) << k;
    EXPECT_LT((cb[k].params.spin_ref_B - ca[k].params.spin_ref_B).norm(), 1e-15) << k;
    EXPECT_EQ(cb[k].params.momentum_Nms, 100.0);
  }
  RowKeeper ka(*a.system), kb(*b.system);
  const auto ra = testing::run(a, {&ka}), rb = testing::run(b, {&kb});
  ASSERT_TRUE(ra.ok && rb.ok);
  // the axes agree to rounding (1e-16): the same slew, every state to 1e-10 (the SR inverse near
  // the singularity amplifies a last-digit difference, but not to this)
  ASSERT_EQ(ra.x_end.size(), rb.x_end.size());
  EXPECT_LT((ra.x_end - rb.x_end).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, ra.x_end.cwiseAbs().maxCoeff()));
  std::printf("[measured] pyramid cluster key against the listed CMGs: max state difference at the end %.3e\n",
              (ra.x_end - rb.x_end).cwiseAbs().maxCoeff());
}

TEST(CmgLoading, BadClusterKeysAreNamed) {
  const std::string head = spacecraft_head(kTight, 1, 0.5, "[1000, 1000, 1000]");
  auto message = [&](const std::string& body) { return testing::load_error(head + body); };
  EXPECT_NE(message("actuators:\n  - {type: cmg_cluster, name: c, layout: cube, momentum: 1 N m s}\n").find("actuators[0].layout"), std::string::npos);
  EXPECT_NE(message("actuators:\n  - {type: cmg_cluster, name: c, layout: pyramid, momentum: 1 N m s, initial_angles: [0, 0]}\n")
                .find("actuators[0].initial_angles: expected one angle per member (4 for pyramid), got 2"),
            std::string::npos);
  EXPECT_NE(message("actuators:\n  - {type: cmg_cluster, name: c, layout: pair, momentum: 1 N m s, command: \"p.value[0]\"}\n"
                    "flight_software:\n  - {type: command_profile, name: p, unit: rad/s, initial: 0}\n")
                .find("without an index"),
            std::string::npos);
  EXPECT_NE(message("actuators:\n  - {type: cmg_cluster, name: c, layout: pair, momentum: 1 N m s}\n  - {type: cmg, name: c_2, momentum: 1 N m s, "
                    "gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]}\n")
                .find("a name used once"),
            std::string::npos);
}

}  // namespace
}  // namespace kosmodyn
