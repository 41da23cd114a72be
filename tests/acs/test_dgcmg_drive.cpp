// Drives and failures of the double-gimbal CMG (review; sim/spacecraft/spacecraft_dgcmg_drive.{hpp,cpp},
// control/dgcmg_steering.hpp failed_columns, docs/cmg.md "Drives and failures of the double-gimbal CMG"):
// rate loops on both gimbals with the gimbals' momentum h = G g + I_o beta' a_o + I_i gamma' a_i, Stop
// failures per gimbal, and the steering without the locked gimbals' columns.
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
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using math::Vec3;
using testing::LoadedRun;
using testing::load;
using testing::replace_once;
using testing::RowKeeper;
using testing::spacecraft_head;
constexpr double kPi = 3.14159265358979323846;

const std::string kTight = "{method: dop853, rtol: 1e-13, atol: 1e-15}";

// One DGCMG d: outer axis z, inner axis y at beta = 0, rotor x, so (by hand) g = Rz(beta) Ry(gamma) x =
// (cos b cos c, sin b cos c, -sin c) and a_i = Rz(beta) y = (-sin b, cos b, 0). `keys` go into the cmg,
// `inner` into its inner_gimbal; the commands are command_profiles po (outer) and pi (inner).
std::string one_dgcmg(const std::string& keys, const std::string& inner, double lam_o, double lam_i) {
  return "actuators:\n  - {type: cmg, name: d, momentum: 20 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0], command: po.value" + keys +
         ", inner_gimbal: {axis: [0, 1, 0], initial_angle: 0.3 rad, command: pi.value" + inner + "}}\n" +
         "flight_software:\n  - {type: command_profile, name: po, unit: rad/s, initial: " + std::to_string(lam_o) + "}\n" +
         "  - {type: command_profile, name: pi, unit: rad/s, initial: " + std::to_string(lam_i) + "}\n";
}
const std::string kDriven = ", gimbal_inertia: 0.3, drive: {model: rate_loop, time_constant: 0.2 s}";
const std::string kInnerDriven = ", gimbal_inertia: 0.1, drive: {model: rate_loop, time_constant: 0.5 s}";

Vec3 g_closed(double b, double c) { return {std::cos(b) * std::cos(c), std::sin(b) * std::cos(c), -std::sin(c)}; }
Vec3 ai_closed(double b) { return {-std::sin(b), std::cos(b), 0.0}; }

// (1) The rate loop's step response. On a body so heavy (J = 1e12 kg m^2) that it does not turn, steps of
// 0.1 rad/s (outer, T_o = 0.2 s) and 0.15 rad/s (inner, T_i = 0.5 s) latched at t = 0 give the first-order
// closed forms beta' = lambda (1 - e^(-t/T)), beta = lambda (t - T (1 - e^(-t/T))) (the loop cancels its load,
// so this holds whatever the body does). The momentum is h = G g + I_o beta' z + I_i gamma' a_i of the
// closed forms (g and a_i by hand, above).
TEST(DgcmgDrive, RateLoopStepResponseIsTheFirstOrderClosedForm) {
  const double G = 20, Io = 0.3, Ii = 0.1, To = 0.2, Ti = 0.5, lo = 0.1, li = 0.15, c0 = 0.3;
  auto r = load(spacecraft_head(kTight, 3, 0.05, "[1e12, 1e12, 1e12]") + one_dgcmg(kDriven, kInnerDriven, lo, li));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto rate = keep.series("d.rate"), inner_rate = keep.series("d.inner_rate");
  double dev_rate = 0, dev_angle = 0, dev_h = 0;
  for (std::size_t k = 0; k < keep.t().size(); ++k) {
    const double t = keep.t()[k], eo = std::exp(-t / To), ei = std::exp(-t / Ti);
    const double bd = lo * (1 - eo), cd = li * (1 - ei), b = lo * (t - To * (1 - eo)), c = c0 + li * (t - Ti * (1 - ei));
    const auto& x = keep.x()[k];
    dev_rate = std::max({dev_rate, std::abs(rate[k] - bd), std::abs(inner_rate[k] - cd)});
    dev_angle = std::max({dev_angle, std::abs(r.system->cmg_angle_rad(x, 0) - b), std::abs(r.system->cmg_inner_angle_rad(x, 0) - c)});
    const Vec3 h = G * g_closed(b, c) + Io * bd * Vec3::UnitZ() + Ii * cd * ai_closed(b);
    dev_h = std::max(dev_h, (r.system->cmg_momentum_B(x) - h).norm());
  }
  EXPECT_GT(keep.t().back(), 2.9);
  EXPECT_LT(dev_rate, 1e-9);
  EXPECT_LT(dev_angle, 1e-9);
  EXPECT_LT(dev_h, 1e-9);
  std::printf("dgcmg rate loops: rate %.2e rad/s, angle %.2e rad, momentum %.2e N m s\n", dev_rate, dev_angle, dev_h);
}

// The shipped scenario with its failure on or off and on the tight integrator.
std::string drive_scenario(bool failure, bool tight) {
  std::string s = testing::scenario_text("dgcmg_drive_failure.yaml");
  if (!failure) s = replace_once(s, "failure: {mode: stop, time: 15 s}", "failure: {mode: none}");
  if (tight) s = replace_once(s, "integrator: {method: rk4, fixed_step: 0.01 s}", "integrator: {method: dop853, rtol: 1e-13, atol: 1e-15}");
  return s;
}

// (2) Total angular momentum C_IB (J w + h), h = sum G g + I_o beta' a_o + I_i gamma' a_i (body, rotors and
// gimbals), is conserved to 1e-12 relative through the slew with all four gimbals on rate loops (no external
// torque; the gimbals' own momentum really is there: max |I beta'| > 0.01 N m s).
TEST(DgcmgDrive, MomentumIsConservedInASlewWithDrivesOnBothGimbals) {
  auto r = load(drive_scenario(false, true));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const Vec3 H0 = r.system->attitude_momentum_I(keep.x().front());
  double dH = 0, gimbal_h = 0;
  const auto& L = r.system->layout();
  for (const auto& x : keep.x()) {
    dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
    for (const char* n : {"d1", "d2"}) {
      gimbal_h = std::max(gimbal_h, 0.3 * std::abs(x[static_cast<Eigen::Index>(L.block(std::string(n) + ".beta_rate").offset)]));
      gimbal_h = std::max(gimbal_h, 0.1 * std::abs(x[static_cast<Eigen::Index>(L.block(std::string(n) + ".gamma_rate").offset)]));
    }
  }
  EXPECT_GT(H0.norm(), 40.0);
  EXPECT_GT(gimbal_h, 1e-2);  // N m s
  EXPECT_LT(dH / H0.norm(), 1e-12);
  std::printf("dgcmg drives conservation: |H| %.3f N m s, dH/H %.2e, largest gimbal momentum %.2e N m s\n", H0.norm(), dH / H0.norm(), gimbal_h);
}


// The states just before and after each event.
class EventStates final : public sim::Observer {
 public:
  void observe(double, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason == sim::OutputReason::EventBefore) before.push_back(x);
    if (reason == sim::OutputReason::EventAfter) after.push_back(x);
  }
  std::vector<sim::Vector> before, after;
};

// (3) Stop failures per gimbal on the heavy body of (1): the outer gimbal locks at 1.3 s, the inner one at
// 2.1 s. From each lock on, that angle is constant to the last bit (EXPECT_EQ on every later row) and its rate
// state is exactly 0; the other gimbal goes on with its own loop. The same with ideal gimbals (no drive): they
// lock at lambda t_lock. On a light turning body (J = 30, 40, 50) the
// same run conserves C_IB (J w + h) to 1e-12 relative through both locks, where the gimbal's momentum
// I beta' a jumps to the body: J dw = I_o beta'(t_lock) z, checked against the rate loop's closed form.
TEST(DgcmgDrive, AStoppedGimbalHoldsItsAngleToTheLastBitAndTheMomentumIsKept) {
  const double To = 0.2, lo = 0.1, t_o = 1.3, t_i = 2.1;
  for (const int variant : {0, 1, 2}) {  // 0: heavy body; 1: light body; 2: ideal gimbals (no drive), light body
    const bool light = variant > 0, ideal = variant == 2;
    const std::string J = light ? "[30, 40, 50]" : "[1e12, 1e12, 1e12]";
    auto r = load(spacecraft_head(kTight, 3, 0.05, J, "[0, 0, 0]", light ? "[0.01, -0.02, 0.015]" : "[0, 0, 0]") +
                  one_dgcmg((ideal ? "" : kDriven) + ", failure: {mode: stop, time: 1.3 s}",
                            (ideal ? "" : kInnerDriven) + ", failure: {mode: stop, time: 2.1 s}", lo, 0.15));
    RowKeeper keep(*r.system);
    EventStates ev;
    const sim::RunResult res = testing::run(r, {&keep, &ev});
    const auto& L = r.system->layout();
    // (an ideal gimbal has no rate state: a zero state stands in for it)
    const Eigen::Index ob = ideal ? -1 : static_cast<Eigen::Index>(L.block("d.beta_rate").offset);
    const Eigen::Index ib = ideal ? -1 : static_cast<Eigen::Index>(L.block("d.gamma_rate").offset);
    auto state = [](const sim::Vector& x, Eigen::Index i) { return i < 0 ? 0.0 : x[i]; };
    double beta_lock = std::nan(""), gamma_lock = std::nan("");
    int after_o = 0, after_i = 0;
    bool outer_held = true, inner_held = true;
    for (std::size_t k = 0; k < keep.t().size(); ++k) {
      const double t = keep.t()[k];
      const auto& x = keep.x()[k];
      if (t > t_o) {
        if (std::isnan(beta_lock)) beta_lock = r.system->cmg_angle_rad(x, 0);
        outer_held = outer_held && r.system->cmg_angle_rad(x, 0) == beta_lock && state(x, ob) == 0.0;
        ++after_o;
      }
      if (t > t_i) {
        if (std::isnan(gamma_lock)) gamma_lock = r.system->cmg_inner_angle_rad(x, 0);
        inner_held = inner_held && r.system->cmg_inner_angle_rad(x, 0) == gamma_lock && state(x, ib) == 0.0;
        ++after_i;
      }
    }
    EXPECT_GT(after_o, 30);
    EXPECT_GT(after_i, 10);
    EXPECT_TRUE(outer_held);
    EXPECT_TRUE(inner_held);
    EXPECT_TRUE(r.system->cmg_failed(0));
    EXPECT_TRUE(r.system->cmg_inner_failed(0));
    if (ideal) {  // an ideal gimbal locks at lambda t; nothing jumps to the body
      EXPECT_NEAR(beta_lock, lo * t_o, 1e-12);
      EXPECT_NEAR(gamma_lock, 0.3 + 0.15 * t_i, 1e-12);
    }
    if (!light) {  // the outer angle where it locked: the closed form of (1) at 1.3 s
      EXPECT_NEAR(beta_lock, lo * (t_o - To * (1 - std::exp(-t_o / To))), 1e-9);
      continue;
    }
    const Vec3 H0 = r.system->attitude_momentum_I(keep.x().front());
    double dH = 0;
    for (const auto& x : keep.x()) dH = std::max(dH, (r.system->attitude_momentum_I(x) - H0).norm());
    EXPECT_LT(dH / H0.norm(), 1e-12) << variant;
    // the body's momentum jump at the outer lock: J (w+ - w-) = I_o beta'(1.3 s) z, beta' of the closed form
    int locks = 0;
    for (const auto& e : res.events)
      if (e.name == "d.failure") ++locks;
    EXPECT_EQ(locks, 2);
    if (ideal) continue;
    ASSERT_GE(ev.before.size(), 1u);
    ASSERT_EQ(ev.before.size(), ev.after.size());
    const Vec3 Jd(30, 40, 50);
    const Vec3 dJw = Jd.cwiseProduct(r.system->body_rate_B(ev.after[0]) - r.system->body_rate_B(ev.before[0]));
    const double bd = lo * (1 - std::exp(-t_o / To));
    EXPECT_NEAR(ev.before[0][ob], bd, 1e-9);
    EXPECT_LT((dJw - 0.3 * bd * Vec3::UnitZ()).norm(), 1e-12);
    EXPECT_EQ(ev.after[0][ob], 0.0);
    std::printf("dgcmg stop: |H| %.4f N m s, dH/H %.2e, beta locked at %.12f rad, gamma at %.12f rad\n", H0.norm(), dH / H0.norm(), beta_lock,
                gamma_lock);
  }
}

// (4) The steering after a failure (control/dgcmg_steering.hpp failed_columns). Three DGCMGs as Skylab carried
// (2500 N m s each; outer axes x, y, z, the layout of test_dgcmg_steering.cpp), unit 1's inner gimbal locked:
// at 200 random configurations away from lock, the pseudo-inverse over the five remaining columns gives unit 1
// an inner rate of exactly 0 and the model's torque sum dgcmg_body_torque_B (-G dg/dt - w x G g) equals the
// request u to 1e-12 relative. The same with an outer gimbal locked (unit 2's). One DGCMG with its inner gimbal
// locked is a single-gimbal CMG about its outer axis: its outer rate is the least-squares one,
// m.m_o/|m_o|^2 with m_o = -z x g = (sin b cos c, -cos b cos c, 0) (by hand), the inner rate 0.
TEST(DgcmgDrive, TheSteeringAfterAFailureRealisesTheTorqueWithTheRemainingColumns) {
  Eigen::Matrix3Xd o(3, 3), i(3, 3), g(3, 3);
  o << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  i << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  g << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  const control::DgcmgCluster c = control::make_dgcmg_cluster(o, i, g, 2500.0, 0.2);
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  control::SrInverseParams sr;
  double worst = 0, min_det = 1e9;
  for (const unsigned failed : {1u << 3, 1u << 4}) {  // unit 1's inner gimbal; unit 2's outer gimbal
    for (int trial = 0; trial < 200; ++trial) {
      control::DgcmgVector a(3), gm(3);
      for (int k = 0; k < 3; ++k) {
        a[k] = kPi * U(rng);
        gm[k] = kPi / 3 * U(rng);
      }
      const Vec3 u = 300.0 * Vec3(U(rng), U(rng), U(rng)), w = 0.02 * Vec3(U(rng), U(rng), U(rng));
      const Vec3 m = control::dgcmg_required_fixed_base_torque(c, a, gm, u, w);
      // the five columns must span 3-D for the torque to be realisable: skip the rare near-singular draws
      control::CmgMatrix A = control::dgcmg_torque_jacobian(c, a, gm);
      for (int j = 0; j < 6; ++j)
        if (failed & (1u << j)) A.col(j).setZero();
      const double det = (A * A.transpose()).determinant();
      if (det < 0.05) continue;
      min_det = std::min(min_det, det);
      const auto r = control::dgcmg_cluster_steering(c, a, gm, m, control::DgcmgInverse::PseudoInverse, sr, 0.0, control::DgcmgLockGuard{}, 1e-14, failed);
      ASSERT_FALSE(r.singular);
      if (failed == 1u << 3) {
        EXPECT_EQ(r.inner_rates_rad_s[1], 0.0);
      } else {
        EXPECT_EQ(r.outer_rates_rad_s[2], 0.0);
      }
      const Vec3 M = control::dgcmg_cluster_body_torque_B(c, a, gm, r.outer_rates_rad_s, r.inner_rates_rad_s, w);
      worst = std::max(worst, (M - u).norm() / u.norm());
    }
  }
  EXPECT_LT(worst, 1e-12);
  // one unit, its inner gimbal locked: the single-gimbal CMG about z
  Eigen::Matrix3Xd o1(3, 1), i1(3, 1), g1(3, 1);
  o1 << 0, 0, 1;
  i1 << 0, 1, 0;
  g1 << 1, 0, 0;
  const control::DgcmgCluster one = control::make_dgcmg_cluster(o1, i1, g1, 100.0, 0.2);
  control::DgcmgVector a(1), gm(1);
  a << 0.7;
  gm << -0.4;
  const Vec3 m(0.12, -0.05, 0.07);
  const Vec3 mo(std::sin(0.7) * std::cos(-0.4), -std::cos(0.7) * std::cos(-0.4), 0.0);
  sr.mu = 100.0;  // the SR inverse's k = k0 exp(-mu det) negligible (det = cos^2 gamma = 0.85: k < 1e-38)
  for (const control::DgcmgInverse inv : {control::DgcmgInverse::PseudoInverse, control::DgcmgInverse::SrInverse}) {
    const auto r1 = control::dgcmg_cluster_steering(one, a, gm, m, inv, sr, 0.0, control::DgcmgLockGuard{}, 1e-14, 1u << 1);
    EXPECT_EQ(r1.inner_rates_rad_s[0], 0.0);
    EXPECT_NEAR(r1.outer_rates_rad_s[0], m.dot(mo) / mo.squaredNorm(), 1e-12);
  }
  EXPECT_THROW(control::dgcmg_cluster_steering(one, a, gm, m, control::DgcmgInverse::PseudoInverse, sr, 0.0, control::DgcmgLockGuard{}, 1e-14, 1u << 2),
               std::invalid_argument);
  std::printf("dgcmg steering after a failure: worst torque error %.2e (min det %.3f)\n", worst, min_det);
}

// (5) The shipped scenarios/acs/dgcmg_drive_failure.yaml: d2's inner gimbal locks at 15 s in the coast; its
// inner angle is constant from then on (bitwise), the steering's inner-rate command for it is exactly 0, the
// steering realises the request with the three remaining columns (torque_error at round-off on every row
// where no rate was scaled), and the slew ends on target. The same file on dop853 conserves C_IB (J w + h)
// to 1e-12 relative through the lock.
TEST(DgcmgDrive, ScenarioGoesOnAfterTheInnerLockAndEndsOnTarget) {
  auto r = load(drive_scenario(true, false));
  RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto inner2 = keep.series("d2.inner_angle"), cmd2 = keep.series("steer.inner_rates[1]"), err = keep.series("steer.torque_error");
  const auto scale = keep.series("steer.scale"), ez = keep.series("pd.error_B.z");
  double locked = std::nan(""), worst_err = 0;
  bool held = true;
  int rows = 0;
  for (std::size_t k = 0; k < keep.t().size(); ++k) {
    if (keep.t()[k] <= 15.0) continue;
    if (std::isnan(locked)) locked = inner2[k];
    held = held && inner2[k] == locked && cmd2[k] == 0.0;
    if (scale[k] == 1.0) worst_err = std::max(worst_err, err[k]);
    ++rows;
  }
  EXPECT_GT(rows, 100);
  EXPECT_TRUE(held);
  EXPECT_LT(worst_err, 1e-12);  // N m (requests of up to ~10 N m)
  EXPECT_LT(std::abs(ez.back()), 1e-6);
  auto t = load(drive_scenario(true, true));
  RowKeeper kt(*t.system);
  testing::run(t, {&kt});
  const Vec3 H0 = t.system->attitude_momentum_I(kt.x().front());
  double dH = 0;
  for (const auto& x : kt.x()) dH = std::max(dH, (t.system->attitude_momentum_I(x) - H0).norm());
  EXPECT_LT(dH / H0.norm(), 1e-12);
  std::printf("dgcmg_drive_failure: d2 inner locked at %.6f rad, worst torque error %.2e N m, final yaw error %.2e rad, dH/H %.2e\n", locked,
              worst_err, ez.back(), dH / H0.norm());
}

// (6) The loader names what is wrong with a DGCMG's drives and failures.
TEST(DgcmgDrive, BadDriveAndFailureKeysAreNamed) {
  const std::string h = spacecraft_head("{method: rk4, fixed_step: 0.01}", 1, 0.5, "[300, 400, 500]");
  const std::string a = testing::kCmgA;
  auto fails_with = [&](const std::string& keys, const std::string& inner, const std::string& what) {
    testing::expect_load_fails(h + a + keys + ", inner_gimbal: {axis: [0, 1, 0]" + inner + "}}\n", what, true);
  };
  fails_with(", gimbal_inertia: 0.1, drive: {model: book}", "", "the book gives no double-gimbal drive data");
  fails_with("", ", gimbal_inertia: 0.1, drive: {model: book}", "inner_gimbal.drive.model");
  fails_with("", ", drive: {model: rate_loop}", "a gimbal_inertia > 0 in inner_gimbal");
  fails_with("", ", gimbal_inertia: 0.1", "inner_gimbal.gimbal_inertia");
  fails_with(", gimbal_inertia: 0.1, drive: {model: rate_loop}, failure: {mode: free_wheel, time: 1 s}", "", "none or stop with an inner_gimbal");
  fails_with("", ", failure: {mode: free_wheel, time: 1 s}", "none or stop for an inner gimbal");
  fails_with("", ", failure: {mode: stop, time: 1 s, brake: 0.1}", "no brake for an inner gimbal");
  fails_with(", rotor: {inertia: 0.1, speed_reference: 100, max_torque: 1}", "", "no rotor with a double gimbal");
}

}  // namespace
}  // namespace kosmodyn
