// Jet unloading (control/jet_unloading.hpp): the open-loop, closed-loop and feed-forward schemes
// of book §6.1 (digest reference/book_ch6_8.md §2.1-§2.4) as state machines stepped here, with the
// momentum integrated by hand: dH/dt = M_ext + M_b for the wheels under ideal stabilisation
// (book (4.2)), or dH/dt = -(wheel body torque) for a commanded wheel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "kosmodyn/control/jet_unloading.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

JetUnloadingParams params(JetUnloadingScheme scheme) {
  JetUnloadingParams p;
  p.scheme = scheme;
  p.on_level_Nms = Vec3::Constant(10.0);  // H_p (digest §3.1 illustrative example)
  p.off_level_Nms = Vec3::Constant(2.0);  // H_0
  p.jet_torque_Nm = Vec3::Constant(0.1);  // M_p
  p.brake_torque_Nm = Vec3::Constant(0.05);
  return p;
}

TEST(JetUnloading, SwitchesOnAboveHpWithTheLatchedSignAndOffAtH0) {
  const JetUnloadingParams p = params(JetUnloadingScheme::OpenLoop);
  JetUnloadingState s;
  struct Step {
    double H;
    int thruster;
  };
  const Step seq[] = {{5.0, 0}, {10.0, 0}, {10.01, -1}, {6.0, -1}, {2.01, -1}, {2.0, 0}, {9.0, 0}, {-10.5, 1}, {-2.5, 1}, {-1.0, 0}};
  for (const Step& st : seq) {
    const JetUnloadingCommand c = jet_unloading_step(p, s, Vec3(0.0, st.H, 0.0));
    EXPECT_EQ(c.thrusters[1], st.thruster) << "H = " << st.H;
    EXPECT_EQ(c.thrusters[0], 0);
    EXPECT_EQ(c.jet_torque_B_Nm.y(), 0.1 * st.thruster);  // -M_p sign H
    EXPECT_EQ(c.wheel_torque_B_Nm, Vec3::Zero());
    EXPECT_EQ(c.active, st.thruster != 0);
  }
}

// Digest §3.1 (illustrative): H_p = 10, H_0 = 2, M_p = 0.1, M_b = 0 gives t_p = 80 s [6.1-d];
// with M_b = 0.02 N m along H, [6.1-c] gives (10 - 2)/(0.1 - 0.02) = 100 s. Stepped at 0.01 s
// from H = 10.001 (just above H_p): the jets-on time is (10.001 - 2)/(M_p - M_b) within a step.
TEST(JetUnloading, OpenLoopJetsOnTimeIsTheBooksTp) {
  EXPECT_NEAR(jet_unloading_time_s(10.0, 2.0, 0.1), 80.0, 1e-12);
  EXPECT_NEAR(jet_unloading_time_s(10.0, 2.0, 0.1, 0.02), 100.0, 1e-12);
  for (double Mb : {0.0, 0.02}) {
    const JetUnloadingParams p = params(JetUnloadingScheme::OpenLoop);
    JetUnloadingState s;
    double H = 10.001, on = 0.0;  // just past H_p: the jets switch on at the first sample
    const double dt = 0.01;
    for (int n = 0; n < 100000; ++n) {
      const JetUnloadingCommand c = jet_unloading_step(p, s, Vec3(H, 0.0, 0.0));
      if (!c.active) break;
      on += dt;
      H += (c.jet_torque_B_Nm.x() + Mb) * dt;  // dH/dt = M_ext + M_b (book (4.2), [6.1-c])
    }
    EXPECT_NEAR(on, jet_unloading_time_s(10.001, 2.0, 0.1, Mb), 1.5 * dt) << "M_b = " << Mb;
    EXPECT_LE(H, 2.0);
    EXPECT_GT(H, 2.0 - 0.1 * dt - 1e-9);  // at most one step of M_p dt below H_0
    std::printf("open loop, M_b = %g: jets on %.2f s (from H = 10.001), H at switch-off %.5f N m s\n", Mb, on, H);
  }
  EXPECT_TRUE(jet_torque_is_feasible(0.1, 0.02, 0.2));
  EXPECT_FALSE(jet_torque_is_feasible(0.1, 0.2, 0.5));   // the disturbance wins
  EXPECT_FALSE(jet_torque_is_feasible(0.3, 0.02, 0.2));  // jets above the wheel: pulse them (§6.1)
}

// Closed loop: the wheel brakes at M_brake and the jets hold the attitude; feed-forward: the wheel
// gets k_M u_p, the net torque on the body is (1 + k_M) u_p. Both take the wheel from just above
// H_p to H_0 in (H_p - H_0)/torque.
TEST(JetUnloading, ClosedLoopAndFeedForwardBrakeTheWheelWithoutDisturbingTheBody) {
  for (JetUnloadingScheme scheme : {JetUnloadingScheme::ClosedLoop, JetUnloadingScheme::FeedForward}) {
    JetUnloadingParams p = params(scheme);
    JetUnloadingState s;
    double H = -10.001, t_on = 0.0, body_impulse = 0.0;
    const double dt = 0.01;
    for (int n = 0; n < 100000; ++n) {
      const JetUnloadingCommand c = jet_unloading_step(p, s, Vec3(0.0, 0.0, H));
      if (!c.active) break;
      t_on += dt;
      if (scheme == JetUnloadingScheme::ClosedLoop) {
        EXPECT_TRUE(c.jets_control_attitude[2]);
      }
      EXPECT_EQ(c.thrusters[2], 1);  // H < 0: the jets' torque is positive
      body_impulse += (c.jet_torque_B_Nm.z() + c.wheel_torque_B_Nm.z()) * dt;
      H -= c.wheel_torque_B_Nm.z() * dt;  // wheel command = body torque = -dH/dt
    }
    const double torque = scheme == JetUnloadingScheme::ClosedLoop ? 0.05 : 0.1;
    EXPECT_NEAR(t_on, 8.001 / torque, 2.0 * dt);
    EXPECT_NEAR(body_impulse, 0.0, 1e-12);  // nominal: the body feels nothing
  }
  // k_M = -0.9: 10 % of the jets' torque reaches the body
  JetUnloadingParams p = params(JetUnloadingScheme::FeedForward);
  p.feedforward_gain = -0.9;
  JetUnloadingState s;
  const JetUnloadingCommand c = jet_unloading_step(p, s, Vec3(11.0, 0.0, 0.0));
  EXPECT_NEAR(c.jet_torque_B_Nm.x() + c.wheel_torque_B_Nm.x(), -0.01, 1e-15);
}

// §2.4: during a programmed slew the wheel momentum moves past H_p (H = H_c + dH) while the body
// takes -dH (I w = -dH); triggering on k_c = I w + H does not start a false unloading.
TEST(JetUnloading, TotalMomentumTriggerIgnoresASlew) {
  const JetUnloadingParams p = params(JetUnloadingScheme::OpenLoop);
  const Mat3 I = Vec3(500.0, 600.0, 700.0).asDiagonal();
  JetUnloadingState sH, sK;
  const Vec3 H_c(0.0, 0.0, 4.0);
  bool falseH = false, falseK = false;
  for (int n = 0; n <= 100; ++n) {
    const double dH = 0.12 * n;  // to 12 N m s on the slew axis
    const Vec3 H = H_c + Vec3(0.0, 0.0, dH);
    const Vec3 w = Vec3(0.0, 0.0, -dH / 700.0);
    falseH |= jet_unloading_step(p, sH, jet_unloading_trigger_B(JetUnloadingTrigger::WheelMomentum, H, I, w)).active;
    falseK |= jet_unloading_step(p, sK, jet_unloading_trigger_B(JetUnloadingTrigger::TotalMomentum, H, I, w)).active;
  }
  EXPECT_TRUE(falseH);
  EXPECT_FALSE(falseK);
}

TEST(JetUnloading, BadInputsAreRefused) {
  JetUnloadingState s;
  JetUnloadingParams p = params(JetUnloadingScheme::OpenLoop);
  p.off_level_Nms = Vec3(2.0, 12.0, 2.0);  // H_0 > H_p
  EXPECT_THROW(jet_unloading_step(p, s, Vec3::Zero()), std::invalid_argument);
  p = params(JetUnloadingScheme::OpenLoop);
  p.jet_torque_Nm.z() = 0.0;
  EXPECT_THROW(jet_unloading_step(p, s, Vec3::Zero()), std::invalid_argument);
  p = params(JetUnloadingScheme::ClosedLoop);
  p.brake_torque_Nm.x() = -1.0;
  EXPECT_THROW(jet_unloading_step(p, s, Vec3::Zero()), std::invalid_argument);
  p = params(JetUnloadingScheme::OpenLoop);
  EXPECT_THROW(jet_unloading_step(p, s, Vec3(std::nan(""), 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(jet_unloading_time_s(2.0, 10.0, 0.1), std::invalid_argument);
  EXPECT_THROW(jet_unloading_time_s(10.0, 2.0, 0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(jet_unloading_time_s(10.0, -2.0, 0.1), std::invalid_argument);
  EXPECT_THROW(jet_torque_is_feasible(0.0, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
