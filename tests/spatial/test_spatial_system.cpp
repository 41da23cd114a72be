// The HybridSystem's discrete state: every mode change is a located event with a handler.
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/sim/spatial_formation_system.hpp"

using namespace kosmodyn;
using math::Vec3;

namespace {

sim::SpatialFormationSystem make_system(bool rigid) {
  models::SpatialFormationModel m;
  for (int k = 0; k < 3; ++k) {
    models::SpatialSatellite s;
    const double a = 2.0 * math::kPi * k / 3.0;
    s.hub_attach_B = 2.0 * Vec3(std::cos(a), std::sin(a), 0.0);
    s.rigid = rigid;
    if (rigid) {
      s.attach_B = Vec3(0.2, 0, 0);
      s.thrust_dir_B = models::nominal_rigid_thrust_dir_B(math::kPi / 3);
    }
    m.satellites.push_back(s);
  }
  return sim::SpatialFormationSystem(m, control::aligned_nominal_program({}), {control::DeployerLawParams{}});
}

sim::SpatialInitialConditions paper_ic() {
  sim::SpatialInitialConditions ic;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * math::kPi * k / 3.0;
    const Vec3 u(std::cos(a), std::sin(a), 0.0);
    ic.tether_dir_B.push_back(u);
    ic.l0_m.push_back(0.01);
    ic.V_r_B.push_back(0.1 * u);  // Table 1
  }
  return ic;
}

std::size_t index_of(const sim::HybridSystem& s, const std::string& name) {
  for (std::size_t i = 0; i < s.event_count(); ++i)
    if (s.event_decl(i).name == name) return i;
  ADD_FAILURE() << "no event " << name;
  return 0;
}

}  // namespace

TEST(SpatialSystem, InitialStateIsTautPayingAndOnTheOrbit) {
  auto sys = make_system(true);
  sim::Vector x = sys.initial_state(paper_ic());
  sim::Vector g(static_cast<Eigen::Index>(sys.event_count()));
  sys.event_functions(0.0, x, g);
  for (Eigen::Index i = 0; i < g.size(); ++i) EXPECT_GT(g[i], 0.0) << sys.event_decl(static_cast<std::size_t>(i)).name;
  // Circular 500 km orbit (Table 2): |R| = R_E + 500 km, |V| = sqrt(mu / R), at the system CM.
  const auto& L = sys.layout();
  const Vec3 r = models::load3(x.data() + L.hub.r);
  EXPECT_NEAR(r.norm(), 6378137.0 + 500e3, 3.0);  // the hub CM is within metres of the system CM
  // Each tether starts with the nominal tension 0.42 N (eq. (10) at t = 0).
  const auto ts = sys.tether_state(x, 0);
  EXPECT_NEAR(ts.tension, 20.0 * 2.01 * 0.01 + 0.0202, 1e-6);
  EXPECT_NEAR(ts.d, 0.01, 1e-12);
  EXPECT_NEAR(ts.alpha_sat, 0.0, 1e-7);
  // tethers, reels, wraps, body contacts with the hub; t1, t2, t_end; 3 pairs of rigid
  // satellites (the attitudes are quaternions: no re-orthonormalisation events)
  EXPECT_EQ(sys.event_count(), 4u * 3u + 3u + 3u);
  // The satellites' spheres start 2 (r + l0 + r_k) sin(60 deg) - 2 r_k = 3.428 m apart.
  EXPECT_NEAR(g[static_cast<Eigen::Index>(index_of(sys, "sat1.touches_sat2"))], 2.0 * 2.21 * std::sin(math::kPi / 3.0) - 0.4,
              1e-9);
  // Separation leaves the rigid satellites' spheres l0 = 1 cm from the hub's (paper §7: the
  // tether starts at l0 along the surface normal, the CM r_k = 0.2 m behind its attachment).
  for (int k = 1; k <= 3; ++k)
    EXPECT_NEAR(g[static_cast<Eigen::Index>(index_of(sys, "sat" + std::to_string(k) + ".touches_hub"))], 0.01, 1e-9);
}

TEST(SpatialSystem, SlackStopReleaseAndHold) {
  auto sys = make_system(true);
  sim::Vector x = sys.initial_state(paper_ic());
  sim::Vector g(static_cast<Eigen::Index>(sys.event_count()));
  const auto& o = sys.layout().sat[0];
  const auto L0 = static_cast<Eigen::Index>(o.L), Ld0 = static_cast<Eigen::Index>(o.L_dot);
  const std::size_t slack = index_of(sys, "tether1.slack_taut"), reel = index_of(sys, "reel1.stop_release");
  // Pay out past the satellite: the slack function goes negative; the handler makes the tether
  // slack and stops the reel (paper §4: T <= 0 stops deployment).
  x[L0] *= 1.5;
  sys.event_functions(0.0, x, g);
  EXPECT_LT(g[static_cast<Eigen::Index>(slack)], 0.0);
  sys.handle_event(slack, 0.0, x);
  EXPECT_EQ(sys.modes().taut[0], 0);
  EXPECT_EQ(sys.modes().reel[0], models::ReelMode::Stopped);
  EXPECT_EQ(x[Ld0], 0.0);
  sys.event_functions(0.0, x, g);
  EXPECT_GT(g[static_cast<Eigen::Index>(slack)], 0.0);  // now watching for taut again
  EXPECT_GT(g[static_cast<Eigen::Index>(reel)], 0.0);   // slack: no release
  // Stretch it hard: taut again, and the tension (>> brake) releases the reel.
  x[L0] = 0.5 * sys.tether_state(x, 0).d;
  sys.event_functions(0.0, x, g);
  EXPECT_LT(g[static_cast<Eigen::Index>(slack)], 0.0);
  sys.handle_event(slack, 0.0, x);
  EXPECT_EQ(sys.modes().taut[0], 1);
  sys.event_functions(0.0, x, g);
  EXPECT_LT(g[static_cast<Eigen::Index>(reel)], 0.0);
  sys.handle_event(reel, 0.0, x);
  EXPECT_EQ(sys.modes().reel[0], models::ReelMode::Paying);
  // t1: thrust off; t2: thrust on and every reel held with L_dot = 0.
  sys.handle_event(index_of(sys, "thrust.t1_off"), 200.0, x);
  EXPECT_FALSE(sys.modes().thrust_on);
  x[Ld0] = 0.3;
  sys.handle_event(index_of(sys, "thrust.t2_on_reels_held"), 600.0, x);
  EXPECT_TRUE(sys.modes().thrust_on);
  for (auto m : sys.modes().reel) EXPECT_EQ(m, models::ReelMode::Held);
  EXPECT_EQ(x[Ld0], 0.0);
}

// ---- quaternion attitude state (issue 18 §5)
// The attitudes are stored as quaternions and read as C(q / |q|): a quaternion whose norm has
// drifted is the same attitude, so the physics (every derivative but the quaternions' own, which
// are linear in q, and every event function) does not see the norm; and the stored kinematics
// dq/dt = q (x) (0, w) / 2 moves C(q) as dC/dt = -[w x] C (math/rotation.hpp, the paper's (18)).
TEST(SpatialSystem, AQuaternionsNormChangesNoPhysicsAndItsKinematicsIsTheDcms) {
  auto sys = make_system(true);
  sim::Vector x = sys.initial_state(paper_ic());
  const auto& L = sys.layout();
  // Tilt the hub and the satellites away from their symmetric start, so that no term vanishes.
  std::vector<std::size_t> q_offsets{L.hub.q};
  for (const auto& o : L.sat) q_offsets.push_back(o.q);
  for (std::size_t j = 0; j < q_offsets.size(); ++j) {
    const auto off = static_cast<Eigen::Index>(q_offsets[j]);
    const math::Quat turn = math::quat_from_axis_angle(Vec3(1.0, 2.0, -0.5 * double(j)).normalized(), 0.3);
    x.segment<4>(off) = math::quat_multiply(math::Quat(x.segment<4>(off)), turn);
  }
  sim::Vector xd(x.size()), g(static_cast<Eigen::Index>(sys.event_count()));
  ASSERT_EQ(sys.derivatives(10.0, x, xd), sim::RhsStatus::Ok);
  sys.event_functions(10.0, x, g);
  // The same attitudes with |q| = 1.3, 0.8, 1.1, 0.95.
  const double scale[] = {1.3, 0.8, 1.1, 0.95};
  sim::Vector xs = x;
  for (std::size_t j = 0; j < q_offsets.size(); ++j) xs.segment<4>(static_cast<Eigen::Index>(q_offsets[j])) *= scale[j];
  sim::Vector xds(x.size()), gs(g.size());
  ASSERT_EQ(sys.derivatives(10.0, xs, xds), sim::RhsStatus::Ok);
  sys.event_functions(10.0, xs, gs);
  std::vector<bool> is_q(static_cast<std::size_t>(x.size()), false);
  for (std::size_t j = 0; j < q_offsets.size(); ++j)
    for (std::size_t i = 0; i < 4; ++i) {
      is_q[q_offsets[j] + i] = true;
      const auto r = static_cast<Eigen::Index>(q_offsets[j] + i);
      EXPECT_NEAR(xds[r], scale[j] * xd[r], 1e-15 * std::abs(xd[r]) + 1e-18) << sys.state_name(q_offsets[j] + i);
    }
  // Everything else: the same to the rounding of C(q) / |q|^2 (a few ulps of each entry;
  // measured 1.6e-14 relative in the derivatives, 7e-15 in the event functions).
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!is_q[static_cast<std::size_t>(i)]) {
      EXPECT_NEAR(xds[i], xd[i], 1e-13 * (std::abs(xd[i]) + 1e-6)) << sys.state_name(static_cast<std::size_t>(i));
    }
  for (Eigen::Index i = 0; i < g.size(); ++i)
    EXPECT_NEAR(gs[i], g[i], 1e-13 * (std::abs(g[i]) + 1e-3)) << sys.event_decl(static_cast<std::size_t>(i)).name;
  // d/dt C(q(t)) by a central difference along the stored q' (step 1e-4 s: truncation
  // h^2 |w|^3 / 6 ~ 2e-12, rounding eps / h ~ 2e-12; measured 1.6e-12 to 2.6e-12) against
  // -[w x] C with w the stored body rate.
  for (std::size_t j = 0; j < q_offsets.size(); ++j) {
    const auto off = static_cast<Eigen::Index>(q_offsets[j]);
    const math::Quat q = x.segment<4>(off), qd = xd.segment<4>(off);
    const Vec3 w = x.segment<3>(static_cast<Eigen::Index>(j == 0 ? L.hub.w : L.sat[j - 1].w));
    const double h = 1e-4;
    const math::Mat3 C_dot_fd = (models::attitude_dcm(q + h * qd) - models::attitude_dcm(q - h * qd)) / (2.0 * h);
    const math::Mat3 C_dot = -math::skew(w) * models::attitude_dcm(q);
    EXPECT_LT((C_dot_fd - C_dot).cwiseAbs().maxCoeff(), 1e-11) << "body " << j << ", |w| = " << w.norm();
    EXPECT_GT(C_dot.cwiseAbs().maxCoeff(), 1e-3);  // a rate that the check can see
  }
}

TEST(SpatialSystem, GravityGradientTorqueActsOnTheHubAndTheRigidSatellites) {
  // The hub (J = diag(320, 352, 400) kg m^2) and one rigid satellite (J = diag(0.3, 0.5, 0.7))
  // at rest, turned 30 deg about Z, on a slack tether 7000 km from the Earth's centre: the only
  // torque is the gravity gradient, M = 3 mu / R^3 u x (J u) with u the unit radius in body axes
  // (book §2.8.1), so w_dot = J^-1 M. Off by default: then w_dot = 0.
  models::SpatialFormationModel m;
  m.hub.J_B = Vec3(320.0, 352.0, 400.0).asDiagonal();
  m.hub.k_theta_Nms = 0.0;
  models::SpatialSatellite s;
  s.rigid = true;
  s.attach_B = Vec3(0.2, 0, 0);
  s.J_B = Vec3(0.3, 0.5, 0.7).asDiagonal();
  s.hub_attach_B = Vec3(2.0, 0.0, 0.0);
  s.thrust_N = 0.0;
  m.satellites.push_back(s);
  const double R = 7.0e6, mu = m.gravity.mu_m3ps2, c = std::cos(math::kPi / 6), sn = std::sin(math::kPi / 6);
  math::Mat3 C;  // OXYZ -> body: turned +30 deg about Z
  C << c, sn, 0, -sn, c, 0, 0, 0, 1;
  const Vec3 r_SH(0.0, 50.0, 20.0);  // the satellite 54 m from the hub, off the radius
  for (const bool on : {false, true}) {
    SCOPED_TRACE(on);
    m.gravity.gravity_gradient = on;
    sim::SpatialFormationSystem sys(m, control::aligned_nominal_program({}), {control::DeployerLawParams{}});
    const auto& L = sys.layout();
    sim::Vector x = sim::Vector::Zero(static_cast<Eigen::Index>(sys.state_size()));
    models::store3(Vec3(R, 0, 0), x.data() + L.hub.r);
    models::store_attitude(C, x.data() + L.hub.q);
    models::store3(r_SH, x.data() + L.sat[0].r);
    models::store_attitude(C, x.data() + L.sat[0].q);
    x[static_cast<Eigen::Index>(L.sat[0].L)] = 100.0;
    auto modes = sys.modes();
    modes.taut[0] = 0;
    modes.reel[0] = models::ReelMode::Held;
    modes.thrust_on = false;
    sys.set_modes(modes);
    sim::Vector xd(x.size());
    ASSERT_EQ(sys.derivatives(0.0, x, xd), sim::RhsStatus::Ok);
    auto expected = [&](const Vec3& r_I, const math::Mat3& J) -> Vec3 {
      if (!on) return Vec3::Zero();
      const Vec3 u = C * r_I.normalized();
      const double n = r_I.norm();
      return J.inverse() * (3.0 * mu / (n * n * n) * u.cross(J * u));
    };
    const Vec3 wd_hub = models::load3(xd.data() + L.hub.w), wd_sat = models::load3(xd.data() + L.sat[0].w);
    const Vec3 e_hub = expected(Vec3(R, 0, 0), m.hub.J_B), e_sat = expected(Vec3(R, 0, 0) + r_SH, s.J_B);
    // Hub: only M_z = 3 mu / R^3 (J_yy - J_xx) u_x u_y, u = (cos 30, -sin 30, 0):
    // w_dot_z = -1.2077e-7 1/s^2.
    if (on) {
      EXPECT_NEAR(e_hub.z(), 3.0 * mu / (R * R * R) * (352.0 - 320.0) * c * (-sn) / 400.0, 1e-20);
      EXPECT_NEAR(e_hub.z(), -1.2077e-7, 1e-11);
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(wd_hub[i], e_hub[i], 1e-12 * (1e-8 + e_hub.norm())) << i;
      EXPECT_NEAR(wd_sat[i], e_sat[i], 1e-12 * (1e-8 + e_sat.norm())) << i;
    }
    if (on) {
      EXPECT_GT(std::abs(wd_sat.x()), 0.0);  // the satellite, off the radius, turns about all axes
    }
  }
}
