// DGCMG steering with the inner-gimbal lock guard (issue 15; control/dgcmg_steering.hpp). The
// realised torque comes from the model's own dgcmg_body_torque_B (models/actuators/cmg.hpp), not from
// the steering's Jacobian; the lock slew is checked against its closed form.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "kosmodyn/control/dgcmg_steering.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"
#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"
#include <nlohmann/json.hpp>

namespace kosmodyn {
namespace {

using control::DgcmgCluster;
using control::DgcmgInverse;
using control::DgcmgLockGuard;
using control::DgcmgVector;
using math::Vec3;
constexpr double kPi = 3.14159265358979323846;

// Three DGCMGs as Skylab carried (book §1.12: 2500 N m s each), the outer axes along x, y, z (a layout
// of this test; the book gives none), each inner axis and rotor completing a right-handed triad.
DgcmgCluster skylab_three() {
  Eigen::Matrix3Xd o(3, 3), i(3, 3), g(3, 3);
  o << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  i << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  g << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return control::make_dgcmg_cluster(o, i, g, 2500.0, 0.2);
}
// One DGCMG: outer z, inner y, rotor x, so g = Rz(beta) Ry(gamma) x = (cos b cos c, sin b cos c, -sin c).
DgcmgCluster single_unit() {
  Eigen::Matrix3Xd o(3, 1), i(3, 1), g(3, 1);
  o << 0, 0, 1;
  i << 0, 1, 0;
  g << 1, 0, 0;
  return control::make_dgcmg_cluster(o, i, g, 100.0, 0.2);
}

DgcmgVector vec(std::initializer_list<double> v) {
  DgcmgVector x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index k = 0;
  for (double e : v) x[k++] = e;
  return x;
}

// (a) Away from lock, both inverses realise the commanded body torque: the model's torque
// sum_k dgcmg_body_torque_B (-G dg/dt - w x G g) equals u to 1e-12 relative, at 200 random
// configurations with |gamma| < 60 deg (det(A A^T) > 0.4 there) and random u, w. The SR inverse is exact
// only where its k = k0 exp(-mu det) is negligible: with mu = 100, k < 1e-21 here. With the default
// mu = 10 its residual m - A lambda = k E (A A^T + k E)^-1 m obeys the closed-form bound
// |res| <= 1.02 k |m| / (lambda_min(A A^T) + 0.98 k) + 1e-14 |m| (rounding) (E's eigenvalues lie in [1 - 2 e0, 1 + 2 e0], e0 = 0.01).
TEST(DgcmgSteering, TorqueRealisedEqualsTheRequestAwayFromLock) {
  const DgcmgCluster c = skylab_three();
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  control::SrInverseParams sr, sr_default;
  sr.mu = 100.0;
  double worst_pinv = 0, worst_sr = 0, min_det = 1e9, worst_bound = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const DgcmgVector a = vec({kPi * U(rng), kPi * U(rng), kPi * U(rng)});
    const DgcmgVector gm = vec({kPi / 3 * U(rng), kPi / 3 * U(rng), kPi / 3 * U(rng)});
    const Vec3 u = 300.0 * Vec3(U(rng), U(rng), U(rng)), w = 0.02 * Vec3(U(rng), U(rng), U(rng));
    const Vec3 m = control::dgcmg_required_fixed_base_torque(c, a, gm, u, w);
    for (DgcmgInverse inv : {DgcmgInverse::PseudoInverse, DgcmgInverse::SrInverse}) {
      const auto r = control::dgcmg_cluster_steering(c, a, gm, m, inv, sr, 0.3 * trial, DgcmgLockGuard{});
      ASSERT_FALSE(r.singular);
      const Vec3 M = control::dgcmg_cluster_body_torque_B(c, a, gm, r.outer_rates_rad_s, r.inner_rates_rad_s, w);
      const double e = (M - u).norm() / u.norm();
      (inv == DgcmgInverse::PseudoInverse ? worst_pinv : worst_sr) = std::max(inv == DgcmgInverse::PseudoInverse ? worst_pinv : worst_sr, e);
      min_det = std::min(min_det, r.determinant);
    }
    const auto rd = control::dgcmg_cluster_steering(c, a, gm, m, DgcmgInverse::SrInverse, sr_default, 0.3 * trial, DgcmgLockGuard{});
    const auto A = control::dgcmg_torque_jacobian(c, a, gm);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A * A.transpose());
    const double k = sr_default.k0 * std::exp(-sr_default.mu * rd.determinant);
    const double bound = 1.02 * k * m.norm() / (es.eigenvalues()[0] + 0.98 * k) + 1e-14 * m.norm();  // + rounding
    worst_bound = std::max(worst_bound, rd.torque_error / bound);
  }
  EXPECT_GT(min_det, 0.4);
  EXPECT_LE(worst_bound, 1.0);
  EXPECT_LT(worst_pinv, 1e-12);
  EXPECT_LT(worst_sr, 1e-12);
  std::printf("dgcmg: torque error pinv %.2e, sr (mu 100) %.2e (min det %.3f); sr (mu 10) residual / bound %.3f\n", worst_pinv, worst_sr,
              min_det, worst_bound);
}

// A single DGCMG gives no torque along its rotor: it realises u minus its g-component exactly, reports
// |u.g|/G as the dropped part, and its rates are the least-squares ones of the model's own
// dgcmg_steering_rates (an independent 2 x 2 normal-equation solve); det = cos^2 gamma.
TEST(DgcmgSteering, OneUnitRealisesTheRequestBesideItsRotorAxis) {
  const DgcmgCluster c = single_unit();
  const double b = 0.7, gm = -0.4;
  const Vec3 u(12.0, -5.0, 7.0), w(0.01, 0.02, -0.03);
  const DgcmgVector a = vec({b}), gv = vec({gm});
  const Vec3 m = control::dgcmg_required_fixed_base_torque(c, a, gv, u, w);
  const auto r = control::dgcmg_cluster_steering(c, a, gv, m, DgcmgInverse::PseudoInverse, {}, 0.0, {});
  ASSERT_FALSE(r.singular);
  const Vec3 g(std::cos(b) * std::cos(gm), std::sin(b) * std::cos(gm), -std::sin(gm));
  const Vec3 M = control::dgcmg_cluster_body_torque_B(c, a, gv, r.outer_rates_rad_s, r.inner_rates_rad_s, w);
  // the realisable part: -G dg/dt is perpendicular to g, so M + w x G g = (u + w x G g) projected
  const Vec3 want = u + w.cross(c.momentum_Nms * g);
  const Vec3 proj = want - want.dot(g) * g;
  EXPECT_LT((M + w.cross(c.momentum_Nms * g) - proj).norm(), 1e-12 * u.norm());
  EXPECT_NEAR(r.torque_error * c.momentum_Nms, std::abs(want.dot(g)), 1e-12 * u.norm());
  EXPECT_NEAR(r.determinant, std::cos(gm) * std::cos(gm), 1e-14);
  EXPECT_NEAR(r.min_lock_measure, std::cos(gm), 1e-14);
  const Eigen::Vector2d ref = models::actuators::dgcmg_steering_rates(control::dgcmg_unit(c, 0), b, gm, u, w);
  EXPECT_NEAR(r.outer_rates_rad_s[0], ref[0], 1e-14);
  EXPECT_NEAR(r.inner_rates_rad_s[0], ref[1], 1e-14);
}

// The null motion changes no torque (to 1e-12) and moves the inner angles toward 0: the added rates
// d_N = (I - A+ A) d satisfy d . d_N = |d_N|^2 >= 0, so sum gamma_k gamma_k'(null) = -|d_N|^2/gain < 0.
TEST(DgcmgSteering, NullMotionDrivesTheInnerAnglesTowardZeroWithoutTorque) {
  const DgcmgCluster c = skylab_three();
  const DgcmgVector a = vec({0.3, -1.1, 2.0}), gm = vec({1.1, -0.5, 0.2});
  const Vec3 u(150.0, -80.0, 40.0), w = Vec3::Zero();
  const Vec3 m = control::dgcmg_required_fixed_base_torque(c, a, gm, u, w);
  const auto r0 = control::dgcmg_cluster_steering(c, a, gm, m, DgcmgInverse::PseudoInverse, {}, 0.0, {});
  DgcmgLockGuard guard;
  guard.gain_1_s = 0.1;
  const auto r1 = control::dgcmg_cluster_steering(c, a, gm, m, DgcmgInverse::PseudoInverse, {}, 0.0, guard);
  const Vec3 M1 = control::dgcmg_cluster_body_torque_B(c, a, gm, r1.outer_rates_rad_s, r1.inner_rates_rad_s, w);
  EXPECT_LT((M1 - u).norm(), 1e-12 * u.norm());
  const double drift = gm.dot(r1.inner_rates_rad_s - r0.inner_rates_rad_s);
  const double dn2 = (r1.outer_rates_rad_s - r0.outer_rates_rad_s).squaredNorm() + (r1.inner_rates_rad_s - r0.inner_rates_rad_s).squaredNorm();
  EXPECT_LT(drift, 0.0);
  EXPECT_NEAR(drift, -dn2 / guard.gain_1_s, 1e-12);
}

// Integrates the angles of one DGCMG under held rates (the rates move the angles linearly between
// ticks, as the assembly's latched commands do), the request dh/dt = G c z fixed: the steering is asked to
// tip the rotor onto the outer axis. Returns the largest |gamma| and the smallest lock measure.
struct LockRun {
  double max_abs_inner = 0, min_lock = 1, gamma_end = 0;
  bool limited = false;
  double closed_form_dev = 0;
};
LockRun lock_slew(const DgcmgLockGuard& guard, double c_1_s, double T_end, double dt) {
  const DgcmgCluster c = single_unit();
  DgcmgVector a = vec({0.0}), gm = vec({0.0});
  LockRun out;
  const Vec3 u = -c.momentum_Nms * c_1_s * Vec3::UnitZ();  // -dh/dt on the body
  for (double t = 0; t < T_end - 1e-9; t += dt) {
    const Vec3 m = control::dgcmg_required_fixed_base_torque(c, a, gm, u, Vec3::Zero());
    const auto r = control::dgcmg_cluster_steering(c, a, gm, m, DgcmgInverse::PseudoInverse, {}, t, guard);
    out.limited = out.limited || r.lock_limited;
    a += dt * r.outer_rates_rad_s;
    gm += dt * r.inner_rates_rad_s;
    out.max_abs_inner = std::max(out.max_abs_inner, std::abs(gm[0]));
    out.min_lock = std::min(out.min_lock, models::actuators::dgcmg_lock_measure(control::dgcmg_unit(c, 0), a[0], gm[0]));
  }
  out.gamma_end = gm[0];
  return out;
}

// (b) The lock guard. Asked for dh/dt = G c a_o, one DGCMG tips its rotor onto the outer axis: the
// exact solution is g' = c (z - (z.g) g), i.e. -gamma' = c cos gamma, gamma(t) = -gd(c t) (the
// Gudermannian), so cos gamma = sech(c t) -> 0: the unit runs into lock (lock measure 6.7e-4 at c t = 8).
// With small held steps (dt = 1 ms, c = 0.1 1/s, 80 s) the unguarded run follows the closed form to
// 1e-4 rad and ends within 0.04 deg of -90 deg (the lock measure sech(8) = 6.7e-4). With the hard limit of 80 deg and the period as hold time,
// |gamma| never exceeds 80 deg (it lands on it, to rounding) and the flag is set.
TEST(DgcmgSteering, LockGuardKeepsTheInnerAngleInsideItsLimitWhereTheUnguardedUnitLocks) {
  const double c = 0.1, T = 80.0, dt = 1e-3;
  const LockRun free = lock_slew({}, c, T, dt);
  const double gd = 2.0 * std::atan(std::tanh(0.5 * c * T));  // gd(8) = 1.5704605 rad
  EXPECT_NEAR(free.gamma_end, -gd, 1e-4);
  EXPECT_NEAR(free.min_lock, 1.0 / std::cosh(c * T), 1e-5);
  EXPECT_GT(free.max_abs_inner, 89.95 * kPi / 180);
  EXPECT_FALSE(free.limited);
  DgcmgLockGuard guard;
  guard.limit_rad = 80.0 * kPi / 180;
  guard.hold_time_s = dt;
  const LockRun held = lock_slew(guard, c, T, dt);
  EXPECT_TRUE(held.limited);
  EXPECT_LE(held.max_abs_inner, guard.limit_rad + 1e-12);
  EXPECT_NEAR(held.max_abs_inner, guard.limit_rad, 1e-12);
  EXPECT_GT(held.min_lock, std::cos(guard.limit_rad) - 1e-12);
  std::printf("lock slew: unguarded |gamma| max %.6f deg (lock measure %.2e), guarded %.6f deg\n", free.max_abs_inner * 180 / kPi,
              free.min_lock, held.max_abs_inner * 180 / kPi);
}

// At the limit the clipped inner rate leaves its torque to the others: with three units, one held at its
// limit, the request is still realised exactly (the other five gimbals span 3-D).
TEST(DgcmgSteering, AClippedUnitLeavesItsTorqueToTheOthers) {
  const DgcmgCluster c = skylab_three();
  const double L = 70.0 * kPi / 180;
  const DgcmgVector a = vec({0.2, 0.4, -0.3}), gm = vec({L, 0.1, -0.2});
  // a request whose unguarded solution drives unit 0 further out
  const Vec3 m0 = control::dgcmg_torque_jacobian(c, a, gm).col(1) * 0.05;
  DgcmgLockGuard guard;
  guard.limit_rad = L;
  const auto free = control::dgcmg_cluster_steering(c, a, gm, m0, DgcmgInverse::PseudoInverse, {}, 0.0, {});
  ASSERT_GT(free.inner_rates_rad_s[0], 0.0);
  const auto r = control::dgcmg_cluster_steering(c, a, gm, m0, DgcmgInverse::PseudoInverse, {}, 0.0, guard);
  EXPECT_TRUE(r.lock_limited);
  EXPECT_EQ(r.limited_mask, 1);
  EXPECT_EQ(r.inner_rates_rad_s[0], 0.0);
  EXPECT_LT(r.torque_error, 1e-12 * m0.norm());
}

TEST(DgcmgSteering, BadArgumentsAreNamed) {
  const DgcmgCluster c = single_unit();
  auto msg = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  DgcmgLockGuard bad;
  bad.limit_rad = 2.0;
  EXPECT_NE(msg([&] { control::dgcmg_cluster_steering(c, vec({0}), vec({0}), Vec3::UnitX(), DgcmgInverse::PseudoInverse, {}, 0, bad); })
                .find("guard.limit_rad must be in [0, pi/2)"),
            std::string::npos);
  EXPECT_NE(msg([&] { control::dgcmg_cluster_steering(c, vec({0, 1}), vec({0}), Vec3::UnitX(), DgcmgInverse::PseudoInverse, {}, 0, {}); })
                .find("outer_rad.size() must be the cluster size 1"),
            std::string::npos);
  Eigen::Matrix3Xd o(3, 1), i(3, 1), g(3, 1);
  o << 0, 0, 1;
  i << 0, 0, 1;
  g << 1, 0, 0;
  EXPECT_NE(msg([&] { control::make_dgcmg_cluster(o, i, g, 1.0, 0.2); }).find("unit 0"), std::string::npos);
}

}  // namespace
}  // namespace kosmodyn

// ---- in the assembly: the cmg_steering module with double-gimbal CMGs (scenarios/acs/dgcmg_slew.yaml)
namespace kosmodyn {
namespace {

using testing::load;
using testing::replace_once;
using testing::RowKeeper;

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The shipped slew: with the guard (inner_limit 70 deg, null motion 0.5 1/s) every inner angle stays
// inside 70 deg (at every output row, and in the state at the end), the hard limit acted
// (steer.lock_limited), and the body ends on target. The same scenario with the guard off
// (inner_limit: 0 deg, inner_gain: 0 1/s) runs a unit through the lock: its lock measure min |cos inner|
// falls below 1e-2 (the inner angle passes +-90 deg).
TEST(DgcmgAssembly, SlewScenarioKeepsTheInnerAnglesInsideTheLimit) {
  const std::string text = testing::scenario_text("dgcmg_slew.yaml");
  auto r = load(text);
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const double L = 70.0 * kPi / 180;
  const double worst = std::max(max_abs(keep.series("d1.inner_angle")), max_abs(keep.series("d2.inner_angle")));
  EXPECT_LE(worst, L + 1e-9);
  EXPECT_EQ(max_abs(keep.series("steer.lock_limited")), 1.0);
  const auto guarded_lock = keep.series("steer.lock_measure");
  EXPECT_GT(*std::min_element(guarded_lock.begin() + 1, guarded_lock.end()), std::cos(L) - 1e-9);  // from the first tick
  const auto ez = keep.series("pd.error_B.z");
  EXPECT_LT(std::abs(ez.back()), 1e-6);

  auto u = load(replace_once(text, "inner_limit: 70 deg, inner_gain: 0.5 1/s", "inner_limit: 0 deg, inner_gain: 0 1/s"));
  RowKeeper ku(*u.system);
  testing::run(u, {&ku});
  const auto lm = ku.series("steer.lock_measure");
  const double min_lock = *std::min_element(lm.begin() + 1, lm.end());
  EXPECT_LT(min_lock, 1e-2);
  EXPECT_EQ(max_abs(ku.series("steer.lock_limited")), 0.0);
  std::printf("dgcmg slew: guarded max |inner| %.4f deg (limit 70), unguarded min lock measure %.2e\n", worst * 180 / kPi, min_lock);
}

// Body + CMG momentum C_IB (J w + h_cmg) is conserved to 1e-12 relative with the DGCMG steering running
// (no external torque; the shipped slew on a tight adaptive integrator).
TEST(DgcmgAssembly, SteeringConservesBodyAndCmgMomentum) {
  auto r = load(replace_once(testing::scenario_text("dgcmg_slew.yaml"), "integrator: {method: rk4, fixed_step: 0.1 s}",
                             "integrator: {method: dop853, rtol: 1e-13, atol: 1e-15}"));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const Vec3 H0 = r.system->attitude_momentum_I(keep.x().front());
  double dH = 0;
  for (const auto& x : keep.x()) dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
  EXPECT_GT(H0.norm(), 10.0);
  EXPECT_LT(dH / H0.norm(), 1e-12);
  std::printf("dgcmg slew conservation: |H| %.3f N m s, dH/H %.2e\n", H0.norm(), dH / H0.norm());
}

// The report's DGCMG plots (report/attitude.cpp): the inner angles with dashed lines at +- the guard's
// limit from summary.json (results.cmg_steering[].inner_limit_rad and cmgs) and at +-90 deg, and the
// lock measure beside the flag.
TEST(DgcmgAssembly, TheReportPlotsTheInnerAnglesWithTheLimitAndTheLockMeasure) {
  auto r = load(testing::scenario_text("dgcmg_slew.yaml"));
  const report::TimeSeries ts = testing::columns_of(*r.system);
  const double L = 70.0 * kPi / 180;
  nlohmann::ordered_json summary = {{"kind", "spacecraft"}, {"results", {{"cmg_steering", nlohmann::ordered_json::array({{{"name", "steer"}, {"inner_limit_rad", L}, {"cmgs", {"d1", "d2"}}}})}}}};
  const auto s = report::extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  const report::AttitudePlot* in = testing::plot(*s, "dgcmg_inner_angles");
  const std::vector<std::string> lock = testing::plot_columns(*s, ts, "dgcmg_lock");
  ASSERT_NE(in, nullptr);
  ASSERT_EQ(in->columns.size(), 2u);
  EXPECT_EQ(ts.columns[in->columns[0]].name, "d1.inner_angle");
  EXPECT_EQ(ts.columns[in->columns[1]].name, "d2.inner_angle");
  ASSERT_EQ(in->limits.size(), 8u);  // +-L and +-90 deg for each
  EXPECT_EQ(in->limits[0].value, L);
  EXPECT_EQ(in->limits[1].value, -L);
  EXPECT_EQ(in->limits[2].value, kPi / 2);
  EXPECT_EQ(lock, (std::vector<std::string>{"steer.lock_measure", "steer.lock_limited"}));
}

TEST(DgcmgAssembly, BadDoubleGimbalSteeringKeysAreNamed) {
  const std::string text = testing::scenario_text("dgcmg_slew.yaml");
  auto fails_with = [](const std::string& t, const std::string& what) { testing::expect_load_fails(t, what, true); };
  fails_with(replace_once(text, "law: pseudo_inverse", "law: pair"), "pseudo_inverse or sr_inverse for double-gimbal CMGs");
  fails_with(replace_once(text, ", inner_angles: truth.cmg_inner_angles", ""), "`inner_angles`");
  fails_with(replace_once(text, "inner_limit: 70 deg", "inner_limit: 95 deg"), "inner_limit");
  fails_with(replace_once(text, "inner_gain: 0.5 1/s", "inner_gain: -1 1/s"), "inner_gain");
}

}  // namespace
}  // namespace kosmodyn
