// Three attitude kinematics integrated side by side under one prescribed body-rate history:
// quaternion (dq/dt = 0.5 q (x) (0, w)), direction cosines (Euler-Poisson, paper eq. (18)) and
// 1-2-3 angles (math::angle_rates_from_body_rate, book eq. (2.7) generalised). They are three
// independent parametrisations of the same flow, so they must give one attitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/models/kinematics.hpp"
#include "kosmodyn/sim/state_layout.hpp"
#include "kosmodyn/sim/system.hpp"
#include "propagate.hpp"

namespace km = kosmodyn::models;
namespace ks = kosmodyn::sim;
namespace mth = kosmodyn::math;
namespace kt = kosmodyn::test;
using km::Mat3;
using km::Vec3;

namespace {

// w_B(t) = (0.1 sin t, 0.05 cos 2t, 0.2) rad/s.
Vec3 prescribed_rate(double t) { return Vec3(0.1 * std::sin(t), 0.05 * std::cos(2.0 * t), 0.2); }

class KinematicsOnly final : public ks::HybridSystem {
 public:
  KinematicsOnly() {
    q_ = layout_.add_block("q_BI", 4);
    C_ = layout_.add_block("C_BI", 9);
    a_ = layout_.add_fixed_block<3>("angles123");
  }
  std::size_t state_size() const override { return layout_.size(); }
  std::string state_name(std::size_t i) const override { return layout_.state_name(i); }
  ks::RhsStatus derivatives(double t, const ks::Vector& x, ks::Vector& xdot) const override {
    const Vec3 w = prescribed_rate(t);
    km::attitude_derivative(km::AttitudeRepresentation::Quaternion, q_.of(x), w, q_.of(xdot));
    km::attitude_derivative(km::AttitudeRepresentation::Dcm, C_.of(x), w, C_.of(xdot));
    a_.of(xdot) = mth::angle_rates_from_body_rate(mth::kSeq123, a_.of(x), w);
    return ks::RhsStatus::Ok;
  }
  std::vector<ks::SignalDecl> signals() const override { return {}; }
  void outputs(double, const ks::Vector&, ks::Vector&) const override {}

  ks::Vector initial_state(const Vec3& angles) const {
    ks::Vector x(static_cast<Eigen::Index>(layout_.size()));
    const Mat3 C0 = mth::dcm_from_angles(mth::kSeq123, angles);
    km::set_attitude(km::AttitudeRepresentation::Quaternion, mth::quat_from_dcm(C0), q_.of(x));
    km::set_attitude(km::AttitudeRepresentation::Dcm, mth::quat_from_dcm(C0), C_.of(x));
    a_.of(x) = angles;
    return x;
  }
  mth::Quat q(const ks::Vector& x) const { return km::quat_from_attitude_state(km::AttitudeRepresentation::Quaternion, q_.of(x)); }
  mth::Quat q_from_C(const ks::Vector& x) const { return km::quat_from_attitude_state(km::AttitudeRepresentation::Dcm, C_.of(x)); }
  Vec3 angles(const ks::Vector& x) const { return a_.of(x); }
  double dcm_defect(const ks::Vector& x) const { return km::attitude_defect(km::AttitudeRepresentation::Dcm, C_.of(x)); }
  double quat_defect(const ks::Vector& x) const {
    return km::attitude_defect(km::AttitudeRepresentation::Quaternion, q_.of(x));
  }

 private:
  ks::StateLayout layout_;
  ks::Block q_, C_;
  ks::FixedBlock<3> a_;
};

}  // namespace

TEST(KinematicsAgreement, QuaternionDcmAndAnglesGiveOneAttitude) {
  KinematicsOnly sys;
  const auto traj = kt::propagate(sys, sys.initial_state(Vec3(0.2, -0.3, 0.4)), 60.0, 0.1);
  double worst_qC = 0, worst_qA = 0, worst_mid = 0, worst_qn = 0, worst_Cn = 0;
  for (const auto& s : traj) {
    const mth::Quat q = sys.q(s.x);
    const mth::Quat q_angles = mth::quat_from_dcm(mth::dcm_from_angles(mth::kSeq123, sys.angles(s.x)));
    worst_qC = std::max(worst_qC, mth::quat_angle_between(q, sys.q_from_C(s.x)));
    worst_qA = std::max(worst_qA, mth::quat_angle_between(q, q_angles));
    worst_mid = std::max(worst_mid, std::abs(sys.angles(s.x)[1]));
    worst_qn = std::max(worst_qn, sys.quat_defect(s.x));
    worst_Cn = std::max(worst_Cn, sys.dcm_defect(s.x));
  }
  // The body really turns (~12 rad about z over 60 s), and the middle angle stays far from the
  // gimbal lock at pi/2 (so the angle kinematics are well conditioned).
  EXPECT_GT(mth::quat_angle_between(sys.q(traj.front().x), sys.q(traj.back().x)), 0.5);
  std::printf("[measured] kinematics over 60 s: angle(q, C) %.2e rad, angle(q, 1-2-3) %.2e rad, max |middle angle| %.3f "
              "rad, |q| defect %.2e, DCM defect %.2e (no normalisation)\n",
              worst_qC, worst_qA, worst_mid, worst_qn, worst_Cn);
  EXPECT_LT(worst_mid, 1.2);
  EXPECT_LT(worst_qC, 1e-10);
  EXPECT_LT(worst_qA, 1e-10);
  EXPECT_LT(worst_qn, 1e-10);
  EXPECT_LT(worst_Cn, 1e-10);
}
