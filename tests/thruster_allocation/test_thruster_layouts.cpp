// Thruster geometry (models/actuators/thruster_layouts): the Fig. 3.1 preset against the book's
// couples (digest book_ch3_4 §1.1), the pure-couple property, the influence matrices against the
// cross product written out, the propellant presets against the book's §1.10 figures (digest
// book_ch1 §4.2 rows 39-43), w = g q ([E10.2]) and the refusals of bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "kosmodyn/models/actuators/thruster_layouts.hpp"

namespace kosmodyn::models::actuators {
namespace {

// Expect a std::invalid_argument whose message contains `part`.
template <class F>
void expect_invalid(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

constexpr double kP = 10.0, kL1 = 2.0, kL2 = 1.5, kL3 = 1.0;

TEST(ThrusterGeometry, ForceAndTorqueOfOneThrusterAreTheCrossProductWrittenOut) {
  // r = (1, 2, 3), d = (0, 0.6, 0.8), P = 5, c = (0.5, -1, 2): r - c = (0.5, 3, 1),
  // F = (0, 3, 4), (r - c) x F = (3*4 - 1*3, 1*0 - 0.5*4, 0.5*3 - 3*0) = (9, -2, 1.5) (by hand).
  const ThrusterGeometry t{"T", Vec3(1, 2, 3), Vec3(0, 0.6, 0.8), 5.0};
  EXPECT_NEAR((force_B(t) - Vec3(0, 3, 4)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((torque_B(t, Vec3(0.5, -1, 2)) - Vec3(9, -2, 1.5)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((torque_B(t, Vec3(0.5, -1, 2), 2.5) - Vec3(4.5, -1, 0.75)).norm(), 0.0, 1e-14);
}

TEST(ThrusterGeometry, InfluenceMatricesHoldThePerNewtonTorqueAndForce) {
  const auto L = fig31_layout(kP, kL1, kL2, kL3, Vec3(0.3, -0.1, 0.2));
  const Vec3 com(0.4, 0.1, -0.3);
  const auto T = torque_influence(L.thrusters, com);
  const auto W = wrench_influence(L.thrusters, com);
  ASSERT_EQ(T.cols(), 12);
  ASSERT_EQ(W.cols(), 12);
  Eigen::VectorXd f(12);
  for (int i = 0; i < 12; ++i) f(i) = 0.5 + 0.7 * i;
  for (int i = 0; i < 12; ++i) {
    const auto& t = L.thrusters[i];
    EXPECT_NEAR((T.col(i) * kP - torque_B(t, com)).norm(), 0.0, 1e-13);
    EXPECT_NEAR((W.col(i).head<3>() - T.col(i)).norm(), 0.0, 0.0);
    EXPECT_NEAR((W.col(i).tail<3>() - t.direction_B).norm(), 0.0, 0.0);
  }
  EXPECT_NEAR((T * f - torque_B(L.thrusters, com, f)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((W.bottomRows<3>() * f - force_B(L.thrusters, f)).norm(), 0.0, 1e-12);
}

// Book §3.1: A1A1 M_x = +P L1, A2A2 -P L1, B1B1/B2B2 +-P L2 about y, C1C1/C2C2 +-P L3 about z,
// each pair a pure couple (no net force).
TEST(Fig31Layout, EveryPairIsAPureCoupleOfPLAboutItsAxis) {
  const Vec3 centre(0.25, -0.5, 1.0);
  const auto L = fig31_layout(kP, kL1, kL2, kL3, centre);
  ASSERT_EQ(L.thrusters.size(), 12u);
  ASSERT_EQ(L.pairs.size(), 6u);
  const char* names[] = {"A1a", "A1b", "A2a", "A2b", "B1a", "B1b", "B2a", "B2b", "C1a", "C1b", "C2a", "C2b"};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(L.thrusters[i].name, names[i]);
  const double arm[] = {kL1, kL1, kL2, kL2, kL3, kL3};
  const int axis[] = {0, 0, 1, 1, 2, 2};
  const int sign[] = {+1, -1, +1, -1, +1, -1};
  for (int k = 0; k < 6; ++k) {
    const auto& pr = L.pairs[k];
    EXPECT_EQ(pr.axis, axis[k]);
    EXPECT_EQ(pr.sign, sign[k]);
    EXPECT_EQ(pr.arm_m, arm[k]);
    const auto& a = L.thrusters[pr.first];
    const auto& b = L.thrusters[pr.second];
    const auto chk = check_pure_couple(a, b);
    EXPECT_TRUE(chk.is_pure_couple);
    EXPECT_EQ(chk.net_force_N, 0.0);  // exactly antiparallel unit directions
    const Vec3 expected = sign[k] * kP * arm[k] * Vec3::Unit(axis[k]);
    EXPECT_NEAR((chk.torque_B - expected).norm(), 0.0, 1e-14 * kP * arm[k]) << a.name;
    // The book's geometry: both nozzle axes in the plane through the centre perpendicular to the
    // pair's axis, antiparallel, their lines of action arm apart.
    const Vec3 e = Vec3::Unit(axis[k]);
    EXPECT_EQ((a.position_B - centre).dot(e), 0.0);
    EXPECT_EQ((b.position_B - centre).dot(e), 0.0);
    EXPECT_EQ(a.direction_B.dot(e), 0.0);
    EXPECT_EQ(b.direction_B.dot(e), 0.0);
    EXPECT_EQ(a.direction_B.dot(b.direction_B), -1.0);
    EXPECT_NEAR((a.position_B - b.position_B).cross(a.direction_B).norm(), arm[k], 1e-15);
  }
}

TEST(Fig31Layout, ACouplesTorqueDoesNotDependOnTheCentreOfMass) {
  const auto L = fig31_layout(kP, kL1, kL2, kL3);
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 com(u(rng), u(rng), u(rng));
    for (const auto& pr : L.pairs) {
      Eigen::VectorXd f = Eigen::VectorXd::Zero(12);
      f(pr.first) = f(pr.second) = kP;
      const Vec3 expected = pr.sign * kP * pr.arm_m * Vec3::Unit(pr.axis);
      // rounding of (r - c) x F with |r - c| <= 3 m, |F| = 10 N: a few 1e-15 of 30 N m
      EXPECT_NEAR((torque_B(L.thrusters, com, f) - expected).norm(), 0.0, 1e-13);
      EXPECT_EQ(force_B(L.thrusters, f).norm(), 0.0);
      // ...whereas one thruster alone does depend on it: tau(c) = tau(0) - c x F
      const auto& a = L.thrusters[pr.first];
      EXPECT_NEAR((torque_B(a, com) - (torque_B(a, Vec3::Zero()) - com.cross(force_B(a)))).norm(), 0.0, 1e-13);
    }
  }
}

TEST(PureCouple, ANonCouplePairIsReported) {
  const ThrusterGeometry a{"a", Vec3(0, 1, 0), Vec3(0, 0, 1), 2.0};
  const ThrusterGeometry b{"b", Vec3(0, -1, 0), Vec3(0, 0.6, -0.8), 2.0};
  const auto chk = check_pure_couple(a, b);
  EXPECT_FALSE(chk.is_pure_couple);
  EXPECT_NEAR(chk.net_force_N, 2.0 * Vec3(0, 0.6, 0.2).norm(), 1e-15);
}

// Book §1.10 (digest book_ch1 §4.2 rows 39-43).
TEST(PropellantPresets, TheBooksSpecificImpulses) {
  struct Row { const char* name; double lo, hi; };
  const Row rows[] = {{"h2o2", 150, 150}, {"hydrazine", 180, 230}, {"bipropellant", 300, 400},
                      {"electrothermal", 200, 250}, {"spt", 1000, 1500}};
  for (const auto& r : rows) {
    const auto p = propellant_preset(r.name);
    EXPECT_EQ(p.isp_min_s, r.lo) << r.name;
    EXPECT_EQ(p.isp_max_s, r.hi) << r.name;
    EXPECT_EQ(p.isp_nominal_s, 0.5 * (r.lo + r.hi)) << r.name;
    EXPECT_NE(p.source.find("§1.10"), std::string::npos) << r.name;
  }
  EXPECT_EQ(propellant_preset_names().size(), 5u);
  expect_invalid([] { propellant_preset("cold_gas"); }, "gives no specific impulse");
  expect_invalid([] { propellant_preset("xenon"); }, "known: h2o2, hydrazine");
}

// [E10.2] q = w / g, [E10.3] q' = w in m/s; [E10.1] P = m_c w; dm = P dt / (g q).
TEST(SpecificImpulse, ExhaustVelocityMassFlowAndPropellantUsed) {
  EXPECT_NEAR(exhaust_velocity_m_s(150.0), 1470.9975, 1e-10);                 // 9.80665 * 150
  EXPECT_NEAR(exhaust_velocity_m_s(150.0, kBookGravity_m_s2), 1470.0, 1e-10);  // book g = 9.8
  EXPECT_NEAR(isp_seconds_from_exhaust_velocity(1470.0, kBookGravity_m_s2), 150.0, 1e-12);  // thruster.hpp
  // the assembly's thruster parameters give the same geometry and the same w and m_c
  ThrusterParams tp;
  tp.name = "J";
  tp.position_B = Vec3(0.1, 0.2, 0.3);
  tp.direction_B = Vec3(0, 0, 1);
  tp.thrust_N = 10.0;
  tp.isp_s = 200.0;
  tp.isp_gravity_m_s2 = 9.8;
  const auto tg = thruster_geometry(tp);
  EXPECT_EQ(tg.name, "J");
  EXPECT_EQ((torque_B(tg, Vec3::Zero()) - torque_B(tp)).norm(), 0.0);
  EXPECT_EQ(exhaust_velocity_m_s(tp.isp_s, tp.isp_gravity_m_s2), exhaust_velocity_m_s(tp));
  EXPECT_EQ(mass_flow_kg_s(tp.thrust_N, tp.isp_s, tp.isp_gravity_m_s2), mass_flow_kg_s(tp));
  EXPECT_NEAR(mass_flow_kg_s(10.0, 200.0, 9.8), 10.0 / 1960.0, 1e-18);
  EXPECT_NEAR(propellant_used_kg(10.0, 10.0, 200.0, 9.8), 100.0 / 1960.0, 1e-17);
  expect_invalid([] { exhaust_velocity_m_s(-1.0); }, "isp_s");
  expect_invalid([] { propellant_used_kg(1.0, -1.0, 200.0); }, "on_time_s");
}

TEST(ThrusterGeometry, BadInputsAreRefusedWithTheirName) {
  expect_invalid([] { validate_thruster({"z", Vec3::Zero(), Vec3::Zero(), 1.0}); }, "thruster 'z': direction_B must be a unit vector");
  expect_invalid([] { validate_thruster({"h", Vec3::Zero(), Vec3(0.5, 0, 0), 1.0}); }, "direction_B must be a unit vector");
  expect_invalid([] { validate_thruster({"n", Vec3::Zero(), Vec3::UnitX(), -2.0}); }, "thruster 'n': thrust_N must be finite and > 0");
  expect_invalid([] { validate_thruster({"p", Vec3(NAN, 0, 0), Vec3::UnitX(), 1.0}); }, "position_B must be finite");
  expect_invalid([] { validate_thruster_set({}); }, "must not be empty");
  expect_invalid([] { validate_thruster_set({{"d", Vec3::Zero(), Vec3::UnitX(), 1.0}, {"d", Vec3::Zero(), Vec3::UnitY(), 1.0}}); },
                 "duplicate thruster name 'd'");
  const ThrusterGeometry ok{"ok", Vec3::Zero(), Vec3::UnitX(), 1.0};
  expect_invalid([&] { torque_B(ok, Vec3(0, NAN, 0)); }, "com_B must be finite");
  expect_invalid([&] { force_B(ok, -1.0); }, "thrust_N must be finite and >= 0");
  expect_invalid([] { fig31_layout(10.0, 0.0, 1.0, 1.0); }, "L1_m must be finite and > 0");
  expect_invalid([&] { torque_influence({ok, {"bad", Vec3::Zero(), Vec3::Zero(), 1.0}}, Vec3::Zero()); }, "thruster 'bad'");
}

}  // namespace
}  // namespace kosmodyn::models::actuators
