// RHS-level tests of the spatial formation model (models/tether_spatial): the pieces against
// closed forms, and the assembled right-hand side against Newton-Euler conservation laws.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/tether_spatial.hpp"

using namespace kosmodyn;
using models::Mat3;
using models::Vec3;

namespace {

constexpr double kPi = math::kPi;

Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  math::Quat q(n(rng), n(rng), n(rng), n(rng));
  return math::dcm_from_quat(math::quat_normalized(q));
}

// A deliberately irregular formation: 3 satellites, one a point mass, non-spherical inertias,
// off-centre attachments and thrust points, different stiffnesses.
models::SpatialFormationModel irregular_model() {
  models::SpatialFormationModel m;
  m.hub.mass_kg = 200.0;
  m.hub.J_B << 320.0, 5.0, -3.0, 5.0, 340.0, 2.0, -3.0, 2.0, 352.0;
  m.hub.k_theta_Nms = 0.0;
  for (int k = 0; k < 3; ++k) {
    models::SpatialSatellite s;
    s.mass_kg = 20.0 + 2.0 * k;
    s.rigid = k != 1;
    s.J_B = Vec3(0.30, 0.32, 0.35 + 0.01 * k).asDiagonal();
    s.attach_B = s.rigid ? Vec3(0.2, 0.01 * k, -0.02) : Vec3::Zero();
    const double a = 2.0 * kPi * k / 3.0;
    s.hub_attach_B = Vec3(2.0 * std::cos(a) - 0.2, 2.0 * std::sin(a), 0.05 * k);
    s.stiffness_N = 7070.0 * (1.0 + 0.1 * k);
    s.thrust_N = 2.0;
    s.thrust_dir_B = models::nominal_rigid_thrust_dir_B(kPi / 3.0);
    s.thrust_point_B = Vec3(0.0, 0.0, 0.05);
    m.satellites.push_back(s);
  }
  m.gravity.enabled = false;
  return m;
}

struct Setup {
  models::SpatialFormationModel model;
  models::SpatialLayout layout;
  models::SpatialModes modes;
  std::vector<double> x, brake;
  models::SpatialWorkspace ws;
};

// A random state with every tether stretched by 0.01-0.1 %.
Setup random_setup(std::uint64_t seed, bool gravity) {
  Setup s;
  s.model = irregular_model();
  s.model.gravity.enabled = gravity;
  s.layout = models::make_spatial_layout(s.model);
  const std::size_t n = s.model.satellites.size();
  s.modes.taut.assign(n, 1);
  s.modes.reel.assign(n, models::ReelMode::Held);
  s.modes.thrust_on = false;
  s.brake.assign(n, 0.0);
  s.ws.resize(n);
  s.x.assign(s.layout.size, 0.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A small test "planet" (mu = 2e5 m^3/s^2 at 2 km) keeps every energy term moderate, so the
  // finite-difference check is not drowned in round-off; the law (a central force) is the same.
  if (gravity) s.model.gravity.mu_m3ps2 = 2e5;
  models::store3(gravity ? Vec3(2000.0, 300.0, -100.0) : Vec3(3.0, -2.0, 1.0), s.x.data() + s.layout.hub.r);
  models::store3(Vec3(u(rng), 1.0 + u(rng), u(rng)), s.x.data() + s.layout.hub.v);
  const Mat3 C_hub = random_rotation(rng);
  models::store_attitude(C_hub, s.x.data() + s.layout.hub.q);
  models::store3(Vec3(0.05 * u(rng), 0.05 * u(rng), 0.1), s.x.data() + s.layout.hub.w);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& sat = s.model.satellites[k];
    const auto& o = s.layout.sat[k];
    Mat3 C = Mat3::Identity();
    if (sat.rigid) {
      C = random_rotation(rng);
      models::store_attitude(C, s.x.data() + o.q);
      models::store3(Vec3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), s.x.data() + o.w);
    }
    const Vec3 dir = Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
    const double L = 50.0 + 400.0 * (1.0 + u(rng));
    const double d = L * (1.0 + 1e-4 * (2.0 + u(rng)));
    // satellite CM = hub attach + d dir - satellite attach
    const Vec3 attach_I = sat.rigid ? Vec3(C.transpose() * sat.attach_B) : sat.attach_B;
    const Vec3 r_SH = C_hub.transpose() * sat.hub_attach_B + d * dir - attach_I;
    models::store3(r_SH, s.x.data() + o.r);
    models::store3(Vec3(u(rng), u(rng), u(rng)), s.x.data() + o.v);
    s.x[o.L] = L;
    s.x[o.L_dot] = 0.0;
  }
  return s;
}

std::vector<double> rhs(Setup& s) {
  std::vector<double> xd(s.x.size(), 0.0);
  models::SpatialInputs in{s.brake.data()};
  EXPECT_TRUE(models::spatial_derivatives(s.model, s.layout, s.modes, in, s.x.data(), xd.data(), s.ws));
  return xd;
}

// Directional derivative of f along xdot by central differences (h chosen so that the
// truncation error, O(h^2), is far below the tolerances used).
template <class F>
auto directional(const Setup& s, const std::vector<double>& xd, double h, F f) {
  std::vector<double> xp = s.x, xm = s.x;
  for (std::size_t i = 0; i < xp.size(); ++i) {
    xp[i] += h * xd[i];
    xm[i] -= h * xd[i];
  }
  return (f(xp.data()) - f(xm.data())) / (2.0 * h);
}

}  // namespace

TEST(TetherSpatial, TensionIsEq13) {
  // paper eq. (13): T = C (d - L)/L; C = 7070 N (Table 2), L = 1000 m, 0.1414 m stretch.
  EXPECT_NEAR(models::tether_tension_taut(7070.0, 1000.1414, 1000.0), 7070.0 * 0.1414 / 1000.0, 1e-12);
  EXPECT_NEAR(models::tether_tension_taut(7070.0, 1000.1414, 1000.0), 0.99970, 1e-5);
  // Elastic energy is the integral of the tension over the stretch: C e^2 / (2 L).
  EXPECT_NEAR(models::tether_elastic_energy(7070.0, 1000.1414, 1000.0), 0.5 * 7070.0 * 0.1414 * 0.1414 / 1000.0, 1e-12);
}

TEST(TetherSpatial, PointMassThrustAtPhiToTether) {
  const double phi = kPi / 3.0;  // paper Table 1
  const Vec3 F = models::point_mass_thrust_I(2.0, phi, Vec3::UnitX(), Vec3::UnitZ());
  EXPECT_NEAR(F.x(), 1.0, 1e-15);                // F cos(phi) outward: the planar Q_l = 3 F cos(phi)
  EXPECT_NEAR(F.y(), 2.0 * std::sin(phi), 1e-15);  // in the spin sense (positive about z)
  EXPECT_NEAR(F.z(), 0.0, 1e-15);
  // A rigid satellite in its nominal attitude (e_x toward the hub, e_z on the spin axis)
  // produces the same force from nominal_rigid_thrust_dir_B.
  const Vec3 u = Vec3(std::cos(0.7), std::sin(0.7), 0.0);
  Mat3 C;  // rows e_x, e_y, e_z in OXYZ
  C.row(0) = -u.transpose();
  C.row(2) = Vec3::UnitZ().transpose();
  C.row(1) = Vec3(C.row(2).transpose().cross(C.row(0).transpose())).transpose();
  const Vec3 F_rigid = C.transpose() * (2.0 * models::nominal_rigid_thrust_dir_B(phi));
  EXPECT_LT((F_rigid - models::point_mass_thrust_I(2.0, phi, u, Vec3::UnitZ())).norm(), 1e-15);
}

TEST(TetherSpatial, AlphaAnglesEq21) {
  const Vec3 dr(300.0, 400.0, 0.0);
  const Vec3 u = dr.normalized();
  EXPECT_NEAR(models::alpha_satellite(dr, -u), 0.0, 1e-7);  // nominal: e_x toward the hub
  // Tilt e_x by 10 deg about z: alpha = 10 deg.
  const double a = 10.0 * kPi / 180.0;
  const Vec3 ex = -(std::cos(a) * u + std::sin(a) * Vec3::UnitZ().cross(u));
  EXPECT_NEAR(models::alpha_satellite(dr, ex), a, 1e-12);
  EXPECT_NEAR(models::alpha_hub(dr, 2.0 * u), 0.0, 1e-7);
  EXPECT_NEAR(models::alpha_hub(dr, Vec3(-400.0, 300.0, 0.0)), kPi / 2.0, 1e-12);
}

TEST(TetherSpatial, SpinRatesOfARigidRotation) {
  // A rigid rotation at w about z: every tether rate (digest §10.7) and the formation rate are w.
  const double w = 0.1;
  const Vec3 W = w * Vec3::UnitZ();
  for (double a : {0.0, 2.0, 4.0}) {
    const Vec3 dr = 1000.0 * Vec3(std::cos(a), std::sin(a), 0.0);
    EXPECT_NEAR(models::tether_spin_rate(dr, W.cross(dr), Vec3::UnitZ()), w, 1e-15);
  }
  models::SpatialFormationModel m;
  for (int k = 0; k < 3; ++k) m.satellites.push_back({});
  const auto L = models::make_spatial_layout(m);
  std::vector<double> x(L.size, 0.0);
  models::store_attitude(Mat3::Identity(), x.data() + L.hub.q);
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * kPi * k / 3.0;
    const Vec3 r = 1002.0 * Vec3(std::cos(a), std::sin(a), 0.0);
    models::store3(r, x.data() + L.sat[k].r);
    models::store3(W.cross(r), x.data() + L.sat[k].v);
  }
  const Vec3 Om = models::formation_spin_rate_I(m, L, x.data());
  EXPECT_NEAR(Om.z(), w, 1e-15);
  EXPECT_NEAR(Om.head<2>().norm(), 0.0, 1e-15);
}

TEST(TetherSpatial, NewtonsThirdLawAndMomentumOfTheFreeSystem) {
  // No gravity, no thrust, no torques: the tether forces are internal, so the total linear
  // momentum rate is zero (Newton's third law) and so is the angular momentum rate.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto s = random_setup(seed, false);
    const auto xd = rhs(s);
    const double m_c = s.model.hub.mass_kg;
    const Vec3 a_hub = models::load3(xd.data() + s.layout.hub.v);
    Vec3 P_dot = m_c * a_hub;
    double F_scale = 0.0;
    for (std::size_t k = 0; k < s.layout.sat.size(); ++k) {
      P_dot += s.model.satellites[k].mass_kg * (a_hub + models::load3(xd.data() + s.layout.sat[k].v));
      F_scale += s.ws.tension_N[k];
      EXPECT_GT(s.ws.tension_N[k], 0.5);  // really stretched
    }
    EXPECT_LT(P_dot.norm(), 1e-13 * F_scale) << "seed " << seed;
    const Vec3 H_dot = directional(s, xd, 1e-4, [&](const double* x) {
      return models::angular_momentum_origin_I(s.model, s.layout, x);
    });
    // Scale: tension x lever arm (~1 km) ~ 1e3 N m; the central difference of H is exact for
    // the quadratic terms and O(h^2 |C''|) for the DCM part.
    EXPECT_LT(H_dot.norm(), 1e-9 * F_scale * 1000.0) << "seed " << seed;
  }
}

TEST(TetherSpatial, EnergyOfTheElasticTetherIsConserved) {
  // Reels held, no thrust, no damping, no alignment torque: kinetic + elastic (+ gravity)
  // energy is conserved; its rate along the flow must vanish.
  for (bool gravity : {false, true}) {
    auto s = random_setup(7, gravity);
    const auto xd = rhs(s);
    const double E_dot = directional(s, xd, 1e-3, [&](const double* x) {
      return models::total_energy(s.model, s.layout, s.modes, x);
    });
    // Power scale: tension (~1-10 N) x relative speed (~1 m/s).
    EXPECT_LT(std::abs(E_dot), 1e-6) << "gravity " << gravity;
    if (gravity) {
      const Vec3 H_dot = directional(s, xd, 1e-3, [&](const double* x) {
        return models::angular_momentum_origin_I(s.model, s.layout, x);
      });
      // The central force keeps H about the planet's centre constant. Scale: the gravity torque
      // on one body about the centre, m g r ~ 20 * 0.05 * 800 = 800 N m; round-off of the
      // difference quotient ~ |H| eps / h ~ 3e-8.
      EXPECT_LT(H_dot.norm(), 1e-6) << "central gravity";
    }
  }
}

TEST(TetherSpatial, J2FieldIsConservativeAndAxisymmetric) {
  // With J2 (models/orbit) the field is still conservative, and symmetric about the pole z: the
  // energy and H_z are conserved (test planet: mu = 2e5, R = 1000 m, J2 = 0.05).
  auto s = random_setup(13, true);
  s.model.gravity.j2_enabled = true;
  s.model.gravity.j2 = 0.05;
  s.model.gravity.radius_m = 1000.0;
  const auto xd = rhs(s);
  const double E_dot = directional(s, xd, 1e-3, [&](const double* x) { return models::total_energy(s.model, s.layout, s.modes, x); });
  EXPECT_LT(std::abs(E_dot), 1e-6);
  const Vec3 H_dot = directional(s, xd, 1e-3, [&](const double* x) { return models::angular_momentum_origin_I(s.model, s.layout, x); });
  EXPECT_LT(std::abs(H_dot.z()), 1e-6);
  EXPECT_GT(H_dot.head<2>().norm(), 1e-3);  // the J2 torque about x, y is real
}

TEST(TetherSpatial, AlignmentTorqueIsExternalAndThrustChangesMomentum) {
  // digest §10.16: M_theta acts on the hub alone, so dH/dt = M_theta e_zc; thrust adds sum F_k
  // to dP/dt and its moment to dH/dt.
  auto s = random_setup(11, false);
  s.model.hub.k_theta_Nms = -100.0;  // paper Table 1
  s.modes.thrust_on = true;
  const auto xd = rhs(s);
  const Vec3 e_zc = models::load_attitude(s.x.data() + s.layout.hub.q).row(2).transpose();
  EXPECT_GT(std::abs(s.ws.M_theta_Nm), 1e-3);
  Vec3 F_sum = Vec3::Zero(), M_thrust = Vec3::Zero();
  const Vec3 r_hub = models::load3(s.x.data() + s.layout.hub.r);
  for (std::size_t k = 0; k < s.layout.sat.size(); ++k) {
    const auto& sat = s.model.satellites[k];
    F_sum += s.ws.thrust_I[k];
    Vec3 p = r_hub + models::load3(s.x.data() + s.layout.sat[k].r);
    if (sat.rigid) p += models::load_attitude(s.x.data() + s.layout.sat[k].q).transpose() * sat.thrust_point_B;
    M_thrust += p.cross(s.ws.thrust_I[k]);
  }
  const Vec3 P_dot = directional(s, xd, 1e-4, [&](const double* x) { return models::linear_momentum_I(s.model, s.layout, x); });
  EXPECT_LT((P_dot - F_sum).norm(), 1e-9);  // |F| ~ 6 N; round-off |P| eps / h ~ 1e-10
  const Vec3 H_dot = directional(s, xd, 1e-4, [&](const double* x) {
    return models::angular_momentum_origin_I(s.model, s.layout, x);
  });
  EXPECT_LT((H_dot - (s.ws.M_theta_Nm * e_zc + M_thrust)).norm(), 1e-6);
}

TEST(TetherSpatial, SlackTetherCarriesNoForce) {
  auto s = random_setup(5, false);
  s.modes.taut = {0, 0, 0};
  const auto xd = rhs(s);
  // Without tether forces every body moves freely: zero accelerations (no gravity), and the
  // rigid bodies' Euler equations reduce to torque-free motion.
  EXPECT_LT(models::load3(xd.data() + s.layout.hub.v).norm(), 1e-15);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(s.ws.tension_N[k], 0.0);
}

TEST(TetherSpatial, DeployerEquation15) {
  // m_in L'' = T - U while paying out (paper eq. (15)); stopped reels do not move.
  auto s = random_setup(9, false);
  s.modes.reel = {models::ReelMode::Paying, models::ReelMode::Stopped, models::ReelMode::Held};
  s.brake = {0.3, 0.3, 0.3};
  const auto x_L = s.x[s.layout.sat[0].L_dot] = 0.25;
  const auto xd = rhs(s);
  EXPECT_DOUBLE_EQ(xd[s.layout.sat[0].L], x_L);
  EXPECT_NEAR(xd[s.layout.sat[0].L_dot], (s.ws.tension_N[0] - 0.3) / 0.2, 1e-12);  // m_in = 0.2 kg, Table 2
  EXPECT_EQ(xd[s.layout.sat[1].L], 0.0);
  EXPECT_EQ(xd[s.layout.sat[1].L_dot], 0.0);
  EXPECT_EQ(xd[s.layout.sat[2].L_dot], 0.0);
}

TEST(TetherSpatial, ValidateRejectsNonPhysicalInput) {
  auto m = irregular_model();
  EXPECT_NO_THROW(models::validate(m));
  auto bad = m;
  bad.satellites[0].stiffness_N = 0.0;
  EXPECT_THROW(models::validate(bad), std::invalid_argument);
  bad = m;
  bad.hub.J_B(0, 0) = 1.0;  // 1 + 340 < 352: not a body
  EXPECT_THROW(models::validate(bad), std::invalid_argument);
  bad = m;
  bad.hub.k_theta_Nms = 5.0;
  EXPECT_THROW(models::validate(bad), std::invalid_argument);
  bad = m;
  bad.satellites[2].rate_damping_Nms = 0.1;
  EXPECT_THROW(models::validate(bad), std::invalid_argument);
}
