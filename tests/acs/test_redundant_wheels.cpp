// Redundant wheel sets on the spacecraft assembly (issue 12): the minimum-norm distribution on the
// book's pyramid against the closed form (4.10), the torque balance A m = M, null motion that moves
// the speeds without touching the body, per-wheel momentum limits, failures (no_torque,
// stuck_command, seized) with the distribution re-solved over the other wheels, and the envelope
// margin. Sources: digest reference/book_ch3_4.md §2.8 (4.8, corrected), §2.9 (4.9), (4.10), the
// null space (1, -1, 1, -1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kosmodyn/control/momentum_envelope.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Vec3;
using testing::load;
using testing::RowKeeper;

using testing::run;

// The book's pyramid (alpha = arctan sqrt2, beta1 = pi/4, digest (4.9)): axes (1, +-1, +-1)/sqrt3.
std::string pyramid(const std::string& extra = "", double max_torque = 0.2) {
  const char* axes[4] = {"[1, 1, 1]", "[1, -1, 1]", "[1, -1, -1]", "[1, 1, -1]"};
  std::string s = "actuators:\n";
  for (int i = 0; i < 4; ++i)
    s += "  - {type: reaction_wheel, name: rw" + std::to_string(i + 1) + ", axis: " + axes[i] +
         ", inertia: 0.02, max_speed: 600 rad/s, max_torque: " + std::to_string(max_torque) + " N m, command: \"dist.wheel_torque[" +
         std::to_string(i) + "]\"" + (i == 1 ? extra : "") + "}\n";
  return s;
}

std::string pd_and_dist(const std::string& dist_extra = "", const std::string& pd_extra = "") {
  return "sensors: [{type: truth, name: truth}]\n"
         "flight_software:\n"
         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.05, damping: 0.8, gyroscopic_compensation: true,"
         " attitude: truth.q_BI, rate: truth.w_B, wheel_momentum: truth.h_wheels_B" +
         pd_extra +
         "}\n"
         "  - {type: wheel_distribution, name: dist, wheels: [rw1, rw2, rw3, rw4], torque: pd.torque_B" +
         dist_extra + "}\n";
}

std::size_t slot(const sim::spacecraft::SpacecraftModel& m, const std::string& name) {
  for (const auto& s : m.slots)
    if (s.name == name) return s.offset;
  ADD_FAILURE() << "no slot " << name;
  return 0;
}

TEST(RedundantWheels, PyramidDistributionIsTheClosedForm410AndBalancesTheCommand) {
  // One tick of a body 5 deg off its inertial target: the PD's torque M and the distribution's m.
  auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 1.0, "[120, 100, 80]", "[5 deg, -3 deg, 4 deg]",
                                         "[0.01 deg/s, -0.02 deg/s, 0.015 deg/s]") +
                pyramid() + pd_and_dist());
  sim::Vector x = r.loaded.job->initial_state();
  r.system->on_sample(0, 0, 0.0, x);
  const auto& m = r.system->model();
  const auto& bus = r.system->bus();
  const std::size_t oM = slot(m, "pd.torque_B"), om = slot(m, "dist.wheel_torque");
  const Vec3 M(bus[oM], bus[oM + 1], bus[oM + 2]);
  ASSERT_GT(M.norm(), 1e-3);  // a real command, far below the 0.2 N m limits
  // (4.10): m1 = (sqrt3/4)(Mx + My + Mz), m2 = (sqrt3/4)(Mx - My + Mz), m3 = (sqrt3/4)(Mx - My - Mz), m4 = (sqrt3/4)(Mx + My - Mz)
  const double c = std::sqrt(3.0) / 4.0;
  const double closed[4] = {c * (M.x() + M.y() + M.z()), c * (M.x() - M.y() + M.z()), c * (M.x() - M.y() - M.z()), c * (M.x() + M.y() - M.z())};
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(bus[om + static_cast<std::size_t>(i)], closed[i], 1e-15 + 1e-13 * M.norm()) << "wheel " << i + 1;
    sum += bus[om + static_cast<std::size_t>(i)] * m.wheels[static_cast<std::size_t>(i)].params.axis_B;
  }
  // the wheels' torques along each body axis add up to the command (nothing saturates)
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(sum[a], M[a], 1e-12 * M.norm());
}

TEST(RedundantWheels, PyramidNullMotionIsTheBooksTuningTermNx) {
  // With null motion the pyramid's torques are the book's tuning form (digest §2.9):
  // m = (4.10) + (sqrt3/4) N_x (1, -1, 1, -1) for one N_x; the body command is unchanged.
  auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 1.0, "[120, 100, 80]", "[5 deg, -3 deg, 4 deg]") +
                pyramid() +
                pd_and_dist(", wheel_speeds: truth.wheel_speed, null_motion: {gain: 0.05 1/s, target_speeds: [30, -10, 20, 0]}"));
  sim::Vector x = r.loaded.job->initial_state();
  r.system->on_sample(0, 0, 0.0, x);
  const auto& m = r.system->model();
  const auto& bus = r.system->bus();
  const std::size_t oM = slot(m, "pd.torque_B"), om = slot(m, "dist.wheel_torque");
  const Vec3 M(bus[oM], bus[oM + 1], bus[oM + 2]);
  const double c = std::sqrt(3.0) / 4.0;
  const double closed[4] = {c * (M.x() + M.y() + M.z()), c * (M.x() - M.y() + M.z()), c * (M.x() - M.y() - M.z()), c * (M.x() + M.y() - M.z())};
  const double sign[4] = {1, -1, 1, -1};
  const double Nx = (bus[om] - closed[0]) / c;
  EXPECT_GT(std::abs(Nx), 1e-3);  // the null motion is on
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(bus[om + static_cast<std::size_t>(i)], closed[i] + c * Nx * sign[i], 1e-15 + 1e-13 * M.norm()) << i;
  // wheels at rest: n = -k I_a Omega_t = -0.001 (30, -10, 20, 0) N m; its part along
  // v = (1, -1, 1, -1)/2 is (n . v) v = -0.015 (1, -1, 1, -1), so c N_x = -0.015
  EXPECT_NEAR(Nx, -0.015 / c, 1e-12);
}

TEST(RedundantWheels, ConesAndTheStandbySchemeBalanceTheCommandWithTheLeastNorm) {
  // 5- and 6-wheel cones about x at alpha* = arctan sqrt2, equal spacing, and 3 orthogonal + 1
  // skew (digest §2.9): A m = M to 1e-12, and m is the least-norm solution (in the row space of
  // A: m = A^T (A A^T)^-1 A m).
  const double alpha = std::atan(std::sqrt(2.0));
  auto cone = [&](int n) {
    std::vector<Vec3> a;
    for (int i = 0; i < n; ++i) {
      const double b = 2.0 * 3.14159265358979323846 * i / n;
      a.push_back(Vec3(std::cos(alpha), std::sin(alpha) * std::cos(b), std::sin(alpha) * std::sin(b)));
    }
    return a;
  };
  const std::vector<std::vector<Vec3>> sets = {cone(5), cone(6), {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(1, 1, 1).normalized()}};
  for (const auto& axes : sets) {
    std::string act = "actuators:\n", names;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "  - {type: reaction_wheel, name: w%zu, axis: [%.17g, %.17g, %.17g], inertia: 0.02, max_speed: 600 rad/s, max_torque: 0.2 N m,"
                    " command: \"dist.wheel_torque[%zu]\"}\n",
                    i, axes[i].x(), axes[i].y(), axes[i].z(), i);
      act += buf;
      names += (i ? ", w" : "w") + std::to_string(i);
    }
    auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 1.0, "[120, 100, 80]", "[5 deg, -3 deg, 4 deg]") + act +
                  "sensors: [{type: truth, name: truth}]\nflight_software:\n"
                  "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.05, damping: 0.8,"
                  " attitude: truth.q_BI, rate: truth.w_B}\n"
                  "  - {type: wheel_distribution, name: dist, wheels: [" + names + "], torque: pd.torque_B}\n");
    sim::Vector x = r.loaded.job->initial_state();
    r.system->on_sample(0, 0, 0.0, x);
    const auto& m = r.system->model();
    const auto& bus = r.system->bus();
    const std::size_t oM = slot(m, "pd.torque_B"), om = slot(m, "dist.wheel_torque");
    const Vec3 M(bus[oM], bus[oM + 1], bus[oM + 2]);
    const auto n = static_cast<Eigen::Index>(axes.size());
    Eigen::MatrixXd A(3, n);
    Eigen::VectorXd mv(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      A.col(i) = axes[static_cast<std::size_t>(i)];
      mv[i] = bus[om + static_cast<std::size_t>(i)];
    }
    const Vec3 sum = A * mv;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sum[a], M[a], 1e-12 * M.norm()) << axes.size() << " wheels";
    const Eigen::VectorXd row_space = A.transpose() * (A * A.transpose()).inverse() * (A * mv);
    EXPECT_LT((row_space - mv).norm(), 1e-13 * mv.norm()) << axes.size() << " wheels";
  }
}

TEST(RedundantWheels, NullMotionMovesTheSpeedsAndLeavesTheBodyAlone) {
  // A body at rest on its inertial target; null motion toward Omega_t = 100 (1, -1, 1, -1) rad/s,
  // which is in the null space of A. Per tick (T = 0.1 s) the null torque n_i = -k I_a (Omega_t -
  // Omega) is held, so the speeds follow Omega_n = Omega_t (1 - (1 - k T)^n) exactly at the ticks;
  // the body gets A n = 0: its rate stays at rounding level (asserted < 1e-12 rad/s).
  const double k = 0.05, T = 0.1, target = 100.0;
  auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 60.0, 10.0, "[120, 100, 80]") + pyramid() +
                pd_and_dist(", wheel_speeds: truth.wheel_speed, null_motion: {gain: 0.05 1/s, target_speeds: [100, -100, 100, -100]}"));
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const auto wx = rows.series("w_B.x"), wy = rows.series("w_B.y"), wz = rows.series("w_B.z");
  const auto Om1 = rows.series("rw1.Omega"), Om2 = rows.series("rw2.Omega");
  for (std::size_t j = 0; j < rows.t().size(); ++j) {
    EXPECT_LT(std::abs(wx[j]) + std::abs(wy[j]) + std::abs(wz[j]), 1e-12) << "t = " << rows.t()[j];
    const double n = std::round(rows.t()[j] / T);
    const double expected = target * (1.0 - std::pow(1.0 - k * T, n));
    EXPECT_NEAR(Om1[j], expected, 1e-9 * target) << "t = " << rows.t()[j];
    EXPECT_NEAR(Om2[j], -expected, 1e-9 * target) << "t = " << rows.t()[j];
  }
  EXPECT_GT(Om1.back(), 0.9 * target * (1.0 - std::exp(-k * 60.0)));  // they did move
}

TEST(RedundantWheels, NullMotionTowardTargetsOutsideTheNullSpaceTakesOnlyTheirNullPart) {
  // Target (100, 0, 0, 0) rad/s is not in the null space: only its projection onto the null
  // direction v = (1, -1, 1, -1)/2, (Omega_t . v) v = 25 (1, -1, 1, -1), can be reached without a
  // torque on the body; the speeds follow that projection at the ZOH rate and the body stays at rest.
  const double k = 0.05, T = 0.1;
  auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 30.0, 10.0, "[120, 100, 80]") + pyramid() +
                pd_and_dist(", wheel_speeds: truth.wheel_speed, null_motion: {gain: 0.05 1/s, target_speeds: [100, 0, 0, 0]}"));
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const auto wx = rows.series("w_B.x"), wy = rows.series("w_B.y"), wz = rows.series("w_B.z");
  const double sign[4] = {1, -1, 1, -1};
  for (std::size_t j = 0; j < rows.t().size(); ++j) {
    EXPECT_LT(std::abs(wx[j]) + std::abs(wy[j]) + std::abs(wz[j]), 1e-12) << "t = " << rows.t()[j];
    const double expected = 25.0 * (1.0 - std::pow(1.0 - k * T, std::round(rows.t()[j] / T)));
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(rows.series("rw" + std::to_string(i + 1) + ".Omega")[j], sign[i] * expected, 1e-9 * 25.0) << "t = " << rows.t()[j];
  }
}

TEST(RedundantWheels, MomentumLimitsKeepTheWheelsBelowTheirSpeedLimit) {
  // A constant 0.05 N m disturbance about x: the PD answers, the wheels take the momentum and would
  // reach 600 rad/s (H* = 12 N m s a wheel; the x capacity 4 H* cos(alpha) = 27.7 N m s, about
  // 550 s of the disturbance). With momentum_limits no wheel reaches its limit in 800 s; without,
  // the limit events fire.
  for (const bool limits : {true, false}) {
    auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 800.0, 10.0, "[120, 100, 80]") +
                  pyramid() + "  - {type: constant_torque, name: load, torque_B: [0.05, 0, 0]}\n" +
                  pd_and_dist(std::string(", wheel_speeds: truth.wheel_speed, momentum_limits: ") + (limits ? "true" : "false")));
    RowKeeper rows(*r.system);
    run(r, {&rows});
    long reached = 0;
    for (std::size_t w = 0; w < 4; ++w) reached += r.system->wheel_transitions(w).limit_reached;
    double peak = 0;
    for (const char* n : {"rw1.Omega", "rw2.Omega", "rw3.Omega", "rw4.Omega"})
      for (double v : rows.series(n)) peak = std::max(peak, std::abs(v));
    if (limits) {
      EXPECT_EQ(reached, 0);
      EXPECT_LE(peak, 600.0 + 1e-9);
      EXPECT_GT(peak, 0.99 * 600.0);  // they went up to it
    } else {
      EXPECT_GT(reached, 0);
    }
  }
}

TEST(RedundantWheels, SeizedWheelKeepsTheMomentumAndTheOthersTakeOver) {
  // A free body (no PD in this part: fixed commands would spin the body) with wheel 2 spinning at
  // 300 rad/s; it seizes at t = 5 s: the body takes its momentum (H_I conserved: no external
  // torque, no friction), Omega_2 = 0 from then on.
  const std::string text = testing::spacecraft_head("{method: rk4, fixed_step: 0.05 s}", 20.0, 0.5, "[120, 100, 80]") +
                           "actuators:\n"
                           "  - {type: reaction_wheel, name: rw1, axis: [1, 1, 1], inertia: 0.02, max_speed: 600 rad/s, initial_speed: 100 rad/s}\n"
                           "  - {type: reaction_wheel, name: rw2, axis: [1, -1, 1], inertia: 0.02, max_speed: 600 rad/s, initial_speed: 300 rad/s,"
                           " failure: {mode: seized, time: 5 s}}\n";
  auto r = load(text);
  RowKeeper rows(*r.system);
  run(r, {&rows});
  const Eigen::Vector3d H0 = r.system->angular_momentum_I(0.0, rows.x().front());
  for (std::size_t j = 0; j < rows.t().size(); ++j) {
    const Eigen::Vector3d H = r.system->angular_momentum_I(rows.t()[j], rows.x()[j]);
    EXPECT_LT((H - H0).norm(), 1e-12 * H0.norm()) << "t = " << rows.t()[j];
  }
  EXPECT_TRUE(r.system->wheel_failed(1));
  EXPECT_DOUBLE_EQ(r.system->wheel_transitions(1).failed_at_s, 5.0);
  EXPECT_EQ(rows.series("rw2.Omega").back(), 0.0);
  // the body turns now: it holds rw2's 6 N m s
  EXPECT_GT(rows.series("w_B.x").back(), 1e-3);
}

TEST(RedundantWheels, AfterAFailureTheDistributionResolvesOverTheOtherThree) {
  // The pyramid with rw2 failing at 2 s (each mode): from then on its commanded torque is 0 and the
  // other three still give the command exactly (three of the pyramid's axes span the space), the
  // working envelope is the parallelepiped of rw1, rw3, rw4: V = 8 h^3 |det(a1, a3, a4)|.
  for (const std::string mode : {"no_torque", "stuck_command", "seized"}) {
    auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 10.0, 1.0, "[120, 100, 80]", "[5 deg, -3 deg, 4 deg]") +
                  pyramid(", failure: {mode: " + mode + ", time: 2 s}") + pd_and_dist(", wheel_speeds: truth.wheel_speed"));
    RowKeeper rows(*r.system);
    run(r, {&rows});
    ASSERT_TRUE(r.system->wheel_failed(1)) << mode;
    const auto& m = r.system->model();
    const auto& bus = r.system->bus();
    const std::size_t oM = slot(m, "pd.torque_B"), om = slot(m, "dist.wheel_torque");
    const Vec3 M(bus[oM], bus[oM + 1], bus[oM + 2]);
    ASSERT_GT(M.norm(), 1e-4) << mode;
    EXPECT_EQ(bus[om + 1], 0.0) << mode;
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < 4; ++i) sum += bus[om + i] * m.wheels[i].params.axis_B;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sum[a], M[a], 1e-12 * M.norm()) << mode;
    const double h = 0.02 * 600.0;
    Eigen::Matrix3d A3;
    A3 << m.wheels[0].params.axis_B, m.wheels[2].params.axis_B, m.wheels[3].params.axis_B;
    const control::Envelope& e = r.system->distribution_envelope(0);
    EXPECT_EQ(e.working_wheels, 3u) << mode;
    EXPECT_EQ(e.faces.size(), 6u) << mode;
    EXPECT_NEAR(e.volume, 8.0 * h * h * h * std::abs(A3.determinant()), 1e-12 * e.volume) << mode;
    if (mode == "no_torque") {
      EXPECT_EQ(rows.series("rw2.motor_torque").back(), 0.0);
    }
    if (mode == "stuck_command") {
      // the drive keeps the command it had at the failure: its torque is constant afterwards
      const auto tq = rows.series("rw2.command");
      for (std::size_t j = 0; j < rows.t().size(); ++j) {
        if (rows.t()[j] > 2.5) {
          EXPECT_EQ(tq[j], tq.back()) << "t = " << rows.t()[j];
        }
      }
      EXPECT_NE(tq.back(), 0.0);
    }
  }
}

TEST(RedundantWheels, EnvelopeMarginAtRestIsTheInscribedRadius) {
  // Wheels at rest: the margin is the distance from the centre to the nearest face, the inscribed
  // radius r = 2 sqrt(2/3) H* of the rhombic dodecahedron (digest §2.9), H* = 0.02 * 600 N m s.
  auto r = load(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 0.2, 0.1, "[120, 100, 80]") + pyramid() +
                pd_and_dist(", wheel_speeds: truth.wheel_speed"));
  sim::Vector x = r.loaded.job->initial_state();
  r.system->on_sample(0, 0, 0.0, x);
  const double H = 0.02 * 600.0;
  EXPECT_NEAR(r.system->bus()[slot(r.system->model(), "dist.envelope_margin")], 2.0 * std::sqrt(2.0 / 3.0) * H, 1e-12 * H);
}

TEST(RedundantWheels, BadInputIsRefusedAtItsKey) {
  const std::string head = testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 1.0, "[120, 100, 80]") + pyramid();
  auto refused = [&](const std::string& fsw_extra, const std::string& expect) { testing::expect_load_fails(head + pd_and_dist(fsw_extra), expect, true); };
  refused(", null_motion: {gain: 0.1 1/s, target_speeds: [1, 2, 3, 4]}", "wheel_speeds");
  refused(", momentum_limits: true", "wheel_speeds");
  refused(", wheel_speeds: truth.wheel_speed, null_motion: {gain: 0.1 1/s, target_speeds: [1, 2]}", "target_speeds");
  try {
    load(head + pd_and_dist().replace(pd_and_dist().find("flight_software"), 0, "") + "");
  } catch (...) {
    ADD_FAILURE() << "a plain distribution is refused";
  }
  // an unknown failure mode
  testing::expect_load_fails(testing::spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 1.0, 1.0, "[120, 100, 80]") +
                                 pyramid(", failure: {mode: broken, time: 1 s}") + pd_and_dist(),
                             "mode");
}

}  // namespace
}  // namespace kosmodyn
