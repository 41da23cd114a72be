// Magnetic unloading laws (control/magnetic_unloading.hpp): the cross-product law (6.3)-(6.6) of
// book §6.2.3, the Meteor two-magnet relay and the three-magnet system of §6.2.4 (digest
// reference/book_ch6_8.md §2.5-§2.7, §5 item 3), and B-dot detumbling checked by an independent
// rigid-body integration (RK4 written here) in an inertial dipole field along a circular orbit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>

#include "kosmodyn/control/magnetic_unloading.hpp"
#include "kosmodyn/models/environment/geomagnetic.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;
namespace env = kosmodyn::models::environment;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
double deg(double d) { return d * kPi / 180.0; }

// ---- the cross-product law -----------------------------------------------------------------------

TEST(CrossProductLaw, TorqueIsTheMinusCPerpendicularPartOfTheMomentum) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  CrossProductLawParams p;
  p.gain = 0.02;  // c [1/s]
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 B = 3e-5 * Vec3(n(rng), n(rng), n(rng));
    const Vec3 k = Vec3(n(rng), n(rng), n(rng));
    const DipoleCommand c = cross_product_law(p, k, B);
    const Vec3 b = B.normalized();
    EXPECT_FALSE(c.saturated);
    EXPECT_LE(std::abs(c.torque_B_Nm.dot(b)), 1e-15 * c.torque_B_Nm.norm() + 1e-30);  // M . B = 0
    EXPECT_LE(std::abs(c.dipole_B_Am2.dot(b)), 1e-13 * c.dipole_B_Am2.norm());        // P perpendicular to B (optimal, §6.2.3)
    // (6.5): M = -c [k - b (b . k)], the perpendicular part of the commanded torque -c k
    const Vec3 commanded = -p.gain * k;
    EXPECT_LE((c.torque_B_Nm - (commanded - b * b.dot(commanded))).norm(), 1e-13 * commanded.norm());
    // [6.2-j]: M . k/|k| = -c |k| sin^2 alpha
    const double sin2 = 1.0 - std::pow(b.dot(k.normalized()), 2);
    EXPECT_NEAR(c.torque_B_Nm.dot(k.normalized()), -p.gain * k.norm() * sin2, 1e-13 * p.gain * k.norm());
  }
  // k parallel to B: no torque at all
  const Vec3 B(1e-5, -2e-5, 3e-5);
  EXPECT_LE(cross_product_law(p, 5.0 * B.normalized(), B).torque_B_Nm.norm(), 1e-16);
}

// Digest §3.1 DERIVED: with k perpendicular to a fixed B, |k(t)| = |k(0)| e^(-c t). Integrated
// here with RK4 of dk/dt = M (5000 steps of 0.1 s); RK4's relative error at c dt = 2e-3 is ~1e-14.
TEST(CrossProductLaw, MomentumPerpendicularToAFixedFieldDecaysAsExpMinusCt) {
  CrossProductLawParams p;
  p.gain = 0.02;
  const Vec3 B(0.0, 2.5e-5, 0.0);
  Vec3 k(3.0, 0.0, -4.0);
  const double dt = 0.1;
  auto f = [&](const Vec3& x) { return cross_product_law(p, x, B).torque_B_Nm; };
  for (int i = 0; i < 5000; ++i) {
    const Vec3 a = f(k), b = f(k + 0.5 * dt * a), c = f(k + 0.5 * dt * b), d = f(k + dt * c);
    k += dt / 6.0 * (a + 2.0 * b + 2.0 * c + d);
  }
  EXPECT_NEAR(k.norm(), 5.0 * std::exp(-p.gain * 500.0), 1e-12);
  EXPECT_NEAR(k.normalized().dot(Vec3(0.6, 0.0, -0.8)), 1.0, 1e-14);  // the direction is kept
}

TEST(CrossProductLaw, SaturationScalesTheDipoleAndKeepsItsDirection) {
  CrossProductLawParams p;
  p.gain = 0.05;
  p.max_dipole_Am2 = Vec3(100.0, 100.0, 50.0);
  const Vec3 B(1e-5, 2e-5, -1.5e-5);
  const Vec3 k(10.0, -5.0, 8.0);
  const DipoleCommand c = cross_product_law(p, k, B);
  const Vec3 raw = p.gain * k.cross(B) / B.squaredNorm();  // (6.4) by hand
  EXPECT_LE((c.unsaturated_B_Am2 - raw).norm(), 1e-12 * raw.norm());
  ASSERT_TRUE(c.saturated);
  const double s = std::min({100.0 / std::abs(raw.x()), 100.0 / std::abs(raw.y()), 50.0 / std::abs(raw.z())});
  EXPECT_NEAR(c.scale, s, 1e-14);
  EXPECT_LE((c.dipole_B_Am2 - s * raw).norm(), 1e-12 * raw.norm());
  EXPECT_LE(c.dipole_B_Am2.cross(raw).norm(), 1e-12 * raw.squaredNorm());  // same direction
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(c.dipole_B_Am2[i]), p.max_dipole_Am2[i] * (1.0 + 1e-15));
  // the torque keeps its direction too: still opposite the perpendicular part of k
  const Vec3 kp = k - B.normalized() * B.normalized().dot(k);
  EXPECT_NEAR(c.torque_B_Nm.normalized().dot(-kp.normalized()), 1.0, 1e-13);
}

TEST(CrossProductLaw, ConstantGainAndRelayVariants) {
  const Vec3 B(1e-5, 2e-5, -1.5e-5);
  const Vec3 k(0.3, -2.0, 0.01);
  // (6.6): P = c1 (k x B)
  CrossProductLawParams p;
  p.gain_form = CrossProductGain::Constant;
  p.gain = 4e7;
  EXPECT_LE((cross_product_law(p, k, B).dipole_B_Am2 - 4e7 * Vec3(k.y() * B.z() - k.z() * B.y(), k.z() * B.x() - k.x() * B.z(),
                                                                     k.x() * B.y() - k.y() * B.x()))
                .norm(),
            1e-9);
  // (b): k -> 1 N m s times sign, dead band 0.05: (1, -1, 0)
  p.variant = CrossProductVariant::RelayMomentum;
  p.relay_momentum_Nms = 1.0;
  p.relay_momentum_deadband_Nms = 0.05;
  EXPECT_LE((cross_product_law(p, k, B).dipole_B_Am2 - 4e7 * Vec3(1.0, -1.0, 0.0).cross(B)).norm(), 1e-9);
  // (c): P_i = +-P0 by the sign of the right-hand side of (6.6), 0 in the threshold
  p.variant = CrossProductVariant::RelayDipole;
  p.relay_dipole_Am2 = Vec3(400.0, 400.0, 400.0);
  p.relay_dipole_threshold_Am2 = 1.0;
  const Vec3 rhs = 4e7 * k.cross(B);
  const DipoleCommand c = cross_product_law(p, k, B);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c.dipole_B_Am2[i], std::abs(rhs[i]) > 1.0 ? 400.0 * (rhs[i] > 0 ? 1 : -1) : 0.0);
}

TEST(CrossProductLaw, BadInputsAreRefused) {
  CrossProductLawParams p;
  EXPECT_THROW(cross_product_law(p, Vec3::Ones(), Vec3(1e-5, 0, 0)), std::invalid_argument);  // gain 0
  p.gain = 0.01;
  EXPECT_THROW(cross_product_law(p, Vec3::Ones(), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(cross_product_law(p, Vec3(std::nan(""), 0, 0), Vec3(1e-5, 0, 0)), std::invalid_argument);
  p.max_dipole_Am2 = Vec3(100.0, 0.0, 100.0);
  EXPECT_THROW(cross_product_law(p, Vec3::Ones(), Vec3(1e-5, 0, 0)), std::invalid_argument);
  p.max_dipole_Am2 = Vec3::Constant(100.0);
  p.variant = CrossProductVariant::RelayDipole;
  p.relay_dipole_Am2 = Vec3::Constant(200.0);  // above the limit
  EXPECT_THROW(cross_product_law(p, Vec3::Ones(), Vec3(1e-5, 0, 0)), std::invalid_argument);
  EXPECT_THROW(saturate_dipole_keep_direction(Vec3::Ones(), Vec3(-1.0, 1.0, 1.0)), std::invalid_argument);
  HysteresisLevels h{1.0, 2.0};
  EXPECT_THROW(validate(h, "test"), std::invalid_argument);
}

// ---- Meteor --------------------------------------------------------------------------------------

TEST(MeteorRelay, SwitchesAtTheLevelsWithHysteresisAndRespectsTheGate) {
  MeteorRelayParams p;
  p.dipole_Am2 = 400.0;
  p.field_gate_T = 1e-5;
  p.momentum = {2.0, 0.5};  // H_p, H_0
  MeteorRelayState s;
  struct Step {
    double Hx, By;
    int Ux, UB;
  };
  // U_x: 0 until |H| > 2; held between 0.5 and 2; 0 below 0.5; the sign follows H at switch-on
  const Step seq[] = {{0.0, 3e-5, 0, 1},   {1.99, 3e-5, 0, 1}, {2.01, 3e-5, 1, 1},  {1.0, 3e-5, 1, 1},   {0.51, -3e-5, 1, -1},
                      {0.49, 3e-5, 0, 1},  {1.5, 3e-5, 0, 1},  {-2.5, 0.5e-5, -1, 0}, {-1.0, -0.99e-5, -1, 0}, {-1.0, -1.01e-5, -1, -1},
                      {-0.3, -3e-5, 0, -1}};
  for (const Step& st : seq) {
    const MeteorRelayOutput o = meteor_relay_step(p, s, st.By, st.Hx, 0.0);
    EXPECT_EQ(o.U_x, st.Ux) << "H_x = " << st.Hx;
    EXPECT_EQ(o.U_B, st.UB) << "B_y = " << st.By;
    EXPECT_EQ(o.U_z, 0);
    // the corrected law: P_z = +P0 U_B U_x, P_x = -P0 U_B U_z; the gate zeroes both
    EXPECT_EQ(o.dipole_B_Am2.z(), 400.0 * st.UB * st.Ux);
    EXPECT_EQ(o.dipole_B_Am2.x(), 0.0);
    EXPECT_EQ(o.dipole_B_Am2.y(), 0.0);
  }
  // sign check of the correction with a full field: M_x = -P0 |B_y| U_x, M_z = -P0 |B_y| U_z
  MeteorRelayState s2;
  const Vec3 B(0.7e-5, -3e-5, 0.4e-5);
  const MeteorRelayOutput o = meteor_relay_step(p, s2, B.y(), 3.0, -3.0);
  const Vec3 M = o.dipole_B_Am2.cross(B);
  EXPECT_NEAR(M.x(), -400.0 * 3e-5 * 1, 1e-18);
  EXPECT_NEAR(M.z(), -400.0 * 3e-5 * -1, 1e-18);
}

// The Meteor scheme on its polar orbit (i = pi/2, 850 km; digest §3.1 items 6-7, 6-8), body held
// in F_orb-A, field by (6.1), wheels taking the magnetic torque (dH/dt = M, book (4.2)). The
// corrected sign unloads H_x and H_z below H_p, to within H_0 plus one sample's change; the
// printed sign makes |H_z| grow.
TEST(MeteorRelay, CorrectedSignUnloadsAndThePrintedSignDoesNot) {
  const double r = 7220.0e3, B0 = env::DipoleField{}.P3_T_m3 / (r * r * r);
  const double w0 = std::sqrt(398602.0e9 / (r * r * r));  // book mu (§2.8.1)
  MeteorRelayParams p;
  p.dipole_Am2 = 400.0;
  p.field_gate_T = B0;  // work only where |B_y| > B0, i.e. |sin u| > 1/2 (the polar caps)
  p.momentum = {2.0, 0.5};
  for (MeteorSign sign : {MeteorSign::Corrected, MeteorSign::AsPrinted}) {
    p.sign = sign;
    MeteorRelayState s;
    Vec3 H(3.0, 0.0, -3.0);
    const double dt = 1.0;
    double maxHz = 0.0;
    int on_samples = 0, gated_on = 0;
    for (int n = 0; n < 3 * 6105; ++n) {
      const Vec3 B = env::aligned_dipole_field_book_a(B0, deg(90.0), w0 * n * dt);
      const MeteorRelayOutput o = meteor_relay_step(p, s, B.y(), H.x(), H.z());
      if (o.U_x != 0 || o.U_z != 0) {
        ++on_samples;
        if (o.U_B != 0) ++gated_on;
        EXPECT_EQ(o.U_B != 0, std::abs(B.y()) > B0);
      }
      H += o.dipole_B_Am2.cross(B) * dt;
      maxHz = std::max(maxHz, std::abs(H.z()));
    }
    std::printf("Meteor, %s sign: H after three orbits (%.4f, %.4f, %.4f) N m s, max |H_z| %.4f\n",
                sign == MeteorSign::Corrected ? "corrected" : "printed", H.x(), H.y(), H.z(), maxHz);
    if (sign == MeteorSign::Corrected) {
      // |dH| per sample <= P0 * 2 B0 * dt = 0.017 N m s
      EXPECT_LT(std::abs(H.x()), 0.5 + 0.02);
      EXPECT_LT(std::abs(H.z()), 0.5 + 0.02);
      EXPECT_LE(maxHz, 3.0 + 1e-12);
      EXPECT_GT(gated_on, 0);
      EXPECT_LT(gated_on, on_samples);  // the gate held the magnets off over the equator
    } else {
      EXPECT_GT(std::abs(H.z()), 3.0 + 10.0);  // grows: 400 A m^2 x ~3e-5 T over ~1/3 of the time
    }
  }
}

TEST(MeteorRelay, BadInputsAreRefused) {
  MeteorRelayState s;
  MeteorRelayParams p;
  p.momentum = {2.0, 0.5};
  EXPECT_NO_THROW(meteor_relay_step(p, s, 1e-5, 0.0, 0.0));
  p.momentum = {0.5, 2.0};  // H_0 > H_p
  EXPECT_THROW(meteor_relay_step(p, s, 1e-5, 0.0, 0.0), std::invalid_argument);
  p.momentum = {2.0, 0.5};
  p.dipole_Am2 = 0.0;
  EXPECT_THROW(meteor_relay_step(p, s, 1e-5, 0.0, 0.0), std::invalid_argument);
  p.dipole_Am2 = 400.0;
  p.field_gate_T = -1e-6;
  EXPECT_THROW(meteor_relay_step(p, s, 1e-5, 0.0, 0.0), std::invalid_argument);
  p.field_gate_T = 0.0;
  EXPECT_THROW(meteor_relay_step(p, s, std::nan(""), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(meteor_relay_step(p, s, 1e-5, INFINITY, 0.0), std::invalid_argument);
}

// ---- three magnets -------------------------------------------------------------------------------

TEST(ThreeMagnetSystem, DetumblesThenEnablesTheWheelsAndUnloadsWithHysteresis) {
  ThreeMagnetParams p;
  p.law.gain = 0.01;
  p.unloading = {1.0, 0.2};
  p.detumbled_momentum_Nms = 0.5;
  ThreeMagnetState s;
  const Mat3 I = Vec3(10.0, 12.0, 15.0).asDiagonal();
  const Vec3 B(1e-5, 2e-5, -1.5e-5);
  // detumbling: epsilon = I w, wheels off
  Vec3 w(0.1, 0.0, 0.0);
  ThreeMagnetOutput o = three_magnet_step(p, s, B, I, w, Vec3(5.0, 0.0, 0.0));
  EXPECT_EQ(o.mode, ThreeMagnetMode::Detumbling);
  EXPECT_FALSE(o.wheels_enabled);
  EXPECT_LE((o.command.dipole_B_Am2 - 0.01 * (I * w).cross(B) / B.squaredNorm()).norm(), 1e-9);
  // |I w| = 0.4 < 0.5: wheels on; |k| = |I w + H| = 0.9: below H_p, idle
  w = Vec3(0.04, 0.0, 0.0);
  o = three_magnet_step(p, s, B, I, w, Vec3(0.5, 0.0, 0.0));
  EXPECT_EQ(o.mode, ThreeMagnetMode::Unloading);
  EXPECT_TRUE(o.wheels_enabled);
  EXPECT_FALSE(o.coils_active);
  EXPECT_EQ(o.command.dipole_B_Am2, Vec3::Zero());
  // |k| = 1.1 > 1: on; the law acts on k_c = I w + H
  o = three_magnet_step(p, s, B, I, w, Vec3(0.7, 0.0, 0.0));
  EXPECT_TRUE(o.coils_active);
  EXPECT_LE((o.command.dipole_B_Am2 - 0.01 * Vec3(1.1, 0.0, 0.0).cross(B) / B.squaredNorm()).norm(), 1e-9);
  // 0.3: held on; 0.1: off; detumbling does not come back
  o = three_magnet_step(p, s, B, I, Vec3::Zero(), Vec3(0.3, 0.0, 0.0));
  EXPECT_TRUE(o.coils_active);
  o = three_magnet_step(p, s, B, I, Vec3::Zero(), Vec3(0.1, 0.0, 0.0));
  EXPECT_FALSE(o.coils_active);
  o = three_magnet_step(p, s, B, I, Vec3(1.0, 0.0, 0.0), Vec3::Zero());
  EXPECT_EQ(o.mode, ThreeMagnetMode::Unloading);
  // H alone (no slews): a body rate does not count
  p.use_total_momentum = false;
  ThreeMagnetState s3;
  s3.mode = ThreeMagnetMode::Unloading;
  o = three_magnet_step(p, s3, B, I, Vec3(1.0, 0.0, 0.0), Vec3(0.5, 0.0, 0.0));
  EXPECT_FALSE(o.coils_active);
  EXPECT_THROW(three_magnet_step(p, s3, Vec3::Zero(), I, w, Vec3::Zero()), std::invalid_argument);
  p.detumbled_momentum_Nms = 0.0;
  EXPECT_THROW(three_magnet_step(p, s3, B, I, w, Vec3::Zero()), std::invalid_argument);
}

// ---- B-dot ---------------------------------------------------------------------------------------

TEST(Bdot, GainAndFieldRates) {
  // k = 2 omega (1 + sin xi) J_min (Avanzini & Giulietti 2012)
  EXPECT_NEAR(bdot_gain_Nms(1e-3, deg(90.0), 10.0), 0.04, 1e-15);
  EXPECT_NEAR(bdot_gain_Nms(1e-3, deg(30.0), 10.0), 0.03, 1e-15);
  EXPECT_NEAR(bdot_gain_Nms(1e-3, 0.0, 10.0), 0.02, 1e-15);
  EXPECT_THROW(bdot_gain_Nms(0.0, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(bdot_gain_Nms(1e-3, -0.1, 10.0), std::invalid_argument);
  EXPECT_THROW(bdot_gain_Nms(1e-3, 0.1, -10.0), std::invalid_argument);
  const Vec3 B(1e-5, 2e-5, -1.5e-5), w(0.1, -0.2, 0.05);
  EXPECT_LE((field_rate_from_body_rate(w, B) - B.cross(w)).norm(), 1e-20);
  EXPECT_LE((field_rate_from_samples(B, 0.5 * B, 2.0) - 0.25 * B).norm(), 1e-21);
  EXPECT_THROW(field_rate_from_samples(B, B, 0.0), std::invalid_argument);
  // with the rate estimate M = -k (w - b (b . w)) and w . M <= 0
  BdotParams p{0.04};
  const DipoleCommand c = bdot_law(p, field_rate_from_body_rate(w, B), B);
  const Vec3 b = B.normalized();
  EXPECT_LE((c.torque_B_Nm + 0.04 * (w - b * b.dot(w))).norm(), 1e-15);
  EXPECT_LT(w.dot(c.torque_B_Nm), 0.0);
  EXPECT_THROW(bdot_law(BdotParams{0.0}, B, B), std::invalid_argument);
  EXPECT_THROW(bdot_law(p, B, Vec3::Zero()), std::invalid_argument);
}

// An independent integration: a rigid body (J w' + w x J w = M, q' = q (0, w)/2, RK4 with a 1 s
// step) on a circular polar orbit at 850 km in the aligned, non-rotating dipole (inertial field
// along the orbit), tumbling at about 5 deg/s, coils of 2 A m^2 per axis (so that the tumbling
// phase, with the coils saturated, lasts several orbits) sampled every 1 s (dipole held over the
// sample).
struct Tumbler {
  Mat3 J = Vec3(10.0, 12.0, 15.0).asDiagonal();
  double r = 7220.0e3;
  double w0 = std::sqrt(398602.0e9 / (7220.0e3 * 7220.0e3 * 7220.0e3));
  double P3 = env::DipoleField{}.P3_T_m3;
  double incl = deg(90.0);
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();
  Vec3 w_B = Vec3(0.05, -0.06, 0.04);

  Vec3 r_I(double t) const {
    const double u = w0 * t;
    return r * Vec3(std::cos(u), std::sin(u) * std::cos(incl), std::sin(u) * std::sin(incl));
  }
  Vec3 B_I(double t) const { return env::dipole_field(r_I(t), Vec3::UnitZ(), P3); }
  Vec3 normal_I() const { return Vec3(0.0, -std::sin(incl), std::cos(incl)); }
  Vec3 B_B(double t, const Eigen::Quaterniond& q) const { return q.conjugate() * B_I(t); }
  double energy() const { return 0.5 * w_B.dot(J * w_B); }

  // One RK4 step of dt with the body dipole P held.
  void step(double t, double dt, const Vec3& P) {
    using V7 = Eigen::Matrix<double, 7, 1>;
    auto f = [&](double tt, const V7& x) {
      Eigen::Quaterniond q(x[0], x[1], x[2], x[3]);
      q.normalize();
      const Vec3 w = x.tail<3>();
      const Vec3 M = P.cross(B_B(tt, q));
      const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
      V7 d;
      d << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z(), J.inverse() * (M - w.cross(J * w));
      return d;
    };
    V7 x;
    x << q_IB.w(), q_IB.x(), q_IB.y(), q_IB.z(), w_B;
    const V7 k1 = f(t, x), k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1), k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2), k4 = f(t + dt, x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q_IB = Eigen::Quaterniond(x[0], x[1], x[2], x[3]).normalized();
    w_B = x.tail<3>();
  }
};

// With the measured field rate (two magnetometer samples): the energy falls orbit by orbit while
// the body tumbles, and the body ends up turning with the field, whose direction turns twice per
// orbit in inertial space on a polar orbit (from 1.5 to 3 omega0 along the orbit, 2 omega0 on
// average), about the orbit normal. Once settled the body's angle about the normal keeps a
// bounded lag behind the field's direction, so over a whole orbit it advances by the field's 4 pi
// and the mean rate is 2 omega0; the tolerance, 2.5 %, is the lag's change over one orbit (the
// field's own rate swings between 1.5 and 3 omega0 and the body follows it only in part), the
// axis within 15 deg of the normal.
TEST(Bdot, MagnetometerDifferenceDetumblesToTwiceTheOrbitalRate) {
  Tumbler b;
  const double T = 2.0 * kPi / b.w0;
  const int per_orbit = static_cast<int>(std::round(T));
  BdotParams p{bdot_gain_Nms(b.w0, b.incl, 10.0), Vec3::Constant(2.0)};
  Vec3 B_prev = b.B_B(0.0, b.q_IB);
  std::vector<double> orbit_energy{b.energy()};
  const int orbits = 16;
  double mean_rate = 0.0, mean_axis = 0.0;
  int saturated = 0;
  for (int n = 1; n <= orbits * per_orbit; ++n) {
    const double t = n - 1.0;
    const Vec3 B = b.B_B(t, b.q_IB);
    const Vec3 Bdot = n == 1 ? Vec3::Zero() : field_rate_from_samples(B, B_prev, 1.0);
    B_prev = B;
    const DipoleCommand c = bdot_law(p, Bdot, B);
    saturated += c.saturated;
    b.step(t, 1.0, c.dipole_B_Am2);
    if (n % per_orbit == 0) orbit_energy.push_back(b.energy());
    if (n > (orbits - 1) * per_orbit) {
      mean_rate += b.w_B.norm() / per_orbit;
      mean_axis += std::abs((b.q_IB * b.w_B).normalized().dot(b.normal_I())) / per_orbit;
    }
  }
  EXPECT_GT(saturated, 1000);  // the limits were reached: the test covers the scaled dipole
  const double final_energy = 0.5 * 15.0 * std::pow(2.0 * b.w0, 2);  // spin 2 omega0 about the major axis
  int checked = 0;
  for (std::size_t k = 1; k < orbit_energy.size(); ++k) {
    if (orbit_energy[k - 1] > 10.0 * final_energy) {
      EXPECT_LT(orbit_energy[k], orbit_energy[k - 1]) << "orbit " << k;
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);  // the tumbling phase spans several orbits (saturated coils)
  EXPECT_LT(orbit_energy.back(), 0.02 * orbit_energy.front());
  EXPECT_NEAR(mean_rate / b.w0, 2.0, 0.05);
  EXPECT_GT(mean_axis, std::cos(deg(15.0)));
  std::printf("B-dot (magnetometer): energy %.4g -> %.4g J (falling over %d orbits), mean rate over the last orbit %.5f omega0,"
              " axis cosine %.6f\n",
              orbit_energy.front(), orbit_energy.back(), checked, mean_rate / b.w0, mean_axis);
}

// With the rate estimate -w x B: w . M = -k |w_perp|^2 <= 0 at every instant, so the energy falls
// at every sample (to RK4's error, 1e-12 J here), and the rate goes on towards zero (Avanzini &
// Giulietti prove global convergence to w = 0).
TEST(Bdot, RateEstimateLosesEnergyEverySampleAndGoesBelowTheOrbitalRate) {
  Tumbler b;
  const double T = 2.0 * kPi / b.w0;
  BdotParams p{bdot_gain_Nms(b.w0, b.incl, 10.0), Vec3::Constant(2.0)};
  double E = b.energy();
  const double E0 = E;
  const int steps = static_cast<int>(16 * T);
  for (int n = 0; n < steps; ++n) {
    const Vec3 B = b.B_B(n, b.q_IB);
    const DipoleCommand c = bdot_law(p, field_rate_from_body_rate(b.w_B, B), B);
    b.step(n, 1.0, c.dipole_B_Am2);
    const double En = b.energy();
    ASSERT_LE(En, E + 1e-12) << "sample " << n;
    E = En;
  }
  EXPECT_LT(b.w_B.norm(), b.w0);
  std::printf("B-dot (rates): energy %.4g -> %.4g J, final rate %.3f omega0\n", E0, E, b.w_B.norm() / b.w0);
}

}  // namespace
