// Velocity steering of variable-speed CMGs (issue 15; control/cmg_steering.hpp vscmg_velocity_steering,
// Schaub & Junkins' weighted minimum-norm form, as Basilisk's vscmgVelocitySteering uses it): the
// closed form of the weights at a gimbal singularity, a slew through the pyramid's internal singularity
// where the plain CMG pseudo-inverse stops, and the bound on the wheel term. The realised torque comes
// from the model's vscmg_body_torque_B, not from the law's own matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_steering.hpp"

namespace kosmodyn {
namespace {

using control::CmgCluster;
using control::CmgVector;
using control::VscmgSteeringParams;
using math::Vec3;

// Four VSCMGs with gimbals in the y-z plane (h = y, z, y, z), g_ref = x: at beta = (0, 0, pi, pi) the
// rotors are +x, +x, -x, -x (H = 0, an internal singularity) and every gimbal torque m_i = -h_i x g_i
// lies in the y-z plane, so no gimbal motion gives torque along x.
CmgCluster yz_cluster() {
  Eigen::Matrix3Xd h(3, 4), r(3, 4);
  h << 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 0, 1;
  r << 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0;
  return control::make_cmg_cluster(h, r, 1000.0, 0.2);
}

// (c) The closed form at the singularity. The wheel columns -J_s g_i = -+J_s x carry the x row alone and
// the gimbal columns J_s Omega m_i the y-z rows alone, so Q W Q^T is block diagonal and, whatever the
// weights (W_s > 0), the minimum-norm wheel accelerations are Omega_i' = -(g_i.x) u_x/(4 J_s)
// = (-u_x, -u_x, +u_x, +u_x)/(4 J_s), and the gimbal rates the y-z pseudo-inverse divided by J_s Omega:
// lambda = (u_z, -u_y, u_z, -u_y)/(2 J_s Omega) (m = (0, 0, 1), (0, -1, 0), (0, 0, -1)... at these angles).
// delta = 0 exactly, so W_s = W_s0 exp(0) = W_s0. The plain pseudo-inverse reports the state singular.
// Tolerances: Q W Q^T has the eigenvalues 4 W_s J_s^2 = 0.08 and 2 W_g (J_s Omega)^2 = 2e6, so the solve
// carries kappa eps = 2.5e7 x 1.1e-16 = 3e-9 relative; the realised torque (backward stable) is to 1e-12.
TEST(VscmgSteering, AtTheSingularityTheWheelsCarryTheMissingAxisInClosedForm) {
  const CmgCluster c = yz_cluster();
  const double pi = 3.14159265358979323846, Js = 0.1, Om0 = 1e4;
  CmgVector beta(4), Om = CmgVector::Constant(4, Om0);
  beta << 0, 0, pi, pi;
  VscmgSteeringParams p;
  p.spin_inertia_kgm2 = Js;
  p.h_bar_Nms = Js * Om0;
  p.wheel_weight0 = 2.0;
  p.mu = 10.0;
  const Vec3 u(40.0, -25.0, 15.0);
  const auto r = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p);
  ASSERT_FALSE(r.singular);
  EXPECT_NEAR(r.delta, 0.0, 1e-20);
  EXPECT_NEAR(r.wheel_weight, p.wheel_weight0, 1e-15);
  const double a = u.x() / (4 * Js);
  EXPECT_NEAR(r.wheel_accel_rad_s2[0], -a, 1e-8 * a);
  EXPECT_NEAR(r.wheel_accel_rad_s2[1], -a, 1e-8 * a);
  EXPECT_NEAR(r.wheel_accel_rad_s2[2], a, 1e-8 * a);
  EXPECT_NEAR(r.wheel_accel_rad_s2[3], a, 1e-8 * a);
  // m_i at these angles: h = y, g = x: -y x x = z; h = z, g = x: -z x x = -y; g = -x: -z, +y.
  // J_s Omega (l1 - l3) = u_z, J_s Omega (-l2 + l4) = u_y; minimum norm: l1 = -l3, l4 = -l2.
  const double hb = Js * Om0;
  EXPECT_NEAR(r.gimbal_rates_rad_s[0], u.z() / (2 * hb), 1e-8 * u.norm() / hb);
  EXPECT_NEAR(r.gimbal_rates_rad_s[2], -u.z() / (2 * hb), 1e-8 * u.norm() / hb);
  EXPECT_NEAR(r.gimbal_rates_rad_s[1], -u.y() / (2 * hb), 1e-8 * u.norm() / hb);
  EXPECT_NEAR(r.gimbal_rates_rad_s[3], u.y() / (2 * hb), 1e-8 * u.norm() / hb);
  const Vec3 M = control::vscmg_body_torque_B(c, beta, Om, Js, r.gimbal_rates_rad_s, r.wheel_accel_rad_s2, Vec3::Zero());
  EXPECT_LT((M - u).norm(), 1e-12 * u.norm());
  // the gimbals alone (a CMG) leave exactly the wheel term, the torque along x
  const Vec3 Mg = control::vscmg_body_torque_B(c, beta, Om, Js, r.gimbal_rates_rad_s, CmgVector::Zero(4), Vec3::Zero());
  EXPECT_NEAR((Mg - u).norm(), std::abs(u.x()), 1e-12 * u.norm());
  EXPECT_TRUE(control::pseudo_inverse_steering(control::torque_jacobian(c, beta), u / hb).singular);
}

// RK4 over (beta, Omega) with the law's output held fixed over each step, as a sampled module holds it.
struct SlewRecord {
  double min_delta = 1e9, max_wheel_weight = 0, max_rel_error = 0, max_wheel_over_bound = 0, max_rate = 0, hx_end = 0;
  double min_gram = 1e9;
};

// (c) The 54.74 deg pyramid of VSCMGs (J_s = 0.1 kg m^2, Omega = 10^4 rad/s: h_bar = 1000 N m s) from
// beta = 0, asked for u = -100 N m along x (dH/dt = 100 N m along +x) for 25 s: the plain pseudo-inverse
// runs into the internal singularity at |H_x| < 2.94 h_bar (GeneralSteering.PyramidSlewAlongXThePseudo
// InverseStopsAtAnInternalSingularityTheSrInversePasses: det(A A^T) < 1e-8). The VSCMG law goes through:
// at every step the torque the model gives equals the request to 1e-12 relative, the path passes the
// singular state itself (delta and det(A A^T) fall below 1e-6, W_s reaches W_s0) with every gimbal rate below
// 12 deg/s, H_x reaches 2.5 h_bar (= -u t to 2e-5: the rates are held over each 1 ms step, an O(dt) error),
// and the wheel term T_s = W_s Q_s Q_s^T (Q W Q^T)^-1 b (the torque error the gimbals alone would leave) obeys its
// closed-form bound |T_s| <= W_s sigma_max(Q_s)^2 |b| / (W_g sigma_min(Q_g)^2 + W_s sigma_min(Q_s)^2)
// (Weyl: lambda_min(Q W Q^T) >= W_g lambda_min(Q_g Q_g^T) + W_s lambda_min(Q_s Q_s^T)), with W_s = W_s0 exp(-mu delta).
TEST(VscmgSteering, PyramidSlewCrossesTheSingularityThatStopsThePseudoInverse) {
  const CmgCluster c = control::pyramid_cluster(1000.0, 10.0);
  VscmgSteeringParams p;
  p.spin_inertia_kgm2 = 0.1;
  p.h_bar_Nms = 1000.0;
  p.wheel_weight0 = 2.0;
  p.mu = 10.0;
  const Vec3 u(-100.0, 0.0, 0.0);
  CmgVector beta = CmgVector::Zero(4), Om = CmgVector::Constant(4, 1e4);
  SlewRecord rec;
  const double dt = 1e-3;
  for (int step = 0; step < 25000; ++step) {
    const auto r = control::vscmg_velocity_steering(c, beta, Om, u, Vec3::Zero(), p);
    ASSERT_FALSE(r.singular);
    const Vec3 M = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, r.gimbal_rates_rad_s, r.wheel_accel_rad_s2, Vec3::Zero());
    rec.max_rel_error = std::max(rec.max_rel_error, (M - u).norm() / u.norm());
    // the wheel term and its bound
    const CmgVector zero = CmgVector::Zero(4);
    const Vec3 Ts = control::vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, zero, r.wheel_accel_rad_s2, Vec3::Zero());
    const auto g = control::spin_directions(c, beta);
    const auto A = control::torque_jacobian(c, beta);
    Eigen::Matrix<double, 3, 4> Qs, Qg;
    for (int i = 0; i < 4; ++i) {
      Qs.col(i) = -p.spin_inertia_kgm2 * Vec3(g.col(i));
      Qg.col(i) = p.spin_inertia_kgm2 * Om[i] * Vec3(A.col(i));
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Qs * Qs.transpose()), eg(Qg * Qg.transpose());
    const double Ws = p.wheel_weight0 * std::exp(-p.mu * r.delta);
    EXPECT_NEAR(r.wheel_weight, Ws, 1e-15);
    const double bound = Ws * es.eigenvalues()[2] * u.norm() / (p.gimbal_weight * std::max(0.0, eg.eigenvalues()[0]) + Ws * std::max(0.0, es.eigenvalues()[0]));
    rec.max_wheel_over_bound = std::max(rec.max_wheel_over_bound, Ts.norm() / bound);
    rec.min_delta = std::min(rec.min_delta, r.delta);
    rec.min_gram = std::min(rec.min_gram, (A * A.transpose()).determinant());
    rec.max_wheel_weight = std::max(rec.max_wheel_weight, r.wheel_weight);
    rec.max_rate = std::max(rec.max_rate, r.gimbal_rates_rad_s.cwiseAbs().maxCoeff());
    // held over the step: beta and Omega move linearly (exact for held rates)
    beta += dt * r.gimbal_rates_rad_s;
    Om += dt * r.wheel_accel_rad_s2;
  }
  Vec3 H = Vec3::Zero();
  const auto g = control::spin_directions(c, beta);
  for (int i = 0; i < 4; ++i) H += p.spin_inertia_kgm2 * Om[i] * Vec3(g.col(i));
  rec.hx_end = H.x();
  EXPECT_LT(rec.max_rel_error, 1e-12);
  EXPECT_LE(rec.max_wheel_over_bound, 1.0 + 1e-12);
  EXPECT_NEAR(rec.hx_end, 2500.0, 2e-5 * 2500);
  EXPECT_LT(rec.min_delta, 1e-6);
  EXPECT_LT(rec.min_gram, 1e-6);
  EXPECT_GT(rec.max_wheel_weight, 0.99 * p.wheel_weight0);
  EXPECT_LT(rec.max_rate, 12.0 * 3.14159265358979323846 / 180);
  EXPECT_GT(rec.hx_end, 2.4 * p.h_bar_Nms);
  std::printf("vscmg slew: min delta %.3e (min det A A^T %.3e), max W_s %.3f, max |Ts|/bound %.3f, max rate %.4f rad/s, H_x %.1f, err %.2e\n",
              rec.min_delta, rec.min_gram, rec.max_wheel_weight, rec.max_wheel_over_bound, rec.max_rate, rec.hx_end, rec.max_rel_error);
}

}  // namespace
}  // namespace kosmodyn

// ---- in the assembly: law vscmg and the rotors' acceleration_command (scenarios/acs/vscmg_singularity.yaml)
#include <nlohmann/json.hpp>

#include "kosmodyn/report/attitude.hpp"
#include "report_fixture.hpp"
#include "spacecraft_fixture.hpp"

namespace kosmodyn {
namespace {

using testing::replace_once;

// The shipped slew on a tight adaptive integrator: the path passes close to the pyramid's singular set
// (delta below 1e-4, the wheel weight above 1.9 of W_s0 = 2 there, and W_s = W_s0 exp(-mu delta) at every
// row), the body ends on target (60 deg about x), and body + CMG momentum C_IB (J w + h_cmg) stays at its
// initial 0 to 1e-12 of the largest |h_cmg| (262 N m s): the rotors' accelerations are internal torques.
TEST(VscmgAssembly, SingularityScenarioFollowsTheSlewAndConservesMomentum) {
  auto r = testing::load(replace_once(testing::scenario_text("vscmg_singularity.yaml"), "integrator: {method: rk4, fixed_step: 0.05 s}",
                                      "integrator: {method: dop853, rtol: 1e-13, atol: 1e-15}"));
  testing::RowKeeper keep(*r.system);
  testing::run(r, {&keep});
  const auto delta = keep.series("steer.determinant"), ws = keep.series("steer.wheel_weight");
  double min_delta = 1e9, max_ws = 0;
  for (std::size_t k = 1; k < delta.size(); ++k) {  // from the first tick
    min_delta = std::min(min_delta, delta[k]);
    max_ws = std::max(max_ws, ws[k]);
    EXPECT_NEAR(ws[k], 2.0 * std::exp(-10.0 * delta[k]), 1e-15);
  }
  EXPECT_LT(min_delta, 1e-4);
  EXPECT_GT(max_ws, 1.9);
  const auto ex = keep.series("pd.error_B.x");
  EXPECT_LT(std::abs(ex.back()), 1e-6);
  double dH = 0, hmax = 0;
  for (const auto& x : keep.x()) {
    dH = std::max(dH, r.system->attitude_momentum_I(x).norm());
    hmax = std::max(hmax, r.system->cmg_momentum_B(x).norm());
  }
  EXPECT_GT(hmax, 250.0);
  EXPECT_LT(dH / hmax, 1e-12);
  std::printf("vscmg slew: min delta %.3e, max W_s %.4f, |H| drift %.2e of %.1f N m s\n", min_delta, max_ws, dH / hmax, hmax);
}

// The report's VSCMG plots: delta (the module's .determinant) beside W_s, and every rotor speed.
TEST(VscmgAssembly, TheReportPlotsTheSingularityMeasureAndTheRotorSpeeds) {
  auto r = testing::load(testing::scenario_text("vscmg_singularity.yaml"));
  const report::TimeSeries ts = testing::columns_of(*r.system);
  const nlohmann::ordered_json summary = {{"kind", "spacecraft"}};  // (no wheels: the kind says it is a spacecraft run)
  const auto s = report::extract_attitude(ts, &summary, 10);
  ASSERT_TRUE(s.has_value());
  auto names = [&](const std::string& id) { return testing::plot_columns(*s, ts, id); };
  EXPECT_EQ(names("vscmg_singularity"), (std::vector<std::string>{"steer.determinant", "steer.wheel_weight"}));
  EXPECT_EQ(names("vscmg_rotor_speeds"), (std::vector<std::string>{"c1.rotor_speed", "c2.rotor_speed", "c3.rotor_speed", "c4.rotor_speed"}));
}

TEST(VscmgAssembly, BadVscmgKeysAreNamed) {
  const std::string text = testing::scenario_text("vscmg_singularity.yaml");
  auto fails_with = [](const std::string& t, const std::string& what) { testing::expect_load_fails(t, what, true); };
  fails_with(replace_once(text, ", rotor_speeds: truth.cmg_rotor_speeds", ""), "`rotor_speeds`");
  fails_with(replace_once(text, "rotor: {inertia: 0.1 kg m^2, initial_speed: 1000 rad/s, speed_reference: 1000 rad/s, max_torque: 10 N m, acceleration_command: \"steer.wheel_accels[0]\"}",
                          "momentum: 100 N m s"),
             "for law: vscmg, CMGs with a rotor");
  fails_with(replace_once(text, "wheel_weight: 2", "wheel_weight: -2"), "wheel_weight");
}

}  // namespace
}  // namespace kosmodyn
