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
// torque; the gimbals' own momentum really is there: |I beta'| reaches 1e-3 of |H|).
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
  EXPECT_GT(gimbal_h, 1e-3 * H0.norm() / 50.0);
  EXPECT_LT(dH / H0.norm(), 1e-12);
  std::printf("dgcmg drives conservation: |H| %.3f N m s, dH/H %.2e, largest gimbal momentum %.2e N m s\n", H0.norm(), dH / H0.norm(), gimbal_h);
}

}  // namespace
}  // namespace kosmodyn
