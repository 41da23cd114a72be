// Planar deployment under the paper's nominal program, integrated by the hybrid loop.
// Sources of the expected values: the closed form of the perfectly aligned system (derived in
// docs/tether_planar.md, digest §11), the integrated balance laws, the linearised hub
// pendulum, paper Table 1 (tau_3 = 170), and event-location consistency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kosmodyn/control/nominal_trajectory.hpp"
#include "kosmodyn/models/tether_planar.hpp"
#include "kosmodyn/sim/planar_deployment_system.hpp"

using namespace kosmodyn;
using sim::PlanarDeploymentConfig;
using sim::PlanarDeploymentResult;

namespace {
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
constexpr double kPi = 3.14159265358979323846;

PlanarDeploymentConfig table1(double l0 = 0.2, double k_theta = -100.0) {
  PlanarDeploymentConfig c;  // defaults are paper Table 1 (see the structs' comments)
  c.initial.l0_m = l0;
  c.program.hub_gain_kgm2ps = k_theta;
  return c;
}

const sim::ConstraintVerdict& verdict(const PlanarDeploymentResult& r, const std::string& prefix) {
  for (const auto& v : r.verdicts) {
    if (v.name.rfind(prefix, 0) == 0) return v;
  }
  throw std::runtime_error("no verdict " + prefix);
}

// Closed form of l_ddot = a - b l_dot (perfect alignment, digest §11): arc 1 with thrust until
// t1, arc 2 without; returns (l, l_dot) at t <= t2.
std::pair<double, double> aligned_closed_form(const PlanarDeploymentConfig& c, double t) {
  const double m = c.model.satellite_mass_kg;
  const double a = c.program.thrust_N * std::cos(c.program.thrust_angle_rad) / m;
  const double b = c.program.brake_gain_kgps / m;
  const double v0 = c.initial.separation_speed_mps, l0 = c.initial.l0_m, t1 = c.program.t1_s;
  const double ta = std::min(t, t1);
  const double v1 = a / b + (v0 - a / b) * std::exp(-b * ta);
  const double l1 = l0 + a / b * ta + (v0 - a / b) * (1.0 - std::exp(-b * ta)) / b;
  if (t <= t1) return {l1, v1};
  const double e = std::exp(-b * (t - t1));
  return {l1 + v1 * (1.0 - e) / b, v1 * e};
}

// Samples every output of the system at the recorder grid and at events.
class Tape final : public sim::Observer {
 public:
  explicit Tape(const sim::PlanarDeploymentSystem& s) : sys_(s) {}
  void observe(double t, const sim::Vector& x, sim::OutputReason) override {
    sim::Vector y(sim::PlanarDeploymentSystem::kSigCount);
    sys_.outputs(t, x, y);
    t_.push_back(t);
    y_.push_back(y);
  }
  std::vector<double> t_;
  std::vector<sim::Vector> y_;

 private:
  const sim::PlanarDeploymentSystem& sys_;
};
}  // namespace

TEST(PlanarDeployment, ClosedFormOfTheAlignedSystem) {
  // The digest's numbers for l0 = 0: l(600) = 992.50 m, l_dot(600) = 0.0758 m/s, and the
  // arc-2 asymptote l0 + (F0 cos(phi) t1 + m V_r)/k_v = l0 + 1000 m.
  PlanarDeploymentConfig c = table1(1e-300);
  const auto [l, v] = aligned_closed_form(c, 600.0);
  EXPECT_NEAR(l, 992.50, 0.005);
  EXPECT_NEAR(v, 0.0758, 0.00005);
  const auto [l_inf, v_inf] = aligned_closed_form(c, 1e6);
  EXPECT_NEAR(l_inf, (c.program.thrust_N * std::cos(c.program.thrust_angle_rad) * c.program.t1_s +
                      c.model.satellite_mass_kg * c.initial.separation_speed_mps) / c.program.brake_gain_kgps,
              1e-9);
  EXPECT_NEAR(l_inf, 1000.0, 1e-9);
  EXPECT_NEAR(v_inf, 0.0, 1e-12);
}

TEST(PlanarDeployment, StiffHubControlConvergesToTheAlignedClosedForm) {
  // k_theta -> -infinity enforces theta == theta_t; then l_ddot = F cos(phi)/m - (k_v/m) l_dot
  // exactly (digest §11). With k_theta = -1e5 (time constant J/|k_theta| = 3.2 ms) the
  // remaining misalignment is < 3e-4 rad and l(t2) must be within 0.1 m of the closed form,
  // l_dot(t2) within 2e-4 m/s. (With k_theta = -100 the start-up transient moves l(t2) by +7.6 m:
  // the aligned closed form is an idealisation, see docs/tether_planar.md.)
  PlanarDeploymentConfig c = table1(0.01, -1e5);
  auto o = sim::default_planar_run_options(601.0);
  o.output_interval_s = 10.0;
  const PlanarDeploymentResult r = sim::run_planar_deployment(c, o);
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  const auto [l, v] = aligned_closed_form(c, 600.0);
  EXPECT_NEAR(r.end_of_braking_time_s, 600.0, 1e-8);
  EXPECT_NEAR(r.end_of_braking_length_m, l, 0.1);
  EXPECT_NEAR(r.end_of_braking_speed_mps, v, 2e-4);
  RecordProperty("l_error_m", sci(r.end_of_braking_length_m - l));
  RecordProperty("l_dot_error_mps", sci(r.end_of_braking_speed_mps - v));
  EXPECT_LT(r.max_abs_misalignment_rad, 1e-3);
}

TEST(PlanarDeployment, Table1NominalProgram) {
  // Paper Table 1 with k_theta = -100 and l0 = 0.2 m (docs/tether_planar.md: the satellite
  // sphere, radius 0.2 m, touching the hub).
  PlanarDeploymentConfig c = table1(0.2);
  c.targets.l_end_tolerance_m = 1.0;  // the paper's example is "1 km tethers"
  const PlanarDeploymentResult r = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_NEAR(r.end_of_braking_time_s, 600.0, 1e-8);
  // The paper's "1 km tethers" hold to 0.3 m; the model's numbers are those of the independent
  // RK4 integration of the corrected equations (PlanarIndependent.Table1ProgramMatchesAnIndependentRk4Integration:
  // l(t2) = 1000.2978061228 m, l'(t2) = 0.0773785588 m/s, t_end = 1712.676273338 s; that reference's
  // error < 1e-9), to the model's requested accuracy rtol 1e-10 (1e-7 m of 1 km; t_end: 1e-5 s).
  EXPECT_NEAR(r.end_of_braking_length_m, 1000.0, 0.3);
  EXPECT_NEAR(r.end_of_braking_length_m, 1000.2978061228, 1e-7);
  // Residual speed: the aligned closed form gives 0.0758 m/s; the transient changes it by 2 %.
  EXPECT_NEAR(r.end_of_braking_speed_mps, 0.0758, 0.003);
  EXPECT_NEAR(r.end_of_braking_speed_mps, 0.0773785588, 1e-9);
  EXPECT_NEAR(r.arrest_impulse_Ns, c.model.satellite_mass_kg * r.end_of_braking_speed_mps, 1e-3);
  // t_end: paper Table 1 tau_3 = 170 = omega0 t_end (digest §9.10) -> 1700 s, to 2 %.
  EXPECT_NEAR(r.t_end_s, 1700.0, 34.0);
  EXPECT_NEAR(r.t_end_s, 1712.676273338, 1e-5);  // the independent RK4 (above)
  EXPECT_NEAR(r.theta_t_dot_at_t_end_radps, 0.1, 1e-9);
  EXPECT_NEAR(r.theta_dot_at_t_end_radps, 0.1, 1e-6);  // digest §10.4: equal to ~4e-8
  // Arc-3 spin-up rate ~ N F0 sin(phi) (l + r) / (J + N m (l + r)^2) (digest §11: 8.64e-5 s^-2),
  // the misalignment transient at the lock costs < 0.1 %.
  const double lr = r.end_of_braking_length_m + c.model.hub_radius_m;
  const double rate = 3 * c.program.thrust_N * std::sin(c.program.thrust_angle_rad) * lr /
                      (c.model.hub_inertia_kgm2 + 3 * c.model.satellite_mass_kg * lr * lr);
  EXPECT_NEAR(rate, 8.64e-5, 0.01e-5);
  const double measured = (r.theta_t_dot_at_t_end_radps - r.spin_at_end_of_braking_radps) / (r.t_end_s - r.end_of_braking_time_s);
  EXPECT_NEAR(measured / rate, 1.0, 1e-3);
  RecordProperty("l_t2_m", sci(r.end_of_braking_length_m));
  RecordProperty("l_dot_t2_mps", sci(r.end_of_braking_speed_mps));
  RecordProperty("t_end_s", sci(r.t_end_s));
  RecordProperty("hub_rate_minus_omega_end", sci(r.theta_dot_at_t_end_radps - 0.1));
  RecordProperty("spin_up_rate_ratio_minus_1", sci(measured / rate - 1.0));
  // Every constraint holds with the paper's F_min = 0.2 N.
  for (const auto& v : r.verdicts) EXPECT_TRUE(v.satisfied) << v.name << ": " << v.detail;
  EXPECT_GT(r.min_tension_N[1], 0.2);
  EXPECT_GT(r.min_l_dot_mps, 0.0);
  EXPECT_EQ(r.reel_stalls, 0);
}

namespace {
// Wraps the deployment system and integrates the work of the generalised forces beside it:
// x = (planar state, integral of Q_theta + Q_theta_t, integral of Q . q_dot).
class BalanceAudit final : public sim::HybridSystem {
 public:
  explicit BalanceAudit(const PlanarDeploymentConfig& c) : inner_(c) {}
  std::size_t state_size() const override { return 8; }
  sim::RhsStatus derivatives(double t, const sim::Vector& x, sim::Vector& xdot) const override {
    x6_ = x.head<6>();
    xd6_.resize(6);
    const auto st = inner_.derivatives(t, x6_, xd6_);
    xdot.head<6>() = xd6_;
    models::TetherPlanarState s;
    s.q = x.head<3>();
    s.q_dot = x.segment<3>(3);
    const auto& p = inner_.config().program;
    models::TetherPlanarInputs u;
    u.thrust_N = control::thrust_for_phase(p, inner_.phase());
    u.thrust_angle_rad = p.thrust_angle_rad;
    u.hub_torque_Nm = control::hub_torque(p, s.q_dot[1], s.q_dot[2]);
    u.tension_N = inner_.tension(t, x6_);
    const Eigen::Vector3d Q = models::generalized_forces(inner_.config().model, s.q, u);
    xdot[6] = Q[1] + Q[2];
    xdot[7] = Q.dot(s.q_dot);
    return st;
  }
  std::size_t event_count() const override { return inner_.event_count(); }
  sim::EventDecl event_decl(std::size_t i) const override { return inner_.event_decl(i); }
  void event_functions(double t, const sim::Vector& x, sim::Vector& g) const override {
    inner_.event_functions(t, x.head<6>(), g);
  }
  sim::EventOutcome handle_event(std::size_t i, double t, sim::Vector& x) override {
    sim::Vector y = x.head<6>();
    const auto o = inner_.handle_event(i, t, y);
    x.head<6>() = y;
    return o;
  }
  std::vector<sim::SignalDecl> signals() const override { return {}; }
  void outputs(double, const sim::Vector&, sim::Vector&) const override {}
  sim::PlanarDeploymentSystem inner_;

 private:
  mutable sim::Vector x6_, xd6_;
};

models::TetherPlanarState planar(const sim::Vector& x) {
  models::TetherPlanarState s;
  s.q = x.head<3>();
  s.q_dot = x.segment<3>(3);
  return s;
}
}  // namespace

TEST(PlanarDeployment, AngularMomentumBalanceOverTheWholeProgram) {
  // H(t) - H(0) = integral of (Q_theta + Q_theta_t) dt, through all four phases and across the
  // impulsive arrest at t2 (which conserves p_theta and p_theta_t). Tolerance 1e-7 of max |H|
  // (rtol 1e-10 over ~2000 steps).
  for (double k_theta : {-100.0, 0.0}) {
    PlanarDeploymentConfig c = table1(k_theta == 0.0 ? 20.0 : 0.2, k_theta);
    BalanceAudit audit(c);
    sim::Vector x0(8);
    x0.head<6>() = audit.inner_.initial_state();
    x0[6] = x0[7] = 0.0;
    auto o = sim::default_planar_run_options(2500.0);
    o.output_interval_s = 50.0;
    const sim::RunResult rr = sim::simulate(audit, x0, o, {});
    ASSERT_TRUE(rr.ok) << rr.failure;
    const double H0 = models::angular_momentum(c.model, planar(x0));
    const double H1 = models::angular_momentum(c.model, planar(rr.x_end));
    EXPECT_NEAR(H1 - H0, rr.x_end[6], 1e-7 * std::max(std::fabs(H0), std::fabs(H1))) << "k_theta " << k_theta;
    RecordProperty(k_theta == 0.0 ? "rel_H_defect_k0" : "rel_H_defect_k100",
                   sci((H1 - H0 - rr.x_end[6]) / std::max(std::fabs(H0), std::fabs(H1))));
  }
}

TEST(PlanarDeployment, EnergyBalanceBeforeTheArrest) {
  // T(t) - T(0) = integral of Q . q_dot dt while the reel pays out (the arrest at t2 is an
  // inelastic impulse and is checked in test_tether_planar_model). Tolerance 1e-7 of max T.
  PlanarDeploymentConfig c = table1(0.2);
  BalanceAudit audit(c);
  sim::Vector x0(8);
  x0.head<6>() = audit.inner_.initial_state();
  x0[6] = x0[7] = 0.0;
  auto o = sim::default_planar_run_options(599.0);
  o.output_interval_s = 50.0;
  const sim::RunResult rr = sim::simulate(audit, x0, o, {});
  ASSERT_TRUE(rr.ok) << rr.failure;
  const double T0 = models::kinetic_energy(c.model, planar(x0));
  const double T1 = models::kinetic_energy(c.model, planar(rr.x_end));
  EXPECT_NEAR(T1 - T0, rr.x_end[7], 1e-7 * std::max(T0, T1));
  RecordProperty("rel_T_defect", sci((T1 - T0 - rr.x_end[7]) / std::max(T0, T1)));
}

TEST(PlanarDeployment, NoHubControlHubSwingsAboutTheTethers) {
  // k_theta = 0, l0 = 20 m (a value where the paper's picture appears, docs/tether_planar.md):
  // theta_dot oscillates about theta_t_dot (paper, Fig. 3), at the hub pendulum frequency
  // Omega = omega sqrt(N m r (l + r) / J) (linearisation, digest §11: period ~3.24 s at 1 km).
  PlanarDeploymentConfig c = table1(20.0, 0.0);
  c.targets.l_end_tolerance_m = 5.0;
  sim::PlanarDeploymentSystem sys(c);
  Tape tape(sys);
  auto o = sim::default_planar_run_options(0.0);
  const PlanarDeploymentResult first = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
  ASSERT_TRUE(first.completed) << first.failure;
  o.t_final_s = first.t_end_s + 60.0;
  o.output_interval_s = 0.01;
  const PlanarDeploymentResult r = sim::run_planar_deployment(sys, o, {&tape});
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_EQ(r.reel_stalls, 0);
  // Zero crossings of delta after t_end (no thrust, reel locked): period.
  std::vector<double> up;
  double sum_rate_diff = 0.0, max_rate_diff = 0.0, sum_tension = 0.0;
  int n = 0;
  for (std::size_t i = 1; i < tape.t_.size(); ++i) {
    if (tape.t_[i] <= r.t_end_s + 1.0) continue;
    const double d0 = tape.y_[i - 1][sim::PlanarDeploymentSystem::kSigMisalignment];
    const double d1 = tape.y_[i][sim::PlanarDeploymentSystem::kSigMisalignment];
    if (d0 < 0.0 && d1 >= 0.0) up.push_back(tape.t_[i - 1] + (tape.t_[i] - tape.t_[i - 1]) * (-d0) / (d1 - d0));
    const double diff = tape.y_[i][sim::PlanarDeploymentSystem::kSigThetaDot] - tape.y_[i][sim::PlanarDeploymentSystem::kSigThetaTDot];
    sum_rate_diff += diff;
    max_rate_diff = std::max(max_rate_diff, std::fabs(diff));
    sum_tension += tape.y_[i][sim::PlanarDeploymentSystem::kSigTension];
    ++n;
  }
  ASSERT_GE(up.size(), 10u);
  const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  const double l = r.end_of_braking_length_m, rr = c.model.hub_radius_m;
  const double omega = 0.1;
  const double Omega = omega * std::sqrt(3 * c.model.satellite_mass_kg * rr * (l + rr) / c.model.hub_inertia_kgm2);
  EXPECT_NEAR(period / (2 * kPi / Omega), 1.0, 0.01);
  EXPECT_NEAR(period, 3.24, 0.05);
  RecordProperty("period_s", sci(period));
  RecordProperty("period_ratio", sci(period / (2 * kPi / Omega)));
  RecordProperty("mean_rate_diff_over_max", sci(sum_rate_diff / n / max_rate_diff));
  RecordProperty("max_rate_diff", sci(max_rate_diff));
  RecordProperty("tension_mean_ratio", sci(sum_tension / n / (c.model.satellite_mass_kg * (l + rr) * omega * omega)));
  // Oscillation ABOUT theta_t_dot: the mean difference is small against the amplitude.
  EXPECT_GT(max_rate_diff, 1e-4);
  EXPECT_LT(std::fabs(sum_rate_diff / n), 0.05 * max_rate_diff);
  // Tension oscillates about the centrifugal value m (l + r) omega^2 (~200 N, the k_theta != 0 value), to 1 %.
  EXPECT_NEAR(sum_tension / n / (c.model.satellite_mass_kg * (l + rr) * omega * omega), 1.0, 0.01);
}

TEST(PlanarDeployment, NoHubControlSmallInitialLengthWrapsTheTethers) {
  // k_theta = 0, l0 = 1 cm: the tethers run ahead of the hub (the tension torque N r F_c sin delta
  // cannot turn the hub fast enough) until delta reaches pi/2 (tether against the hub): the run
  // fails and says when; the reel stall before it is reported with its time.
  PlanarDeploymentConfig c = table1(0.01, 0.0);
  const PlanarDeploymentResult r = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("misalignment"), std::string::npos) << r.failure;
  EXPECT_LT(r.t_final_s, 10.0);
  const auto& stall = verdict(r, "l_dot >= 0");
  EXPECT_FALSE(stall.satisfied);
  EXPECT_LT(stall.first_violation_time_s, r.t_final_s);
  EXPECT_FALSE(r.all_constraints_met());
}

TEST(PlanarDeployment, TensionViolationIsLocatedExactly) {
  // F_min = 0.4 N: the brake-phase tension of Table 1 falls below it (its minimum is ~0.31 N).
  // The first violation time is a located event: a run stopped there has F_c = F_min to 1e-7 N,
  // and the tension was above F_min one second earlier.
  PlanarDeploymentConfig c = table1(0.2);
  c.targets.tension_min_N = 0.4;
  const PlanarDeploymentResult r = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
  const auto& v = verdict(r, "tension >= F_min");
  ASSERT_FALSE(v.satisfied);
  EXPECT_GT(v.first_violation_time_s, c.program.t1_s);
  EXPECT_LT(v.first_violation_time_s, c.program.t2_s);
  EXPECT_LT(v.worst_value, 0.4);
  EXPECT_NEAR(v.worst_value, r.min_tension_N[1], 1e-12);
  for (double dt : {0.0, -1.0}) {
    sim::PlanarDeploymentSystem sys(c);
    const PlanarDeploymentResult part = sim::run_planar_deployment(sys, sim::default_planar_run_options(v.first_violation_time_s + dt));
    const double F = sys.tension(part.t_final_s, part.run.x_end);
    if (dt == 0.0) {
      EXPECT_NEAR(F, 0.4, 1e-7);
      RecordProperty("F_at_violation_minus_Fmin", sci(F - 0.4));
      RecordProperty("t_violation", sci(v.first_violation_time_s));
    } else {
      EXPECT_GT(F, 0.4);
    }
  }
}

TEST(PlanarDeployment, SpinAboveTargetAtEndOfBrakingIsReported) {
  PlanarDeploymentConfig c = table1(0.2);
  c.program.omega_end_radps = 0.001;  // below the spin at t2 (~0.0039 1/s)
  const PlanarDeploymentResult r = sim::run_planar_deployment(c, sim::default_planar_run_options(2500.0));
  const auto& v = verdict(r, "theta_t_dot(t_end)");
  EXPECT_FALSE(v.satisfied);
  EXPECT_NEAR(r.t_end_s, 600.0, 1e-8);
  EXPECT_NEAR(v.worst_value, r.spin_at_end_of_braking_radps - 0.001, 1e-15);
}

TEST(PlanarDeployment, SymmetricStarsOfTwoToFiveSatellites) {
  // The per-satellite tether dynamics do not depend on N under alignment, so every star
  // reaches ~1 km at t2 (within the misalignment effect of a few metres) and spins up.
  for (int n : {2, 4, 5}) {
    PlanarDeploymentConfig c = table1(0.2);
    c.model.satellite_count = n;
    const PlanarDeploymentResult r = sim::run_planar_deployment(c, sim::default_planar_run_options(3000.0));
    ASSERT_TRUE(r.completed) << "N=" << n << ": " << r.failure;
    EXPECT_NEAR(r.end_of_braking_length_m, 1000.0, 10.0) << "N=" << n;
    EXPECT_NEAR(r.theta_t_dot_at_t_end_radps, 0.1, 1e-9);
  }
}

TEST(PlanarDeployment, BadConfigurationIsRejectedWithAMessage) {
  PlanarDeploymentConfig c = table1(0.0);
  EXPECT_THROW(sim::PlanarDeploymentSystem{c}, std::invalid_argument);
  c = table1(0.2);
  c.program.t2_s = 100.0;  // before t1
  try {
    sim::PlanarDeploymentSystem s(c);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("t2"), std::string::npos);
  }
}

TEST(NominalTrajectory, InterpolatesThePlanarRun) {
  PlanarDeploymentConfig c = table1(0.2);
  auto o = sim::default_planar_run_options(2500.0);
  o.output_interval_s = 1.0;
  const sim::NominalRun nr = sim::build_nominal_trajectory(c, o);
  const auto& tr = nr.trajectory;
  EXPECT_NEAR(tr.t_first_s(), 0.0, 0.0);
  // Right-continuous at the arrest: l_dot = 0 and the reel locked from t2 on.
  const auto at2 = tr.at(600.0);
  EXPECT_EQ(at2.l_dot_mps, 0.0);
  EXPECT_TRUE(at2.reel_locked);
  EXPECT_TRUE(at2.thrust_on);
  EXPECT_EQ(at2.phase, control::DeploymentPhase::SpinUp);
  const auto before = tr.at(600.0 - 1e-6);
  EXPECT_FALSE(before.thrust_on);
  EXPECT_NEAR(before.l_dot_mps, nr.result.end_of_braking_speed_mps, 1e-6);
  EXPECT_NEAR(tr.at(3000.0).l_m, nr.result.end_of_braking_length_m, 1e-9);
  // Mid-sample values against independent runs stopped at those times: Hermite l to 1e-5 m
  // at 1 s spacing, l_dot (linear) to 1e-4 m/s.
  for (double t : {37.3, 250.5, 599.5}) {
    sim::PlanarDeploymentSystem sys(c);
    const auto part = sim::run_planar_deployment(sys, sim::default_planar_run_options(t));
    const auto p = tr.at(t);
    EXPECT_NEAR(p.l_m, part.run.x_end[0], 1e-5) << t;
    EXPECT_NEAR(p.l_dot_mps, part.run.x_end[3], 1e-4) << t;
    EXPECT_NEAR(p.tension_N, sys.tension(t, part.run.x_end), 1e-3) << t;
  }
  EXPECT_THROW(control::NominalTrajectory(std::vector<control::NominalTrajectorySample>(1)), std::invalid_argument);
}
