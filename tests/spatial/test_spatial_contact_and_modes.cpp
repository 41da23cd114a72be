// Hub-contact stop and the slack/taut mode logic of SpatialFormationSystem on constructed
// geometries with closed-form answers (docs/tether_spatial.md, "Hub contact" and "Mode logic").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "kosmodyn/sim/spatial_formation_system.hpp"

using namespace kosmodyn;
using math::Vec3;

namespace {

// A hub so heavy that the tether forces (< 10 N) move and turn it by < 1e-11 over the run: the
// hub attachment is a fixed point, and the satellite's motion about it has a closed form.
constexpr double kHeavy = 1e12;

models::SpatialFormationModel one_satellite_model(const Vec3& hub_attach_B, const Vec3& centre_B) {
  models::SpatialFormationModel m;
  m.gravity.enabled = false;
  m.hub.mass_kg = kHeavy;
  m.hub.J_B = math::Mat3::Identity() * kHeavy;
  m.hub.k_theta_Nms = 0.0;
  m.hub.centre_B = centre_B;
  models::SpatialSatellite s;  // point mass, 20 kg, C = 7070 N, m_in = 0.2 kg (paper Tables 1-2)
  s.hub_attach_B = hub_attach_B;
  s.thrust_N = 0.0;
  m.satellites.push_back(s);
  return m;
}

// A program that never switches (time events far away) with constant nominal values.
control::NominalProgram constant_program(double l_dot, double tension) {
  control::ThrustSchedule sch{1e6, 2e6, 3e6};
  return control::NominalProgram(0.0, 1e6, {100.0, 100.0}, {l_dot, l_dot}, {tension, tension}, {0.0, 0.0}, sch,
                                 "constant (test)");
}

sim::Vector hub_at_rest(const sim::SpatialFormationSystem& sys) {
  sim::Vector x = sim::Vector::Zero(static_cast<Eigen::Index>(sys.state_size()));
  models::store_attitude(math::Mat3::Identity(), x.data() + sys.layout().hub.q);
  return x;
}

std::size_t index_of(const sim::HybridSystem& s, const std::string& name) {
  for (std::size_t i = 0; i < s.event_count(); ++i)
    if (s.event_decl(i).name == name) return i;
  ADD_FAILURE() << "no event " << name;
  return 0;
}

sim::RunOptions run_options(double t_final) {
  sim::RunOptions o;
  o.t_final_s = t_final;
  o.output_interval_s = 0.01;
  o.integrator.method = "dop853";
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-12;
  return o;
}

// A satellite circling the (fixed) hub attachment A on a taut held tether, in the plane of the
// hub's x and y axes: dr = d (cos b, sin b, 0) in the frame of the surface normal n at A, with
// b = b0 + w t. The tension that keeps it on the circle is m w^2 d, so L = d / (1 + m w^2 d / C).
// The angle between the tether and n is b, which reaches 90 deg at t* = (pi/2 - b0) / w.
struct Circling {
  double t_stop, alpha_paper_at_stop, alpha_surface_at_stop, d_at_stop;
  sim::RunResult result;
};

Circling run_circling(double d, const Vec3& centre_B, double attach_angle) {
  const double r = 2.0;  // hub radius, paper Table 1
  const Vec3 u(std::cos(attach_angle), std::sin(attach_angle), 0.0);  // surface normal at A
  const Vec3 A = centre_B + r * u;
  sim::SpatialFormationSystem sys(one_satellite_model(A, centre_B), constant_program(0.0, 0.0),
                                  {control::DeployerLawParams{}});
  const double w = 0.5, b0 = 0.3, m = 20.0, C = 7070.0;
  const Vec3 t_hat = Vec3::UnitZ().cross(u);
  sim::Vector x = hub_at_rest(sys);
  const auto& o = sys.layout().sat[0];
  const Vec3 rel = d * (std::cos(b0) * u + std::sin(b0) * t_hat);
  models::store3(A + rel, x.data() + o.r);
  models::store3(w * Vec3::UnitZ().cross(rel), x.data() + o.v);
  x[static_cast<Eigen::Index>(o.L)] = d / (1.0 + m * w * w * d / C);
  auto modes = sys.modes();
  modes.reel[0] = models::ReelMode::Held;  // the reel does not move: a rigid circle
  sys.set_modes(modes);
  Circling c;
  c.result = sim::simulate(sys, x, run_options(10.0), {});
  c.t_stop = c.result.t_end_s;
  const auto ts = sys.tether_state(c.result.x_end, 0);
  c.alpha_paper_at_stop = ts.alpha_hub;
  c.alpha_surface_at_stop = ts.alpha_surface;
  c.d_at_stop = ts.d;
  return c;
}

}  // namespace

TEST(SpatialHubContact, ShortTetherStopsWhenItLeansOntoTheHubSurface) {
  // A 5 cm tether (the old stop was armed only beyond 1 m): closed form t* = (pi/2 - 0.3) / 0.5.
  const double t_star = (math::kPi / 2 - 0.3) / 0.5;  // 2.5416 s
  const auto c = run_circling(0.05, Vec3::Zero(), 0.0);
  ASSERT_TRUE(c.result.ok) << c.result.failure;
  ASSERT_FALSE(c.result.events.empty());
  EXPECT_EQ(c.result.events.back().name, "tether1.wraps_hub");
  EXPECT_NEAR(c.t_stop, t_star, 1e-6);  // integration error of a 0.5 rad/s circle at rtol 1e-10
  EXPECT_NEAR(c.alpha_surface_at_stop, math::kPi / 2, 1e-9);
  EXPECT_NEAR(c.d_at_stop, 0.05, 1e-6);  // still on the circle (stretch m w^2 d L / C = 3.5e-7 m is in L)
}

TEST(SpatialHubContact, LongTetherStopsAtTheSameAngle) {
  const double t_star = (math::kPi / 2 - 0.3) / 0.5;
  const auto c = run_circling(10.0, Vec3::Zero(), 0.0);
  ASSERT_TRUE(c.result.ok) << c.result.failure;
  EXPECT_EQ(c.result.events.back().name, "tether1.wraps_hub");
  EXPECT_NEAR(c.t_stop, t_star, 1e-6);
}

TEST(SpatialHubContact, ContactIsMeasuredFromTheSurfaceNormalNotFromTheCm) {
  // Fig. 5's CM offset (0.1 r along x_c, paper §7): the geometric centre is at -0.2 m x_c from
  // the CM. For the attachment at 120 deg the paper's alpha_ck (eq. (21), from the CM) differs
  // from the angle to the surface normal by the angle between r_ck = (-1.2, 1.732) and
  // u = (-0.5, 0.866): atan2(1.732, -1.2) - 2 pi / 3 = 0.0823 rad. The stop must come at the
  // surface's 90 deg (same t* as without offset). Leaning in the spin sense (toward +t) from u,
  // the tether points at 120 + 90 deg and r_ck at 124.7 deg, so there alpha_ck = 90 deg - 0.0823
  // rad = 1.4885 rad: a stop on alpha_ck would come 0.16 s late, the tether 4.7 deg into the hub.
  const double t_star = (math::kPi / 2 - 0.3) / 0.5;
  const Vec3 centre(-0.2, 0.0, 0.0);
  const auto c = run_circling(1.0, centre, 2.0 * math::kPi / 3.0);
  ASSERT_TRUE(c.result.ok) << c.result.failure;
  EXPECT_EQ(c.result.events.back().name, "tether1.wraps_hub");
  EXPECT_NEAR(c.t_stop, t_star, 1e-6);
  const double offset_angle = std::atan2(std::sqrt(3.0), -1.2) - 2.0 * math::kPi / 3.0;
  EXPECT_NEAR(offset_angle, 0.0823, 1e-4);
  EXPECT_NEAR(c.alpha_paper_at_stop, math::kPi / 2 - offset_angle, 1e-8);
}

TEST(SpatialBodyContact, GapIsTheDistanceBetweenTheSpheres) {
  // Hub centre at -0.2 m x_c from the CM (Fig. 5's offset), hub turned 90 deg about z, the
  // attachment at r = 2 m from the centre along the hub's y; a rigid satellite with r_k = 0.2 m.
  models::SpatialHub hub;
  hub.centre_B = Vec3(-0.2, 0.0, 0.0);
  models::SpatialSatellite sat;
  sat.rigid = true;
  sat.attach_B = Vec3(0.2, 0.0, 0.0);
  sat.hub_attach_B = hub.centre_B + Vec3(0.0, 2.0, 0.0);
  math::Mat3 C_BI;  // hub axes = OXYZ turned +90 deg about z: x_c = Y, y_c = -X
  C_BI << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  // The centre in OXYZ: C^T (-0.2, 0, 0) = (0, -0.2, 0). A satellite CM at (3, -0.2, 4) is
  // 5 m from it: gap 5 - (2 + 0.2).
  EXPECT_NEAR(models::hub_body_gap_m(hub, sat, C_BI, Vec3(3.0, -0.2, 4.0)), 2.8, 1e-14);
  EXPECT_NEAR(models::hub_body_gap_m(hub, sat, C_BI, Vec3(0.0, 1.9, 0.0)), 2.1 - 2.2, 1e-14);  // overlap
  sat.rigid = false;  // a point mass has no body
  EXPECT_TRUE(std::isinf(models::hub_body_gap_m(hub, sat, C_BI, Vec3(0.0, 1.9, 0.0))));
}

TEST(SpatialBodyContact, SatelliteDriftingIntoTheHubStopsAtTheCollision) {
  // A rigid satellite (r_k = 0.5 m, attachment on its far side: e_x away from the hub) drifting
  // straight at the fixed hub at 0.1 m/s on a slack tether: no force, no torque, so its CM moves
  // uniformly and the tether chord stays along the surface normal (no wrap). The spheres touch
  // when the CM is at r + r_k = 2.5 m from the centre: from 3.0 m, at t* = 0.5 / 0.1 = 5 s.
  auto model = one_satellite_model(Vec3(2, 0, 0), Vec3::Zero());
  model.satellites[0].rigid = true;
  model.satellites[0].attach_B = Vec3(0.5, 0.0, 0.0);
  model.satellites[0].J_B = math::Mat3::Identity() * 0.32;
  sim::SpatialFormationSystem sys(model, constant_program(0.0, 0.0), {control::DeployerLawParams{}});
  sim::Vector x = hub_at_rest(sys);
  const auto& o = sys.layout().sat[0];
  models::store3(Vec3(3.0, 0, 0), x.data() + o.r);
  models::store3(Vec3(-0.1, 0, 0), x.data() + o.v);
  models::store_attitude(math::Mat3::Identity(), x.data() + o.q);  // e_x = +X, away from the hub
  x[static_cast<Eigen::Index>(o.L)] = 10.0;                  // d = 1.5 m: slack
  auto modes = sys.modes();
  modes.taut[0] = 0;
  modes.reel[0] = models::ReelMode::Held;
  sys.set_modes(modes);
  const auto r = sim::simulate(sys, x, run_options(10.0), {});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().name, "sat1.touches_hub");
  EXPECT_NEAR(r.t_end_s, 5.0, 1e-9);  // uniform motion: only the root finder's tolerance
  const auto ts = sys.tether_state(r.x_end, 0);
  EXPECT_LT(ts.alpha_surface, 1e-9);  // the tether never leaned: the body, not the tether, hit

  // The run's verdict names the collision.
  sim::SpatialRunMonitor monitor(sys, sim::SuccessCriteria{});
  monitor.observe(r.t_end_s, r.x_end, sim::OutputReason::Final);
  const auto summary = monitor.summary(r);
  EXPECT_FALSE(summary.success);
  EXPECT_NE(summary.reason.find("sat1 collides with the hub"), std::string::npos) << summary.reason;
  EXPECT_EQ(summary.reason_class, "satellite collides with the hub");
}

TEST(SpatialBodyContact, TwoSatellitesDriftingTogetherStopAtTheirCollision) {
  // Two rigid satellites (r_k = 0.3 m and 0.2 m) far from a fixed hub, on slack tethers, closing
  // at 0.1 + 0.15 m/s along Y from 2.0 m apart: the spheres touch at a centre distance of
  // 0.5 m, at t* = 1.5 / 0.25 = 6 s. Their tethers' chords point away from the hub throughout.
  auto model = one_satellite_model(Vec3(2, 0, 0), Vec3::Zero());
  models::SpatialSatellite s2 = model.satellites[0];
  s2.hub_attach_B = Vec3(2, 0, 0) * 1.0;
  model.satellites.push_back(s2);
  for (auto& s : model.satellites) {
    s.rigid = true;
    s.J_B = math::Mat3::Identity() * 0.32;
  }
  model.satellites[0].attach_B = Vec3(-0.3, 0.0, 0.0);  // e_x = +X: attachment toward the hub
  model.satellites[1].attach_B = Vec3(-0.2, 0.0, 0.0);
  sim::SpatialFormationSystem sys(model, constant_program(0.0, 0.0), {control::DeployerLawParams{}});
  ASSERT_EQ(sys.event_decl(sys.event_count() - 1).name, "sat1.touches_sat2");
  sim::Vector x = hub_at_rest(sys);
  auto modes = sys.modes();
  const double Y[2] = {-1.0, 1.0}, V[2] = {0.1, -0.15};
  for (int k = 0; k < 2; ++k) {
    const auto& o = sys.layout().sat[static_cast<std::size_t>(k)];
    models::store3(Vec3(20.0, Y[k], 0.0), x.data() + o.r);
    models::store3(Vec3(0.0, V[k], 0.0), x.data() + o.v);
    models::store_attitude(math::Mat3::Identity(), x.data() + o.q);
    x[static_cast<Eigen::Index>(o.L)] = 100.0;  // slack
    modes.taut[static_cast<std::size_t>(k)] = 0;
    modes.reel[static_cast<std::size_t>(k)] = models::ReelMode::Held;
  }
  sys.set_modes(modes);
  const auto r = sim::simulate(sys, x, run_options(10.0), {});
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().name, "sat1.touches_sat2");
  EXPECT_NEAR(r.t_end_s, 6.0, 1e-9);
  sim::SpatialRunMonitor monitor(sys, sim::SuccessCriteria{});
  monitor.observe(r.t_end_s, r.x_end, sim::OutputReason::Final);
  const auto summary = monitor.summary(r);
  EXPECT_NE(summary.reason.find("sat1 collides with sat2"), std::string::npos) << summary.reason;
  EXPECT_EQ(summary.reason_class, "satellites collide");
  EXPECT_NEAR(models::satellite_body_gap_m(model.satellites[0], Vec3(0, 0, 0), model.satellites[1], Vec3(3, 4, 0)),
              5.0 - 0.5, 1e-15);
  model.satellites[1].rigid = false;
  EXPECT_TRUE(std::isinf(models::satellite_body_gap_m(model.satellites[0], Vec3::Zero(), model.satellites[1], Vec3::Zero())));
}

TEST(SpatialModes, ReelOverrunningAnOutboundSatelliteStopsAndTheTetherStaysTaut) {
  // A satellite coasting outward at v0 = 0.1 m/s on a 100 m tether whose reel pays out faster
  // (L' = 0.15 m/s). The tension falls to zero, the event stops the reel (paper §4: T <= 0 stops
  // deployment); the satellite still moves out, so the tether is stretched again at once and
  // must stay taut (before the fix it was marked slack for good and the satellite coasted off
  // at 0.1 m/s with no force: fig6_no_damping's tether 2, d - L = 16 km "slack").
  // Brake (16) in the feed-forward form with K_l = 0: U = 0.5 N + K_v (L' - 0.1), K_v = 7.8.
  // Once sliding (reel and satellite accelerate together, T = U + m_in v'), with s = v - v*,
  // v* = 0.1 - 0.5 / 7.8 = 0.0359 m/s: m s' = -T, T = K_v (L' - v*) + m_in s', and L' = v - e'
  // with the stretch e = T / k, k = C / L = 70.7 N/m (the tether shortens as T decays, so the
  // reel pays out slower than the satellite moves). For s ~ exp(-lambda t):
  //   (K_v m / k) lambda^2 - (m + m_in) lambda + K_v = 0,
  // slow root lambda = 0.404 1/s (tau = 2.475 s; a rigid tether would give (m + m_in) / K_v =
  // 2.590 s, 1.9e-4 m/s off at 10 s).
  sim::SpatialFormationSystem sys(one_satellite_model(Vec3(2, 0, 0), Vec3::Zero()), constant_program(0.1, 0.5),
                                  {[] {
                                    control::DeployerLawParams p;
                                    p.K_l_Npm = 0.0;
                                    p.hold_after_t2 = false;
                                    return p;
                                  }()});
  const double d0 = 100.0, v0 = 0.1, m = 20.0, m_in = 0.2, K_v = 7.8;
  sim::Vector x = hub_at_rest(sys);
  const auto& o = sys.layout().sat[0];
  models::store3(Vec3(2.0 + d0, 0, 0), x.data() + o.r);
  models::store3(Vec3(v0, 0, 0), x.data() + o.v);
  x[static_cast<Eigen::Index>(o.L)] = d0 - 1e-5;  // 0.7 mN
  x[static_cast<Eigen::Index>(o.L_dot)] = 0.15;

  // The handler alone, at d = L with the reel overrunning: reel stopped, tether taut.
  {
    sim::Vector xe = x;
    xe[static_cast<Eigen::Index>(o.L)] = d0;
    auto copy = sys;
    copy.handle_event(index_of(copy, "tether1.slack_taut"), 0.0, xe);
    EXPECT_EQ(copy.modes().taut[0], 1);
    EXPECT_EQ(copy.modes().reel[0], models::ReelMode::Stopped);
    EXPECT_EQ(xe[static_cast<Eigen::Index>(o.L_dot)], 0.0);
    // The same point with the satellite moving in (d' < 0): genuinely slack.
    models::store3(Vec3(-0.05, 0, 0), xe.data() + o.v);
    auto copy2 = sys;
    copy2.handle_event(index_of(copy2, "tether1.slack_taut"), 0.0, xe);
    EXPECT_EQ(copy2.modes().taut[0], 0);
  }

  // The run: the satellite is braked toward v*; the tether is never slack.
  struct Watch final : sim::Observer {
    const sim::SpatialFormationSystem* s;
    double worst_slack_stretch = 0, v_at_10 = 0;
    long slack_samples = 0;
    void observe(double t, const sim::Vector& xs, sim::OutputReason) override {
      const auto ts = s->tether_state(xs, 0);
      if (!s->modes().taut[0]) {
        ++slack_samples;
        worst_slack_stretch = std::max(worst_slack_stretch, ts.d - ts.L);
      }
      if (std::abs(t - 10.0) < 1e-9) v_at_10 = ts.d_dot;
    }
  } watch;
  watch.s = &sys;
  const auto r = sim::simulate(sys, x, run_options(10.0), {&watch});
  ASSERT_TRUE(r.ok) << r.failure;
  const double v_star = 0.1 - 0.5 / K_v, k = 7070.0 / d0, a = K_v * m / k, b = m + m_in;
  const double lambda = (b - std::sqrt(b * b - 4.0 * a * K_v)) / (2.0 * a);
  EXPECT_NEAR(lambda, 0.404, 1e-3);
  // Tolerance 5e-5 m/s: the fast root (8.75 1/s) of the start-up re-shares the initial amplitude
  // by O(0.404 / 8.75) = 5 % of s(10 s) = 1.1e-3 m/s; L grows by 0.5 % (k by -0.5 %).
  EXPECT_NEAR(watch.v_at_10, v_star + (v0 - v_star) * std::exp(-lambda * 10.0), 5e-5);
  EXPECT_EQ(watch.slack_samples, 0);
  EXPECT_EQ(watch.worst_slack_stretch, 0.0);
  // Bounded events, for a stated reason: one arrest at zero tension, one release (T > U + 1 mN,
  // 0.1 ms later); then the reel on the 70.7 N/m tether is critically damped by K_v
  // (zeta = K_v / (2 sqrt(C / L m_in)) = 1.04), so L' does not overshoot and T stays > 0.
  long tether_reel_events = 0;
  for (const auto& e : r.events)
    if (e.name.rfind("tether1.", 0) == 0 || e.name.rfind("reel1.", 0) == 0) ++tether_reel_events;
  EXPECT_EQ(tether_reel_events, 2);
}
