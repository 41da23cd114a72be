#pragma once
// Momentum unloading by reaction jets (book §6.1, Figs. 6.1-6.4; digest reference/book_ch6_8.md
// §1.2-§1.4, §2.1-§2.4, §5 item 13; features F16-F19).
//
// A small state machine per body axis, stepped by the caller at its sample times: momentum in
// (the wheels' H or the total k_c = I w + H of [6.1-h], per body axis: for three wheels on the
// body axes the per-wheel momenta, for another set H_B = sum h_k a_k), and out the jets' on/off per
// axis, the unloading torque command and, by the scheme, the wheels' part:
//  * OpenLoop (§2.1, Fig. 6.2): when |H_i| > H_p the jets of axis i are switched on with the sign
//    s_i = sign(H_i) latched at switch-on and give the external torque -M_p s_i; the wheel loop
//    keeps the attitude and its momentum decays, H = H_p + M_b t - M_p t sign H [6.1-c]; off when
//    |H_i| <= H_0 (relay with hysteresis). Jets-on time t_p = (H_p - H_0)/M_p [6.1-d] (the book
//    drops M_b; with it (H_p - H_0)/(M_p - M_b sign H), digest §5 item 13).
//  * ClosedLoop (§2.2, Fig. 6.3): on the same switch, attitude control of axis i goes to the jet
//    controller and the wheel is braked; the output says so (jets_control_attitude) and gives the
//    wheel's braking command, a body torque +M_brake s_i (the wheel's own momentum falls,
//    dH/dt = -M_brake s_i; reaction_wheel.hpp: command = body torque = -dH/dt), which the jet
//    controller rejects. Off at |H_i| <= H_0: control back to the wheels.
//  * FeedForward ("by the disturbance", §2.3, Fig. 6.4): the jet command u_p = -M_p s_i and, at
//    the same time, k_M u_p to the wheel, with k_M = -1 nominally so the wheel's torque on the body
//    cancels the jets' and the net torque is about zero while the wheel decelerates. A k_M other
//    than -1 models the torque mismatch the book warns of.
// The trigger signal (§2.4): the wheel momentum H for stabilisation only, the total momentum k_c
// for missions with programmed slews (a slew moves H far past H_p but not k_c).
//
// Signs: dH/dt = M_ext with ideal stabilisation (book (4.2)), so the jets' torque must be
// opposite to H. The state (the latched s_i) is the caller's; nothing is hidden.
#include <array>

#include "kosmodyn/math/rotation.hpp"

namespace kosmodyn::control {

using math::Mat3;
using math::Vec3;

enum class JetUnloadingScheme { OpenLoop, ClosedLoop, FeedForward };
enum class JetUnloadingTrigger {
  WheelMomentum,  ///< H (the wheels' tachometers), book §6.1 for stabilisation only
  TotalMomentum,  ///< k_c = I w + H, book [6.1-h], for missions with slews
};

struct JetUnloadingParams {
  JetUnloadingScheme scheme = JetUnloadingScheme::OpenLoop;
  JetUnloadingTrigger trigger = JetUnloadingTrigger::WheelMomentum;
  Vec3 on_level_Nms = Vec3::Zero();   ///< H_p per body axis, > H_0
  Vec3 off_level_Nms = Vec3::Zero();  ///< H_0 per body axis, >= 0
  Vec3 jet_torque_Nm = Vec3::Zero();  ///< M_p per axis, > 0 (the jets' unloading torque)
  Vec3 brake_torque_Nm = Vec3::Zero();  ///< ClosedLoop: the wheel braking torque, > 0 then
  double feedforward_gain = -1.0;     ///< FeedForward: k_M, finite (nominal -1)
};
/// Throws std::invalid_argument naming the field (levels, torques, gain).
void validate(const JetUnloadingParams& p);

struct JetUnloadingState {
  std::array<int, 3> sign{0, 0, 0};  ///< s_i latched at switch-on; 0: axis idle
};

struct JetUnloadingCommand {
  std::array<int, 3> thrusters{0, 0, 0};  ///< per axis: -1, 0, +1, the sign of the jets' torque
  Vec3 jet_torque_B_Nm = Vec3::Zero();    ///< OpenLoop, FeedForward: -M_p s; ClosedLoop: the nominal -(brake) the jets must give
  Vec3 wheel_torque_B_Nm = Vec3::Zero();  ///< the wheels' extra body-torque command (brake or feed-forward); 0 in OpenLoop
  std::array<bool, 3> jets_control_attitude{false, false, false};  ///< ClosedLoop: the jet attitude loop has the axis
  bool active = false;                    ///< some axis unloading
};

/// The trigger signal of §2.4: H, or k_c = I w + H.
Vec3 jet_unloading_trigger_B(JetUnloadingTrigger trigger, const Vec3& H_wheels_B, const Mat3& I_B, const Vec3& w_B);

/// One sample: the per-axis momentum (the trigger signal) in, the command out; updates state.
JetUnloadingCommand jet_unloading_step(const JetUnloadingParams& p, JetUnloadingState& state, const Vec3& momentum_B_Nms);

/// Jets-on time from H_p to H_0 under a constant disturbance M_b along the axis (signed, in the
/// sense of H): (H_p - H_0)/(M_p - M_b); with M_b = 0 this is the book's [6.1-d]. Throws unless
/// H_p > H_0 >= 0, M_p > 0 and M_p > M_b (else the jets cannot unload).
double jet_unloading_time_s(double on_level_Nms, double off_level_Nms, double jet_torque_Nm, double disturbance_Nm = 0.0);

/// The book's design condition M_b < M_p < M_wheel (§6.1); true when it holds (all magnitudes).
bool jet_torque_is_feasible(double jet_torque_Nm, double disturbance_Nm, double wheel_torque_Nm);

}  // namespace kosmodyn::control
