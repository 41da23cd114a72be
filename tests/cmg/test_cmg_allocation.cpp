// The per-step CMG calls (model, cluster, steering laws, selectors, measures) do not allocate for a
// fixed small cluster (design.md convention 10; the brief: plain data in and out, no allocation per
// step). The counter replaces malloc and operator new, so it is included in this one file only.
#include <gtest/gtest.h>

#include "../common/allocation_counter.hpp"
#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_envelope.hpp"
#include "kosmodyn/control/cmg_steering.hpp"
#include "kosmodyn/models/actuators/cmg.hpp"

namespace {

using namespace kosmodyn;
using control::CmgVector;
using math::Vec3;

TEST(CmgAllocation, NoAllocationPerStep) {
  const control::CmgCluster pyr = control::pyramid_cluster(1000.0, 0.2), tp = control::two_pair_cluster(1000.0, 0.2);
  const models::actuators::CmgParams cmg = models::actuators::gyrodyne_preset();
  const models::actuators::GimbalDriveParams drive;
  const models::actuators::EmBearingParams bearing;
  const control::SrInverseParams sr;
  control::VscmgSteeringParams vp;
  vp.h_bar_Nms = 1000.0;
  CmgVector beta(4), w(4), Om(4);
  beta << 0.1, -0.4, 0.7, 1.3;
  w << 1.0, 2.0, 0.5, 1.0;
  Om.setConstant(1e4);
  double sink = 0;
  g_allocations = 0;
  g_armed = true;
  for (int i = 0; i < 200; ++i) {
    const Vec3 wB(1e-3, -2e-3, 1e-3 * i / 200.0), u(10.0, -5.0, 2.0);
    const auto A = control::torque_jacobian(pyr, beta);
    const Vec3 m = control::required_fixed_base_torque(pyr, beta, u, wB);
    const auto r1 = control::pseudo_inverse_steering(A, m);
    const auto r2 = control::sr_inverse_steering(A, m, sr, 0.01 * i);
    const auto r3 = control::weighted_pseudo_inverse_steering(A, m, w);
    const auto s = control::singularity_measures(A);
    const auto cls = control::classify_singularity(pyr, beta);
    const auto v = control::vscmg_velocity_steering(pyr, beta, Om, u, wB, vp);
    sink += control::cluster_body_torque_B(pyr, beta, r1.rates_rad_s, wB).norm() + r2.rates_rad_s.sum() + r3.rates_rad_s.sum() +
            s.w_volume + cls.min_singular_value + v.wheel_accel_rad_s2.sum() + control::saturation_margin(pyr, beta);
    const std::array<double, 4> b4{beta[0], beta[1], beta[2], beta[3]};
    const auto st = control::two_pair_state(b4);
    const double d = control::delta_rhombus_area(st.x, st.y, st.z) + control::delta_gram(st.x, 0.0, 0.0) +
                     control::delta_w_volume(0.5, 0.0, 0.0);
    const auto t = control::two_pair_tuning_steering(b4, control::required_fixed_base_torque(tp, beta, u, wB), d, 2.0);
    const auto p = control::pair_steering_cramer(beta[0], beta[1], 10.0, 5.0, 1e-3, 1000.0);
    const auto q = control::three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0.01, 0.02, 1.0);
    const auto g = control::parallel_group_steering(beta, 0.01, 0.02);
    sink += control::parallel_group_equal_angle_steering(beta, 0.01, 0.02, 1.0).rates_rad_s.sum();
    sink += t.rates_rad_s[0] + p.rates_rad_s.sum() + q.steering.rates_rad_s.sum() + g.rates_rad_s.sum();
    sink += models::actuators::cmg_body_torque_B(cmg, beta[0], 0.1, wB).norm();
    Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Constant(1e-3);
    sink += models::actuators::gimbal_drive_derivative(drive, x, 0.05).sum();
    sink += models::actuators::em_bearing_rates(bearing, Eigen::Vector4d::Constant(1e-4), 0.05, 0.05).derivative.sum();
    beta += 1e-3 * r1.rates_rad_s;
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
