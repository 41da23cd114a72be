// A day of momentum budget with each unloading scheme, at the level of the laws: the body held in
// F_orb-A on a 700 km sun-synchronous orbit (i = 98 deg, book §8.2 Resurs) under a constant
// body-fixed disturbance, the three wheels taking every external torque (ideal stabilisation:
// dk/dt = M - w x k in body axes with k = I w + H and w = (0, 0, -omega0) constant, so
// dH/dt = M - w x H for a diagonal I). The field is the book's (6.1) at i = 98 deg. The wheels are
// three orthogonal 1 N m s wheels, whose envelope (control/momentum_envelope.hpp) is the cube
// |H_i| <= 1. Integrated here with RK4, 1 s steps, the laws sampled every 1 s.
//
// Checks: without unloading the stored momentum leaves the envelope within the day (the secular
// H_z = M_z t); with magnetic or jet unloading it stays inside all day. The x and y disturbances only
// drive the momentum circle of radius |M_xy|/omega0 (through the origin: |H_xy| <= 2 |M_xy|/omega0
// = 0.049 N m s < H_p), so the x and y jets never fire, and the z jets' impulse balances the
// disturbance's 3e-5 N m x 86400 s = 2.592 N m s less what is stored at the end.
// The magnetorquers' energy per day (5 W per coil at 100 A m^2: an assumption, not in the book) and
// the jets' impulse are printed: the figures the issue asks the scenarios to report.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "kosmodyn/control/jet_unloading.hpp"
#include "kosmodyn/control/magnetic_unloading.hpp"
#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/models/actuators/magnetorquer.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::math::Vec3;
namespace env = kosmodyn::models::environment;
namespace act = kosmodyn::models::actuators;

constexpr double kPi = 3.14159265358979323846;

struct Day {
  double r = 7070.0e3;  // book R = 6370 km + 700 km
  double w0 = std::sqrt(398602.0e9 / (r * r * r));
  double B0 = env::DipoleField{}.P3_T_m3 / (r * r * r);
  double incl = 98.0 * kPi / 180.0;
  Vec3 M_d = Vec3(2e-5, -1.5e-5, 3e-5);  // constant body-fixed disturbance [N m]
  Envelope envelope = compute_envelope(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Ones());

  Vec3 B_B(double t) const { return env::aligned_dipole_field_book_a(B0, incl, w0 * t); }
  // One day; `control(t, H)` returns the torque held over the next second as a function of time
  // (the magnetic torque depends on B(t) within the step). Returns whether H stayed inside.
  struct Result {
    bool inside = true;
    double max_norm = 0.0;
    double leave_time = -1.0;
    Vec3 H_end = Vec3::Zero();
  };
  Result run(const std::function<std::function<Vec3(double)>(double, const Vec3&)>& control) const {
    Result res;
    Vec3 H = Vec3::Zero();
    const Vec3 w(0.0, 0.0, -w0);
    for (int n = 0; n < 86400; ++n) {
      const double t = n;
      const auto M_c = control(t, H);
      auto f = [&](double tt, const Vec3& h) { return Vec3(M_d + M_c(tt) - w.cross(h)); };
      const Vec3 k1 = f(t, H), k2 = f(t + 0.5, H + 0.5 * k1), k3 = f(t + 0.5, H + 0.5 * k2), k4 = f(t + 1.0, H + k3);
      H += (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
      res.max_norm = std::max(res.max_norm, H.norm());
      if (res.inside && !contains(envelope, H)) {
        res.inside = false;
        res.leave_time = t + 1.0;
      }
    }
    res.H_end = H;
    return res;
  }
};

TEST(DayBudget, WithoutUnloadingTheMomentumLeavesTheEnvelope) {
  const Day d;
  const auto r = d.run([](double, const Vec3&) { return [](double) { return Vec3::Zero(); }; });
  EXPECT_FALSE(r.inside);
  // H_z = M_z t reaches the 1 N m s face at 1/3e-5 = 33333 s (the x-y circle does not reach it)
  EXPECT_NEAR(r.leave_time, 1.0 / 3e-5, 2.0);
}

TEST(DayBudget, MagneticUnloadingKeepsTheMomentumInsideAllDay) {
  const Day d;
  const act::MagnetorquerSet coils = [] {
    act::MagnetorquerSet s = act::orthogonal_magnetorquers(Vec3::Constant(100.0));
    for (auto& c : s.coils) c.max_power_W = 5.0;
    return s;
  }();
  ThreeMagnetParams p;
  p.law.gain = 0.005;
  p.law.max_dipole_Am2 = Vec3::Constant(100.0);
  p.unloading = {0.3, 0.05};
  p.detumbled_momentum_Nms = 1.0;
  p.use_total_momentum = false;  // no slews: the tachometers' H (book §6.2.4)
  ThreeMagnetState s;
  s.mode = ThreeMagnetMode::Unloading;
  double energy_J = 0.0, on_s = 0.0;
  const Eigen::Matrix3d I = Vec3(100.0, 120.0, 150.0).asDiagonal();
  const auto r = d.run([&](double t, const Vec3& H) {
    const ThreeMagnetOutput o = three_magnet_step(p, s, d.B_B(t), I, Vec3(0.0, 0.0, -d.w0), H);
    const act::DipoleAllocation a = act::allocate_dipole(coils, o.command.dipole_B_Am2);
    energy_J += act::coil_power_W(coils, a.moments_Am2) * 1.0;
    on_s += o.coils_active;
    const Vec3 P = a.dipole_B_Am2;
    return std::function<Vec3(double)>([&d, P](double tt) { return act::magnetic_torque_B(P, d.B_B(tt)); });
  });
  EXPECT_TRUE(r.inside) << "left at " << r.leave_time;
  EXPECT_LT(r.max_norm, 0.3 + 0.05);  // H_p plus what a sample and the field's slack add
  EXPECT_GT(on_s, 0.0);
  std::printf("magnetic unloading, a day: max |H| %.4f N m s, coils on %.0f s, coil energy %.0f J (%.3f W average)\n", r.max_norm, on_s,
              energy_J, energy_J / 86400.0);
}

TEST(DayBudget, JetUnloadingKeepsTheMomentumInsideAndFiresForTheDisturbanceImpulse) {
  const Day d;
  JetUnloadingParams p;
  p.on_level_Nms = Vec3::Constant(0.3);
  p.off_level_Nms = Vec3::Constant(0.05);
  p.jet_torque_Nm = Vec3::Constant(0.005);
  JetUnloadingState s;
  Vec3 on_s = Vec3::Zero();
  const auto r = d.run([&](double, const Vec3& H) {
    const JetUnloadingCommand c = jet_unloading_step(p, s, H);
    for (int i = 0; i < 3; ++i) on_s[i] += c.thrusters[i] != 0;
    const Vec3 M = c.jet_torque_B_Nm;
    return std::function<Vec3(double)>([M](double) { return M; });
  });
  EXPECT_TRUE(r.inside) << "left at " << r.leave_time;
  EXPECT_EQ(on_s.x(), 0.0);
  EXPECT_EQ(on_s.y(), 0.0);
  // z momentum balance (no w x H term along z): M_p t_on = M_z 86400 s - H_z(end), exact to
  // rounding; and H_z(end) between H_0 and H_p (a cycle in progress), so t_on is within
  // [(M_z 86400 - H_p)/M_p, (M_z 86400 - H_0)/M_p] = [458.4, 508.4] s
  EXPECT_NEAR(on_s.z() * 0.005, 3e-5 * 86400.0 - r.H_end.z(), 1e-10);
  EXPECT_GE(on_s.z(), (3e-5 * 86400.0 - 0.3) / 0.005 - 1.0);
  EXPECT_LE(on_s.z(), (3e-5 * 86400.0 - 0.05) / 0.005 + 1.0);
  std::printf("jet unloading, a day: max |H| %.4f N m s, z jets on %.0f s (H_z at the end %.4f), jet impulse %.3f N m s\n", r.max_norm,
              on_s.z(), r.H_end.z(), on_s.z() * 0.005);
}

}  // namespace
